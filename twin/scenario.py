"""Scenario files (YAML): schema, validation, and errors that name the file, the key path and the line.

`load_scenario(path)` returns a validated `Scenario` or raises `ScenarioError` whose message reads
`FILE:LINE:COL: key.path: what is wrong`.

Numbers are strict: finite, within the bounds below (SI units), a boolean (`yes`, `off`) or a quoted
string is not a number, an integer is a valid float. The YAML itself is strict (`twin.strict_yaml`:
duplicate keys are errors). Start, targets and soft limits must lie inside the model's travel, start
and targets inside the soft limits, target velocities and accelerations within the axis' limits.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    field_validator,
    model_validator,
)

from twin.faults.spec import FaultSpec, Monitoring, StopLimits
from twin.faults.spec import problems as fault_problems
from twin.located import located_at, nodes_at, pydantic_message
from twin.otg.contract import dof_max
from twin.plant.machine import load_machine
from twin.plant.models import ModelError, ModelSource, load_model
from twin.strict_yaml import YamlError, load_yaml
from twin.textfile import read_input


class ScenarioError(ValueError):
    """Invalid scenario input; the message starts with `file:line:col:`."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


# Bounds of the numbers a scenario may hold (SI units). Far beyond any machine, they keep every
# quantity the OTG and the physics compute from them (powers up to the 4th) finite in LREAL.
MAX_POSITION = 1e3  # [m] for a drive whose model sets no travel
MAX_LIMIT = 1e6  # [m/s, m/s², m/s³] velocity, acceleration and jerk limits
MAX_DURATION = 86400.0  # [s] max_time, hold, dwell, jog and minimum durations (a day)
MAX_LATENCY_STEPS = 100_000  # physics steps of encoder dead time

Position = Annotated[float, Field(ge=-MAX_POSITION, le=MAX_POSITION)]
Rate = Annotated[float, Field(ge=-MAX_LIMIT, le=MAX_LIMIT)]  # a target velocity or acceleration
Limit = Annotated[float, Field(gt=0, le=MAX_LIMIT)]
NegativeLimit = Annotated[float, Field(lt=0, ge=-MAX_LIMIT)]
Duration = Annotated[float, Field(gt=0, le=MAX_DURATION)]
NonNegativeDuration = Annotated[float, Field(ge=0, le=MAX_DURATION)]
Share = Annotated[float, Field(ge=0, le=1)]
Length = Annotated[float, Field(gt=0, le=MAX_POSITION)]  # a window, a tolerance [m]
NonNegativeLength = Annotated[float, Field(ge=0, le=MAX_POSITION)]
Gain = Annotated[float, Field(gt=0, le=1e9)]
IntegralTime = Annotated[float, Field(ge=1e-6, le=1e3)]  # [s]


def _as_tuple(value: Any) -> Any:
    return tuple(value) if isinstance(value, list) else value


# ---------------------------------------------------------------- drives, encoders, axes
class DriveTuning(_Strict):
    """Gains of the cascaded servo; any field left out keeps the scenario-wide value."""

    kv: Gain | None = None  # position loop gain [1/s]
    kpv: Gain | None = None  # velocity loop gain [N·s/m]
    tn: IntegralTime | None = None  # velocity loop integral time [s]
    velocity_feedforward: Share | None = None
    acceleration_feedforward: Share | None = None


class DriveSettings(_Strict):
    mode: Literal["native", "python"] = "native"
    interpolation: Literal["linear", "cubic"] = "cubic"
    kv: Gain = 150.0
    kpv: Gain = 20000.0
    tn: IntegralTime = 0.008
    velocity_feedforward: Share = 1.0
    acceleration_feedforward: Share = 1.0

    def tuned(self, tuning: DriveTuning | None) -> DriveSettings:
        if tuning is None:
            return self
        return self.model_copy(update={k: v for k, v in tuning.model_dump().items() if v is not None})


