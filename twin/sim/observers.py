"""Observers: systems of the last phase that read what a cycle produced and write no signal the
loop uses — the rows of the `RunResult`, the records for `Recorder`s (MCAP), the progress callback."""

from __future__ import annotations

import struct
import time as wallclock
from collections.abc import Callable, Sequence

import mujoco
import numpy as np

from twin.otg.contract import OtgBackend, OtgView, static_input_fields, trajectory_duration
from twin.plant.machine.signals import MachineProbe
from twin.sim.physics import PhysicsTask
from twin.sim.plc import PlcProgramSeat
from twin.sim.recording import (
    BATCH_CYCLES,
    AxisSample,
    CycleBatch,
    CycleLayout,
    CycleRecord,
    Recorder,
    takes_batches,
    takes_io,
)
from twin.sim.system import Signal, System


class ResultRows(System):
    """Collects one row per cycle of setpoints, encoder readings, motor and tool positions, efforts,
    OTG results and compute times: packed into preallocated chunks of a numpy structured array
    (`table()`), so a run keeps no Python objects per cycle for the garbage collector to walk."""

    name = "rows"
    PORTS = ("setpoint", "encoder_position", "motor_position", "tool_position", "effort", "compute_time",
             "result", "recalculated")
    CHUNK = 4096  # rows per preallocated chunk

    def __init__(self, plc: PlcProgramSeat, plant: PhysicsTask):
        super().__init__()
        for port, signal in zip(self.PORTS, (plc.setpoint, plant.encoder_position, plant.motor_position,
                                             plant.tool_position, plant.effort, plc.compute_time, plc.result,
                                             plc.recalculated)):
            self.input(port, signal)
        dofs, drives = len(plc.setpoint.value[0]), len(plant.encoder_position.value)
        self.dtype = np.dtype([("setpoint", "<f8", (4, dofs)), ("encoder_position", "<f8", (drives,)),
                               ("motor_position", "<f8", (drives,)), ("tool_position", "<f8", (drives,)),
                               ("effort", "<f8", (drives,)), ("compute_time", "<f8"), ("result", "<i8"),
                               ("recalculated", "?")])
        self._pack = struct.Struct(f"<{4 * dofs + 4 * drives + 1}dq?").pack_into
        self._size = self.dtype.itemsize
        self._chunks: list[bytearray] = []
        self._filled = self.CHUNK  # rows in the last chunk
        self.update = self._row_packer()  # type: ignore[method-assign, assignment]

    def _row_packer(self) -> Callable[[float], None]:
        """`update`: the inputs' values packed as one row (a closure over the signals; a new chunk
        every `CHUNK` rows)."""
        setpoint, position, motor, tool, effort, compute, result, recalculated = (
            self.inputs[port] for port in self.PORTS)
        pack, size, chunk_rows, rows = self._pack, self._size, self.CHUNK, self

        def update(t: float) -> None:
            i = rows._filled
            if i == chunk_rows:
                rows._chunks.append(bytearray(chunk_rows * size))
                i = 0
            p, v, a, j = setpoint.value
            pack(rows._chunks[-1], i * size, *p, *v, *a, *j, *position.value, *motor.value, *tool.value,
                 *effort.value, compute.value, result.value, recalculated.value)
            rows._filled = i + 1

        return update

    def window(self, start: int, n: int) -> np.ndarray:
        """Rows `start` … `start + n − 1` (a view when they lie in one chunk, as batches of a
        divisor of `CHUNK` cycles do)."""
        chunk, offset = divmod(start, self.CHUNK)
        if offset + n <= self.CHUNK:
            return np.frombuffer(self._chunks[chunk], self.dtype, count=n, offset=offset * self._size)
        return self.table()[start: start + n]

    def table(self) -> np.ndarray:
        """Every row so far, one per cycle (`dtype`)."""
        if not self._chunks:
            return np.zeros(0, self.dtype)
        full = b"".join(self._chunks[:-1]) + bytes(self._chunks[-1][: self._filled * self._size])
        return np.frombuffer(full, self.dtype)


