"""The bounded-cost mode of RuckigOtg against ruckig's delayed plan (tests/parity/parity_bounded.py), and both
transpiler backends bit for bit in it. FB behaviour and the per-call cost against a budget: tests/otg/test_bounded_fb.py."""

from __future__ import annotations

import random

import parity_bounded
import parity_multi
import pytest
from test_cbackend_parity import state

from twin.resources import scl_sources
from twin.transpiler import load_program

CASES = 240


def test_bounded_calculations_take_over_with_ruckigs_plan_from_the_takeover_state():
    outcomes, stats = parity_bounded.run(parity_bounded.BoundedRunner(), CASES, seed=20261224)
    failures = [parity_bounded.describe(o) for o in outcomes if o.failures]
    print(f"\n{CASES} bounded calculations: {stats}")
    assert not failures, "\n".join(failures[:10])
    # every scenario reaches compared setpoints; errors, immediate and late takeovers occur
    assert {o.scenario for o in outcomes if o.followed} == set(parity_bounded.SCENARIOS)
    assert stats["error"] > 0 and stats["followed calls"] > 20 * CASES
    latencies = {o.latency for o in outcomes if o.takeover}
    assert 1 in latencies and max(latencies) == 118 * 4 + 5


def test_every_stage_fits_a_quarter_millisecond_on_a_1516_3_over_the_parity_categories():
    """At one stage per call, every call of a bounded calculation (start, stages, takeover) over the categories of
    parity_multi stays within 0.25 ms on a CPU 1516-3 by the cost model; the one-call FB does not."""
    bounded, one_call = parity_bounded.call_costs(60, seed=20261226, cpu="1516-3")
    assert len(bounded) > 60 * 20
    assert max(bounded) <= 0.25e-3, max(bounded)
    assert max(one_call) > 0.5e-3


@pytest.mark.slow   # one C build of the OTG
def test_the_bounded_mode_is_bit_identical_on_both_backends():
    programs = [load_program(*map(str, scl_sources()), temps="kept", backend=b) for b in ("python", "c")]
    fbs = [p.instance("RuckigOtg") for p in programs]
    raws = [fb.raw for fb in fbs]
    instance = programs[0].blocks["RuckigOtg"].instance
    output = instance.field("output").type
    rng = random.Random(20261225)
    for index in range(60):
        case = parity_multi.draw(rng, parity_multi.category_of(index))
        stages, retarget = rng.choice(parity_bounded.STAGES), rng.randrange(1, 240)
        traces = []
        for raw, fb in zip(raws, fbs):
            parity_multi.write_scl_input(raw.input, case)
            raw.enable, raw.reset = False, False
            fb.run()
            raw.enable, raw.cycleTime, raw.stagesPerCycle = True, float(case["dt"]), stages
            trace = []
            for call in range(400):   # a calculation of 4 DoFs takes up to 185 calls
                if call == retarget:
                    raw.input.targetPosition[0] = raw.input.targetPosition[0] + 1.0
                fb.run()
                trace.append((raw.status, raw.calculating, state(raw.output, output)))
                n = case["n"]
                raw.input.currentPosition[0:n] = raw.output.newPosition[0:n]
                raw.input.currentVelocity[0:n] = raw.output.newVelocity[0:n]
                raw.input.currentAcceleration[0:n] = raw.output.newAcceleration[0:n]
            traces.append(trace)
        assert traces[0] == traces[1], case
        assert state(raws[0], instance) == state(raws[1], instance), case