class EncoderSettings(_Strict):
    """Resolution as metres per count, counts per mm (linear scale) or counts per revolution of a
    motor encoder with the screw lead; default 1 µm."""

    resolution: Annotated[float, Field(ge=1e-12, le=1.0)] | None = None  # metres per count
    counts_per_mm: Annotated[float, Field(ge=1e-3, le=1e9)] | None = None
    counts_per_rev: Annotated[int, Field(ge=1, le=2**40)] | None = None
    lead: Annotated[float, Field(gt=0, le=1.0)] | None = None  # [m per revolution], with counts_per_rev
    latency_steps: Annotated[int, Field(ge=0, le=MAX_LATENCY_STEPS)] = 0  # physics steps between sampling and use

    @model_validator(mode="after")
    def _one_resolution(self):
        given = [k for k in ("resolution", "counts_per_mm", "counts_per_rev") if getattr(self, k) is not None]
        if len(given) > 1:
            raise ValueError(f"give only one of resolution, counts_per_mm, counts_per_rev (got {', '.join(given)})")
        if (self.counts_per_rev is None) != (self.lead is None):
            raise ValueError("counts_per_rev and lead go together")
        if not 1e-12 <= self.metres_per_count <= 1.0:
            raise ValueError(f"a count of {self.metres_per_count:g} m is outside 1e-12 m .. 1 m")
        return self

    @property
    def metres_per_count(self) -> float:
        if self.counts_per_mm is not None:
            return 1e-3 / self.counts_per_mm
        if self.counts_per_rev is not None and self.lead is not None:  # together, by the validator
            return self.lead / self.counts_per_rev
        return self.resolution if self.resolution is not None else 1e-6


class Axis(_Strict):
    drives: Annotated[list[str], Field(min_length=1)]
    max_velocity: Limit
    max_acceleration: Limit
    max_jerk: Limit
    min_velocity: NegativeLimit | None = None
    min_acceleration: NegativeLimit | None = None
    start: Position = 0.0
    soft_limits: Annotated[tuple[Position, Position], BeforeValidator(_as_tuple)] | None = None
    synchronization: Literal["time", "time_if_necessary", "phase", "none"] | None = None  # overrides otg's
    drive: DriveTuning | None = None
    encoder: EncoderSettings | None = None

    @field_validator("soft_limits")
    @classmethod
    def _ordered(cls, value):
        if value is not None and not value[0] < value[1]:
            raise ValueError("soft_limits must be [min, max] with min < max")
        return value


class OtgOptions(_Strict):
    synchronization: Literal["time", "time_if_necessary", "phase", "none"] = "time"
    duration_discretization: Literal["continuous", "discrete"] = "continuous"
    feedback: Literal["setpoint", "encoder", "encoder_tolerance"] = "setpoint"
    state_tolerance: Length | None = None  # for feedback "encoder_tolerance"
    # axes planned by one OTG instance each, e.g. [[x, y], [z]]; default: one OTG for all axes
    groups: Annotated[list[Annotated[list[str], Field(min_length=1)]], Field(min_length=1)] | None = None
    # > 0: the SCL FB's bounded-cost mode, that many calculation stages per PLC cycle (docs/otg.md)
    stages_per_cycle: Annotated[int, Field(ge=0, le=32767)] = 0   # the FB input is an Int


# ---------------------------------------------------------------- sequence
class MoveSpec(_Strict):
    target: dict[str, Position]
    velocity: dict[str, Rate] = {}
    acceleration: dict[str, Rate] = {}
    minimum_duration: Duration | None = None  # [s] the OTG's minimumDuration for this move


class RetargetSpec(MoveSpec):
    at: NonNegativeDuration  # simulated time [s] at which the new target replaces the running move


class JogSpec(_Strict):
    velocity: dict[str, Rate]
    acceleration: dict[str, Rate] = {}
    duration: Duration | None = None  # None: until the velocity is reached


class MoveStep(_Strict):
    move: MoveSpec


class RetargetStep(_Strict):
    retarget: RetargetSpec


class JogStep(_Strict):
    jog: JogSpec


class DwellStep(_Strict):
    dwell: Duration  # seconds


class EnableStep(_Strict):
    enable: dict[str, bool]


