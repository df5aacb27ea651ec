"""The input and output of `SclRuckig` with the attribute names and semantics of `ruckig.InputParameter` /
`ruckig.OutputParameter`, their values living in the RuckigOtg instance itself (C memory on the C backend,
the generated lists on the Python backend).

`SclInput` writes each field into the FB's `input` when it is set (converted once: ruckig's infinite limits
are the FB's 0, an open side of the position window is ±LREAL_MAX, enumerations are the FB's Ints), so an
update with it is one FB call. Reading a field returns a new list (a value, as ruckig's properties do).
`SclOutput` reads the FB's `output` on demand: its fields are those of the last update (a live view, as a
`ruckig.OutputParameter` is overwritten by the next update), and every list it returns is a copy.
The field list is twin.otg.contract's.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import ruckig

from twin.otg.contract import (
    INPUT_ENUMS,
    INPUT_OPTIONAL_ENUM_VECTORS,
    INPUT_OPTIONAL_VECTORS,
    INPUT_VECTORS,
    OUTPUT_VECTORS,
    copy_input,
    input_to_dict,
    pass_to_input,
)

_INF = float("inf")
_LREAL_MAX = 1.7976931348623157e308  # SCL has no infinity literal: an open side of a position window
# ruckig's "not limited" value of a field, written as the FB's 0 (docs/otg.md, Orders)
_UNLIMITED = {"max_acceleration": _INF, "max_jerk": _INF, "min_acceleration": -_INF}
_WINDOW = ("min_position", "max_position")
_ENUMS = {**INPUT_ENUMS, **INPUT_OPTIONAL_ENUM_VECTORS}


def member(name: str) -> str:
    """The typeRuckigInput / typeRuckigOutput member of a ruckig field (current_position -> currentPosition)."""
    head, *rest = name.split("_")
    return head + "".join(word.capitalize() for word in rest)


def _flag(name: str) -> str:
    """The `use*` flag of an optional field (min_velocity -> useMinVelocity)."""
    m = member(name)
    return "use" + m[0].upper() + m[1:]


class LengthError(ValueError):
    """A per-DoF list of the wrong length (or with entries that are no numbers)."""


class ListMemory:
    """Arrays of the Python backend (flat lists): the first `n` entries are the DoFs."""

    def __init__(self, n: int, unpack: Callable[[Any, int], list] = lambda array, n: array[:n]):
        self.n = n
        self.unpack = unpack  # unpack(array, n): the first n entries as a new list

    def put(self, array, values, name: str) -> None:
        """Write floats, checked."""
        try:
            values = [float(x) for x in values]
        except (TypeError, ValueError):
            raise LengthError(f"{name}: {self.n} numbers expected (one per DoF), got {values!r}") from None
        self.write(array, values, name)

    def write(self, array, values: list, name: str) -> None:
        """Write values of the array's type, length checked."""
        if len(values) != self.n:
            raise LengthError(f"{name}: {self.n} values expected (one per DoF), got {len(values)}")
        array[0:self.n] = values

    def copier(self, targets: list, sources: list):
        """A callable copying the first n entries of each source into its target."""
        n, pairs = self.n, list(zip(targets, sources))

        def copy() -> None:
            for target, source in pairs:
                target[0:n] = source[0:n]
        return copy


class CMemory(ListMemory):
    """Arrays of the C backend (cdata): cffi converts and checks the values on writing (a list of the wrong
    length writes nothing; an entry that is no number raises after the entries before it were written)."""

    def __init__(self, n: int, program):
        super().__init__(n, program.unpack)
        self.program = program

    def put(self, array, values, name: str) -> None:
        try:
            if len(values) != self.n:
                raise ValueError
            array[0:self.n] = values
        except (TypeError, ValueError, OverflowError):
            raise LengthError(f"{name}: {self.n} numbers expected (one per DoF), got {values!r}") from None

    def copier(self, targets: list, sources: list):
        return self.program.copier(targets, sources, self.n)


def _vector(name: str) -> property:
    """A per-DoF float list the FB reads as it is."""
    m = member(name)

    def fget(self):
        return self._unpack(self._arrays[m], self.degrees_of_freedom)

    def fset(self, values):
        self._memory.put(self._arrays[m], values, name)   # converted and checked (or the error named)
    return property(fget, fset, doc=f"{name} (typeRuckigInput.{m})")


