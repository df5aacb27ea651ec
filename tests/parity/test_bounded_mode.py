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
    assert 1 in latencies and max(latencies) == 131 * 4 + 7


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
            for call in range(720):   # a calculation of 4 DoFs takes up to 477 calls, after a retarget up to 240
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


# Cases whose step 2 has a shrink of more than 43 iterations (SHRINK_ITERATIONS of RuckigPositionThirdStep2Vel):
# found by parity_multi.draw (seed 7, case 1282; seed 23, case 2796).
RESUMED = (
    {'category': 'integer', 'n': 4, 'dt': 0.004, 'sync': 0, 'per_dof_sync': None, 'interface': 0,
     'per_dof_interface': None, 'enabled': [True, True, True, True], 'minimum_duration': None, 'discrete': False,
     'v_min': None, 'a_min': None, 'p0': [0.0, 0.0, -1.0, 0.0], 'v0': [-1.0, -1.0, 1.0, 0.0],
     'a0': [1.0, 0.0, 0.0, -1.0], 'pf': [0.0, -1.0, 1.0, 0.0], 'vf': [-1.0, 0.0, 1.0, 1.0],
     'af': [1.0, 0.0, 1.0, 1.0], 'v_max': [3.0, 1.0, 2.0, 2.0], 'a_max': [2.0, 2.0, 2.0, 3.0],
     'j_max': [1.0, 1.0, 1.0, 1.0]},
    {'category': 'beyond-limits', 'n': 3, 'dt': 0.004, 'sync': 2, 'per_dof_sync': None, 'interface': 0,
     'per_dof_interface': None, 'enabled': [True, True, True], 'minimum_duration': None, 'discrete': False,
     'v_min': None, 'a_min': None, 'p0': [3.4906497153757265, -4.366559250016543, -3.0920789014409484],
     'v0': [-0.647877953923528, 0.0, 8.732336266849298], 'a0': [16.005139205460836, -40.17819251643824, 22.39947829863547],
     'pf': [-7.602268516567134, 1.1060615432952943, 0.031320718903780555], 'vf': [-0.9930136946159243, 0.0, -0.556506195476794],
     'af': [0.0, 0.0, 0.0], 'v_max': [6.908610741422138, 12.194775603554122, 3.083579796254021],
     'a_max': [13.714259169076039, 13.453305690924648, 13.780342219833418],
     'j_max': [10.52793536862368, 0.8577785754848916, 3.0767109622152953]},
)


def test_a_shrink_of_more_than_43_iterations_resumes_in_the_next_stage_with_the_one_call_result():
    """At one stage per call the shrink of a UDUD extremum, a UDUD root and a UDDU root each leaves a call with
    its 43 iterations done and pending; the next stage finishes the step, and the takeover's plan is the one-call
    plan from the takeover state bit for bit (and ruckig's)."""
    runner = parity_bounded.BoundedRunner()
    resume = runner.raw.progress.resume
    pending = set()
    for case in RESUMED:
        n, raw = case["n"], runner.raw
        parity_multi.write_scl_input(raw.input, case)
        raw.enable, raw.reset = False, False
        runner.fb.run()
        raw.enable, raw.cycleTime, raw.stagesPerCycle = True, float(case["dt"]), 1
        runner.fb.run()
        while raw.calculating:
            was = bool(resume.pending)
            if was:
                assert resume.shrink.iteration == 43 and not resume.shrink.done
                pending.add((int(resume.pendingSigns), bool(resume.pendingExtremum)))
            runner._call(n)
            assert not (was and resume.pending and resume.shrink.iteration != 86)
        assert raw.output.newCalculation and raw.status == 0x7000
        outcome = runner.run(case, "start", 1, random.Random(1))
        assert outcome.takeover and not outcome.failures, outcome.failures
    assert pending == {(0, False), (1, True), (1, False)}   # UDDU root, UDUD extremum, UDUD root