# -- machine: payload changes (needs `machine:`)
class PayloadSpec(_Strict):
    axis: str  # the axis whose tool point carries the payload
    mass: Annotated[float, Field(ge=0, le=1e4)]  # [kg] carried from this step on (0: none)


class PayloadStep(_Strict):
    payload: PayloadSpec


STEP_KINDS = ("move", "retarget", "jog", "dwell", "enable", "payload")


def _step_kind(value: Any) -> str | None:
    if isinstance(value, dict) and len(value) == 1:
        key = next(iter(value))
        return key if key in STEP_KINDS else None
    return None


Step = Annotated[
    Annotated[MoveStep, Tag("move")] | Annotated[RetargetStep, Tag("retarget")] | Annotated[JogStep, Tag("jog")] | Annotated[DwellStep, Tag("dwell")] | Annotated[EnableStep, Tag("enable")] | Annotated[PayloadStep, Tag("payload")],
    Discriminator(
        _step_kind,
        custom_error_type="step_kind",
        custom_error_message=f"a step is a mapping with exactly one key of {', '.join(STEP_KINDS)}",
    ),
]


# ---------------------------------------------------------------- plc: the user's SCL program in the loop
class PlcIo(_Strict):
    """FB interface path (e.g. `actualPosition`, `io.status.estop`) → twin signal (docs/plc-program.md)."""

    inputs: dict[str, str] = {}  # VAR_INPUT path ← signal (encoder.position, input.estop, …)
    outputs: dict[str, str] = {}  # VAR_OUTPUT path → signal (drive.setpoint.position, output.gripper, …)


class PlcInputEvent(_Strict):
    at: NonNegativeDuration  # simulated time [s] from which the values hold
    set: Annotated[dict[str, bool], Field(min_length=1)]  # digital input name → value


# ---------------------------------------------------------------- checks
class FollowingErrorCheck(_Strict):
    window: Length  # |setpoint − actual| allowed [m]
    time: NonNegativeDuration = 0.0  # how long it may stay outside the window [s]


class SetpointLimitsCheck(_Strict):
    tolerance: Annotated[float, Field(ge=0, le=1)] = 1e-9  # relative to each limit


class SoftLimitsCheck(_Strict):
    margin: NonNegativeLength = 0.0  # [m] tolerated beyond the soft limits


class FinalPositionCheck(_Strict):
    window: Length  # [m]
    settle_time: NonNegativeDuration  # [s] after the last setpoint arrived


class SkewCheck(_Strict):
    max: Length  # [m] between the drives of one axis


class OtgStatusCheck(_Strict):
    pass


class CycleOverrunCheck(_Strict):
    budget: Annotated[float, Field(gt=0, le=1e3)] = 1.0  # share of the PLC cycle the OTG call may take


# -- machine: sizing checks (need `machine:`)
class TorqueReserveCheck(_Strict):
    reserve: Annotated[float, Field(ge=0, lt=1)] = 0.15  # least 1 − |τ|/τ_peak(speed) allowed


class RmsTorqueCheck(_Strict):
    limit: Annotated[float, Field(gt=0, le=10)] = 0.9  # largest RMS torque over the sequence ÷ rated torque


class MotorSpeedCheck(_Strict):
    limit: Annotated[float, Field(gt=0, le=1)] = 1.0  # largest |speed| ÷ max_speed


class ResidualVibrationCheck(_Strict):
    window: Length  # [m] tool point around the move's target
    settle_time: NonNegativeDuration  # [s] after the setpoint arrived


class TaktCheck(_Strict):
    window: Length | None = None  # [m] in position; default: final_position's window (twin/checks/takt.py)
    limit: Duration | None = None  # [s] set from the scenario's `takt:`; the check is judged only with it


# -- faults: the reaction to injected faults (twin.faults, docs/faults.md)
class StopReactionCheck(_Strict):
    time: Duration  # [s] from the E-stop (or the first fault reaction) to standstill
    distance: Length  # [m] largest travel of a drive from then until standstill (a vertical axis: its drop)
    velocity: Limit = 0.001  # [m/s] below which a drive stands still


