"""The topics of a run log, their schemas, and the per-cycle CDR encoders.

Per-cycle channels are ROS 2 CDR with `ros2msg` schemas (defined here) by default, or JSON with
JSON schemas (`twin.logging.json_cycle`): a JSON float costs ~0.5 µs to format as text, which for
~85 floats per four-drive cycle makes the JSON recorder two to four times as costly as the CDR one
(benchmark/logging_overhead.py prints the ratio). Both have the same
field paths (`/axes.axes[0].following_error`) and bit-exact values. Rare messages (the scene, log
lines) are always JSON, with Foxglove's official JSON schemas (`twin.logging.official_schemas`); an SCL
program's digital I/O (`/plc/io`, at each change) with a JSON schema of its names.
"""

from __future__ import annotations

import json
import math
import struct
from itertools import chain
from typing import TYPE_CHECKING, Any

import numpy as np

from twin.logging import official_schemas
from twin.logging.cdr import ENCAPSULATION, Field, FixedMessage
from twin.otg import contract as otg_fields
from twin.otg.contract import enum_value

if TYPE_CHECKING:
    from twin.sim.recording import CycleBatch

TOPIC_INPUT = "/otg/input"
TOPIC_OUTPUT = "/otg/output"
TOPIC_AXES = "/axes"
TOPIC_TF = "/tf"
TOPIC_SCENE = "/scene"
TOPIC_LOG = "/log"
TOPIC_IO = "/plc/io"  # an SCL program's digital inputs and outputs, at each change
IO_SCHEMA_NAME = "ruckig_twin.PlcDigitalIo"
PER_CYCLE_TOPICS = (TOPIC_INPUT, TOPIC_OUTPUT, TOPIC_AXES, TOPIC_TF)

RUN_METADATA = "ruckig-twin.run"  # written at start: RunInfo, versions, epoch
CLOSE_METADATA = "ruckig-twin.closed"  # written by close(): cycles and events recorded
ENCODING_METADATA_KEY = "per_cycle_encoding"  # in RUN_METADATA: "json" or "cdr"

EPOCH_NS = 946_684_800 * 1_000_000_000  # simulated t = 0 is 2000-01-01T00:00:00Z


def log_time(sim_time: float) -> int:
    """MCAP log time [ns] of a simulated time [s]."""
    return EPOCH_NS + round(sim_time * 1e9)


# optional input fields: logged with a `has_NAME` flag (NaN / -1 in the value when absent)
_INPUT_OPTIONALS = otg_fields.INPUT_OPTIONAL_VECTORS + ("minimum_duration",) + tuple(otg_fields.INPUT_OPTIONAL_ENUM_VECTORS)


def input_message(dofs: int) -> FixedMessage:
    vectors = otg_fields.INPUT_VECTORS + otg_fields.INPUT_OPTIONAL_VECTORS
    return FixedMessage(
        "ruckig_twin/msg/OtgInput",
        [Field("sim_time", "float64")]
        + [Field(name, "float64", dofs) for name in vectors]
        + [Field("minimum_duration", "float64")]
        + [Field(name, "int32") for name in otg_fields.INPUT_ENUMS]
        + [Field(name, "int32", dofs) for name in otg_fields.INPUT_OPTIONAL_ENUM_VECTORS]
        + [Field("cycle", "uint32")]
        + [Field("enabled", "bool", dofs)]
        + [Field(f"has_{name}", "bool") for name in _INPUT_OPTIONALS],
    )


# the effective OTG limits per DoF (min_* default to the negated max_*), logged beside the output
# so one message plots a setpoint against its limits
OUTPUT_LIMIT_FIELDS = ("velocity_limit_max", "velocity_limit_min", "acceleration_limit_max", "acceleration_limit_min")


def output_message(dofs: int) -> FixedMessage:
    return FixedMessage(
        "ruckig_twin/msg/OtgOutput",
        [Field("sim_time", "float64")]
        + [Field(name, "float64", dofs) for name in otg_fields.OUTPUT_VECTORS + OUTPUT_LIMIT_FIELDS]
        + [Field(name, "float64") for name in otg_fields.OUTPUT_SCALARS]
        + [Field("otg_compute_time", "float64"), Field("result", "int32"), Field("status", "int32")]
        + [Field("cycle", "uint32"), Field("new_calculation", "bool"), Field("recalculated", "bool")],
    )


AXIS_FIELDS = (
    "setpoint_position",
    "setpoint_velocity",
    "setpoint_acceleration",
    "setpoint_jerk",
    "measured_position",
    "measured_velocity",
    "following_error",
    "effort",
)
AXIS_STATE = FixedMessage("ruckig_twin/msg/AxisState", [Field(name, "float64") for name in AXIS_FIELDS])


def axes_message(drives: int) -> FixedMessage:
    """One entry per drive (`RunInfo.axis_names`); a dual-drive axis has two."""
    return FixedMessage(
        "ruckig_twin/msg/AxisStates",
        [Field("sim_time", "float64"), Field("axes", AXIS_STATE, drives), Field("cycle", "uint32")],
    )


