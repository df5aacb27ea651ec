"""The proven bound of one call of FB "RuckigOtg" (docs/otg.md, "Proven bound").

`otg_bound(checked, dofs, stages_per_cycle)` analyses the FB with stagesPerCycle = S and every nDofs = dofs
(premise: the FB serves that many axes; every "typeRuckigInput" and "typeRuckigTrajectory" it holds has
that nDofs) twice:
- whole: the FB body with its calls of "RuckigCalculateStage" analysed inline (the stage unknown);
- windows: the FB with those calls counting only the call itself (`rest`), plus the bound of each stage
  s = 0 .. count-1 ("RuckigCalculateStage" with stage = s in the context the FB calls it in), summed over
  S consecutive stages. A call runs at most S passes of its stage loop (the loop's counter rule), each with
  the next stage index (the FB sets #stage to 0 at the start and adds 1 after each stage; premise: nothing
  else writes the instance's #stage), so it runs the stages of some window s0 .. s0+S-1 (those at or
  beyond count run none).
Both are upper bounds; `seconds(cpu)` is the smaller of the two on that CPU.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from ..timing import estimate_seconds
from .domain import Itv, hull
from .interpreter import BoundAnalysis, cmax

OTG = "ruckigotg"
STAGE = "ruckigcalculatestage"
STAGE_COUNT = "ruckigcalculatestagecount"


def dof_premises(checked, dofs: int) -> dict:
    """nDofs = dofs for every UDT with an nDofs member."""
    return {(u.name.lower(), "ndofs"): Itv(dofs, dofs) for u in checked.udts.values()
            if u.name and u.field("ndofs") is not None}


@dataclass
class OtgBound:
    dofs: int
    stages_per_cycle: int
    whole: Counter                  # the FB call, its stages analysed inline
    rest: Counter                   # the FB call without the bodies of its stages
    stages: list[Counter] = field(default_factory=list)   # stage s of "RuckigCalculateStage"
    loop_passes: dict = field(default_factory=dict)       # A.Loc -> the largest bound of that loop

    def windows(self) -> list[Counter]:
        """The stages a call can run, summed: every window of stages_per_cycle consecutive stages."""
        s, n = self.stages_per_cycle, len(self.stages)
        if s <= 0 or not n:
            return [Counter()]
        out = []
        for first in range(n):
            total: Counter = Counter()
            for c in self.stages[first:first + s]:
                total.update(c)
            out.append(total)
        return out

    def seconds(self, cpu: str) -> float:
        """The bound of one call [s] on `cpu`."""
        windowed = estimate_seconds(self.rest, cpu) + max(estimate_seconds(w, cpu) for w in self.windows())
        return min(estimate_seconds(self.whole, cpu), windowed)

    def counts(self) -> Counter:
        """A bound {class: count} of one call (valid on every CPU)."""
        windowed = Counter(self.rest)
        windowed.update(cmax(self.windows()))
        return min((self.whole, windowed), key=lambda c: estimate_seconds(c, "1516-3"))


def otg_bound(checked, dofs: int, stages_per_cycle: int) -> OtgBound:
    """The proven bound of one "RuckigOtg" call with `dofs` axes and stagesPerCycle = stages_per_cycle."""
    context = {"stagespercycle": Itv(stages_per_cycle, stages_per_cycle)}
    premises = dof_premises(checked, dofs)
    full = BoundAnalysis(checked, premises)
    whole = full.call_bound(OTG, context)
    split = BoundAnalysis(checked, premises, stubs=(STAGE,))
    rest = split.call_bound(OTG, context)
    stages = []
    calls = split.stub_contexts.get(STAGE, [])
    if stages_per_cycle > 0 and calls:
        common = _common(calls)
        count = split.call_value(STAGE_COUNT, {"n": Itv(dofs, dofs)})
        if not isinstance(count, Itv) or count.const is None:
            raise ValueError(f'"RuckigCalculateStageCount" is not known for {dofs} DoFs')
        stages = [split.call_bound(STAGE, {**common, "stage": Itv(s, s)}) for s in range(count.const)]
    passes = dict(split.loop_passes)
    for loc, n in full.loop_passes.items():
        passes[loc] = max(n, passes.get(loc, 0))
    return OtgBound(dofs, stages_per_cycle, whole, rest, stages, passes)


def _common(contexts: list[dict]) -> dict:
    """What every context knows (the hull of the values)."""
    out = dict(contexts[0])
    for ctx in contexts[1:]:
        out = {k: h for k, v in out.items() if k in ctx and (h := hull(v, ctx[k])) is not None}
    out.pop("stage", None)
    return out
