"""`McapRecorder`: a `twin.sim.recording.Recorder` that writes a run to an MCAP file for Foxglove.

The file is written through foxglove-sdk (Rust, zstd chunks with CRCs) to `PATH.part` and renamed to
`PATH` when the recorder closes, so `PATH` only ever names a finalized log. `close()` is
idempotent and also runs at interpreter exit; a Ctrl-C that arrives while a cycle is being logged is
held until that cycle is on every channel. After a hard crash (SIGKILL, power loss) `PATH.part`
keeps every completed chunk and `twin.logging.reader` reads it back as an incomplete run.
"""

from __future__ import annotations

import json
import os
import signal
import threading
import weakref
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import foxglove
import mujoco
from foxglove import Channel, Context, Schema
from foxglove.mcap import MCAPCompression, MCAPWriteOptions

from twin.logging import cdr, json_cycle
from twin.logging.channels import (
    CLOSE_METADATA,
    ENCODING_METADATA_KEY,
    EPOCH_NS,
    IO_SCHEMA_NAME,
    LOG_LEVELS,
    LOG_SCHEMA,
    LOG_SCHEMA_NAME,
    RUN_METADATA,
    SCENE_SCHEMA,
    SCENE_SCHEMA_NAME,
    TOPIC_AXES,
    TOPIC_INPUT,
    TOPIC_IO,
    TOPIC_LOG,
    TOPIC_OUTPUT,
    TOPIC_SCENE,
    TOPIC_TF,
    BatchEncoder,
    CycleEncoder,
    io_schema,
    log_time,
    time_json,
)
from twin.logging.metadata import run_metadata
from twin.logging.reader import LogError
from twin.logging.scene import (
    FRAME_TRANSFORMS_DEFINITION,
    FRAME_TRANSFORMS_SCHEMA_NAME,
    FrameTransformsMessage,
    TransformBatchPacker,
    TransformPacker,
    body_name,
    frame_bodies,
    scene_update,
)
from twin.sim.recording import CycleBatch, CycleRecord, RunInfo

ENCODINGS = ("cdr", "json")  # of the per-cycle channels: compact, fast CDR (the default), or JSON text
DEFAULT_ENCODING = "cdr"

LIVE_SCENE_TOPIC = "/live/scene"  # the scene again for clients that join the live view late
def part_path(path: Path) -> Path:
    return path.with_name(path.name + ".part")



class _SceneResender(foxglove.websocket.ServerListener):
    """Sends the scene to each live client that subscribes to it (set once the run starts)."""

    def __init__(self):
        self.channel: Channel | None = None
        self.payload = b""

    def on_subscribe(self, client, channel) -> None:
        if channel.topic == LIVE_SCENE_TOPIC and self.channel is not None:
            self.channel.log(self.payload, log_time=EPOCH_NS)


class _Session:
    """Everything `close` needs, kept apart from the recorder so a finalizer can reach it."""

    def __init__(self, path: Path):
        self.path = path
        self.part = part_path(path)
        self.context: Any = None  # channels close when their context is dropped
        self.writer: Any = None
        self.server: Any = None
        self.cycles = 0
        self.events = 0
        self.busy = False  # inside the log calls of one cycle or event
        self.interrupted = False  # a Ctrl-C arrived while busy: raised once the cycle is complete
        self._previous_handler: Any = None

    def defer_interrupts(self) -> None:
        """Hold a Ctrl-C that arrives between a cycle's log calls until the cycle is complete
        (only when Python's default SIGINT handler is installed and we run in the main thread)."""
        if threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            self._previous_handler = signal.default_int_handler
            signal.signal(signal.SIGINT, self._on_interrupt)

    def _on_interrupt(self, signum, frame) -> None:
        if self.busy:
            self.interrupted = True
        else:
            raise KeyboardInterrupt

    @contextmanager
    def held(self):
        """Run the block with a Ctrl-C held until it is done, then raise the one held (none after an error)."""
        self.busy = True
        try:
            yield
        finally:
            self.busy = False
        self.raise_held()

    def raise_held(self) -> None:
        if self.interrupted:
            self.interrupted = False
            raise KeyboardInterrupt

    def finish(self) -> None:
        """Finalize the log; a Ctrl-C (or SIGTERM) arriving meanwhile is held until it is renamed."""
        self.busy = True
        try:
            if self.writer is not None:
                self.writer.write_metadata(CLOSE_METADATA, {"cycles": str(self.cycles), "events": str(self.events)})
                self.writer.close()
                os.replace(self.part, self.path)
        finally:
            self.busy = False
            if self._previous_handler is not None and signal.getsignal(signal.SIGINT) == self._on_interrupt:
                signal.signal(signal.SIGINT, self._previous_handler)
            if self.server is not None:
                self.server.stop()
        self.raise_held()