class FaultDetectedCheck(_Strict):
    cycles: Annotated[int, Field(gt=0, le=1_000_000)] = 10  # PLC cycles from a fault to its detection (a drive trip or the PLC's reaction)


class DisabledStandstillCheck(_Strict):
    velocity: Limit = 1e-9  # [m/s] largest setpoint speed of an axis after it was disabled


class Checks(_Strict):
    following_error: FollowingErrorCheck | None = None
    setpoint_limits: SetpointLimitsCheck | None = None
    soft_limits: SoftLimitsCheck | None = None
    final_position: FinalPositionCheck | None = None
    skew: SkewCheck | None = None
    otg_status: OtgStatusCheck | None = None
    cycle_overrun: CycleOverrunCheck | None = None
    torque_reserve: TorqueReserveCheck | None = None
    rms_torque: RmsTorqueCheck | None = None
    motor_speed: MotorSpeedCheck | None = None
    residual_vibration: ResidualVibrationCheck | None = None
    takt: TaktCheck | None = None
    stop_reaction: StopReactionCheck | None = None
    fault_detected: FaultDetectedCheck | None = None
    disabled_standstill: DisabledStandstillCheck | None = None


# ---------------------------------------------------------------- the PLC
class PlcSettings(_Strict):
    """The PLC: its CPU (with `cpu`, the OTG's execution time per cycle is estimated from its counted
    operations, twin.transpiler.cost, and `cycle_overrun` judges that, not host time) and, with
    `sources` and `program`, the user's SCL FB run as the PLC task every cycle in place of the YAML
    sequence."""

    cpu: Literal["1511-1", "1513-1", "1515-2", "1516-3", "1518-4"] | None = None
    sources: Annotated[list[str], Field(min_length=1)] | None = None  # .scl/.udt/.db/.csv, relative to the scenario file
    program: str | None = None  # the FB called once per PLC cycle (its instance DB persists)
    otg: str = "otg"  # path of the program's "RuckigOtg" instance (its result and status are the run's)
    io: PlcIo = PlcIo()
    inputs: list[PlcInputEvent] = []  # digital input timeline, in time order

    @model_validator(mode="after")
    def _program_whole(self):
        if (self.sources is None) != (self.program is None):
            raise ValueError("sources and program go together (the FB to run and the files that define it)")
        if self.program is None and (self.inputs or self.io != PlcIo()):
            raise ValueError("io and inputs belong to a plc program (give sources and program)")
        if self.program is not None and self.cpu is not None:
            raise ValueError("cpu estimates the OTG of the YAML sequence; with a plc program it is not supported yet")
        times = [e.at for e in self.inputs]
        if times != sorted(times):
            raise ValueError("inputs: the events' `at` times must not decrease")
        return self


