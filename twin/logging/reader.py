"""Read a run log back: metadata, attachments, and every channel decoded into numpy arrays.

The per-cycle channels decode by their message encoding (JSON or CDR) into the same arrays.
A finalized log is read completely; a `PATH.part` left by a crash is read up to its last intact
record (`Run.complete` is False). Anything that is not an MCAP raises `UnreadableLog`, an MCAP that
is not a ruckig-twin run raises `ForeignLog`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from mcap.records import Attachment, Channel, Footer, Message, Metadata
from mcap.stream_reader import StreamReader

from twin.logging import cdr, json_cycle
from twin.logging.channels import (
    CLOSE_METADATA,
    ENCODING_METADATA_KEY,
    RUN_METADATA,
    TOPIC_AXES,
    TOPIC_INPUT,
    TOPIC_IO,
    TOPIC_LOG,
    TOPIC_OUTPUT,
    TOPIC_SCENE,
    TOPIC_TF,
    axes_message,
    input_message,
    output_message,
)
from twin.logging.scene import FrameTransformsMessage
from twin.otg import contract as otg_fields

MCAP_MAGIC = b"\x89MCAP0\r\n"


class LogError(Exception):
    """A log that cannot be used; the message names the file."""


class UnreadableLog(LogError):
    pass


class ForeignLog(LogError):
    pass


@dataclass
class Run:
    path: Path
    complete: bool  # finalized by McapRecorder.close and read to its footer
    stopped: str | None  # why reading stopped before the footer (truncated by a crash, damaged)
    info: dict[str, str]  # the ruckig-twin.run metadata
    closed: dict[str, str] | None  # the ruckig-twin.closed metadata (cycles, events)
    attachments: dict[str, bytes]
    counts: dict[str, int]  # messages per topic
    encoding: str | None  # of the per-cycle channels: "json" or "cdr" (None: unknown, no cycle logged)
    input: np.ndarray  # structured, one row per cycle (fields of ruckig_twin/msg/OtgInput)
    output: np.ndarray
    axes: np.ndarray  # structured (cycles, drives): fields of ruckig_twin/msg/AxisState
    transforms: np.ndarray  # (cycles, frames, 7): x y z qx qy qz qw
    scene: dict | None
    logs: list[dict] = field(default_factory=list)
    io: list[dict] = field(default_factory=list)  # an SCL program's digital I/O at each change (/plc/io)

    @property
    def dofs(self) -> int:
        return int(self.info["dofs"])

    @property
    def axis_names(self) -> list[str]:
        return json.loads(self.info["axis_names"])

    @property
    def frames(self) -> list[str]:
        return json.loads(self.info["frames"])

    @property
    def cycle_time(self) -> float:
        return float(self.info["cycle_time"])

    @property
    def otg_backend(self) -> str:
        return self.info["otg_backend"]

    @property
    def cycles(self) -> int:
        """Cycles with both the OTG input and output logged."""
        return min(len(self.input), len(self.output))

    def otg_input(self, cycle: int) -> dict[str, Any]:
        """The logged OTG input of a cycle, in the form of `CycleRecord.otg_input`."""
        row = self.input[cycle]
        record: dict[str, Any] = {name: row[name].tolist() for name in otg_fields.INPUT_VECTORS}
        for name in otg_fields.INPUT_OPTIONAL_VECTORS:
            record[name] = row[name].tolist() if row[f"has_{name}"] else None
        for name in otg_fields.INPUT_ENUMS:
            record[name] = int(row[name])
        for name in otg_fields.INPUT_OPTIONAL_ENUM_VECTORS:
            record[name] = row[name].tolist() if row[f"has_{name}"] else None
        record["enabled"] = row["enabled"].tolist()
        record["minimum_duration"] = float(row["minimum_duration"]) if row["has_minimum_duration"] else None
        return record


def _records(path: Path) -> tuple[list, str | None]:
    """All records up to the end of the file or the first damaged one, and why reading stopped
    early (None: the whole file, footer included, was read)."""
    try:
        with open(path, "rb") as stream:
            if stream.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
                raise UnreadableLog(f"{path}: not an MCAP file")
            stream.seek(0)
            records = []
            try:
                for record in StreamReader(stream, validate_crcs=True).records:
                    records.append(record)
            except Exception as exc:  # a truncated or damaged tail: keep what was read before it
                return records, f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
    except OSError as exc:
        raise UnreadableLog(f"{path}: {exc.strerror or exc}") from None
    return records, None if any(isinstance(r, Footer) for r in records) else "no footer"


def read_run(path: str | Path) -> Run:
    path = Path(path)
    records, stopped = _records(path)
    topics: dict[int, str] = {}
    encodings: dict[str, str] = {}  # message encoding per topic
    payloads: dict[str, list[bytes]] = {}
    metadata: dict[str, dict[str, str]] = {}
    attachments: dict[str, bytes] = {}
    for record in records:
        if isinstance(record, Message):
            topic = topics.get(record.channel_id)
            if topic is not None:
                payloads[topic].append(record.data)
        elif isinstance(record, Channel):
            if record.id not in topics:
                topics[record.id] = record.topic
                encodings[record.topic] = record.message_encoding
                payloads.setdefault(record.topic, [])
        elif isinstance(record, Metadata):
            metadata[record.name] = dict(record.metadata)
        elif isinstance(record, Attachment):
            attachments[record.name] = bytes(record.data)
    if not records:
        raise UnreadableLog(f"{path}: no MCAP records could be read" + (f" ({stopped})" if stopped else ""))
    info = metadata.get(RUN_METADATA)
    if info is None and stopped not in (None, "no footer"):
        raise UnreadableLog(f"{path}: a damaged MCAP file: reading stopped before the run metadata ({stopped})")
    if info is None:
        raise ForeignLog(f"{path}: an MCAP file, but not a ruckig-twin run log (no {RUN_METADATA} metadata)")
    for topic in (TOPIC_INPUT, TOPIC_OUTPUT, TOPIC_AXES, TOPIC_TF):
        payloads.setdefault(topic, [])  # a channel appears in the file with its first message
    try:
        dofs = int(info["dofs"])
        frames = json.loads(info["frames"])
        drives = len(json.loads(info["axis_names"]))

        def decoded(topic: str, message):
            encoding = encodings.get(topic, cdr.MESSAGE_ENCODING)
            if encoding == json_cycle.MESSAGE_ENCODING:
                return json_cycle.decode_message(message, payloads[topic])
            if encoding == cdr.MESSAGE_ENCODING:
                return message.decode(payloads[topic])
            raise ValueError(f"{topic}: message encoding {encoding!r}")

        if encodings.get(TOPIC_TF) == json_cycle.MESSAGE_ENCODING:
            transforms = json_cycle.decode_transforms(frames, payloads[TOPIC_TF])
        elif encodings.get(TOPIC_TF, cdr.MESSAGE_ENCODING) == cdr.MESSAGE_ENCODING:
            transforms = FrameTransformsMessage(frames).decode(payloads[TOPIC_TF])
        else:
            raise ValueError(f"{TOPIC_TF}: message encoding {encodings[TOPIC_TF]!r}")
        return Run(
            path=path,
            complete=stopped is None,
            stopped=stopped,
            info=info,
            closed=metadata.get(CLOSE_METADATA),
            attachments=attachments,
            counts={topic: len(messages) for topic, messages in payloads.items()},
            encoding=encodings.get(TOPIC_INPUT, info.get(ENCODING_METADATA_KEY)),
            input=decoded(TOPIC_INPUT, input_message(dofs)),
            output=decoded(TOPIC_OUTPUT, output_message(dofs)),
            axes=decoded(TOPIC_AXES, axes_message(drives))["axes"],
            transforms=transforms,
            scene=json.loads(payloads[TOPIC_SCENE][0]) if payloads.get(TOPIC_SCENE) else None,
            logs=[json.loads(m) for m in payloads.get(TOPIC_LOG, [])],
            io=[json.loads(m) for m in payloads.get(TOPIC_IO, [])],
        )
    except (KeyError, TypeError, ValueError) as exc:
        raise ForeignLog(f"{path}: a ruckig-twin log this version cannot decode ({exc})") from None
