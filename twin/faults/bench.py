"""Seating the fault systems of a scenario in the twin's diagram.

With `faults:` or `monitoring:` in the scenario the diagram gains: the fault timeline (after the
PLC program), the bus injector (between the PLC's setpoint and the drives, only with bus faults),
the power gate (before the plant), the encoder injector (the encoder seat) and the drive monitor
(after it); the PLC program gets the fault reaction. Without them nothing is seated."""

from __future__ import annotations

from collections.abc import Callable

from twin.faults.injectors import BusFaults, EncoderFaults
from twin.faults.monitor import DriveMonitor
from twin.faults.power import PowerGate
from twin.faults.reaction import FaultReaction
from twin.faults.record import FaultRecord
from twin.faults.spec import Monitoring
from twin.faults.timeline import FaultTimeline
from twin.plant.drives import NativeDrives, PowerStage
from twin.sim.physics import PhysicsTask
from twin.sim.system import Signal, System


def wanted(scenario) -> bool:
    return bool(scenario.faults) or scenario.monitoring is not None


class FaultBench:
    """The fault systems of one run. `plant` is the assembled `twin.sim.build.Plant`."""

    def __init__(self, scenario, plant, drive_axis: list[int], log: Callable[[float, str, str], None]):
        s = scenario
        self.scenario, self.drive_axis = s, drive_axis
        names = s.drive_names()
        monitoring = s.monitoring or Monitoring()
        self.record = FaultRecord(list(s.faults))
        self.timeline = FaultTimeline(list(s.faults), log, self.record,
                                      plant.payloads.set if plant.payloads else None)
        native = plant.drives if isinstance(plant.drives, NativeDrives) else None
        base = [float(abs(plant.model.actuator_forcerange[i]).max()) for i in plant.actuator_ids]
        brake = [monitoring.brake_force.get(name, b) for name, b in zip(names, base)]
        self.stage = PowerStage(plant.model, plant.actuator_ids, brake, monitoring.brake_delay, native)
        self.gate = PowerGate(self.stage, list(s.faults), names, log, self.record, monitoring.ss1_time)
        self.monitor = DriveMonitor(list(s.faults), names, drive_axis, monitoring.following_error,
                                    s.cycle_time, log, self.record)
        self.reaction = FaultReaction(s, drive_axis, self.timeline.estop, self.monitor.status, log, self.record)
        self.encoders: EncoderFaults | None = None
        self.bus: BusFaults | None = None

    def encoder_seat(self, encoder_position: Signal) -> EncoderFaults:
        """The system for the twin's encoder seat."""
        self.encoders = EncoderFaults(encoder_position, self.timeline.active, list(self.scenario.faults),
                                      self.scenario.drive_names())
        return self.encoders

    def connect(self, plc: System, plant: PhysicsTask) -> None:
        """Wire the systems to the PLC program and the plant (after both exist): the bus seat between
        them when there are bus faults, the timeline to the program's step, the gate and monitor."""
        s = self.scenario
        setpoint = plc.outputs["setpoint"]
        if any(f.kind == "bus" for f in s.faults):
            self.bus = BusFaults(setpoint, self.timeline.active, list(s.faults), s.cycle_time)
            setpoint = self.bus.received
            if any(f.kind == "bus" and f.spec.kind == "jitter" for f in s.faults):
                plant.late_steps = plant.input("late_steps", self.bus.late)
        plant.setpoint = plant.input("setpoint", setpoint)
        self.timeline.step = self.timeline.input("step", plc.outputs["step"])
        gate, monitor, encoders = self.gate, self.monitor, self.encoders
        if encoders is None:
            raise RuntimeError("the twin seats the encoder fault injector (encoder_seat) before connect")
        gate.torque_enable = gate.input("torque_enable", plc.outputs["torque_enable"])
        gate.brake_request = gate.input("brake_request", plc.outputs["brake_request"])
        gate.drive_status = gate.input("drive_status", monitor.status)
        gate.estop = gate.input("estop", self.timeline.estop)
        gate.active = gate.input("active", self.timeline.active)
        monitor.setpoint = monitor.input("setpoint", setpoint)
        monitor.encoder_position = monitor.input("encoder_position", encoders.reading)
        monitor.encoder_valid = monitor.input("encoder_valid", encoders.valid)
        monitor.active = monitor.input("active", self.timeline.active)
        monitor.torque_on = monitor.input("torque_on", gate.torque_on)

    def before_plant(self) -> list[System]:
        return [self.bus, self.gate] if self.bus is not None else [self.gate]

    def after_plant(self) -> list[System]:
        return [self.monitor]
