"""The PLC program seat and its YAML implementation.

A PLC program is a system of the `plc` phase: each PLC cycle it reads the process image (encoder
positions per drive) and writes the drive setpoints (position, velocity, acceleration, jerk per
axis) and the OTG's result; it sets `stop` when the run is over. `SequenceProgram` is the scenario's
YAML step chain driving one OTG; a user's SCL program is another implementation of the same seat.
"""

from __future__ import annotations

import time as wallclock
from abc import ABC, abstractmethod
from collections.abc import Callable
from math import isfinite
from typing import TYPE_CHECKING

import numpy as np
import ruckig

from twin.otg.contract import OtgBackend
from twin.scenario import Scenario
from twin.sim.feedback import Feedback
from twin.sim.sequencer import Sequencer
from twin.sim.system import Signal, System

if TYPE_CHECKING:
    from twin.faults.reaction import FaultReaction

ERROR_HOLD = "setpoint held after an OTG error"
WORKING = int(ruckig.Result.Working)

Log = Callable[[float, str, str], None]


class PlcProgramSeat(System, ABC):
    """The seat of the PLC program: every implementation writes these signals each PLC cycle —
    `setpoint` (p [m], v [m/s], a [m/s²], j [m/s³], each a list per axis), `result` (the
    `ruckig.Result` value), `status` (the FB's status word), `recalculated`, `otg_state` (the current
    state [p, v, a] the OTG planned from), `command_changed` (the OTG's command changed this cycle),
    `compute_time` [s] (host wall time of the OTG call), `stop` (the run is over) — and reports its
    `progress()` and, after the last cycle, `finish(cycles)`."""

    name = "plc"
    setpoint: Signal
    result: Signal
    status: Signal
    recalculated: Signal
    otg_state: Signal
    command_changed: Signal
    compute_time: Signal
    stop: Signal

    def declare_seat_outputs(self, start: list[float], current: list) -> None:
        """The seat's outputs, at rest at `start` [m]; `current` is the OTG's initial state [p, v, a]."""
        zeros = [0.0] * len(start)
        self.setpoint = self.output("setpoint", "m, m/s, m/s², m/s³", (start, zeros, zeros, zeros))
        self.result = self.output("result", "ruckig.Result", WORKING)
        self.status = self.output("status", "status word", 0)
        self.recalculated = self.output("recalculated", "bool", False)
        self.otg_state = self.output("otg_state", "m, m/s, m/s²", current)
        self.command_changed = self.output("command_changed", "bool", False)
        self.compute_time = self.output("compute_time", "s", 0.0)
        self.stop = self.output("stop", "bool", False)

    @property
    @abstractmethod
    def done(self) -> bool:
        """The program has reached its end (the run then holds for `hold` and stops)."""

    @abstractmethod
    def progress(self) -> tuple[int, int]:
        """(steps done, steps)."""

    @abstractmethod
    def finish(self, cycles: int) -> None:
        """After the last cycle (`cycles` run)."""