# ---------------------------------------------------------------- scenario
class Scenario(_Strict):
    name: str
    description: str = ""
    model: str | None = None  # path of the MJCF, relative to the scenario file
    machine: str | None = None  # or of a machine description (YAML), relative to the scenario file
    physics_step: Annotated[float, Field(ge=1e-6, le=0.1)] = 0.0005  # [s]
    cycle_time: Annotated[float, Field(gt=0, le=60.0)] = 0.001  # [s] the PLC cycle
    max_time: Duration = 30.0  # the run stops here even if the sequence has not finished
    hold: NonNegativeDuration = 0.3  # simulated time after the last step, to watch settling
    takt: Duration | None = None  # [s] the sequence's required duration (the takt check judges it)
    otg: OtgOptions = OtgOptions()
    plc: PlcSettings = PlcSettings()
    drive: DriveSettings = DriveSettings()
    encoder: EncoderSettings = EncoderSettings()
    axes: Annotated[dict[str, Axis], Field(min_length=1)]  # at most RUCKIG_DOF_MAX (the SCL arrays)
    sequence: list[Step] = []  # required unless `plc` names the program to run instead
    checks: Checks = Checks()
    # -- faults injected into the run, the controlled-stop limits, the drives' monitoring (twin.faults)
    faults: list[FaultSpec] = []
    stop: dict[str, StopLimits] = {}
    monitoring: Monitoring | None = None

    @model_validator(mode="after")
    def _sequence_or_plc(self):
        if self.plc.program is None and not self.sequence:
            raise ValueError("a scenario needs a sequence (at least one step) or a plc program")
        if self.plc.program is not None and self.sequence:
            raise ValueError("give either a sequence or a plc program, not both (the program replaces the sequence)")
        if self.plc.program is not None:
            if any(f.at_step is not None for f in self.faults):
                raise ValueError("a fault of a plc program starts at a time (at:), not at a sequence step (at_step:)")
            if any(f.kind == "estop" for f in self.faults) and "input.estop" not in self.plc.io.inputs.values():
                raise ValueError("an estop fault needs the plc program to read the E-stop: map an FB input to "
                                 "input.estop under plc.io.inputs")
        return self

    @field_validator("axes")
    @classmethod
    def _within_dof_cap(cls, value):
        if len(value) > dof_max():
            raise ValueError(f"at most {dof_max()} axes (RUCKIG_DOF_MAX of the SCL), got {len(value)}")
        return value

    @field_validator("model", "machine")
    @classmethod
    def _a_path(cls, value: str | None) -> str | None:
        if value is not None and (not value or "\0" in value):
            raise ValueError("must be a file path (not empty, no NUL character)")
        return value

    @model_validator(mode="after")
    def _model_or_machine(self):
        if (self.model is None) == (self.machine is None):
            raise ValueError("give exactly one of model (MJCF) and machine (machine description)")
        return self
    @model_validator(mode="before")
    @classmethod
    def _takt_limit(cls, data: Any) -> Any:
        """`takt:` becomes the limit of the takt check (`checks.takt.limit`)."""
        if not isinstance(data, dict) or not isinstance(data.get("takt"), (int, float)) or not data["takt"] > 0:
            return data  # absent, or invalid: the schema reports it at `takt`
        checks = data.get("checks")
        if checks is not None and not isinstance(checks, dict):
            return data  # the schema reports it
        takt = (checks or {}).get("takt")
        if takt is not None and not isinstance(takt, dict):
            return data
        return {**data, "checks": {**(checks or {}), "takt": {**(takt or {}), "limit": data["takt"]}}}

    @property
    def steps_per_cycle(self) -> int:
        return round(self.cycle_time / self.physics_step)

    def drive_names(self) -> list[str]:
        return [d for axis in self.axes.values() for d in axis.drives]


class LoadedScenario:
    """A validated scenario with its source text, its model and its located warnings."""

    def __init__(self, path: Path, text: str, scenario: Scenario, model: ModelSource,
                 overrides: dict[str, Any] | None = None, warnings: list[str] | None = None):
        self.path = path
        self.text = text  # the file as read, before overrides
        self.scenario = scenario
        self.model = model
        self.overrides = dict(overrides or {})  # dotted key → value, as applied over the file
        self.warnings = list(warnings or [])  # `FILE:LINE:COL: key.path: …` of settings without effect


# ---------------------------------------------------------------- loading and locations
def _strip_tags(loc: tuple) -> tuple:
    """Drop the step-kind tags pydantic inserts for the tagged union ('move', 'move' → 'move')."""
    out = []
    for i, e in enumerate(loc):
        if isinstance(e, str) and e in STEP_KINDS and i + 1 < len(loc) and loc[i + 1] == e:
            continue
        out.append(e)
    return tuple(out)


