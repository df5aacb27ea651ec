"""The OTG data contract, in one place: the DoF cap, the enumerations by scenario name, the fields of
the input and output, their plain-dict form (`CycleRecord.otg_input` / `otg_output`, the logs), and
the `OtgBackend` protocol both backends implement.

Keys are the attribute names of `ruckig.InputParameter` / `ruckig.OutputParameter`; the SCL backends'
inputs and outputs (twin.otg.params) have the same attributes, so a logged input can be fed back to either.
"""

from __future__ import annotations

import csv
from functools import lru_cache
from typing import Any, Protocol

import ruckig

from twin.resources import scl_dir

# scenario names of the enumerations
SYNCHRONIZATION = {
    "time": ruckig.Synchronization.Time,
    "time_if_necessary": ruckig.Synchronization.TimeIfNecessary,
    "phase": ruckig.Synchronization.Phase,
    "none": ruckig.Synchronization.No,
}
DISCRETIZATION = {
    "continuous": ruckig.DurationDiscretization.Continuous,
    "discrete": ruckig.DurationDiscretization.Discrete,
}
CONTROL_INTERFACE = {"position": ruckig.ControlInterface.Position, "velocity": ruckig.ControlInterface.Velocity}


@lru_cache(maxsize=1)
def dof_max() -> int:
    """`RUCKIG_DOF_MAX`, the PLC user constant the SCL arrays are sized by (scl/RuckigUserConstants.csv)."""
    with open(scl_dir() / "RuckigUserConstants.csv", newline="") as fh:
        for row in csv.DictReader(fh):
            if row["Name"] == "RUCKIG_DOF_MAX":
                return int(row["Value"])
    raise LookupError("RUCKIG_DOF_MAX is missing from scl/RuckigUserConstants.csv")


# An OTG input: a `ruckig.InputParameter` or an object with its attributes (twin.otg.params.SclInput,
# twin.otg.groups.GroupedInput); typed loosely, as the binding's properties are generated.
OtgInput = Any


class OtgView(Protocol):
    """What a recorder reads of the OTG a PLC program drives: its name, its input as the OTG saw it
    (`OtgInput`), its output (time, new_calculation, trajectory.duration)."""

    name: str

    @property
    def input(self) -> OtgInput: ...

    @property
    def output(self) -> Any: ...


class OtgBackend(OtgView, Protocol):
    """One OTG instance behind the surface of `ruckig.Ruckig`: `input` (`OtgInput`) is what the PLC
    program writes, `update()` is one PLC cycle's call, `output` what it wrote."""

    input: OtgInput
    output: Any  # new_position … new_jerk, time, new_calculation, trajectory.duration, pass_to_input
    last_error: str  # the reason of the last failed update ("" when none)

    def update(self) -> int:
        """One OTG call; the `ruckig.Result` value (never raises for bad input or an SCL run-time error)."""

    def status(self, result: int) -> int:
        """The SCL status word of the last call (the result itself where the backend has none)."""

    @property
    def stops_on_error(self) -> bool:
        """Whether the output after an error is the backend's own jerk-limited stop."""

    @property
    def supports_state_tolerance(self) -> bool:
        """Whether the backend has the FB's `currentStateTolerance`."""

    def set_state_tolerance(self, tolerance: float) -> None:
        """Set the FB's `currentStateTolerance` [m] (only where `supports_state_tolerance`)."""

    def estimated_call_seconds(self, cpu: str) -> float:
        """The last update's execution time [s] on S7-1500 `cpu`, estimated from its counted
        operations (only for an OTG made with `instrument=True`)."""

# per-DoF float lists every input has
INPUT_VECTORS = (
    "current_position",
    "current_velocity",
    "current_acceleration",
    "target_position",
    "target_velocity",
    "target_acceleration",
    "max_velocity",
    "max_acceleration",
    "max_jerk",
    "min_position",
    "max_position",
)
# per-DoF float lists that may be None (ruckig: unset, i.e. the negated maxima)
INPUT_OPTIONAL_VECTORS = ("min_velocity", "min_acceleration")
INPUT_ENUMS = {
    "control_interface": ruckig.ControlInterface,
    "synchronization": ruckig.Synchronization,
    "duration_discretization": ruckig.DurationDiscretization,
}
INPUT_OPTIONAL_ENUM_VECTORS = {
    "per_dof_control_interface": ruckig.ControlInterface,
    "per_dof_synchronization": ruckig.Synchronization,
}
# every field a caller sets, in the order `copy_input` sets them
INPUT_FIELDS = (INPUT_VECTORS + INPUT_OPTIONAL_VECTORS + tuple(INPUT_ENUMS) + tuple(INPUT_OPTIONAL_ENUM_VECTORS)
                + ("enabled", "minimum_duration"))