class CycleEncoder:
    """Packs one `CycleRecord` into the input, output and axes messages.

    The input message is packed whole only when `CycleRecord.input_revision` changes; in between,
    only the current state, the time and the cycle number are written into that template. The
    output's limit fields follow the same revision."""

    def __init__(self, dofs: int, drives: int):
        self.input = input_message(dofs)
        self.output = output_message(dofs)
        self.axes = axes_message(drives)
        self._nan = (math.nan,) * dofs
        self._minus_one = (-1,) * dofs
        self._all_enabled = (True,) * dofs
        self._low = (otg_fields.INPUT_DEFAULT_LIMITS["min_position"],) * dofs
        self._high = (otg_fields.INPUT_DEFAULT_LIMITS["max_position"],) * dofs
        self._state = struct.Struct(f"<{1 + 3 * dofs}d")  # sim_time and the current state, at offset 4
        self._cycle = struct.Struct("<I")
        self._cycle_offset = self.input.offset("cycle")
        self._revision: int | None = None
        self._template = bytearray()
        self._limits: tuple[float, ...] = ()
        self._axes_pack = self.axes.struct.pack
        self._encapsulation = ENCAPSULATION

    def encode_input(self, record) -> bytes:
        d = record.otg_input
        if record.input_revision != self._revision or not self._template:
            self._template = bytearray(self.pack_input(record.index, record.time, d))
            self._limits = self.output_limits(d)
            self._revision = record.input_revision
            return bytes(self._template)
        template = self._template
        self._state.pack_into(template, 4, record.time, *d["current_position"], *d["current_velocity"],
                              *d["current_acceleration"])
        self._cycle.pack_into(template, self._cycle_offset, record.index)
        return bytes(template)

    def pack_input(self, cycle: int, sim_time: float, d: dict[str, Any]) -> bytes:
        """The whole input message from a `CycleRecord.otg_input` dict."""
        if not d.keys() <= otg_fields.INPUT_KEYS:
            unknown = ", ".join(sorted(set(d) - otg_fields.INPUT_KEYS))
            raise ValueError(f"CycleRecord.otg_input has unknown keys: {unknown}")
        get = d.get
        min_v, min_a, min_t = get("min_velocity"), get("min_acceleration"), get("minimum_duration")
        per_ci, per_sync = get("per_dof_control_interface"), get("per_dof_synchronization")
        return self.input.pack(
            sim_time,
            *d["current_position"],
            *d["current_velocity"],
            *d["current_acceleration"],
            *d["target_position"],
            *d["target_velocity"],
            *d["target_acceleration"],
            *d["max_velocity"],
            *d["max_acceleration"],
            *d["max_jerk"],
            *get("min_position", self._low),
            *get("max_position", self._high),
            *(self._nan if min_v is None else min_v),
            *(self._nan if min_a is None else min_a),
            math.nan if min_t is None else min_t,
            enum_value(get("control_interface", 0)),
            enum_value(get("synchronization", 0)),
            enum_value(get("duration_discretization", 0)),
            *(self._minus_one if per_ci is None else map(enum_value, per_ci)),
            *(self._minus_one if per_sync is None else map(enum_value, per_sync)),
            cycle,
            *get("enabled", self._all_enabled),
            min_v is not None,
            min_a is not None,
            min_t is not None,
            per_ci is not None,
            per_sync is not None,
        )

    @staticmethod
    def output_limits(d: dict[str, Any]) -> tuple[float, ...]:
        """The effective limits (`OUTPUT_LIMIT_FIELDS`) of an input, flattened."""
        v_max, a_max = d["max_velocity"], d["max_acceleration"]
        v_min, a_min = d.get("min_velocity"), d.get("min_acceleration")
        return (
            *v_max,
            *([-v for v in v_max] if v_min is None else v_min),
            *a_max,
            *([-a for a in a_max] if a_min is None else a_min),
        )

    def encode_output(self, record) -> bytes:
        """After `encode_input` of the same record (which keeps the limits current)."""
        o = record.otg_output
        return self.output.pack(
            record.time,
            *o["new_position"],
            *o["new_velocity"],
            *o["new_acceleration"],
            *o["new_jerk"],
            *self._limits,
            o["time"],
            o["trajectory_duration"],
            record.otg_compute_time,
            record.result,
            record.status,
            record.index,
            o["new_calculation"],
            record.recalculated,
        )

    def encode_axes(self, record) -> bytes:
        return self._axes_pack(self._encapsulation, record.time, *chain.from_iterable(record.axes), record.index)