class IoFeed(System):
    """Hands an SCL program's digital inputs and outputs to the recorders that take them (`io`): at the
    end of the first cycle and of every cycle in which one changed, at the records' time (end of cycle)."""

    name = "io_recorders"

    def __init__(self, recorders: Sequence[Recorder], inputs: dict[str, Signal], outputs: dict[str, Signal],
                 cycle_time: float):
        super().__init__()
        self.recorders = [r for r in recorders if takes_io(r)]
        self.digital_in = {n: self.input(f"input.{n}", s) for n, s in inputs.items()}
        self.digital_out = {n: self.input(f"output.{n}", s) for n, s in outputs.items()}
        self.cycle_time = cycle_time
        self.cycle = 0
        self.last: tuple | None = None

    def update(self, t: float) -> None:
        self.cycle += 1
        values = (tuple(bool(s.value) for s in self.digital_in.values()),
                  tuple(bool(s.value) for s in self.digital_out.values()))
        if values != self.last:
            self.last = values
            inputs, outputs = dict(zip(self.digital_in, values[0])), dict(zip(self.digital_out, values[1]))
            for r in self.recorders:
                r.io(self.cycle * self.cycle_time, inputs, outputs)  # type: ignore[attr-defined]


class RecordFeed(System):
    """Hands each cycle to the recorders: one `CycleRecord` (the OTG call exactly as made, the
    drives afterwards) per cycle to a `Recorder`; to a `BatchRecorder` the same values as a
    `CycleBatch` — what `rows` (the run's `ResultRows`, which runs before the feed) packed, and the
    rest packed here into preallocated rows — handed over when it is full and by `flush` (before
    the recorders close)."""

    name = "recorders"

    def __init__(self, recorders: Sequence[Recorder], plc: PlcProgramSeat, plant: PhysicsTask, otg: OtgView,
                 drive_axis: list[int], cycle_time: float, data: mujoco.MjData, rows: ResultRows,
                 batch_cycles: int = BATCH_CYCLES):
        super().__init__()
        self.results = rows
        self.recorders = [r for r in recorders if not takes_batches(r)]
        self.batch_recorders = [r for r in recorders if takes_batches(r)]
        self.otg, self.drive_axis, self.cycle_time, self.data = otg, drive_axis, cycle_time, data
        self.plc = plc
        for port, signal in (("setpoint", plc.setpoint), ("otg_state", plc.otg_state),
                             ("command_changed", plc.command_changed), ("result", plc.result),
                             ("status", plc.status), ("recalculated", plc.recalculated),
                             ("compute_time", plc.compute_time), ("encoder_position", plant.encoder_position),
                             ("encoder_velocity", plant.encoder_velocity), ("motor_position", plant.motor_position),
                             ("effort", plant.effort)):
            self.input(port, signal)
        self.plant = plant
        self.static_input: dict = {}
        self.revision = 0  # counts the static-input snapshots (CycleRecord.input_revision)
        self.static_inputs: dict[int, dict] = {}  # revision → its static input (CycleBatch.inputs)
        self.cycle = 0
        self.wall_time = 0.0
        self.layout = CycleLayout(len(plc.setpoint.value[0]), drive_axis, cycle_time)
        self.batch_cycles = batch_cycles
        self._buffer = bytearray(self.layout.struct.size * batch_cycles if self.batch_recorders else 0)
        self._rows = np.frombuffer(self._buffer, self.layout.dtype)
        self._xpos = np.empty((len(self._rows), *data.xpos.shape))
        self._xquat = np.empty((len(self._rows), *data.xquat.shape))
        self._filled = 0  # rows of the batch in progress
        self._start = 0  # cycle index of its first row
        nothing: Callable[[], None] = lambda: None  # noqa: E731
        self.update = self._updater(self._record if self.recorders else nothing,  # type: ignore[method-assign, assignment]
                                    self._capturer() if self.batch_recorders else nothing)

    def _updater(self, record: Callable[[], None], capture: Callable[[], None]) -> Callable[[float], None]:
        """`update`: a new static-input revision when the command changed, the cycle's record and
        its batch row, timed into `wall_time`."""
        feed, changed, otg, perf = self, self.plc.command_changed, self.otg, wallclock.perf_counter

        def update(t: float) -> None:
            start = perf()
            if changed.value:
                feed.static_input = static_input_fields(otg.input)
                feed.revision += 1
                feed.static_inputs[feed.revision] = feed.static_input
            record()
            capture()
            feed.cycle += 1
            feed.wall_time += perf() - start

        return update

    def _record(self) -> None:
        plc, plant = self.plc, self.plant
        otg_input = self.static_input.copy()  # the current state as the OTG saw it
        otg_input["current_position"], otg_input["current_velocity"], otg_input["current_acceleration"] = \
            plc.otg_state.value
        p, v, a, j = plc.setpoint.value
        measured, velocities = plant.encoder_position.value, plant.encoder_velocity.value
        actual, effort = plant.motor_position.value, plant.effort.value
        new = tuple.__new__  # NamedTuple records without their Python-level __new__
        samples = tuple([
            new(AxisSample, (p[ax], v[ax], a[ax], j[ax], measured[n], velocities[n], p[ax] - actual[n], effort[n]))
            for n, ax in enumerate(self.drive_axis)
        ])
        out = self.otg.output
        k = self.cycle
        result = plc.result.value
        record = new(CycleRecord, (
            k,  # index
            (k + 1) * self.cycle_time,  # time
            otg_input,
            self.revision,
            {"new_position": p, "new_velocity": v, "new_acceleration": a, "new_jerk": j, "time": out.time,
             "new_calculation": bool(out.new_calculation), "trajectory_duration": trajectory_duration(out)},
            result,
            plc.status.value,
            bool(plc.recalculated.value),
            plc.compute_time.value,  # otg_compute_time
            samples,
        ))
        data = self.data
        for r in self.recorders:
            r.cycle(record, data)

    def _capturer(self) -> Callable[[], None]:
        """`_capture()`: the cycle's row of the batch (one `pack_into`, so a cycle is in the batch
        whole or not at all) and the body poses; a full batch goes to the batch recorders. A
        closure over the signals and buffers (no attribute lookups per cycle)."""
        otg, feed, state, status, velocity = self.otg, self, self.plc.otg_state, self.plc.status, self.plant.encoder_velocity
        pack, size, buffer, batch = self.layout.struct.pack_into, self.layout.struct.size, self._buffer, self.batch_cycles
        xpos, xquat = self.data.xpos, self.data.xquat
        xpos_rows, xquat_rows = list(self._xpos), list(self._xquat)  # views of each row (cheaper to fill)
        duration = trajectory_duration

        def capture() -> None:
            i = feed._filled
            current, out = state.value, otg.output
            pack(buffer, i * size, *current[0], *current[1], *current[2], out.time, duration(out), *velocity.value,
                 status.value, feed.revision, out.new_calculation)
            xpos_rows[i][...] = xpos
            xquat_rows[i][...] = xquat
            feed._filled = i + 1
            if i + 1 == batch:
                feed._hand_over()

        return capture

    def flush(self) -> None:
        """Hand the cycles captured so far to the batch recorders (again, after an interrupt:
        they take each cycle once); its time counts in `wall_time`."""
        start = wallclock.perf_counter()
        try:
            self._hand_over()
        finally:
            self.wall_time += wallclock.perf_counter() - start

    def _hand_over(self) -> None:
        n = self._filled
        if not n:
            return
        batch = CycleBatch(self.layout, self._start, self._rows[:n], self.results.window(self._start, n),
                           self._xpos[:n], self._xquat[:n], self.static_inputs)
        for r in self.batch_recorders:
            r.cycles(batch)  # type: ignore[attr-defined]
        self._start += n
        self._filled = 0