def load_scenario(path: str | Path, overrides: Mapping[str, Any] | None = None) -> LoadedScenario:
    """Read, override and validate a scenario file. `overrides` maps dotted key paths to values
    (`{"axes.x.max_jerk": 300, "sequence.0.move.target.x": 0.2}`) set on the file's data before it is
    validated, exactly as if the file said so; an error in an overridden value names its dotted key."""
    path = Path(path)
    text = read_input(path, "scenario", ScenarioError)
    try:
        root, data = load_yaml(text, str(path))
    except YamlError as exc:
        raise ScenarioError(str(exc)) from None
    if not isinstance(data, dict):
        raise ScenarioError(f"{path}:1:1: a scenario is a YAML mapping")
    overrides = dict(overrides or {})
    overridden = apply_overrides(path, data, overrides)

    def located(loc: tuple, message: str) -> str:
        key = _overriding_key(loc, overridden)
        if key is None:
            return located_at(path, root, loc, message)
        dotted = ".".join(str(e) for e in loc)
        where = f"{dotted}: " if dotted != key else ""
        return f"{path}: override {key}: {where}{message}"

    def source_text(loc: tuple) -> str | None:
        if _overriding_key(loc, overridden) is not None:
            return None
        node = nodes_at(root, loc)[1]
        return node.value if isinstance(node, yaml.ScalarNode) else None

    try:
        scenario = Scenario.model_validate(data)
    except ValidationError as exc:
        raise ScenarioError("\n".join(
            located(loc, pydantic_message(e, loc, source_text(loc)))
            for e in exc.errors() for loc in [_strip_tags(e["loc"])])) from None
    except RecursionError:
        raise ScenarioError(f"{path}:1:1: the scenario is nested too deeply") from None
    source_key = "machine" if scenario.machine is not None else "model"
    model_path = (path.parent / getattr(scenario, source_key)).resolve()
    try:
        if scenario.machine is not None:
            model = load_machine(model_path, scenario.physics_step)
        else:
            model = load_model(model_path)
    except ModelError as exc:
        raise ScenarioError(located((source_key,), str(exc))) from None
    problems = list(_semantic_problems(scenario, model))
    if problems:
        raise ScenarioError("\n".join(located(loc, msg) for loc, msg in problems))
    warnings = [located(loc, msg) for loc, msg in _ineffective_settings(scenario)]
    return LoadedScenario(path, text, scenario, model, overrides, warnings)


# ---------------------------------------------------------------- overrides
def apply_overrides(path: Path, data: dict, overrides: dict[str, Any]) -> dict[str, tuple]:
    """Set each dotted key of `overrides` in the parsed YAML `data` (mapping keys, list indices);
    returns {dotted key: its key path}. A key path may add a key to a mapping that the file leaves
    out (the schema then judges it), but not a new axis nor a sequence step."""
    done: dict[str, tuple] = {}
    for key, value in overrides.items():
        parts = tuple(key.split(".")) if isinstance(key, str) else ()
        if not parts or not all(parts):
            raise ScenarioError(f"{path}: override {key!r}: a key is a dotted path such as axes.x.max_jerk")
        node: Any = data
        loc: list = []
        for i, part in enumerate(parts):
            last = i == len(parts) - 1
            where = ".".join(map(str, loc)) or "the scenario"
            if isinstance(node, list):
                if not part.isdigit() or int(part) >= len(node):
                    raise ScenarioError(f"{path}: override {key}: {where} has steps 0..{len(node) - 1}, not {part!r}")
                index = int(part)
                loc.append(index)
                if last:
                    node[index] = value
                else:
                    node = node[index]
            elif isinstance(node, dict):
                if part not in node and tuple(loc) == ("axes",):
                    raise ScenarioError(f"{path}: override {key}: the scenario has no axis {part!r} "
                                        f"(its axes: {', '.join(map(str, node))})")
                loc.append(part)
                if last:
                    node[part] = value
                else:
                    if node.get(part) is None:
                        node[part] = {}
                    node = node[part]
            else:
                raise ScenarioError(f"{path}: override {key}: {where} is a value, not a mapping or a list")
        done[key] = tuple(loc)
    return done


def _overriding_key(loc: tuple, overridden: dict[str, tuple]) -> str | None:
    """The override whose key path is `loc` or lies on the way to it (or below it), if any."""
    for key, target in overridden.items():
        n = min(len(loc), len(target))
        if loc[:n] == target[:n]:
            return key
    return None


