"""Several OTG instances behind one `OtgBackend`: each group of axes (e.g. a dual-drive gantry's X/Y
and an independent Z) has an OTG FB of its own, planned and synchronized on its own.

The PLC program writes the full-width input (all axes); each `update` copies every group's slice
into that group's OTG, calls them in order and merges their outputs back into full-width lists. The
merged result is the worst of the groups' (an error if any failed, `Working` while any works,
`Finished` once all are)."""

from __future__ import annotations

from collections.abc import Sequence

import ruckig

from twin.otg.backends import make_otg
from twin.otg.contract import OtgBackend

WORKING = int(ruckig.Result.Working)

_VECTORS = ("current_position", "current_velocity", "current_acceleration", "target_position", "target_velocity",
            "target_acceleration", "max_velocity", "max_acceleration", "max_jerk", "min_position", "max_position",
            "enabled")
_OPTIONAL_VECTORS = ("min_velocity", "min_acceleration", "per_dof_control_interface", "per_dof_synchronization")
_SCALARS = ("control_interface", "synchronization", "duration_discretization", "minimum_duration")


class _Trajectory:
    def __init__(self) -> None:
        self.duration = 0.0


class GroupedOutput:
    """The groups' outputs as one `ruckig.OutputParameter`-like object of all axes."""

    def __init__(self, dofs: int):
        self.new_position = [0.0] * dofs
        self.new_velocity = [0.0] * dofs
        self.new_acceleration = [0.0] * dofs
        self.new_jerk = [0.0] * dofs
        self.time = 0.0  # the first group's trajectory time [s]
        self.new_calculation = False  # any group planned anew
        self.status = 0
        self.trajectory = _Trajectory()  # duration: the longest group's [s]

    def pass_to_input(self, inp: ruckig.InputParameter) -> None:
        inp.current_position = self.new_position
        inp.current_velocity = self.new_velocity
        inp.current_acceleration = self.new_acceleration


class GroupedOtg:
    """An `OtgBackend` over `groups`: (axis indices, that group's own OTG)."""

    def __init__(self, name: str, dofs: int, groups: Sequence[tuple[Sequence[int], OtgBackend]]):
        self.name = name
        self.groups = [(list(axes), otg) for axes, otg in groups]
        self.input = ruckig.InputParameter(dofs)
        self.output = GroupedOutput(dofs)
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
        inp, out = self.input, self.output
        vectors = {name: getattr(inp, name) for name in _VECTORS}
        optional = {name: getattr(inp, name) for name in _OPTIONAL_VECTORS}
        scalars = {name: getattr(inp, name) for name in _SCALARS}
        worst: tuple[int, OtgBackend] | None = None
        errors = []
        new_calculation, duration = False, 0.0
        dofs = len(vectors["current_position"])
        merged = [[0.0] * dofs for _ in range(4)]  # fresh lists: last cycle's setpoints stay as they were
        position, velocity, acceleration, jerk = merged
        for n, (axes, otg) in enumerate(self.groups):
            sub = otg.input
            for name, values in vectors.items():
                setattr(sub, name, [values[i] for i in axes])
            for name, values in optional.items():
                setattr(sub, name, None if values is None else [values[i] for i in axes])
            for name, value in scalars.items():
                setattr(sub, name, value)
            result = otg.update()
            if otg.last_error:
                errors.append(f"group {n + 1}: {otg.last_error}")
            if worst is None or _worse(result, worst[0]):
                worst = (result, otg)
            o = otg.output
            for k, i in enumerate(axes):
                position[i] = o.new_position[k]
                velocity[i] = o.new_velocity[k]
                acceleration[i] = o.new_acceleration[k]
                jerk[i] = o.new_jerk[k]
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
