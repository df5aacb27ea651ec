"""What the twin's cycle loop hands to a recorder (MCAP logger, JSON summary, tests).

The loop calls `start` once, then `cycle` once per PLC cycle, `event` whenever something worth a
log line happens, and `close` exactly once (also after an exception or Ctrl-C). A `BatchRecorder`
gets the cycles as `CycleBatch`es instead — the same values, captured into preallocated numpy
arrays on the loop and handed over every `BATCH_CYCLES` cycles and once more before `close`.
"""

from __future__ import annotations

import struct
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Protocol

import mujoco
import numpy as np

BATCH_CYCLES = 512  # cycles per `CycleBatch` (the live view and a hard crash see the log per batch)


@dataclass(frozen=True)
class RunInfo:
    """Static facts about a run, known before the first cycle."""

    scenario_name: str
    scenario_path: str
    scenario_text: str  # the scenario YAML exactly as read
    model_path: str
    model_text: str  # the MJCF exactly as read
    otg_backend: str  # "scl" or "ruckig"
    dofs: int
    cycle_time: float  # PLC cycle [s]
    physics_step: float  # MuJoCo timestep [s]
    axis_names: tuple[str, ...]
    body_names: tuple[str, ...]  # moving bodies to publish as frame transforms
    metadata: dict[str, str] = field(default_factory=dict)  # package versions, git revision, ...


class AxisSample(NamedTuple):
    """One axis at the end of one PLC cycle (a tuple in this field order, as the log lays it out)."""

    setpoint_position: float
    setpoint_velocity: float
    setpoint_acceleration: float
    setpoint_jerk: float
    measured_position: float  # encoder reading the OTG/drive saw
    measured_velocity: float
    following_error: float  # setpoint_position - true axis position
    effort: float  # drive force/torque command [N or N·m]


class CycleRecord(NamedTuple):
    """One PLC cycle: the OTG call exactly as made, and the axes afterwards.

    Tuples, not frozen dataclasses: the loop builds one record and one sample per drive every
    cycle, and a frozen dataclass costs several times as much to construct. Treat them, and the
    dicts and lists they hold, as read-only."""

    index: int  # type: ignore[assignment]  # 0-based PLC cycle number (shadows tuple.index by design)
    time: float  # simulated time at the end of the cycle [s]
    otg_input: dict[str, Any]  # every field of the OTG input as the OTG saw it (lists per DoF)
    input_revision: int  # changes whenever an otg_input field other than current_* differs from the last record's
    otg_output: dict[str, Any]  # new_position/velocity/acceleration/jerk, time, new_calculation, trajectory_duration
    result: int  # ruckig.Result value of this call
    status: int  # SCL status word (or the ruckig result for the ruckig backend)
    recalculated: bool
    otg_compute_time: float  # wall time of the OTG call [s]
    axes: tuple[AxisSample, ...]


class Recorder(Protocol):
    """Receives a run as it happens."""

    def start(self, info: RunInfo, model: mujoco.MjModel, data: mujoco.MjData) -> None: ...

    def cycle(self, record: CycleRecord, data: mujoco.MjData) -> None: ...

    def event(self, time: float, level: str, message: str) -> None:
        """`level` is one of "debug", "info", "warning", "error"."""

    # optional: `io(time, inputs, outputs)` takes an SCL program's digital inputs and outputs ({name: bool})
    # at the end of the first cycle [s] and of each cycle in which one changed (twin.sim.observers.IoFeed)

    def close(self) -> None:
        """Finalize; must be safe to call after a failed or interrupted run."""


class CycleLayout:
    """The row of one cycle in `CycleBatch.rows` — what the run's result rows do not hold already —
    for `dofs` axes and the drives of `drive_axis` (the axis of each drive): a numpy structured
    `dtype` and the `struct` that packs Python values into it (the same bytes: little endian, no
    padding)."""

    def __init__(self, dofs: int, drive_axis: list[int], cycle_time: float):
        drives = len(drive_axis)
        self.dofs, self.drive_axis, self.cycle_time = dofs, list(drive_axis), cycle_time
        self.dtype = np.dtype([
            ("current", "<f8", (3, dofs)),  # p [m], v [m/s], a [m/s²] the OTG planned from (otg_input current_*)
            ("output_time", "<f8"),  # otg_output time [s]
            ("trajectory_duration", "<f8"),  # [s]
            ("encoder_velocity", "<f8", (drives,)),  # [m/s]
            ("status", "<i4"),
            ("input_revision", "<i4"),
            ("new_calculation", "?"),
        ])
        self.struct = struct.Struct(f"<{3 * dofs + 2 + drives}d2i?")
        assert self.struct.size == self.dtype.itemsize


class CycleBatch(NamedTuple):
    """Consecutive PLC cycles from index `start` on: what their `CycleRecord`s hold, as arrays.
    Row i is cycle `start + i` at simulated time (start + i + 1) · cycle_time; the recorder reads
    the arrays during `cycles` only (the loop reuses them)."""

    layout: CycleLayout
    start: int
    rows: np.ndarray  # layout.dtype, one per cycle
    results: np.ndarray  # the run's result rows of these cycles (`twin.sim.observers.ResultRows.dtype`:
    # setpoint (4, dofs) new p, v, a, j; encoder_position, motor_position, tool_position, effort per
    # drive; compute_time; result; recalculated)
    xpos: np.ndarray  # (cycles, nbody, 3) MjData.xpos at each cycle's end [m]
    xquat: np.ndarray  # (cycles, nbody, 4) MjData.xquat (w, x, y, z) at each cycle's end
    inputs: Mapping[int, dict[str, Any]]  # input_revision → the OTG input's other fields (static_input_fields)

    def since(self, index: int) -> CycleBatch:
        """The cycles from `index` on."""
        skip = min(max(index - self.start, 0), len(self.rows))
        return self._replace(start=self.start + skip, rows=self.rows[skip:], results=self.results[skip:],
                             xpos=self.xpos[skip:], xquat=self.xquat[skip:])


class BatchRecorder(Recorder, Protocol):
    """A recorder that takes batches of cycles (`cycles`) where `batched` is True, and one
    `CycleRecord` per cycle (`cycle`) otherwise."""

    batched: bool

    def cycles(self, batch: CycleBatch) -> None:
        """The batch's cycles. After an interrupt the loop may hand over again cycles the recorder
        already has: it takes each cycle index once."""


def takes_io(recorder: Recorder) -> bool:
    return callable(getattr(recorder, "io", None))


def takes_batches(recorder: Recorder) -> bool:
    return bool(getattr(recorder, "batched", False))