def _semantic_problems(s: Scenario, model: ModelSource):
    """Cross-field rules the schema alone cannot express, as (key path, message)."""
    ratio = s.cycle_time / s.physics_step
    if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
        yield ("cycle_time",), f"must be an integer multiple of physics_step ({s.physics_step} s)"
    if s.cycle_time > s.max_time:
        yield ("cycle_time",), f"is longer than max_time ({s.max_time:g} s)"
    declared = {d.name for d in model.drives}
    seen: dict[str, str] = {}
    for axis_name, axis in s.axes.items():
        for i, drive in enumerate(axis.drives):
            if drive not in declared:
                yield ("axes", axis_name, "drives", i), f"model has no drive {drive!r} (it declares {', '.join(sorted(declared))})"
            elif drive in seen:
                yield ("axes", axis_name, "drives", i), f"drive {drive!r} already belongs to axis {seen[drive]!r}"
            seen[drive] = axis_name
    unassigned = [d.name for d in model.drives if d.name not in seen]
    if unassigned:
        yield ("axes",), (f"the model's drives {', '.join(unassigned)} follow no axis; every drive of "
                          f"{model.path.name} must be listed under some axis' drives")
    if s.otg.groups is not None:
        grouped: dict[str, int] = {}
        for g, group in enumerate(s.otg.groups):
            for i, axis_name in enumerate(group):
                if axis_name not in s.axes:
                    yield ("otg", "groups", g, i), f"unknown axis {axis_name!r} (the axes: {', '.join(s.axes)})"
                elif axis_name in grouped:
                    yield ("otg", "groups", g, i), f"axis {axis_name!r} is already in group {grouped[axis_name] + 1}"
                grouped.setdefault(axis_name, g)
        missing = [a for a in s.axes if a not in grouped]
        if missing:
            yield ("otg", "groups"), f"every axis belongs to one group; {', '.join(missing)} to none"
    ranges = {name: _position_range(axis, model) for name, axis in s.axes.items()}
    for name, axis in s.axes.items():
        travel = _axis_travel(axis, model)
        if axis.soft_limits is not None:
            lo, hi = axis.soft_limits
            if travel is not None and (lo < travel[0] or hi > travel[1]):
                yield ("axes", name, "soft_limits"), (f"[{lo:g}, {hi:g}] m reach outside the travel "
                                                      f"[{travel[0]:g}, {travel[1]:g}] m of the model's joints")
        problem = _outside(axis.start, ranges[name])
        if problem:
            yield ("axes", name, "start"), problem
    yield from fault_problems(s, model.machine is not None)  # faults, stop, monitoring (twin.faults.spec)
    if s.otg.feedback == "encoder_tolerance" and s.otg.state_tolerance is None:
        yield ("otg", "feedback"), "feedback 'encoder_tolerance' needs otg.state_tolerance"
    if model.machine is None:
        for name in ("torque_reserve", "rms_torque", "motor_speed", "residual_vibration"):
            if getattr(s.checks, name) is not None:
                yield ("checks", name), "needs a machine description (machine:): an MJCF model has no motor data"
    if s.checks.skew is not None and not any(len(a.drives) > 1 for a in s.axes.values()):
        yield ("checks", "skew"), "no axis has more than one drive"
    yield from _sequence_problems(s, ranges, model)


def _sequence_problems(s: Scenario, ranges: dict[str, tuple[float, float, str]], model: ModelSource):
    earliest = 0.0  # the earliest simulated time [s] the current step can start
    for i, step in enumerate(s.sequence):
        kind = next(iter(step.model_fields_set))
        spec = getattr(step, kind)
        for field in ("target", "velocity", "acceleration"):
            for axis_name, value in (getattr(spec, field, None) or {}).items():
                loc = ("sequence", i, kind, field, axis_name)
                axis = s.axes.get(axis_name)
                if axis is None:
                    yield loc, f"unknown axis {axis_name!r}"
                    continue
                problem = (_outside(value, ranges[axis_name]) if field == "target"
                           else _beyond_limits(value, axis, field, "m/s" if field == "velocity" else "m/s²"))
                if problem:
                    yield loc, problem
        if kind == "enable":
            for axis_name in spec:
                if axis_name not in s.axes:
                    yield ("sequence", i, kind, axis_name), f"unknown axis {axis_name!r}"
        if kind == "payload":
            if model.machine is None:
                yield ("sequence", i, kind), "a payload step needs a machine description (machine:), not an MJCF model"
            elif spec.axis not in s.axes:
                yield ("sequence", i, kind, "axis"), f"unknown axis {spec.axis!r}"
        if kind == "retarget":
            if i == 0:
                yield ("sequence", i, kind), "a retarget needs a step before it to interrupt"
            elif spec.at < earliest - 1e-12:
                yield (("sequence", i, kind, "at"),
                       f"{spec.at:g} s is before step {i - 1} (sequence.{i - 1}) can start ({earliest:g} s at the "
                       f"earliest); it would never interrupt it")
            if spec.at >= s.max_time:
                yield ("sequence", i, kind, "at"), f"{spec.at:g} s is not before max_time ({s.max_time:g} s)"
            earliest = max(earliest, spec.at)
        following = s.sequence[i + 1] if i + 1 < len(s.sequence) else None
        if following is None or "retarget" not in following.model_fields_set:
            earliest += _shortest_duration(kind, spec)


