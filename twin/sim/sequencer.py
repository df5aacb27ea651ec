"""The scenario's sequence as a PLC step chain: moves, retargets, jogs, dwells, enable toggles and
payload changes, written into the OTG input (or the plant) at the start of a cycle.

Disabling a moving axis (`enable: {y: false}`) first stops it as PLCopen MC_Stop does: the OTG
takes that axis to the velocity interface with target velocity and acceleration 0, unsynchronized
(a time-optimal, jerk-limited stop within the axis' limits); its `enabled` flag drops, and the step
completes, once the axis' OTG state stands still. An axis at rest is disabled at once.

A move (or retarget, or a jog without duration) completes when the OTG reports `Finished`; a step
followed by a retarget is interrupted at the retarget's `at` time (or waits for it).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import ruckig

from twin.otg.contract import OtgInput
from twin.scenario import Scenario

FINISHED = int(ruckig.Result.Finished)
SEQUENCE_COMPLETE = "sequence complete"  # the info event logged when the last step completes
STILL = 1e-9  # [m/s, m/s²] below which an axis' OTG state stands still


class Sequencer:
    def __init__(self, scenario: Scenario, inp: OtgInput, log: Callable[[float, str, str], None],
                 payload: Callable[[str, float], None] | None = None):
        self.payload = payload  # (axis, mass [kg]): a payload step's effect on the plant
        self.axes = list(scenario.axes)
        # (kind, step): the kind names the step model's one field (typed loosely: one model per kind)
        self.steps: list[tuple[str, Any]] = [(next(iter(step.model_fields_set)), step) for step in scenario.sequence]
        self.inp = inp
        self.log = log
        self.index = -1
        self.started_at = 0.0
        self.cycles_in_step = 0
        self.done = False
        self.changed = False  # the input changed in the last poll (for the recorder's static fields)
        self.disabled: list[tuple[float, int]] = []
        self.stopping: list[int] = []  # axes of the current enable step stopped before they are disabled
        self._restore: tuple = (None, None)  # (time [s], axis) each time an axis' `enabled` dropped

    @property
    def step_name(self) -> str:
        return self.steps[self.index][0] if 0 <= self.index < len(self.steps) else "done"

    def poll(self, t: float, last_result: int) -> None:
        """Advance past every completed step at cycle start time `t`; apply the next one."""
        self.changed = False
        if self.done:
            return
        if self.index < 0:
            self._begin(0, t)
        while not self.done and self._complete(t, last_result):
            self._begin(self.index + 1, t)
        self.cycles_in_step += 1

    def abort(self, t: float, reason: str) -> None:
        if not self.done:
            self.log(t, "error", f"sequence aborted in step {self.index + 1} ({self.step_name}): {reason}")
            self.done = True

    def _complete(self, t: float, last_result: int) -> bool:
        kind, step = self.steps[self.index]
        following = self.steps[self.index + 1] if self.index + 1 < len(self.steps) else None
        if following is not None and following[0] == "retarget":
            return t >= following[1].retarget.at - 1e-12
        if kind == "enable":
            return self._disabled_when_still(t)
        if kind == "payload":
            return True
        if kind == "dwell":
            return t - self.started_at >= step.dwell - 1e-12
        if kind == "jog" and step.jog.duration is not None:
            return t - self.started_at >= step.jog.duration - 1e-12
        return self.cycles_in_step > 0 and last_result == FINISHED

    def _begin(self, index: int, t: float) -> None:
        if index >= len(self.steps):
            self.done = True
            self.log(t, "info", SEQUENCE_COMPLETE)
            return
        self.index, self.started_at, self.cycles_in_step = index, t, 0
        kind, step = self.steps[index]
        following = self.steps[index + 1] if index + 1 < len(self.steps) else None
        if following is not None and following[0] == "retarget" and following[1].retarget.at < t - 1e-12:
            self.abort(t, f"sequence.{index + 1}.retarget.at: {following[1].retarget.at:g} s is before the step it "
                          f"interrupts began ({t:g} s); the retarget would be skipped")
            return
        self.changed = True
        inp = self.inp
        if kind in ("move", "retarget"):
            spec = getattr(step, kind)
            inp.control_interface = ruckig.ControlInterface.Position
            inp.target_position = self._merged(inp.target_position, spec.target)
            inp.target_velocity = self._merged([0.0] * len(self.axes), spec.velocity)
            inp.target_acceleration = self._merged([0.0] * len(self.axes), spec.acceleration)
            inp.minimum_duration = spec.minimum_duration
            self.log(t, "info", f"step {index + 1}: {kind} to {self._describe(spec.target)}")
        elif kind == "jog":
            inp.control_interface = ruckig.ControlInterface.Velocity
            inp.minimum_duration = None
            inp.target_velocity = self._merged([0.0] * len(self.axes), step.jog.velocity)
            inp.target_acceleration = self._merged([0.0] * len(self.axes), step.jog.acceleration)
            self.log(t, "info", f"step {index + 1}: jog at {self._describe(step.jog.velocity)} m/s")
        elif kind == "dwell":
            self.log(t, "info", f"step {index + 1}: dwell {step.dwell:g} s")
        elif kind == "payload":
            assert self.payload is not None, "a payload step needs a machine (the scenario rules say so)"
            self.payload(step.payload.axis, step.payload.mass)
            self.log(t, "info", f"step {index + 1}: payload {step.payload.mass:g} kg on {step.payload.axis}")
        else:
            enabled = list(inp.enabled)
            for name, on in step.enable.items():
                a = self.axes.index(name)
                if enabled[a] and not on and self._moving(a):
                    self.stopping.append(a)
                    continue
                if enabled[a] and not on:
                    self.disabled.append((t, a))
                enabled[a] = on
            inp.enabled = enabled
            self.log(t, "info", f"step {index + 1}: enable {step.enable}")
            if self.stopping:
                self._stop_before_disabling()
                names = ", ".join(self.axes[a] for a in self.stopping)
                self.log(t, "info", f"step {index + 1}: {names} moving: stopped (velocity 0) before disabling")

    def _moving(self, a: int) -> bool:
        inp = self.inp
        return abs(inp.current_velocity[a]) > STILL or abs(inp.current_acceleration[a]) > STILL

    def _stop_before_disabling(self) -> None:
        """Each axis of `stopping` to the velocity interface, target 0, without synchronization."""
        inp, n = self.inp, len(self.axes)
        self._restore = (inp.per_dof_control_interface, inp.per_dof_synchronization)
        interface = list(inp.per_dof_control_interface or [inp.control_interface] * n)
        sync = list(inp.per_dof_synchronization or [inp.synchronization] * n)
        velocity, acceleration = list(inp.target_velocity), list(inp.target_acceleration)
        for a in self.stopping:
            interface[a], sync[a] = ruckig.ControlInterface.Velocity, ruckig.Synchronization.No
            velocity[a] = acceleration[a] = 0.0
        inp.per_dof_control_interface, inp.per_dof_synchronization = interface, sync
        inp.target_velocity, inp.target_acceleration = velocity, acceleration

    def _disabled_when_still(self, t: float) -> bool:
        """Whether the enable step is over: every axis it stops stands still, and is then disabled."""
        if not self.stopping:
            return True
        if any(self._moving(a) for a in self.stopping):
            return False
        inp = self.inp
        enabled = list(inp.enabled)
        for a in self.stopping:
            enabled[a] = False
            self.disabled.append((t, a))
        inp.enabled = enabled
        inp.per_dof_control_interface, inp.per_dof_synchronization = self._restore
        self.log(t, "info", f"{', '.join(self.axes[a] for a in self.stopping)} at rest: disabled")
        self.stopping = []
        self.changed = True
        return True

    def _merged(self, current: list[float], values: dict[str, float]) -> list[float]:
        out = list(current)
        for name, value in values.items():
            out[self.axes.index(name)] = value
        return out

    @staticmethod
    def _describe(values: dict[str, float]) -> str:
        return ", ".join(f"{k}={v:g}" for k, v in values.items())