class MachineSampler(System):
    """Samples the machine signals (motor torque and speed, tool point) at each cycle's end."""

    name = "machine"

    def __init__(self, probe: MachineProbe, plant: PhysicsTask):
        super().__init__()
        self.input("effort", plant.effort)  # the probe reads MuJoCo's data as the plant left it
        self.update = lambda t: probe.sample()  # type: ignore[method-assign]


class CycleTimeEstimate(System):
    """The OTG call's execution time on the configured S7-1500 CPU, estimated from the operations it
    counted (deterministic: the same every run), one row per cycle."""

    name = "plc_time"

    def __init__(self, otg: OtgBackend, cpu: str, plc: PlcProgramSeat):
        super().__init__()
        self.input("result", plc.result)  # after the PLC's OTG call of this cycle
        self.rows: list[float] = []
        append, estimate = self.rows.append, otg.estimated_call_seconds
        self.update = lambda t: append(estimate(cpu))  # type: ignore[method-assign]


class ProgressReport(System):
    """Calls `progress(simulated time [s], steps done, steps)` every `every` cycles."""

    name = "progress"

    def __init__(self, progress: Callable[[float, int, int], None], plc: PlcProgramSeat, cycle_time: float,
                 every: int = 100):
        super().__init__()
        self.progress, self.plc, self.cycle_time, self.every = progress, plc, cycle_time, every
        self.cycle = 0

    def update(self, t: float) -> None:
        k = self.cycle
        self.cycle = k + 1
        if k % self.every == 0:
            self.progress((k + 1) * self.cycle_time, *self.plc.progress())