class SequenceProgram(PlcProgramSeat):
    """The scenario's sequence as a PLC program around one OTG FB.

    Inputs: `encoder_position` [m] per drive (read only by the encoder feedback modes).
    `payload(axis, mass [kg])` applies a payload step to the plant (machine descriptions).
    Outputs: `setpoint` (p [m], v [m/s], a [m/s²], j [m/s³], each a list per axis), `result` (the
    `ruckig.Result` value), `status` (the FB's status word), `recalculated`, `otg_state` (the current
    state [p, v, a] the OTG planned from), `command_changed` (the PLC program changed the OTG's
    command this cycle), `compute_time` [s] (host wall time of the OTG call), `stop`, `step` (the
    1-based step number). With a `reaction` (twin.faults.reaction) it also reads `estop` and
    `drive_status` and writes `torque_enable` and `brake_request` per drive."""

    name = "plc"

    def __init__(self, scenario: Scenario, otg: OtgBackend, feedback: Feedback, drive_axis: list[int],
                 encoder_position: Signal, log: Log, payload: Callable[[str, float], None] | None = None,
                 reaction: FaultReaction | None = None):
        super().__init__()
        self.otg, self.feedback, self.log = otg, feedback, log
        self.encoder_position = self.input("encoder_position", encoder_position)
        inp = otg.input
        self.sequencer = Sequencer(scenario, inp, log, payload)  # payload: a payload step's effect on the plant
        self.hold_cycles = int(round(scenario.hold / scenario.cycle_time))
        self.cycle_time = scenario.cycle_time
        self.max_time = scenario.max_time
        dofs = len(scenario.axes)
        averaging = np.zeros((dofs, len(drive_axis)))  # axis position = mean of its drives
        for n, a in enumerate(drive_axis):
            averaging[a, n] = 1.0
        self.averaging = averaging / averaging.sum(axis=1, keepdims=True)
        self.current = [list(inp.current_position), list(inp.current_velocity), list(inp.current_acceleration)]
        self._perf = wallclock.perf_counter
        self._status_of = otg.status
        self.last_result = WORKING
        self.last_p = list(inp.current_position)
        self.end_cycle: int | None = None
        self.cycle = 0
        self.declare_seat_outputs(self.last_p, self.current)
        self.step = self.output("step", "step number", 0)  # 1-based, as in the log; len + 1 once done
        self.reaction = reaction  # the fault reaction (twin.faults.reaction), with its own ports
        if reaction is not None:
            reaction.seat(self)

    @property
    def done(self) -> bool:
        """The sequence has run to its end (or was aborted)."""
        return self.sequencer.done

    def progress(self) -> tuple[int, int]:
        """(steps done, steps)."""
        s = self.sequencer
        return (len(s.steps) if s.done else s.index), len(s.steps)

    def update(self, t: float) -> None:
        k = self.cycle
        self.cycle = k + 1
        sequencer, otg, feedback = self.sequencer, self.otg, self.feedback
        sequencer.poll(t, self.last_result)
        if self.reaction is not None:  # with faults (twin.faults): the reaction, and the step its timeline reads
            self.reaction.react(t, sequencer, otg.input, self.last_result)
            self.step.value = len(sequencer.steps) + 1 if sequencer.done else sequencer.index + 1
        if sequencer.done and self.end_cycle is None:
            self.end_cycle = k + self.hold_cycles
        if self.end_cycle is not None and k >= self.end_cycle:
            self.stop.value = True
            return
        current = self.current
        if feedback.uses_encoder:
            current[0] = (self.averaging @ self.encoder_position.value).tolist()
            feedback.before_update(otg, current[0])
        self.otg_state.value = current
        self.command_changed.value = sequencer.changed or k == 0
        perf = self._perf
        t0 = perf()
        result = otg.update()
        self.compute_time.value = perf() - t0
        last_result = self.last_result
        out = otg.output
        if result < 0:
            if last_result >= 0:
                self._report_error(t, result)
            sequencer.abort(t + self.cycle_time, f"OTG error {result}")
        p, v, a, j = out.new_position, out.new_velocity, out.new_acceleration, out.new_jerk  # each read is a copy
        if result >= 0 or (otg.stops_on_error and _finite(p, v, a, j)):
            recalculated = out.new_calculation
            feedback.after_update(otg)
            self.current = [p, v, a]  # what pass_to_input wrote
            if result != last_result and last_result >= 0 and result >= 0:
                self.log(t + self.cycle_time, "debug", f"OTG {result_name(result)}")
        else:
            p = self.last_p
            v, a, j = [0.0] * len(p), [0.0] * len(p), [0.0] * len(p)
            recalculated = False
        self.last_result, self.last_p = result, p
        self.setpoint.value = (p, v, a, j)
        self.result.value = result
        self.status.value = self._status_of(result)
        self.recalculated.value = recalculated

    def _report_error(self, t: float, result: int) -> None:
        otg = self.otg
        status = otg.status(result)
        word = f", status 16#{status:04X}" if status != result else ""
        reason = f": {otg.last_error}" if otg.last_error else ""
        reaction = "the FB's stop is followed" if otg.stops_on_error else ERROR_HOLD
        self.log(t + self.cycle_time, "error",
                 f"OTG error {result} ({result_name(result)}{word}){reason}; {reaction}")

    def finish(self, cycles: int) -> None:
        """After the last cycle: report a sequence that `max_time` cut short."""
        s = self.sequencer
        if not s.done:
            self.log(cycles * self.cycle_time, "error",
                     f"max_time {self.max_time:g} s reached in step {s.index + 1} ({s.step_name})")


def result_name(result: int) -> str:
    try:
        return ruckig.Result(result).name
    except ValueError:
        return "Error"


def _finite(*vectors) -> bool:
    return all(isfinite(x) for vector in vectors for x in vector)
