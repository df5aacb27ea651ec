"""Phase synchronization of DoFs of different orders against ruckig (parity_multi.compare).

A lower-order phase DoF copies all seven segment times of the limiting DoF, but Ruckig's profile check of
its order plays only some of them (second- or first-order velocity interface: t[1]; first-order UDDU
position: t[3]); its t_sum, and the SCL's tSum, are those alone. The case a fuzz run reported (2 axes,
velocity interface, Phase, axis 0 at rest without a jerk limit) is such a copy: SCL and ruckig agree in
every number, and the harness now measures both by the times the profile plays. The same copy, on a DoF
that is not at rest, is a Ruckig bug the SCL reproduces bit for bit; the harness reports it.
"""

from __future__ import annotations

import math
import random

import parity_multi as pm
import pytest
import ruckig

INF = math.inf
TOL = pm.TOL

# The fuzz find (/work/briefs/bad-phase-case.json), repr-exact.
FOUND = {"category": "mixed", "n": 2, "dt": 0.005, "sync": 0, "per_dof_sync": [2, 2], "interface": 0,
         "per_dof_interface": [1, 1], "enabled": [True, True], "minimum_duration": None, "discrete": False,
         "v_min": None, "a_min": None, "p0": [-0.8662659947260377, 0.8359455594908296],
         "v0": [0.0, 0.06287755690547175], "a0": [0.0, 1.2035508064118363],
         "pf": [3.744068082741681, -0.2705447410687311], "vf": [0.0, -1.1915935036694214],
         "af": [0.0, -0.27677984684178786], "v_max": [7.1264513145942265, 13.477331024349134],
         "a_max": [7.8562882066387045, 7.670697797020919], "j_max": [INF, 2.1600132679039596]}

# The one failure of the 1,000,000-case multi run (docs/otg.md): axis 0 (Phase, velocity interface, second
# order) has v0 = vf = 0 but a0, af != 0; its copy plays nothing and it drifts with af from t = 0.
DRIFT = {"category": "mixed", "n": 3, "dt": 0.005, "sync": 0, "per_dof_sync": [2, 3, 3], "interface": 0,
         "per_dof_interface": [1, 0, 0], "enabled": [True, True, True], "minimum_duration": None,
         "discrete": False, "v_min": None, "a_min": None,
         "p0": [-10.61335875425867, -5.523946993925432, 3.0154265601649426],
         "v0": [0.0, -0.7601953598412987, 0.9759533273787352],
         "a0": [0.5105096536222744, 0.15235932925679216, 1.2612685639178514],
         "pf": [2.220664026110737, -3.8938283031860164, 5.5355823056210465], "vf": [0.0, 0.0, 0.0],
         "af": [-0.10524365309506226, -0.4457972086596573, -0.7626810147065585],
         "v_max": [15.33628902295593, 11.843170558880209, 4.701973583537448],
         "a_max": [12.569239710584858, 16.31128255730785, 1.9527362378968176],
         "j_max": [INF, 13.675312794281083, INF]}

# Axis 0 (velocity interface, second order) moves at v0 = vf = 0.3 beside a position axis at 0.6 on one
# line; the limiting axis' profile starts with t[0] > 0, which the copy's positions integrate but its
# t_sum (t[1] = 0 only) does not play: ruckig's position jumps by 0.219 at t = 0, the SCL's too.
JUMP = {"category": "x", "n": 2, "dt": 0.001, "sync": 0, "per_dof_sync": [2, 2], "interface": 0,
        "per_dof_interface": [1, 0], "enabled": [True, True], "minimum_duration": None, "discrete": False,
        "v_min": None, "a_min": None, "p0": [0.0, 0.0], "v0": [0.3, 0.6], "a0": [0.0, 0.0], "pf": [0.25, 0.5],
        "vf": [0.3, 0.6], "af": [0.0, 0.0], "v_max": [5.0, 5.0], "a_max": [5.0, 5.0], "j_max": [INF, 5.0]}

VARIANTS = 400


@pytest.fixture(scope="module")
def calc():
    return pm.MultiCalculator()


def _ruckig(case: dict) -> ruckig.Trajectory:
    traj = ruckig.Trajectory(case["n"])
    ruckig.Ruckig(case["n"], case["dt"]).calculate(pm.ruckig_input(case), traj)
    return traj


@pytest.mark.parametrize("backend", ["python", "c"])
def test_the_found_case_matches_ruckig(backend):
    calc = pm.MultiCalculator(backend=backend)
    out = pm.compare(calc, FOUND, random.Random(0))
    assert out.ok and out.same_family, out.failures
    _, scl, _ = calc.calculate_case(FOUND)
    ref = _ruckig(FOUND)
    # Both phase-synchronized: axis 0 holds axis 1's seven times; it plays t[1] = 0 of them.
    assert list(scl.profiles[0].t) == list(scl.profiles[1].t) == list(ref.profiles[0][0].t) == list(ref.profiles[0][1].t)
    assert pm.played_durations(scl.profiles[0].t, 2, True, True) == [0.0] * 7
    assert list(scl.profiles[0].tSum) == [0.0] * 7 and scl.profiles[1].tSum[6] == scl.duration
    for t in (0.0, 0.3 * scl.duration, scl.duration, scl.duration + 0.2):
        assert calc.sample(scl, t, 1)[0] == (FOUND["p0"][0], 0.0, 0.0)
        assert tuple(x[0] for x in ref.at_time(t)) == (FOUND["p0"][0], 0.0, 0.0)