def _converted(name: str, optional: bool) -> property:
    """A per-DoF float list kept as given (the getter's value) and written converted: ruckig's unlimited
    value as 0, the position window clipped to ±LREAL_MAX; `optional`: None clears the FB's use-flag."""
    m, flag, unlimited = member(name), _flag(name), _UNLIMITED.get(name)

    def fget(self):
        value = self._given[name]
        return None if value is None else list(value)

    def fset(self, values):
        raw = self._raw
        if values is None:
            if not optional:
                raise LengthError(f"{name}: a list of {self._memory.n} numbers expected, got None")
            setattr(raw, flag, False)
            self._given[name] = None
            return
        values = [float(x) for x in _sequence(values, name)]
        if len(values) != self._memory.n:
            raise LengthError(f"{name}: {self._memory.n} values expected (one per DoF), got {len(values)}")
        self._given[name] = values
        if name in _WINDOW:
            self._write_window()
            return
        if unlimited in values:
            values = [0.0 if x == unlimited else x for x in values]
        self._memory.write(self._arrays[m], values, name)
        if optional:
            setattr(raw, flag, True)
    return property(fget, fset, doc=f"{name} (typeRuckigInput.{m})")


def _optional_vector(name: str) -> property:
    """A per-DoF float list or None (ruckig: not given), the FB's use-flag and array."""
    m, flag = member(name), _flag(name)

    def fget(self):
        return self._unpack(self._arrays[m], self.degrees_of_freedom) if getattr(self._raw, flag) else None

    def fset(self, values):
        if values is not None:
            self._memory.put(self._arrays[m], values, name)
        setattr(self._raw, flag, values is not None)
    return property(fget, fset, doc=f"{name} (typeRuckigInput.{flag}, {m})")


def _enum(name: str) -> property:
    """A ruckig enumeration, the FB's Int."""
    m, enum = member(name), _ENUMS[name]
    members = {x.value: x for x in enum.__members__.values()}

    def fget(self):
        return members[getattr(self._raw, m)]

    def fset(self, value):
        setattr(self._raw, m, _enum_int(enum, value, name))
    return property(fget, fset, doc=f"{name} (typeRuckigInput.{m})")


def _enum_vector(name: str) -> property:
    """A per-DoF list of a ruckig enumeration or None, the FB's use-flag and Int array."""
    m, flag, enum = member(name), _flag(name), _ENUMS[name]
    members = {x.value: x for x in enum.__members__.values()}

    def fget(self):
        if not getattr(self._raw, flag):
            return None
        return [members[x] for x in self._unpack(self._arrays[m], self.degrees_of_freedom)]

    def fset(self, values):
        if values is not None:
            self._memory.write(self._arrays[m], [_enum_int(enum, x, name) for x in _sequence(values, name)], name)
        setattr(self._raw, flag, values is not None)
    return property(fget, fset, doc=f"{name} (typeRuckigInput.{flag}, {m})")


def _enum_int(enum, value, name: str) -> int:
    if isinstance(value, enum):
        return value.value
    try:
        return enum(value).value
    except (TypeError, ValueError):
        raise ValueError(f"{name}: a ruckig.{enum.__name__} expected, got {value!r}") from None


def _sequence(values, name: str):
    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__"):
        raise LengthError(f"{name}: a list expected, got {values!r}")
    return values


class SclInput:
    """`ruckig.InputParameter`'s fields over the `input` of one RuckigOtg instance (`raw`: the instance's
    generated object; `memory`: how its arrays are read and written). Made by `SclRuckig` as its `input`;
    `copy_from(inp)` takes every field of another input (e.g. a `ruckig.InputParameter`),
    `to_ruckig()` gives one."""

    def __init__(self, raw, memory: ListMemory):
        self._owner = raw  # keeps the instance alive while its arrays are used
        self._raw = raw.input
        self._memory, self._unpack = memory, memory.unpack
        self.degrees_of_freedom = memory.n
        arrays = [member(n) for n in INPUT_VECTORS + INPUT_OPTIONAL_VECTORS + tuple(INPUT_OPTIONAL_ENUM_VECTORS)]
        self._arrays = {m: getattr(self._raw, m) for m in arrays + ["disabled"]}
        # what the caller gave for the fields written converted (ruckig's defaults to begin with)
        self._given: dict[str, Any] = {name: [_INF] * memory.n for name in ("max_acceleration", "max_jerk",
                                                                            "max_position")}
        self._given.update(min_position=[-_INF] * memory.n, min_acceleration=None, minimum_duration=None)
        self._open = ([-_INF] * memory.n, [_INF] * memory.n)

    def _write_window(self) -> None:
        """usePositionLimits when any side of [min_position, max_position] is finite, ±inf as ±LREAL_MAX."""
        low, high = self._given["min_position"], self._given["max_position"]
        limited = low != self._open[0] or high != self._open[1]
        self._raw.usePositionLimits = limited
        if limited:
            self._memory.write(self._arrays["minPosition"], [max(x, -_LREAL_MAX) for x in low], "min_position")
            self._memory.write(self._arrays["maxPosition"], [min(x, _LREAL_MAX) for x in high], "max_position")

    @property
    def enabled(self) -> list[bool]:
        return [not d for d in self._unpack(self._arrays["disabled"], self.degrees_of_freedom)]

    @enabled.setter
    def enabled(self, values) -> None:
        self._memory.write(self._arrays["disabled"], [not e for e in _sequence(values, "enabled")], "enabled")

    @property
    def minimum_duration(self) -> float | None:
        return self._given["minimum_duration"]

    @minimum_duration.setter
    def minimum_duration(self, value) -> None:
        value = None if value is None else float(value)
        self._given["minimum_duration"] = value
        self._raw.minimumDuration = -1.0 if value is None else value

    def copy_from(self, inp) -> None:
        """Every field of `inp` (a `ruckig.InputParameter` or another input of the same DoFs)."""
        copy_input(inp, self)

    def to_ruckig(self) -> ruckig.InputParameter:
        """A `ruckig.InputParameter` with these fields."""
        inp = ruckig.InputParameter(self.degrees_of_freedom)
        copy_input(self, inp)
        return inp

    def __repr__(self) -> str:
        return f"SclInput({input_to_dict(self)})"