class McapRecorder:
    """Records a run to `path` (MCAP); with `live`, also serves it on ws://127.0.0.1:`port`.
    `encoding` ("json" or "cdr") is that of the per-cycle channels. With CDR it is a
    `BatchRecorder`: the twin hands it `CycleBatch`es, which it encodes with numpy and logs channel
    by channel (the live view then gets the cycles batch by batch); `cycle` logs one record."""

    def __init__(self, path: str | os.PathLike, live: bool = False, port: int = 8765, encoding: str = DEFAULT_ENCODING):
        """Raises `LogError` when `path` cannot be written (before anything runs)."""
        if encoding not in ENCODINGS:
            raise LogError(f"per-cycle encoding {encoding!r} is not one of {', '.join(ENCODINGS)}")
        self.encoding = encoding
        self.batched = encoding == "cdr"  # takes `cycles` (twin.sim.recording.BatchRecorder)
        self.path = Path(path)
        if self.path.is_dir() or not self.path.parent.is_dir() or not os.access(self.path.parent, os.W_OK):
            raise LogError(f"{self.path}: cannot write a log there (not a writable file path in an existing directory)")
        self.live = live
        self._session = _Session(self.path)
        self._close = weakref.finalize(self, self._session.finish)
        self._scene_resender = _SceneResender()
        if live:  # serve from the start, so a busy port is refused before the run
            self._session.context = Context()
            try:
                self._session.server = foxglove.start_server(
                    name="ruckig-twin",
                    host="127.0.0.1",
                    port=port,
                    context=self._session.context,
                    capabilities=[foxglove.Capability.Time],
                    server_listener=self._scene_resender,
                    channel_filter=lambda channel: channel.topic != TOPIC_SCENE,
                )
            except Exception as exc:  # the SDK reports bind failures as RuntimeError
                raise LogError(f"cannot serve the live view on 127.0.0.1:{port}: {exc}") from None

    @property
    def server(self):
        """The live WebSocket server (None unless `live`); its `.port` is the bound port."""
        return self._session.server

    def start(self, info: RunInfo, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        session = self._session
        if session.writer is not None or not self._close.alive:
            raise RuntimeError("McapRecorder.start called twice")
        session.defer_interrupts()
        with session.held():  # a log with metadata, attachments, channels and scene, or none
            self._open(info, model, data)

    def _open(self, info: RunInfo, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        session = self._session
        frame_ids = frame_bodies(model, info.body_names)
        frames = [body_name(model, body) for body in frame_ids]
        context = session.context = session.context or Context()
        session.writer = foxglove.open_mcap(
            session.part,
            allow_overwrite=True,
            context=context,
            writer_options=MCAPWriteOptions(compression=MCAPCompression.Zstd),  # zstd on its own threads
            channel_filter=(lambda channel: channel.topic != LIVE_SCENE_TOPIC) if self.live else None,
        )
        session.writer.write_metadata(RUN_METADATA, {**run_metadata(info, frames), ENCODING_METADATA_KEY: self.encoding})
        for name, media_type, text in (
            (Path(info.scenario_path).name or "scenario.yaml", "application/yaml", info.scenario_text),
            (Path(info.model_path).name or "model.xml", "application/xml", info.model_text),
        ):
            session.writer.attach(log_time=EPOCH_NS, create_time=EPOCH_NS, name=name, media_type=media_type, data=text.encode())

        otg_metadata = {"dofs": str(info.dofs)}
        axis_metadata = {"axis_names": json.dumps(list(info.axis_names))}
        tf_metadata = {"frames": json.dumps(frames)}

        def cdr_channel(topic: str, name: str, definition: str, channel_metadata: dict[str, str]):
            schema = Schema(name=name, encoding=cdr.SCHEMA_ENCODING, data=definition.encode())
            channel = Channel(topic, schema=schema, message_encoding=cdr.MESSAGE_ENCODING, context=context, metadata=channel_metadata)
            return channel.base

        def json_channel(topic: str, name: str, schema_data: bytes, channel_metadata: dict[str, str] | None = None):
            schema = Schema(name=name, encoding=json_cycle.SCHEMA_ENCODING, data=schema_data)
            return Channel(topic, schema=schema, message_encoding=json_cycle.MESSAGE_ENCODING, context=context,
                           metadata=channel_metadata)

        if self.encoding == "cdr":
            encoder: Any = CycleEncoder(info.dofs, len(info.axis_names))
            self._encoder = encoder
            self._input = cdr_channel(TOPIC_INPUT, encoder.input.name, encoder.input.definition, otg_metadata)
            self._output = cdr_channel(TOPIC_OUTPUT, encoder.output.name, encoder.output.definition, otg_metadata)
            self._axes = cdr_channel(TOPIC_AXES, encoder.axes.name, encoder.axes.definition, axis_metadata)
            self._tf = cdr_channel(TOPIC_TF, FRAME_TRANSFORMS_SCHEMA_NAME, FRAME_TRANSFORMS_DEFINITION, tf_metadata)
            transforms = FrameTransformsMessage(frames)
            pack_transforms = TransformPacker(transforms, frame_ids, model.nbody)
            self._encode_transforms = lambda stamp, cycle, data: pack_transforms(stamp, data)
            self._batch_encoder = BatchEncoder(encoder)
            self._batch_transforms = TransformBatchPacker(transforms, frame_ids)
        else:
            encoder = self._encoder = json_cycle.JsonCycleEncoder(info.dofs, len(info.axis_names), frames, frame_ids, model.nbody)

            def schema_of(message) -> bytes:
                return json.dumps(json_cycle.message_schema(message)).encode()

            self._input = json_channel(TOPIC_INPUT, encoder.input.name, schema_of(encoder.input), otg_metadata).base
            self._output = json_channel(TOPIC_OUTPUT, encoder.output.name, schema_of(encoder.output), otg_metadata).base
            self._axes = json_channel(TOPIC_AXES, encoder.axes.name, schema_of(encoder.axes), axis_metadata).base
            self._tf = json_channel(TOPIC_TF, json_cycle.FRAME_TRANSFORMS_SCHEMA_NAME, json_cycle.FRAME_TRANSFORMS_SCHEMA,
                                    tf_metadata).base
            self._encode_transforms = encoder.encode_transforms
        self._log = json_channel(TOPIC_LOG, LOG_SCHEMA_NAME, LOG_SCHEMA)
        self._json_channel = json_channel
        self._io: Any = None   # `/plc/io`, made at the first `io` call (the names are known then)

        scene = json.dumps(scene_update(model, data, frame_ids, time_json(EPOCH_NS))).encode()
        json_channel(TOPIC_SCENE, SCENE_SCHEMA_NAME, SCENE_SCHEMA).log(scene, log_time=EPOCH_NS)
        if self.live:
            self._scene_resender.payload = scene
            self._scene_resender.channel = json_channel(LIVE_SCENE_TOPIC, SCENE_SCHEMA_NAME, SCENE_SCHEMA)

    def cycle(self, record: CycleRecord, data: mujoco.MjData) -> None:
        stamp = log_time(record.time)
        encoder = self._encoder
        inputs = encoder.encode_input(record)
        outputs = encoder.encode_output(record)
        axes = encoder.encode_axes(record)
        transforms = self._encode_transforms(stamp, record.index, data)
        with self._whole_cycles(1):  # a cycle is logged on every channel or on none
            self._input.log(inputs, stamp)
            self._output.log(outputs, stamp)
            self._axes.log(axes, stamp)
            self._tf.log(transforms, stamp)
        self._after_cycles(stamp)

    def cycles(self, batch: CycleBatch) -> None:
        """The batch's cycles not logged yet, channel by channel; a Ctrl-C meanwhile is held until
        all of them are on every channel."""
        session = self._session
        batch = batch.since(session.cycles)
        n = len(batch.rows)
        if not n:
            return
        with self._whole_cycles(n):
            stamps, messages = self._batch_encoder.encode(batch)
            messages.append(self._batch_transforms(stamps, batch.xpos, batch.xquat))
            times = stamps.tolist()
            for channel, raw in zip((self._input, self._output, self._axes, self._tf), messages):
                log, size, blob = channel.log, raw.shape[1], raw.tobytes()
                for offset, stamp in zip(range(0, n * size, size), times):
                    log(blob[offset: offset + size], stamp)
        self._after_cycles(times[-1])

    @contextmanager
    def _whole_cycles(self, n: int):
        """Log `n` cycles with a Ctrl-C held until they are on every channel (counted when they are)."""
        session = self._session
        session.busy = True
        try:
            yield
            session.cycles += n
        finally:
            session.busy = False

    def _after_cycles(self, stamp: int) -> None:
        """Raise the Ctrl-C held meanwhile; tell the live view the log time."""
        session = self._session
        session.raise_held()
        if session.server is not None:
            session.server.broadcast_time(stamp)

    def event(self, time: float, level: str, message: str) -> None:
        if level not in LOG_LEVELS:
            raise ValueError(f"log level {level!r} is not one of {', '.join(LOG_LEVELS)}")
        stamp = log_time(time)
        line = {"timestamp": time_json(stamp), "level": LOG_LEVELS[level], "message": message, "name": "ruckig-twin", "file": "", "line": 0}
        payload = json.dumps(line).encode()
        session = self._session
        with session.held():
            self._log.log(payload, log_time=stamp)
            session.events += 1

    def io(self, time: float, inputs: dict[str, bool], outputs: dict[str, bool]) -> None:
        """An SCL program's digital inputs and outputs, on `/plc/io` (at the first cycle and each change)."""
        stamp = log_time(time)
        payload = json.dumps({"timestamp": time_json(stamp), "inputs": inputs, "outputs": outputs}).encode()
        with self._session.held():
            if self._io is None:
                self._io = self._json_channel(TOPIC_IO, IO_SCHEMA_NAME, io_schema(list(inputs), list(outputs)))
            self._io.log(payload, log_time=stamp)

    def close(self) -> None:
        self._close()