def test_the_harness_reports_a_copy_that_misses_its_target_as_ruckig_does(calc):
    """The drifting axis: SCL = ruckig at every sample, and both miss vf = 0 at the end of the copied times."""
    out = pm.compare(calc, DRIFT, random.Random(0))
    assert out.same_family
    assert len(out.failures) == 1 and out.failures[0].startswith("DoF 0 plays 0.0 s of its copied segment times"), out.failures
    ref = _ruckig(DRIFT)
    _, v, _ = ref.at_time(math.fsum(ref.profiles[0][0].t))
    assert abs(v[0] - DRIFT["vf"][0]) > 0.1


def test_the_harness_reports_a_copy_whose_position_jumps_as_ruckig_does(calc):
    out = pm.compare(calc, JUMP, random.Random(0))
    assert out.same_family
    assert len(out.failures) == 1 and out.failures[0].startswith("DoF 0 invalid: ['joint 1: stored p"), out.failures
    _, scl, _ = calc.calculate_case(JUMP)
    ref = _ruckig(JUMP)
    jump = math.fsum(ref.profiles[0][0].t) * JUMP["v0"][0]
    assert ref.at_time(0.0)[0][0] == pytest.approx(JUMP["p0"][0] + jump, abs=1e-15)
    assert calc.sample(scl, 0.0, 1)[0][0] == ref.at_time(0.0)[0][0]


def _variant(rng: random.Random, interfaces: str) -> dict:
    """States on one line (parity_multi's phase-line), every axis Phase, 40 % of the axes without a jerk limit;
    in 30 % of the cases all axes start and end at rest and position axes are first order with p. 0.4."""
    n = rng.randint(2, 4)
    case = pm._case(n, pm._phase_line(rng, n), "phase-mixed-orders", rng, per_dof_sync=[2] * n)
    case["per_dof_interface"] = [{"position": 0, "velocity": 1}.get(interfaces, rng.randint(0, 1)) for _ in range(n)]
    case["j_max"] = [INF if rng.random() < 0.4 else j for j in case["j_max"]]
    if rng.random() < 0.3:
        for key in ("v0", "a0", "vf", "af"):
            case[key] = [0.0] * n
        for d in range(n):
            if case["per_dof_interface"][d] == 0 and rng.random() < 0.4:
                case["a_max"][d] = case["j_max"][d] = INF
    return case


def _copied_across_orders(case: dict, profiles) -> bool:
    """Some DoF runs the segment times of a DoF of another order (phase synchronization across orders)."""
    n = case["n"]
    return any(list(profiles[d].t) == list(profiles[k].t) and pm.order(case, d) != pm.order(case, k)
               for d in range(n) for k in range(d + 1, n))


def _misses_like_ruckig(case: dict, out: pm.Outcome) -> bool:
    """Every failure is a lower-order copy missing its target, and ruckig's own trajectory misses it too."""
    if not out.same_family or not out.failures:
        return False
    ref = _ruckig(case)
    for failure in out.failures:
        if " of its copied segment times and misses its target " not in failure:
            return False
        d = int(failure.split()[1])
        p, v, a = ref.at_time(ref.profiles[0][d].brake.duration + math.fsum(ref.profiles[0][d].t))
        if abs(v[d] - case["vf"][d]) <= pm.V_TOL * max(1.0, abs(case["vf"][d])):
            return False
    return True


@pytest.mark.parametrize("interfaces", ["position", "velocity", "mixed"])
def test_mixed_order_phase_variants_match_ruckig(calc, interfaces):
    rng = random.Random({"position": 51, "velocity": 52, "mixed": 53}[interfaces])
    copies, mirrored, problems = 0, 0, []
    for _ in range(VARIANTS):
        case = _variant(rng, interfaces)
        out = pm.compare(calc, case, rng)
        if out.failures:
            if _misses_like_ruckig(case, out):
                mirrored += 1
            else:
                problems.append(f"{out.failures[:2]}\n  {case!r}")
            continue
        if out.scl_cls == "ok":
            _, scl, _ = calc.calculate_case(case)
            copies += _copied_across_orders(case, scl.profiles)
    print(f"\n{interfaces}: {VARIANTS} cases, {copies} phase copies across orders, {mirrored} mirrored ruckig misses")
    assert not problems, "\n".join(problems[:3])
    assert copies >= 20, "too few phase copies across orders to test"