for _name in INPUT_VECTORS + INPUT_OPTIONAL_VECTORS:
    _kind = (_converted(_name, _name in INPUT_OPTIONAL_VECTORS) if _name in _UNLIMITED or _name in _WINDOW
             else _optional_vector(_name) if _name in INPUT_OPTIONAL_VECTORS else _vector(_name))
    setattr(SclInput, _name, _kind)
for _name in INPUT_ENUMS:
    setattr(SclInput, _name, _enum(_name))
for _name in INPUT_OPTIONAL_ENUM_VECTORS:
    setattr(SclInput, _name, _enum_vector(_name))


class SclTrajectory:
    """`ruckig.Trajectory`'s part the FB reports: duration, independent_min_durations, position extrema."""

    def __init__(self, raw_output, memory: ListMemory):
        self._o, self._unpack, self._n = raw_output, memory.unpack, memory.n

    @property
    def duration(self) -> float:
        return self._o.trajectoryDuration

    @property
    def independent_min_durations(self) -> list[float]:
        return self._unpack(self._o.independentMinDurations, self._n)

    @property
    def position_min(self) -> list[float]:
        return self._unpack(self._o.positionMin, self._n)

    @property
    def position_max(self) -> list[float]:
        return self._unpack(self._o.positionMax, self._n)


class SclOutput:
    """`ruckig.OutputParameter`'s fields over the `output` of one RuckigOtg instance (see the module)."""

    # OUTPUT_VECTORS, properties set below the class
    new_position: list[float]
    new_velocity: list[float]
    new_acceleration: list[float]
    new_jerk: list[float]

    def __init__(self, raw, memory: ListMemory, inp: SclInput):
        self._owner, self._o, self._unpack, self._input = raw, raw.output, memory.unpack, inp
        self.degrees_of_freedom = memory.n
        self.trajectory = SclTrajectory(raw.output, memory)
        o, state = raw.output, [member(n) for n in ("current_position", "current_velocity", "current_acceleration")]
        self._vectors = tuple(getattr(o, member(n)) for n in OUTPUT_VECTORS)
        self._pass = memory.copier([inp._arrays[m] for m in state], list(self._vectors[:3]))

    @property
    def time(self) -> float:
        return self._o.currentTime

    @property
    def new_calculation(self) -> bool:
        return bool(self._o.newCalculation)

    @property
    def recalculation_count(self) -> int:
        return self._o.recalculationCount

    @property
    def calculating(self) -> bool:
        """Bounded-cost mode: a calculation is in progress."""
        return bool(self._o.calculating)

    @property
    def calculation_cycles(self) -> int:
        """Bounded-cost mode: calls from the start of the last calculation to its takeover."""
        return self._o.calculationCycles

    @property
    def status(self) -> int:
        """The FB's status word of the last call."""
        return self._owner.status

    def pass_to_input(self, inp) -> None:
        """The new state as `inp`'s current state: C memory to C memory for this FB's own input."""
        if inp is self._input:
            self._pass()
        else:
            pass_to_input(self, inp)


def _setpoint(k: int, name: str) -> property:
    """The k-th setpoint vector of the FB's output (a new list)."""

    def fget(self) -> list[float]:
        return self._unpack(self._vectors[k], self.degrees_of_freedom)
    return property(fget, doc=f"{name} (typeRuckigOutput.{member(name)})")


for _k, _name in enumerate(OUTPUT_VECTORS):
    setattr(SclOutput, _name, _setpoint(_k, _name))
