"""The plant task: drives, MuJoCo and encoders for one PLC cycle of physics steps.

Each physics step at time t is split as MuJoCo allows: `mj_step1` computes the state and sensors
at t, the encoders sample them, the drives write their control for t (the setpoint interpolated at
t and, in Python mode, the encoder readings), and `mj_step2` integrates to t + dt. The PLC cycle
runs between `mj_step1` and `mj_step2` of the step that starts the cycle, so it reads the encoders
at the cycle's start time and its setpoint is in force from that same step.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from twin.plant.drives import Interpolator, NativeDrives, PythonDrives
from twin.plant.encoders import Encoders
from twin.sim.system import Signal, System


class PhysicsTask(System):
    """Inputs: `setpoint` (the PLC's p, v, a per axis for the end of the cycle; j is not used).
    Outputs, as the plant stands at the cycle's end (what the next PLC cycle reads):
    `encoder_position` [m] and `encoder_velocity` [m/s] per drive (delayed, quantised),
    `motor_position` [m] (the drive's actuator), `tool_position` [m] (the tool point it moves, from
    the model's tool sensor through the compliance; the motor side on a rigid model), `effort` [N]
    per drive."""

    name = "plant"

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, encoders: Encoders, interpolator: Interpolator,
                 drives: NativeDrives | PythonDrives, steps_per_cycle: int, actuator_ids: list[int],
                 setpoint: Signal, tool_sensor_adr: list[int] | None = None):
        super().__init__()
        self.model, self.data = model, data
        self.encoders, self.interpolator, self.drives = encoders, interpolator, drives
        self.steps_per_cycle = steps_per_cycle
        self.setpoint = self.input("setpoint", setpoint)
        self.late_steps: Signal | None = None  # a bus fault's late setpoint (twin.faults), seated as an input
        self.native = isinstance(drives, NativeDrives)
        if isinstance(drives, NativeDrives):
            drives.attach(interpolator)
        self.ctrl_index = _as_slice(drives.ctrl_index)
        # what every update uses, fetched once (MjData's arrays are views)
        self._fixed = (model, data, data.ctrl, data.sensordata, self.ctrl_index, encoders, drives, interpolator,
                       mujoco.mj_step1, mujoco.mj_step2)
        self.profile = False  # when True, `physics_time` accumulates the wall time inside mj_step1/2
        self.physics_time = 0.0
        self.wall_time = 0.0  # wall time of the updates [s]
        self._read_motor = _list_reader(data.actuator_length, actuator_ids)
        self._read_effort = _list_reader(data.actuator_force, actuator_ids)
        self._read_tool = None if tool_sensor_adr is None else _list_reader(data.sensordata, tool_sensor_adr)
        mujoco.mj_step1(model, data)  # the state at t = 0; the encoders sample it
        encoders.prime(data.sensordata)
        measured, velocities = encoders.read()
        self.encoder_position = self.output("encoder_position", "m", measured)
        self.encoder_velocity = self.output("encoder_velocity", "m/s", velocities)
        motor = self._read_motor()
        self.motor_position = self.output("motor_position", "m", motor)
        self.tool_position = self.output("tool_position", "m", motor if self._read_tool is None else self._read_tool())
        self.effort = self.output("effort", "N", self._read_effort())

    def update(self, t: float) -> None:
        perf = time.perf_counter
        start = perf()
        m, d, ctrl, sensordata, index, encoders, drives, interpolator, step1, step2 = self._fixed
        p, v, a, _ = self.setpoint.value
        interpolator.next_cycle(p, v, a)
        if self.profile:
            self._steps_profiled()
        elif isinstance(drives, NativeDrives):
            rows = drives.controls(interpolator)
            if self.late_steps is not None:
                rows = _arrived_late(rows, self.late_steps.value)
            if encoders.delayed:
                sample = encoders.sample
                for row in rows:
                    ctrl[index] = row
                    step2(m, d)
                    step1(m, d)
                    sample(sensordata)
            else:
                for row in rows:
                    ctrl[index] = row
                    step2(m, d)
                    step1(m, d)
        else:
            force, read, sample = drives.force, encoders.read, encoders.sample
            table = interpolator.table().tolist()
            if self.late_steps is not None:
                table = _arrived_late(table, self.late_steps.value)
            for row in table:
                ctrl[index] = force(row, *read())
                step2(m, d)
                step1(m, d)
                sample(sensordata)
        self.encoder_position.value, self.encoder_velocity.value = encoders.read()
        motor = self._read_motor()
        self.motor_position.value = motor
        self.tool_position.value = motor if self._read_tool is None else self._read_tool()
        self.effort.value = self._read_effort()
        self.wall_time += perf() - start

    def _steps_profiled(self) -> None:
        """The same steps with the time inside the physics calls measured (for the benchmark)."""
        m, d = self.model, self.data
        ctrl, sensordata, encoders, drives = d.ctrl, d.sensordata, self.encoders, self.drives
        perf = time.perf_counter
        native = isinstance(drives, NativeDrives)
        rows: list[Any] = (drives.controls(self.interpolator) if isinstance(drives, NativeDrives)
                           else self.interpolator.table().tolist())
        if self.late_steps is not None:
            rows = _arrived_late(rows, self.late_steps.value)
        spent = 0.0
        for row in rows:
            ctrl[self.ctrl_index] = row if isinstance(drives, NativeDrives) else drives.force(row, *encoders.read())
            t0 = perf()
            mujoco.mj_step2(m, d)
            mujoco.mj_step1(m, d)
            spent += perf() - t0
            if encoders.delayed or not native:
                encoders.sample(sensordata)
        self.physics_time += spent


def _arrived_late(rows: list, late: int) -> list:
    """A cycle's rows when its setpoint arrives `late` physics steps late: the steps before it keep
    the previous setpoint (row 0, the last cycle's end state); from then on the rows run on time."""
    if late <= 0:
        return rows
    return [rows[0]] * (late + 1) + rows[late + 1:]


def _as_slice(index):
    """A contiguous ascending index array as a slice (a cheaper write into `ctrl`)."""
    if len(index) and all(int(b) - int(a) == 1 for a, b in zip(index, index[1:])):
        return slice(int(index[0]), int(index[-1]) + 1)
    return index


def _list_reader(array: np.ndarray, index: list[int]) -> Callable[[], list[float]]:
    """`array[index].tolist()` for a view into MjData; through a fixed slice when `index` is contiguous."""
    if index == list(range(index[0], index[0] + len(index))):
        return array[index[0]:index[0] + len(index)].tolist
    selected = np.array(index, dtype=np.intp)
    return lambda: array[selected].tolist()
