"""The closed loop: the systems of a scenario in one diagram, and the cycle loop that runs it.

`build_twin(loaded, backend)` assembles the diagram — PLC program (the YAML sequence around the
OTG, or the scenario's SCL program with its digital inputs and drive status), plant (drives, MuJoCo, encoders), observers (result rows, recorders, progress) — with an
empty seat for a fault injector between the encoders and the PLC; `Twin.run(recorders, progress)`
compiles it into a flat list of update calls, runs it and returns the `RunResult`.
"""

from __future__ import annotations

import json
import math
import time as wallclock
from collections.abc import Callable, Sequence

import numpy as np

from twin.faults.bench import FaultBench
from twin.faults.bench import wanted as faults_wanted
from twin.otg.contract import OtgBackend, OtgView
from twin.plant.models import moving_body_names
from twin.scenario import LoadedScenario
from twin.sim.build import build_otg, build_plant
from twin.sim.diagram import Diagram
from twin.sim.feedback import Feedback
from twin.sim.observers import CycleTimeEstimate, IoFeed, MachineSampler, ProgressReport, RecordFeed, ResultRows
from twin.sim.physics import PhysicsTask
from twin.sim.plc import PlcProgramSeat, SequenceProgram
from twin.sim.plc_signals import DigitalInputs, DriveStatus
from twin.sim.recording import Recorder, RunInfo
from twin.sim.result import RunResult
from twin.sim.scl_program import PlcProgramError, SclProgram, digital_input_names
from twin.sim.system import Signal, System

# The seat for a fault injector between the encoders and the PLC: a factory given the plant's
# `encoder_position` signal that returns a system whose output port "encoder_position" is what the
# PLC reads instead. It runs after the plant, so the PLC sees its output in the next cycle, as it
# would see the encoders. Without one, the PLC reads the encoders directly (nothing runs in between).
EncoderSeat = Callable[[Signal], System]


