"""Several OTG instances behind one `OtgBackend`: each group of axes (e.g. a dual-drive gantry's X/Y
and an independent Z) has an OTG FB of its own, planned and synchronized on its own.

The PLC program writes the full-width input (all axes), which writes each group's slice into that
group's OTG input as it is set; each `update` calls the groups' OTGs in order and merges their outputs
back into full-width lists. The merged result is the worst of the groups' (an error if any failed,
`Working` while any works, `Finished` once all are)."""

from __future__ import annotations

from collections.abc import Sequence

import ruckig

from twin.otg.backends import make_otg
from twin.otg.contract import (
    INPUT_ENUMS,
    INPUT_OPTIONAL_ENUM_VECTORS,
    INPUT_OPTIONAL_VECTORS,
    INPUT_VECTORS,
    OtgBackend,
    pass_to_input,
)

WORKING = int(ruckig.Result.Working)

# the fields of one value per axis (a list; optional ones may be None) and the scalars, from the contract
_PER_AXIS = INPUT_VECTORS + INPUT_OPTIONAL_VECTORS + tuple(INPUT_OPTIONAL_ENUM_VECTORS) + ("enabled",)
_SCALARS = tuple(INPUT_ENUMS) + ("minimum_duration",)


def _per_axis(name: str) -> property:
    """Set: each group's slice into its OTG's input at once. Get: the groups' values merged (a new list)."""

    def fget(self):
        merged: list = [None] * self.degrees_of_freedom
        for axes, otg in self._groups:
            values = getattr(otg.input, name)
            if values is None:
                return None
            for k, i in enumerate(axes):
                merged[i] = values[k]
        return merged

    def fset(self, values):
        if values is not None and len(values) != self.degrees_of_freedom:
            raise ValueError(f"{name}: {self.degrees_of_freedom} values expected (one per axis), got {len(values)}")
        for axes, otg in self._groups:
            setattr(otg.input, name, None if values is None else [values[i] for i in axes])
    return property(fget, fset)


def _scalar(name: str) -> property:
    """The same value in every group's input."""

    def fget(self):
        return getattr(self._groups[0][1].input, name)

    def fset(self, value):
        for _, otg in self._groups:
            setattr(otg.input, name, value)
    return property(fget, fset)


class GroupedInput:
    """The input of all axes (the attributes of `ruckig.InputParameter`) over the groups' own inputs: a
    field set here is written into each group's input at once (for the SCL backends straight into the FB)."""

    def __init__(self, dofs: int, groups: list[tuple[list[int], OtgBackend]]):
        self.degrees_of_freedom = dofs
        self._groups = groups


for _name in _PER_AXIS:
    setattr(GroupedInput, _name, _per_axis(_name))
for _name in _SCALARS:
    setattr(GroupedInput, _name, _scalar(_name))


class _Trajectory:
    def __init__(self) -> None:
        self.duration = 0.0


class GroupedOutput:
    """The groups' outputs as one `ruckig.OutputParameter`-like object of all axes."""

    def __init__(self, dofs: int, inp: GroupedInput, groups: list[tuple[list[int], OtgBackend]]):
        self.new_position = [0.0] * dofs
        self.new_velocity = [0.0] * dofs
        self.new_acceleration = [0.0] * dofs
        self.new_jerk = [0.0] * dofs
        self.time = 0.0  # the first group's trajectory time [s]
        self.new_calculation = False  # any group planned anew
        self.status = 0
        self.trajectory = _Trajectory()  # duration: the longest group's [s]
        self._input, self._groups = inp, groups

    def pass_to_input(self, inp) -> None:
        """The new state as `inp`'s current state: each group's own `pass_to_input` for the grouped input."""
        if inp is self._input:
            for _, otg in self._groups:
                otg.output.pass_to_input(otg.input)
            return
        pass_to_input(self, inp)


class GroupedOtg:
    """An `OtgBackend` over `groups`: (axis indices, that group's own OTG)."""

    def __init__(self, name: str, dofs: int, groups: Sequence[tuple[Sequence[int], OtgBackend]]):
        self.name = name
        self.groups = [(list(axes), otg) for axes, otg in groups]
        self.input = GroupedInput(dofs, self.groups)
        self.output = GroupedOutput(dofs, self.input, self.groups)
        self.last_error = ""
        self._worst: OtgBackend = self.groups[0][1]

    @property
    def stops_on_error(self) -> bool:
        return all(otg.stops_on_error for _, otg in self.groups)

    @property
    def supports_state_tolerance(self) -> bool:
        return all(otg.supports_state_tolerance for _, otg in self.groups)

    def set_state_tolerance(self, tolerance: float) -> None:
        for _, otg in self.groups:
            otg.set_state_tolerance(tolerance)

    def estimated_call_seconds(self, cpu: str) -> float:
        """The groups' FB calls run one after the other in the PLC cycle: their times add up."""
        return sum(otg.estimated_call_seconds(cpu) for _, otg in self.groups)

    def status(self, result: int) -> int:
        """The status word of the group with the worst result."""
        return self._worst.status(result)

    def update(self) -> int:
        out = self.output
        worst: tuple[int, OtgBackend] | None = None
        errors = []
        new_calculation, duration = False, 0.0
        dofs = self.input.degrees_of_freedom
        merged = [[0.0] * dofs for _ in range(4)]  # fresh lists: last cycle's setpoints stay as they were
        for n, (axes, otg) in enumerate(self.groups):
            result = otg.update()
            if otg.last_error:
                errors.append(f"group {n + 1}: {otg.last_error}")
            if worst is None or _worse(result, worst[0]):
                worst = (result, otg)
            o = otg.output
            for target, values in zip(merged, (o.new_position, o.new_velocity, o.new_acceleration, o.new_jerk)):
                for k, i in enumerate(axes):
                    target[i] = values[k]
            new_calculation = new_calculation or bool(o.new_calculation)
            duration = max(duration, float(o.trajectory.duration))
        assert worst is not None
        first = self.groups[0][1].output
        out.time = first.time
        out.new_calculation = new_calculation
        out.trajectory.duration = duration
        out.new_position, out.new_velocity, out.new_acceleration, out.new_jerk = merged
        self._worst = worst[1]
        out.status = worst[1].status(worst[0])
        self.last_error = "; ".join(errors)
        return worst[0]


def _rank(result: int) -> tuple[int, int]:
    """Errors (the more negative, the higher) over Working over Finished."""
    if result < 0:
        return (2, -result)
    return (1, 0) if result == WORKING else (0, 0)


def _worse(a: int, b: int) -> bool:
    """Whether result `a` outranks `b`."""
    return _rank(a) > _rank(b)


def make_otg_for(backend: str, dofs: int, cycle_time: float, groups: Sequence[Sequence[int]] | None,
                 instrument: bool = False, stages_per_cycle: int = 0) -> OtgBackend:
    """One OTG for all `dofs` axes, or one per group of axis indices behind a `GroupedOtg`."""
    if groups is None:
        return make_otg(backend, dofs, cycle_time, instrument, stages_per_cycle)
    return GroupedOtg(backend, dofs, [(g, make_otg(backend, len(g), cycle_time, instrument, stages_per_cycle))
                                      for g in groups])