def _shortest_duration(kind: str, spec: Any) -> float:
    """The least time [s] a step can take (a move at least its minimum duration)."""
    if kind == "dwell":
        return spec
    if kind == "jog":
        return spec.duration or 0.0
    if kind in ("move", "retarget"):
        return spec.minimum_duration or 0.0
    return 0.0


def _axis_travel(axis: Axis, model: ModelSource) -> tuple[float, float] | None:
    """The positions [m] every drive of the axis can reach (the intersection of their travels)."""
    travels = [t for t in (model.travel.get(d) for d in axis.drives) if t is not None]
    if not travels:
        return None
    return max(t[0] for t in travels), min(t[1] for t in travels)


def _position_range(axis: Axis, model: ModelSource) -> tuple[float, float, str]:
    """The positions [m] allowed for the axis' start and targets, and what bounds them."""
    lo, hi, what = -MAX_POSITION, MAX_POSITION, "the bounds"
    travel = _axis_travel(axis, model)
    if travel is not None:
        lo, hi, what = travel[0], travel[1], "the travel of the model's joints"
    if axis.soft_limits is not None:
        soft_lo, soft_hi = axis.soft_limits
        if soft_lo >= lo and soft_hi <= hi:
            lo, hi, what = soft_lo, soft_hi, "the soft limits"
    return lo, hi, what


def _outside(position: float, allowed: tuple[float, float, str]) -> str | None:
    lo, hi, what = allowed
    if lo <= position <= hi:
        return None
    return f"{position:g} m is outside {what} [{lo:g}, {hi:g}] m"


def _beyond_limits(value: float, axis: Axis, field: str, unit: str) -> str | None:
    """A target velocity or acceleration outside [min, max] of the axis."""
    if field == "velocity":
        hi, lo = axis.max_velocity, axis.min_velocity if axis.min_velocity is not None else -axis.max_velocity
        names = "max_velocity", "min_velocity"
    else:
        hi = axis.max_acceleration
        lo = axis.min_acceleration if axis.min_acceleration is not None else -axis.max_acceleration
        names = "max_acceleration", "min_acceleration"
    if value > hi:
        return f"{value:g} {unit} is above the axis' {names[0]} ({hi:g} {unit})"
    if value < lo:
        return f"{value:g} {unit} is below the axis' {names[1]} ({lo:g} {unit})"
    return None


def _ineffective_settings(s: Scenario):
    """Settings the run would not use, as (key path, message): encoder settings when neither the
    drives (native) nor the OTG (setpoint feedback) read the encoders."""
    if s.drive.mode != "native" or s.otg.feedback != "setpoint":
        return
    reason = ("has no effect on the motion: native drives servo on the simulator's joint state and "
              "setpoint feedback reads no encoder (it only shapes the logged measured positions); "
              "use drive.mode python or otg.feedback encoder to close a loop over it")
    if s.encoder.model_fields_set:
        yield ("encoder",), reason
    for name, axis in s.axes.items():
        if axis.encoder is not None:
            yield ("axes", name, "encoder"), reason