class Twin:
    """The assembled closed loop for one scenario and one OTG backend."""

    def __init__(self, loaded: LoadedScenario, backend: str, encoder_seat: EncoderSeat | None = None):
        s = loaded.scenario
        self.loaded = loaded
        self.scenario = s
        self.axis_names = list(s.axes)
        self.drive_names = s.drive_names()
        self.drive_axis = [i for i, axis in enumerate(s.axes.values()) for _ in axis.drives]
        plant = build_plant(loaded, self.drive_axis)
        self.model, self.data = plant.model, plant.data
        self.otg: OtgView  # the OTG the PLC program drives, as the recorders see it
        self.backend: OtgBackend | None = None  # the same, when the twin drives it (the YAML sequence)
        if s.plc.program is None:
            self.otg = self.backend = build_otg(s, backend)
            self.feedback = Feedback(s.otg.feedback, self.backend, s.otg.state_tolerance)
        elif backend != "scl":
            raise PlcProgramError(f"{loaded.path}: plc: the program {s.plc.program} calls the SCL \"RuckigOtg\"; "
                                  f"run it with the scl OTG backend (--otg scl), not {backend!r}")
        setpoint = Signal("plc.setpoint", "m, m/s, m/s², m/s³")  # rewired to the PLC's output below
        self.plant = PhysicsTask(plant.model, plant.data, plant.encoders, plant.interpolator, plant.drives,
                                 s.steps_per_cycle, plant.actuator_ids, setpoint, plant.tool_sensor_adr)
        self.faults: list[System] = []
        # faults: the scenario's fault systems (twin.faults.bench), seated only when it has any
        self.bench = FaultBench(s, plant, self.drive_axis, self._log) if faults_wanted(s) else None
        if self.bench is not None:
            if encoder_seat is not None:
                raise ValueError("a scenario with faults seats its own encoder fault injector")
            encoder_seat = self.bench.encoder_seat
        reading = self.plant.encoder_position
        if encoder_seat is not None:
            seated = encoder_seat(self.plant.encoder_position)
            self.faults.append(seated)
            reading = seated.outputs["encoder_position"]
        self.probe = plant.probe
        self.plc_io: list[System] = []  # digital inputs (before the program), drive status (after the plant)
        self.plc: PlcProgramSeat
        if self.backend is not None:
            self.plc = SequenceProgram(s, self.backend, self.feedback, self.drive_axis, reading, self._log,
                                       plant.payloads.set if plant.payloads else None,
                                       self.bench.reaction if self.bench is not None else None)
        else:
            self.plc = self._scl_program(reading)
            self.otg = self.plc.otg
        self.plant.setpoint = self.plant.input("setpoint", self.plc.setpoint)
        if self.bench is not None:
            self.bench.connect(self.plc, self.plant)
        self.events: list[tuple[float, str, str]] = []
        self._recorders: Sequence[Recorder] = ()

    def _scl_program(self, reading: Signal) -> SclProgram:
        """The scenario's SCL program, with the digital inputs and drive status it reads."""
        plc = self.scenario.plc
        assert plc is not None
        bench = self.bench  # with faults: the drive monitor's trips and the E-stop reach the program
        status = DriveStatus(len(self.drive_axis), Signal("plc.drive_enable", "bool"),
                             bench.monitor.status if bench is not None else None)
        names = digital_input_names(plc)
        estop = bench.timeline.estop if bench is not None and "estop" in names else None
        inputs = DigitalInputs(names, plc.inputs, self._log, estop)
        sources = {"encoder.position": reading, "encoder.velocity": self.plant.encoder_velocity,
                   "drive.ready": status.ready, "drive.fault": status.fault, "drive.enabled": status.enabled,
                   **{f"input.{name}": signal for name, signal in inputs.signals.items()}}
        program = SclProgram(self.loaded, len(self.drive_axis), sources, self._log)
        status.enable = status.input("enable", program.drive_enable)
        self.plc_io = [inputs, status]
        return program

    def _log(self, t: float, level: str, message: str) -> None:
        self.events.append((t, level, message))
        for r in self._recorders:
            r.event(t, level, message)

    def diagram(self, recorders: Sequence[Recorder] = (),
                progress: Callable[[float, int, int], None] | None = None) -> tuple[Diagram, ResultRows]:
        """The run's diagram: PLC, plant, faults, observers."""
        rows = ResultRows(self.plc, self.plant)
        observers: list[System] = [rows]
        if self.probe is not None:
            observers.append(MachineSampler(self.probe, self.plant))
        if self.scenario.plc.cpu is not None:
            assert self.backend is not None, "plc.cpu with a plc program is refused at load"
            self.cycle_estimate = CycleTimeEstimate(self.backend, self.scenario.plc.cpu, self.plc)
            observers.append(self.cycle_estimate)
        if recorders:
            observers.append(RecordFeed(recorders, self.plc, self.plant, self.otg, self.drive_axis,
                                        self.scenario.cycle_time, self.data, rows))
            digital_in = next((x.signals for x in self.plc_io if isinstance(x, DigitalInputs)), {})
            digital_out = self.plc.digital if isinstance(self.plc, SclProgram) else {}
            if digital_in or digital_out:
                observers.append(IoFeed(recorders, digital_in, digital_out, self.scenario.cycle_time))
        if progress is not None:
            observers.append(ProgressReport(progress, self.plc, self.scenario.cycle_time))
        before = [x for x in self.plc_io if isinstance(x, DigitalInputs)]
        after = [x for x in self.plc_io if not isinstance(x, DigitalInputs)]
        bench = self.bench
        if bench is None:
            return Diagram({"plc": [*before, self.plc], "plant": [self.plant, *self.faults, *after],
                            "observe": observers}), rows
        return Diagram({"plc": [*before, self.plc, bench.timeline],
                        "plant": [*bench.before_plant(), self.plant, *self.faults, *bench.after_plant(), *after],
                        "observe": observers}), rows

    def run_info(self, metadata: dict[str, str]) -> RunInfo:
        """Static facts for the recorders; metadata gains the feedback mode, the drive mode and, for
        `encoder_tolerance`, the FB's current-state tolerance, for the bounded-cost mode its stages per cycle
        (a replay needs them)."""
        s, loaded = self.scenario, self.loaded
        metadata = {**metadata, "feedback": s.otg.feedback, "drive_mode": s.drive.mode}
        if s.otg.feedback == "encoder_tolerance":
            metadata["current_state_tolerance"] = repr(s.otg.state_tolerance)
        if s.otg.stages_per_cycle:
            metadata["otg_stages_per_cycle"] = str(s.otg.stages_per_cycle)
        if s.otg.groups is not None:
            names = list(s.axes)
            metadata["otg_groups"] = json.dumps([[names.index(a) for a in group] for group in s.otg.groups])
        return RunInfo(
            scenario_name=s.name,
            scenario_path=str(loaded.path),
            scenario_text=loaded.text,
            model_path=str(loaded.model.path),
            model_text=loaded.model.text,
            otg_backend=self.otg.name,
            dofs=len(self.axis_names),
            cycle_time=s.cycle_time,
            physics_step=s.physics_step,
            axis_names=tuple(self.drive_names),
            body_names=moving_body_names(self.model),
            metadata=metadata,
        )

    def run(
        self,
        recorders: Sequence[Recorder] = (),
        progress: Callable[[float, int, int], None] | None = None,
        metadata: dict[str, str] | None = None,
    ) -> RunResult:
        """Run the scenario to the end of its sequence (plus `hold`) or to `max_time`.
        `progress(simulated_time, steps_done, steps)` is called every 100 cycles."""
        diagram, rows = self.diagram(recorders, progress)
        self._recorders = recorders
        for r in recorders:
            r.start(self.run_info(metadata or {}), self.model, self.data)
        try:
            return self._loop(diagram, rows)
        finally:
            try:
                for feed in self._feeds(diagram):
                    feed.flush()  # every completed cycle, also after an error or Ctrl-C
            finally:
                for r in recorders:
                    r.close()

    @staticmethod
    def _feeds(diagram: Diagram) -> list[RecordFeed]:
        return [x for x in diagram.phases["observe"] if isinstance(x, RecordFeed)]

    def _loop(self, diagram: Diagram, rows: ResultRows) -> RunResult:
        s = self.scenario
        cycle = s.cycle_time
        max_cycles = int(math.ceil(s.max_time / cycle - 1e-9))
        run_cycle = diagram.compile_cycle(self.plc.stop, after="plc")
        perf = wallclock.perf_counter
        wall_start = perf()
        k = max_cycles
        for k in range(max_cycles):
            if run_cycle(k * cycle):
                break
        else:
            k = max_cycles
        for feed in self._feeds(diagram):
            feed.flush()  # the last batch's logging is the loop's work too (in `wall`)
        wall = perf() - wall_start
        self.plc.finish(k)
        return self._result(rows, wall, diagram)

    def _result(self, rows: ResultRows, wall: float, diagram: Diagram) -> RunResult:
        s, events = self.scenario, self.events
        table = rows.table()
        c = {name: np.ascontiguousarray(table[name]) for name in rows.PORTS}
        cycles = len(c["result"])
        axes = list(s.axes.values())
        sp, effort, actual, compute = c["setpoint"], c["effort"], c["motor_position"], c["compute_time"]
        recording = sum(feed.wall_time for feed in self._feeds(diagram))
        return RunResult(
            scenario=s.name,
            backend=self.otg.name,
            feedback=s.otg.feedback,
            drive_mode=s.drive.mode,
            cycle_time=s.cycle_time,
            physics_step=s.physics_step,
            axis_names=self.axis_names,
            drive_names=self.drive_names,
            drive_axis=self.drive_axis,
            max_velocity=[a.max_velocity for a in axes],
            min_velocity=[a.min_velocity if a.min_velocity is not None else -a.max_velocity for a in axes],
            max_acceleration=[a.max_acceleration for a in axes],
            min_acceleration=[a.min_acceleration if a.min_acceleration is not None else -a.max_acceleration
                              for a in axes],
            max_jerk=[a.max_jerk for a in axes],
            soft_limits=[a.soft_limits for a in axes],
            time=(np.arange(cycles) + 1) * s.cycle_time,
            setpoint=sp,
            measured=c["encoder_position"],
            actual=actual,
            tool=c["tool_position"],
            following_error=sp[:, 0, :][:, self.drive_axis] - actual,
            effort=effort,
            result=c["result"],
            recalculated=c["recalculated"],
            otg_time=compute,
            sequence_complete=self.plc.done and not any(lvl == "error" for _, lvl, _ in events),
            events=events,
            wall_time=wall,
            timing={"otg": float(compute.sum()), "physics_and_drives": self.plant.wall_time, "recording": recording},
            machine=self.probe.signals(effort) if self.probe is not None else None,
            plc_cpu=s.plc.cpu,
            plc_time=(np.array(self.cycle_estimate.rows, dtype=float)[:cycles] if s.plc.cpu is not None else None),
            faults=self.bench.record if self.bench is not None else None,
            disabled=list(self.plc.sequencer.disabled) if isinstance(self.plc, SequenceProgram) else [],
            digital_outputs={name: np.array(values, dtype=bool) for name, values in
                             (self.plc.digital_outputs().items() if isinstance(self.plc, SclProgram) else ())},
        )


def build_twin(loaded: LoadedScenario, backend: str, encoder_seat: EncoderSeat | None = None) -> Twin:
    return Twin(loaded, backend, encoder_seat)
