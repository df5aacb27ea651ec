"""The scenario's `faults:`, `stop:` and `monitoring:` blocks (pydantic models) and the cross-field
rules the schema alone cannot express (known drives and axes, fault times within `max_time`)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, NonNegativeFloat, PositiveFloat, PositiveInt, model_validator

FAULT_KINDS = ("estop", "encoder", "drive_fault", "bus", "payload")


class _Strict(BaseModel):
    """Strict like the scenario's models: no coercion (a boolean or a string is not a number), finite numbers."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


class EstopSpec(_Strict):
    """IEC 60204-1 stop category: 0 torque off at once, 1 controlled stop then torque off,
    2 controlled stop with torque kept."""

    category: Literal[0, 1, 2]


class EncoderFaultSpec(_Strict):
    drive: str
    kind: Literal["freeze", "loss", "noise", "offset"]  # stale value, invalid flag, noise burst, jump
    duration: PositiveFloat | None = None  # [s]; None: to the end of the run
    amplitude: PositiveFloat = 1e-4  # [m] standard deviation of a noise burst
    offset: Annotated[float, Field(allow_inf_nan=False)] = 1e-3  # [m] of an offset jump
    seed: int = 0  # of the noise burst


class DriveFaultSpec(_Strict):
    drive: str
    kind: Literal["trip", "torque_limit"] = "trip"  # trip: torque off, brake; or a reduced torque limit
    torque_limit: Annotated[float, Field(gt=0, lt=1)] = 0.5  # share of the force limit (torque_limit)
    duration: PositiveFloat | None = None  # [s] of a reduced torque limit; None: to the end


class BusFaultSpec(_Strict):
    kind: Literal["drop", "latency", "jitter"]  # dropped telegrams, extra latency, PLC cycle jitter
    duration: PositiveFloat  # [s]
    hold: Literal["hold", "extrapolate"] = "hold"  # what a drive does without a new setpoint (drop)
    cycles: PositiveInt = 1  # [PLC cycles] of extra latency (latency)
    steps: PositiveInt = 1  # [physics steps] a setpoint arrives late by at most, uniformly (jitter)
    seed: int = 0  # of the jitter


class PayloadFaultSpec(_Strict):
    axis: str
    mass: Annotated[float, Field(ge=0, allow_inf_nan=False)]  # [kg] carried from then on (0: dropped)


class FaultSpec(_Strict):
    """One fault: when (`at` [s] or `at_step`, the 1-based step number as in the log's `step N:`)
    and exactly one of the fault kinds."""

    at: NonNegativeFloat | None = None
    at_step: PositiveInt | None = None
    estop: EstopSpec | None = None
    encoder: EncoderFaultSpec | None = None
    drive_fault: DriveFaultSpec | None = None
    bus: BusFaultSpec | None = None
    payload: PayloadFaultSpec | None = None

    @model_validator(mode="after")
    def _one_time_one_kind(self):
        if (self.at is None) == (self.at_step is None):
            raise ValueError("give exactly one of at [s] and at_step (the step number)")
        kinds = [k for k in FAULT_KINDS if getattr(self, k) is not None]
        if len(kinds) != 1:
            raise ValueError(f"a fault has exactly one kind of {', '.join(FAULT_KINDS)} (got {len(kinds)})")
        return self

    @property
    def kind(self) -> str:
        return next(k for k in FAULT_KINDS if getattr(self, k) is not None)

    @property
    def spec(self) -> Any:
        return getattr(self, self.kind)

    @property
    def duration(self) -> float | None:
        return getattr(self.spec, "duration", None)


class StopLimits(_Strict):
    """Limits of the controlled stop (E-stop categories 1 and 2, the stop after a drive fault, the
    stop of an axis being disabled); a field left out keeps the axis' own limit."""

    max_acceleration: PositiveFloat | None = None  # [m/s²]
    max_jerk: PositiveFloat | None = None  # [m/s³]


class FollowingErrorMonitor(_Strict):
    window: PositiveFloat = 0.005  # [m] |setpoint − encoder| allowed
    time: NonNegativeFloat = 0.005  # [s] outside the window before the drive trips


class Monitoring(_Strict):
    """What the drives monitor and how they stop."""

    following_error: FollowingErrorMonitor = FollowingErrorMonitor()
    brake_delay: NonNegativeFloat = 0.02  # [s] from torque off until the holding brake holds
    brake_force: dict[str, PositiveFloat] = {}  # [N] holding force per drive; default its force limit
    # [s] safe stop 1 (SS1-t, the drives' or the safety relay's timer): safe torque off this long after a
    # category 1 E-stop, whatever the PLC program does; None: no timer, the program's brake request ends the stop
    ss1_time: PositiveFloat | None = None


def problems(scenario, machine_payloads: bool):
    """(key path, message) for each fault, stop limit or monitoring entry that does not fit the scenario."""
    drives = scenario.drive_names()
    axes = list(scenario.axes)
    steps = len(scenario.sequence)
    for i, fault in enumerate(scenario.faults):
        where = ("faults", i)
        if fault.at is not None and fault.at >= scenario.max_time:
            yield where + ("at",), f"{fault.at:g} s is not before the end of the run (max_time {scenario.max_time:g} s)"
        if fault.at_step is not None and fault.at_step > steps:
            yield where + ("at_step",), f"the sequence has steps 1..{steps}, not {fault.at_step}"
        spec = fault.spec
        drive = getattr(spec, "drive", None)
        if drive is not None and drive not in drives:
            yield where + (fault.kind, "drive"), f"unknown drive {drive!r} (the drives: {', '.join(drives)})"
        if fault.kind == "bus" and spec.kind == "jitter" and spec.steps >= scenario.steps_per_cycle:
            yield where + ("bus", "steps"), (f"a setpoint arrives late within its cycle: at most "
                                             f"{scenario.steps_per_cycle - 1} physics steps, not {spec.steps}")
        if fault.kind == "payload":
            if not machine_payloads:
                yield where + ("payload",), "a payload fault needs a machine description (machine:), not an MJCF model"
            elif spec.axis not in axes:
                yield where + ("payload", "axis"), f"unknown axis {spec.axis!r} (the axes: {', '.join(axes)})"
    for name in scenario.stop:
        if name not in axes:
            yield ("stop", name), f"unknown axis {name!r} (the axes: {', '.join(axes)})"
    if scenario.monitoring is not None:
        for name in scenario.monitoring.brake_force:
            if name not in drives:
                yield ("monitoring", "brake_force", name), f"unknown drive {name!r} (the drives: {', '.join(drives)})"
