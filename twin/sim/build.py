"""Assembling the systems of one scenario: the plant (model, drives, encoders, interpolator), the OTG
with the scenario's limits, and the PLC program around it."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from twin.otg.contract import DISCRETIZATION, SYNCHRONIZATION, OtgBackend
from twin.otg.groups import make_otg_for
from twin.plant.drives import Interpolator, MotorLimits, NativeDrives, PythonDrives, ServoGains
from twin.plant.encoders import Encoders
from twin.plant.machine.signals import MachineProbe, Payloads
from twin.plant.models import compile_model, drive_inertia, holding_forces, place_drives
from twin.scenario import LoadedScenario, Scenario


@dataclass
class Plant:
    """The compiled machine at its start configuration, with its drives, encoders and interpolator."""

    model: mujoco.MjModel
    data: mujoco.MjData
    actuator_ids: list[int]
    drives: NativeDrives | PythonDrives
    encoders: Encoders
    interpolator: Interpolator
    tool_sensor_adr: list[int] | None = None  # per drive, the tool point's position sensor (None: rigid)
    probe: MachineProbe | None = None  # machine descriptions: motor torque and speed, tool point
    payloads: Payloads | None = None  # machine descriptions: what a payload step changes


def build_plant(loaded: LoadedScenario, drive_axis: list[int]) -> Plant:
    s = loaded.scenario
    axis_names = list(s.axes)
    declarations = {d.name: d for d in loaded.model.drives}
    drives = [declarations[name] for name in s.drive_names()]
    plain = compile_model(loaded.model, None)
    actuator_ids = [plain.actuator(d.actuator).id for d in drives]
    gains = servo_gains(s, plain, actuator_ids)
    native = s.drive.mode == "native"
    model = compile_model(loaded.model, {d.name: g.pid() for d, g in zip(drives, gains)} if native else None)
    model.opt.timestep = s.physics_step
    data = mujoco.MjData(model)
    start = [s.axes[axis_names[a]].start for a in drive_axis]
    place_drives(model, data, actuator_ids, start)
    machine = loaded.model.machine
    inertia = drive_inertia(model, actuator_ids, machine.flex_joints if machine else ()).tolist()
    hold = holding_forces(model, data, actuator_ids).tolist()
    ctrl_adr = [int(model.actuator_ctrladr[i]) for i in actuator_ids]
    # machine descriptions: motor limits, the probe of the machine signals, payloads
    motors: list[MotorLimits | None] | None = [machine.motors[name] for name in s.drive_names()] if machine else None
    axis_drives = {name: axis.drives for name, axis in s.axes.items()}
    probe = (MachineProbe(model, data, machine, s.drive_names(), list(axis_drives.values()), actuator_ids)
             if machine else None)
    payloads = Payloads(model, machine, axis_drives, probe.masses_changed) if machine and probe else None
    servo: NativeDrives | PythonDrives
    if native:
        servo = NativeDrives(ctrl_adr, gains, inertia, motors)
        servo.bind(model, data, actuator_ids)
        for i, force, g in zip(actuator_ids, hold, gains):
            data.act[model.actuator_actadr[i]] = force / g.pid().ki
    else:
        servo = PythonDrives(ctrl_adr, gains, inertia, s.physics_step, motors)
        servo.preload(hold)
    encoder_settings = [(s.axes[axis_names[a]].encoder or s.encoder) for a in drive_axis]
    encoders = Encoders(
        [int(model.sensor_adr[model.sensor(d.position_sensor).id]) for d in drives],
        [int(model.sensor_adr[model.sensor(d.velocity_sensor).id]) for d in drives],
        [e.metres_per_count for e in encoder_settings],
        [e.latency_steps for e in encoder_settings],
    )
    interpolator = Interpolator(s.drive.interpolation, s.steps_per_cycle, s.cycle_time, drive_axis, len(axis_names))
    axis_start = [a.start for a in s.axes.values()]
    zeros = [0.0] * len(axis_start)
    interpolator.reset(axis_start, zeros, zeros)
    tool = None
    if machine:
        tool = [int(model.sensor_adr[model.sensor(machine.tool_sensors[machine.drive_axis[d]]).id])
                for d in s.drive_names()]
    return Plant(model, data, actuator_ids, servo, encoders, interpolator, tool, probe, payloads)


def servo_gains(s: Scenario, model: mujoco.MjModel, actuator_ids: list[int]) -> list[ServoGains]:
    """Each drive's gains (scenario defaults with its axis' overrides) and its motor force limit."""
    settings = [s.drive.tuned(axis.drive) for axis in s.axes.values() for _ in axis.drives]
    gains = []
    for g, i in zip(settings, actuator_ids):
        limit = float(np.max(np.abs(model.actuator_forcerange[i]))) if model.actuator_forcelimited[i] else math.inf
        gains.append(ServoGains(g.kv, g.kpv, g.tn, g.velocity_feedforward, g.acceleration_feedforward, limit))
    return gains


def build_otg(s: Scenario, backend: str) -> OtgBackend:
    """The OTG for all axes of the scenario (one instance per group of `otg.groups`, behind one
    `GroupedOtg`), its input set to the start state and the limits."""
    names = list(s.axes)
    groups = None if s.otg.groups is None else [[names.index(a) for a in group] for group in s.otg.groups]
    otg = make_otg_for(backend, len(names), s.cycle_time, groups, instrument=s.plc.cpu is not None,
                       stages_per_cycle=s.otg.stages_per_cycle)
    inp = otg.input
    axes = list(s.axes.values())
    start = [a.start for a in axes]
    zeros = [0.0] * len(axes)
    inp.current_position, inp.current_velocity, inp.current_acceleration = start, zeros, zeros
    inp.target_position, inp.target_velocity, inp.target_acceleration = start, zeros, zeros
    inp.max_velocity = [a.max_velocity for a in axes]
    inp.max_acceleration = [a.max_acceleration for a in axes]
    inp.max_jerk = [a.max_jerk for a in axes]
    if any(a.min_velocity is not None for a in axes):
        inp.min_velocity = [a.min_velocity if a.min_velocity is not None else -a.max_velocity for a in axes]
    if any(a.min_acceleration is not None for a in axes):
        inp.min_acceleration = [
            a.min_acceleration if a.min_acceleration is not None else -a.max_acceleration for a in axes
        ]
    inp.synchronization = SYNCHRONIZATION[s.otg.synchronization]
    if any(a.synchronization is not None for a in axes):
        inp.per_dof_synchronization = [SYNCHRONIZATION[a.synchronization or s.otg.synchronization] for a in axes]
    inp.duration_discretization = DISCRETIZATION[s.otg.duration_discretization]
    return otg
