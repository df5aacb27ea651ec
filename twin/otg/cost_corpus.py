"""A seeded worst-case corpus of RuckigOtg calls for the execution-time estimate (`ruckig-twin scl cost`):
calculations from rest and from moving states (retargets), brake pre-phases (current state beyond the
limits), step 2 (a minimum duration), every synchronization (Time, TimeIfNecessary, Phase, None), the
velocity interface; and one steady call (no recalculation) per case."""

from __future__ import annotations

import itertools
import random
from dataclasses import dataclass, field

import ruckig

from .contract import input_to_dict
from .scl_ruckig import OutputParameter, SclRuckig

KINDS = ("retarget", "brake", "minimum-duration", "phase", "time-if-necessary", "none", "velocity", "rest")
CYCLE_TIME = 0.001  # [s]


@dataclass
class CountedCall:
    kind: str          # the corpus case kind
    calculating: bool  # the call calculated a new trajectory
    counts: dict[str, int] = field(default_factory=dict)
    case: int = 0      # index of the corpus case
    calculation: int = -1  # serial number of the calculation the call belongs to (-1: none)
    input: dict | None = None  # the input of a calculation's first call (contract.input_to_dict)


def _limits(rng: random.Random, inp: ruckig.InputParameter, n: int) -> None:
    inp.max_velocity = [rng.uniform(0.5, 3.0) for _ in range(n)]
    inp.max_acceleration = [rng.uniform(0.5, 6.0) for _ in range(n)]
    inp.max_jerk = [rng.uniform(2.0, 40.0) for _ in range(n)]


def _case(rng: random.Random, kind: str, n: int) -> ruckig.InputParameter:
    inp = ruckig.InputParameter(n)
    _limits(rng, inp, n)
    moving = kind not in ("rest", "phase")
    inp.current_position = [rng.uniform(-5, 5) for _ in range(n)]
    inp.current_velocity = [rng.uniform(-0.8, 0.8) * v if moving else 0.0 for v in inp.max_velocity]
    inp.current_acceleration = [rng.uniform(-0.8, 0.8) * a if moving else 0.0 for a in inp.max_acceleration]
    inp.target_position = [rng.uniform(-5, 5) for _ in range(n)]
    inp.target_velocity = [rng.uniform(-0.5, 0.5) * v if moving and rng.random() < 0.5 else 0.0
                           for v in inp.max_velocity]
    if kind == "brake":
        inp.current_velocity = [rng.choice((-1, 1)) * v * rng.uniform(1.1, 2.0) for v in inp.max_velocity]
        inp.current_acceleration = [rng.choice((-1, 1)) * a * rng.uniform(0.5, 1.5) for a in inp.max_acceleration]
    elif kind == "minimum-duration":
        inp.minimum_duration = rng.uniform(4.0, 12.0)
    elif kind == "phase":
        inp.synchronization = ruckig.Synchronization.Phase
    elif kind == "time-if-necessary":
        inp.synchronization = ruckig.Synchronization.TimeIfNecessary
    elif kind == "none":
        inp.synchronization = ruckig.Synchronization.No
    elif kind == "velocity":
        inp.control_interface = ruckig.ControlInterface.Velocity
        inp.target_velocity = [rng.uniform(-1, 1) * v for v in inp.max_velocity]
    return inp


@dataclass
class CorpusCase:
    kind: str
    input: ruckig.InputParameter
    retarget_cycles: int = 0              # > 0: after that many cycles of motion, retarget
    retarget_position: list[float] = field(default_factory=list)


def corpus_cases(dofs: int, cases: int, seed: int) -> list[CorpusCase]:
    """The seeded cases: kinds in turn (KINDS), "retarget" cases retarget after 1-300 cycles of motion."""
    rng = random.Random(seed)
    out = []
    for index in range(cases):
        kind = KINDS[index % len(KINDS)]
        case = CorpusCase(kind, _case(rng, kind, dofs))
        if kind == "retarget":
            case.retarget_cycles = rng.randint(1, 300)
            case.retarget_position = [rng.uniform(-5, 5) for _ in range(dofs)]
        out.append(case)
    return out


def run_corpus(dofs: int, cases: int, seed: int, scl_paths: tuple[str, ...] | None = None,
               stages_per_cycle: int = 0, position_window: float | None = None) -> list[CountedCall]:
    """Counted calls of the corpus: per case the calls of the first calculation, for "retarget" cases those of
    the calculation that retargets after its cycles of motion, and one steady call. A calculation is one call,
    or with `stages_per_cycle` > 0 (the FB's bounded-cost mode) every call from its start to its takeover.
    `position_window` [m] switches the position limits on, at -window .. +window for every DoF."""
    otg = SclRuckig(dofs, CYCLE_TIME, scl_paths=scl_paths, instrument=True, stages_per_cycle=stages_per_cycle)
    out = OutputParameter(dofs)
    calls: list[CountedCall] = []
    serials = itertools.count()

    def calculation(kind: str, index: int) -> None:
        serial = next(serials)
        start = input_to_dict(inp)
        otg.update(inp, out)
        calls.append(CountedCall(kind, True, otg.last_counts, index, serial, start))
        while out.calculating:
            out.pass_to_input(inp)
            otg.update(inp, out)
            calls.append(CountedCall(kind, True, otg.last_counts, index, serial))

    for index, case in enumerate(corpus_cases(dofs, cases, seed)):
        inp = case.input
        if position_window is not None:
            inp.min_position, inp.max_position = [-position_window] * dofs, [position_window] * dofs
        otg.reset()
        calculation(case.kind, index)
        if case.retarget_cycles:
            for _ in range(case.retarget_cycles):
                out.pass_to_input(inp)
                otg.update(inp, out)
            out.pass_to_input(inp)
            inp.target_position = list(case.retarget_position)
            calculation(case.kind, index)
        out.pass_to_input(inp)
        otg.update(inp, out)
        calls.append(CountedCall(case.kind, out.new_calculation or out.calculating, otg.last_counts, index))
    return calls