INPUT_KEYS = frozenset(INPUT_FIELDS + ("degrees_of_freedom",))
# ruckig's defaults for keys a caller may leave out
INPUT_DEFAULT_LIMITS = {"min_position": float("-inf"), "max_position": float("inf")}

OUTPUT_VECTORS = ("new_position", "new_velocity", "new_acceleration", "new_jerk")
OUTPUT_SCALARS = ("time", "trajectory_duration")


def enum_value(value: Any) -> int:
    """A ruckig enum member (nanobind enums refuse `int()`) or a plain int, as int."""
    return int(getattr(value, "value", value))


def input_to_dict(inp: OtgInput) -> dict[str, Any]:
    """Every field of a ruckig input the community version reads, enums as ints."""
    record: dict[str, Any] = {name: list(getattr(inp, name)) for name in INPUT_VECTORS}
    for name in INPUT_OPTIONAL_VECTORS:
        value = getattr(inp, name)
        record[name] = None if value is None else list(value)
    for name in INPUT_ENUMS:
        record[name] = enum_value(getattr(inp, name))
    for name in INPUT_OPTIONAL_ENUM_VECTORS:
        value = getattr(inp, name)
        record[name] = None if value is None else [enum_value(v) for v in value]
    record["enabled"] = list(inp.enabled)
    record["minimum_duration"] = inp.minimum_duration
    return record


def static_input_fields(inp: OtgInput) -> dict[str, Any]:
    """Every input field except the current state (what changes only when the PLC program commands)."""
    return {
        "max_velocity": list(inp.max_velocity),
        "max_acceleration": list(inp.max_acceleration),
        "max_jerk": list(inp.max_jerk),
        "min_position": list(inp.min_position),
        "max_position": list(inp.max_position),
        "min_velocity": None if inp.min_velocity is None else list(inp.min_velocity),
        "min_acceleration": None if inp.min_acceleration is None else list(inp.min_acceleration),
        "enabled": list(inp.enabled),
        "control_interface": enum_value(inp.control_interface),
        "synchronization": enum_value(inp.synchronization),
        "duration_discretization": enum_value(inp.duration_discretization),
        "minimum_duration": inp.minimum_duration,
        "per_dof_control_interface": _enum_values(inp.per_dof_control_interface),
        "per_dof_synchronization": _enum_values(inp.per_dof_synchronization),
        "degrees_of_freedom": inp.degrees_of_freedom,
        "target_position": list(inp.target_position),
        "target_velocity": list(inp.target_velocity),
        "target_acceleration": list(inp.target_acceleration),
    }


def _enum_values(values) -> list[int] | None:
    return None if values is None else [enum_value(v) for v in values]


def trajectory_duration(output: Any) -> float:
    """Duration of the trajectory an output belongs to (both backends expose `trajectory.duration`)."""
    return float(output.trajectory.duration)


def output_to_dict(output: Any) -> dict[str, Any]:
    """The logged part of an OTG output (ruckig.OutputParameter or the SCL backend's)."""
    return {
        "new_position": list(output.new_position),
        "new_velocity": list(output.new_velocity),
        "new_acceleration": list(output.new_acceleration),
        "new_jerk": list(output.new_jerk),
        "time": float(output.time),
        "trajectory_duration": trajectory_duration(output),
        "new_calculation": bool(output.new_calculation),
    }


def copy_input(source: OtgInput, target: OtgInput) -> None:
    """Every field of one input into another of the same DoFs (either kind)."""
    for name in INPUT_FIELDS:
        setattr(target, name, getattr(source, name))


def pass_to_input(output: Any, inp: OtgInput) -> None:
    """ruckig's `pass_to_input` through the attributes: the new state as `inp`'s current state."""
    inp.current_position = output.new_position
    inp.current_velocity = output.new_velocity
    inp.current_acceleration = output.new_acceleration


def set_input(inp: OtgInput, record: dict[str, Any]) -> None:
    """Write a logged input (as decoded by `twin.logging.reader`) into an input."""
    for name in INPUT_VECTORS:
        setattr(inp, name, [float(v) for v in record[name]])
    for name in INPUT_OPTIONAL_VECTORS:
        value = record[name]
        setattr(inp, name, None if value is None else [float(v) for v in value])
    for name, enum in INPUT_ENUMS.items():
        setattr(inp, name, enum(int(record[name])))
    for name, enum in INPUT_OPTIONAL_ENUM_VECTORS.items():
        value = record[name]
        setattr(inp, name, None if value is None else [enum(int(v)) for v in value])
    inp.enabled = [bool(v) for v in record["enabled"]]
    inp.minimum_duration = None if record["minimum_duration"] is None else float(record["minimum_duration"])