class BatchEncoder:
    """Packs the input, output and axes messages of every cycle of a `CycleBatch` at once, as
    numpy columns written into the messages' structured dtypes: the same bytes that
    `CycleEncoder` packs from those cycles' records (the static input and the output's limits
    are packed by it once per input revision)."""

    def __init__(self, records: CycleEncoder):
        self.records = records
        self._revisions: dict[int, tuple[np.ndarray, tuple[float, ...]]] = {}  # revision → input template, limits
        self._header = np.frombuffer(ENCAPSULATION, np.uint8)

    def _revision(self, revision: int, static: dict[str, Any], dofs: int) -> tuple[np.ndarray, tuple[float, ...]]:
        known = self._revisions.get(revision)
        if known is None:
            zeros = [0.0] * dofs  # the current state and time are written over for each cycle
            d = {**static, "current_position": zeros, "current_velocity": zeros, "current_acceleration": zeros}
            known = self._revisions[revision] = (np.frombuffer(self.records.pack_input(0, 0.0, d), np.uint8),
                                                 self.records.output_limits(d))
        return known

    def encode(self, batch: CycleBatch) -> tuple[np.ndarray, list[np.ndarray]]:
        """(log times [ns], [input, output, axes] messages as (cycles, size) byte arrays)."""
        rows, results, layout = batch.rows, batch.results, batch.layout
        n, dofs = len(rows), layout.dofs
        index = np.arange(batch.start, batch.start + n)
        sim_time = (index + 1) * layout.cycle_time  # as CycleRecord.time
        stamps = EPOCH_NS + np.rint(sim_time * 1e9).astype(np.int64)  # log_time: round() is half-even too
        revisions, which = np.unique(rows["input_revision"], return_inverse=True)
        templates, limits = zip(*(self._revision(int(r), batch.inputs[int(r)], dofs) for r in revisions))

        inputs = np.stack(templates)[which]
        message = inputs.view(self.records.input.dtype)[:, 0]
        message["sim_time"] = sim_time
        for k, name in enumerate(("current_position", "current_velocity", "current_acceleration")):
            message[name] = rows["current"][:, k]
        message["cycle"] = index

        outputs, message = self._blank(self.records.output, n)
        message["sim_time"] = sim_time
        for k, name in enumerate(otg_fields.OUTPUT_VECTORS):
            message[name] = results["setpoint"][:, k]
        limit = np.array(limits)[which]
        for k, name in enumerate(OUTPUT_LIMIT_FIELDS):
            message[name] = limit[:, k * dofs: (k + 1) * dofs]
        message["time"] = rows["output_time"]
        message["trajectory_duration"] = rows["trajectory_duration"]
        message["otg_compute_time"] = results["compute_time"]
        message["result"] = results["result"]
        message["status"] = rows["status"]
        message["new_calculation"] = rows["new_calculation"]
        message["recalculated"] = results["recalculated"]
        message["cycle"] = index

        axes, message = self._blank(self.records.axes, n)
        message["sim_time"] = sim_time
        message["cycle"] = index
        drive = message["axes"]
        setpoint = results["setpoint"][:, :, layout.drive_axis]  # (cycles, p v a j, drives)
        for k, name in enumerate(AXIS_FIELDS[:4]):
            drive[name] = setpoint[:, k]
        drive["measured_position"] = results["encoder_position"]
        drive["measured_velocity"] = rows["encoder_velocity"]
        drive["following_error"] = setpoint[:, 0] - results["motor_position"]
        drive["effort"] = results["effort"]
        return stamps, [inputs, outputs, axes]

    def _blank(self, kind: FixedMessage, n: int) -> tuple[np.ndarray, np.ndarray]:
        """n messages of zeros with their encapsulation header: the bytes and the structured view."""
        raw = np.zeros((n, kind.struct.size), np.uint8)
        raw[:, : len(ENCAPSULATION)] = self._header
        return raw, raw.view(kind.dtype)[:, 0]


SCENE_SCHEMA_NAME = "foxglove.SceneUpdate"
SCENE_SCHEMA = official_schemas.schema("SceneUpdate")
LOG_SCHEMA_NAME = "foxglove.Log"
LOG_LEVELS = {"debug": 1, "info": 2, "warning": 3, "error": 4}  # foxglove.LogLevel
LOG_SCHEMA = official_schemas.schema("Log")


def io_schema(inputs: list[str], outputs: list[str]) -> bytes:
    """JSON schema of `/plc/io`: the timestamp and each digital input and output by name (booleans)."""
    def booleans(names: list[str], what: str) -> dict:
        return {"type": "object", "description": f"the program's digital {what}",
                "properties": {n: {"type": "boolean"} for n in names}}

    return json.dumps({
        "title": IO_SCHEMA_NAME, "type": "object",
        "properties": {
            "timestamp": {"type": "object", "description": "end of the PLC cycle",
                          "properties": {"sec": {"type": "integer", "minimum": 0},
                                         "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}},
            "inputs": booleans(inputs, "inputs (input.<name>)"),
            "outputs": booleans(outputs, "outputs (output.<name>)"),
        },
    }).encode()


def time_json(ns: int) -> dict[str, int]:
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}
