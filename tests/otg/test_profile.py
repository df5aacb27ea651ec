"""Profile blocks (scl/RuckigProfile.scl): integration, the checks on hand-built and ruckig-built profiles,
boundaries and the position extrema."""

import random
import struct

import pytest
import ruckig
from step1_cases import LIMIT_NAMES, draw_case, limits_of, reference

UDDU, UDUD = 0, 1


def _limit(name):
    return LIMIT_NAMES.index(name)


def _profile_from_ruckig(program, ref, case):
    """An SCL profile with the segment durations and boundary of a `ruckig` profile."""
    p = program.new("typeRuckigProfile")
    for i in range(7):
        p.t[i] = ref.t[i]
    p.p[0], p.v[0], p.a[0] = ref.p[0], ref.v[0], ref.a[0]
    p.pf, p.vf, p.af = case["pf"], case["vf"], case["af"]
    return p


def _check(program, profile, limits, jf, vMax, vMin, aMax, aMin, signs=UDDU, set_limits=False):
    r = program.call("RuckigProfileCheck", controlSigns=signs, limits=limits, setLimits=set_limits,
                     jf=jf, vMax=vMax, vMin=vMin, aMax=aMax, aMin=aMin, profile=profile)
    return r["RET_VAL"], r["profile"]


def _rest_to_rest(program):
    """UP_NONE_UDDU from 0 to 1 with vMax = aMax = jMax = 1: t = (c, 0, 2c, 0, 0, 0, c), c = 0.5^(1/3)."""
    c = 0.5 ** (1.0 / 3.0)
    p = program.new("typeRuckigProfile")
    for i, t in enumerate((c, 0.0, 2 * c, 0.0, 0.0, 0.0, c)):
        p.t[i] = t
    p.pf = 1.0
    return p


def test_integrate(program):
    r = program.call("RuckigProfileIntegrate", t=2.0, p0=1.0, v0=0.5, a0=-1.0, j=3.0)
    assert (r["p"], r["v"], r["a"]) == (1.0 + 2.0 * 0.5 + 4.0 * -1.0 / 2 + 8.0 * 3.0 / 6, 0.5 - 2.0 + 4.0 * 3.0 / 2, 5.0)


def _bits(x):
    return struct.pack("<d", x)


def _ruckig_segment(t, p, v, a, j):
    """One segment of Ruckig's integration (profile.hpp, check): p, v, a at its end."""
    return p + t * (v + t * (a / 2 + t * j / 6)), v + t * (a + t * j / 2), a + t * j


def test_integration_is_ruckigs_bit_for_bit(program):
    """Integrate, the checks' loops: Ruckig's expressions bit for bit, signed zeros included (the zero-jerk
    shortcut must not change a value)."""
    rng = random.Random(12)
    special = (0.0, -0.0, 1e-300, -1e-300)

    def draw(scale):
        return rng.choice(special) if rng.random() < 0.6 else rng.uniform(-scale, scale)

    for _ in range(2000):
        t, p0, v0, a0, j = draw(3.0), draw(5), draw(2), draw(2), draw(9)
        t = -t if t < 0.0 else t   # a duration: positive, +0.0 or -0.0
        r = program.call("RuckigProfileIntegrate", t=t, p0=p0, v0=v0, a0=a0, j=j)
        assert [_bits(r[k]) for k in "pva"] == [_bits(x) for x in _ruckig_segment(t, p0, v0, a0, j)], (t, p0, v0, a0, j)
    for signs in (UDDU, UDUD):
        for _ in range(100):
            prof = program.new("typeRuckigProfile")
            for i in range(7):
                prof.t[i] = rng.choice((0.0, -0.0, rng.uniform(0, 2)))
            prof.p[0], prof.v[0], prof.a[0] = draw(5), draw(2), draw(2)
            jf = rng.choice((1.0, -1.0)) * rng.uniform(0.1, 10)
            _, got = _check(program, prof, _limit("NONE"), jf, 1e9, -1e9, 1e9, -1e9, signs=signs)
            r = program.call("RuckigProfileCheckForVelocity", controlSigns=signs, limits=_limit("NONE"), jf=jf,
                             aMax=1e9, aMin=-1e9, profile=prof)
            for checked in (got, r["profile"]):
                p, v, a = checked.p[0], checked.v[0], checked.a[0]
                for i in range(7):
                    p, v, a = _ruckig_segment(checked.t[i], p, v, a, checked.j[i])
                    assert [_bits(checked.p[i + 1]), _bits(checked.v[i + 1]), _bits(checked.a[i + 1])] == \
                        [_bits(p), _bits(v), _bits(a)], (signs, i)


def test_check_accepts_and_integrates_rest_to_rest(program):
    ok, p = _check(program, _rest_to_rest(program), _limit("NONE"), 1.0, 1.0, -1.0, 1.0, -1.0)
    c = 0.5 ** (1.0 / 3.0)
    assert ok
    assert [p.j[i] for i in range(7)] == [1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0]
    assert p.tSum[6] == pytest.approx(4 * c, abs=1e-15)
    assert p.p[7] == pytest.approx(1.0, abs=1e-14) and p.v[7] == pytest.approx(0.0, abs=1e-14)
    assert (p.direction, p.limits, p.controlSigns) == (0, _limit("NONE"), UDDU)


def _off_target(p):
    p.pf = 1.0 + 2e-8   # final position off by more than 1e-8


def _negative_duration(p):
    p.t[5] = -1e-300


def _too_long(p):
    p.t[3] = 1e13   # beyond 1e12 s


@pytest.mark.parametrize("mutate, limits", [
    (_off_target, "NONE"),
    (_negative_duration, "NONE"),
    (_too_long, "NONE"),
    (None, "VEL"),    # a VEL family needs a velocity plateau t[3]
    (None, "ACC0"),   # ACC0 needs t[1]
    (None, "ACC1"),   # ACC1 needs t[5]
])
def test_check_rejects(program, mutate, limits):
    p = _rest_to_rest(program)
    if mutate:
        mutate(p)
    ok, _ = _check(program, p, _limit(limits), 1.0, 1.0, -1.0, 1.0, -1.0)
    assert not ok


def test_check_limits_with_tolerance(program):
    c = 0.5 ** (1.0 / 3.0)
    # peak acceleration c and peak velocity c^2: inside limits just at them, outside just below them
    assert _check(program, _rest_to_rest(program), _limit("NONE"), 1.0, 1.0, -1.0, c - 0.5e-12, -1.0)[0]
    assert not _check(program, _rest_to_rest(program), _limit("NONE"), 1.0, 1.0, -1.0, c - 2e-12, -1.0)[0]
    assert not _check(program, _rest_to_rest(program), _limit("NONE"), 1.0, 1.0, -1.0, 1.0, -c + 2e-12)[0]
    # the velocity peak c^2 is reached at the end of segment 1 (v2 is not checked) but v3 = v2: checked
    assert _check(program, _rest_to_rest(program), _limit("NONE"), 1.0, c * c - 0.5e-12, -1.0, 1.0, -1.0)[0]
    assert not _check(program, _rest_to_rest(program), _limit("NONE"), 1.0, c * c - 2e-12, -1.0, 1.0, -1.0)[0]


def test_check_interior_velocity_extremum(program):
    """From v0 = 0, a0 = 1 one jerk-down segment of 2 s ends at v = 0, a = -1; the velocity peak 0.5 lies
    inside segment 2 (a changes sign there), so only the interior-extremum test can reject it."""
    p = program.new("typeRuckigProfile")
    p.a[0], p.t[2] = 1.0, 2.0
    wide = dict(jf=1.0, vMin=-10.0, aMax=10.0, aMin=-10.0)
    integrated = _check(program, p, _limit("NONE"), vMax=10.0, **wide)[1]
    assert (integrated.v[3], integrated.a[3]) == (0.0, -1.0)
    p.pf, p.vf, p.af = integrated.p[7], integrated.v[7], integrated.a[7]
    assert _check(program, p, _limit("NONE"), vMax=0.5, **wide)[0]
    assert not _check(program, p, _limit("NONE"), vMax=0.5 - 2e-12, **wide)[0]


def test_set_limits_makes_plateau_accelerations_exact(program):
    rng = random.Random(11)
    seen = 0
    for _ in range(400):
        case = draw_case(rng, "position")
        result, trajectory = reference([case])
        ref = trajectory.profiles[0][0]
        name = str(ref)
        if result != ruckig.Result.Working or "_ACC0_ACC1_UDDU" not in name or ref.brake.duration > 0:
            continue
        v_max, v_min, a_max, a_min, j_max = limits_of(case)
        if name.startswith("DOWN"):
            v_max, v_min, a_max, a_min, j_max = v_min, v_max, a_min, a_max, -j_max
        ok, p = _check(program, _profile_from_ruckig(program, ref, case), _limit("ACC0_ACC1"), j_max,
                       v_max, v_min, a_max, a_min, set_limits=True)
        assert ok and p.a[1] == a_max and p.a[3] == 0.0 and p.a[5] == a_min
        seen += 1
    assert seen >= 5


def _family_arguments(name, case):
    direction, rest = name.split("_", 1)
    limits, signs = rest.rsplit("_", 1)
    v_max, v_min, a_max, a_min, j_max = limits_of(case)
    if direction == "DOWN":
        v_max, v_min, a_max, a_min, j_max = v_min, v_max, a_min, a_max, -j_max
    return _limit(limits), (UDDU if signs == "UDDU" else UDUD), j_max, v_max, v_min, a_max, a_min


def test_check_reproduces_ruckig_step1_profiles_exactly(program):
    """Ruckig's step-1 profile, re-checked: accepted, with bit-identical integration."""
    rng = random.Random(12)
    for k in range(150):
        case = draw_case(rng, ("position", "integer", "directional")[k % 3])
        result, trajectory = reference([case])
        if result != ruckig.Result.Working:
            continue
        ref = trajectory.profiles[0][0]
        limits, signs, j_max, v_max, v_min, a_max, a_min = _family_arguments(str(ref), case)
        ok, p = _check(program, _profile_from_ruckig(program, ref, case), limits, j_max, v_max, v_min, a_max, a_min,
                       signs=signs, set_limits=LIMIT_NAMES[limits] in ("ACC0_ACC1", "ACC1"))
        assert ok, (case, str(ref))
        for i in range(8):
            assert (p.a[i], p.v[i], p.p[i]) == (ref.a[i], ref.v[i], ref.p[i]), (case, str(ref), i)
        assert [p.j[i] for i in range(7)] == list(ref.j)


def test_check_with_timing_bounds_the_jerk(program):
    base = dict(controlSigns=UDDU, limits=_limit("NONE"), tf=0.0, vMax=1.0, vMin=-1.0, aMax=1.0, aMin=-1.0)
    r = program.call("RuckigProfileCheckWithTiming", jf=1.0, jMax=1.0 - 0.5e-12, profile=_rest_to_rest(program), **base)
    assert r["RET_VAL"]
    untouched = _rest_to_rest(program)
    r = program.call("RuckigProfileCheckWithTiming", jf=1.0, jMax=1.0 - 2e-12, profile=untouched, **base)
    assert not r["RET_VAL"] and r["profile"].tSum[6] == 0.0 and r["profile"].j[0] == 0.0


def test_check_for_velocity_accepts_ruckig_velocity_profiles(program):
    rng = random.Random(13)
    checked = 0
    for _ in range(60):
        inp = ruckig.InputParameter(1)
        inp.control_interface = ruckig.ControlInterface.Velocity
        inp.current_velocity = [rng.gauss(0, 0.8)]
        inp.current_acceleration = [rng.gauss(0, 0.8) if rng.random() < 0.8 else 0.0]
        inp.target_velocity = [rng.gauss(0, 0.8)]
        inp.target_acceleration = [rng.gauss(0, 0.8) if rng.random() < 0.6 else 0.0]
        inp.max_acceleration = [rng.uniform(0.08, 16) + abs(inp.target_acceleration[0])]
        inp.max_jerk = [rng.uniform(0.08, 16)]
        inp.max_velocity = [1.0]
        trajectory = ruckig.Trajectory(1)
        if ruckig.Ruckig(1).calculate(inp, trajectory) != ruckig.Result.Working:
            continue
        ref = trajectory.profiles[0][0]
        if ref.brake.duration > 0:
            continue
        direction, rest = str(ref).split("_", 1)
        limits, _ = rest.rsplit("_", 1)
        a_max, a_min, j_max = inp.max_acceleration[0], -inp.max_acceleration[0], inp.max_jerk[0]
        if direction == "DOWN":
            a_max, a_min, j_max = a_min, a_max, -j_max
        p = program.new("typeRuckigProfile")
        for i in range(7):
            p.t[i] = ref.t[i]
        p.p[0], p.v[0], p.a[0] = ref.p[0], ref.v[0], ref.a[0]
        p.vf, p.af = inp.target_velocity[0], inp.target_acceleration[0]
        r = program.call("RuckigProfileCheckForVelocity", controlSigns=UDDU, limits=_limit(limits), jf=j_max,
                         aMax=a_max, aMin=a_min, profile=p)
        assert r["RET_VAL"], str(ref)
        assert [r["profile"].v[i] for i in range(8)] == list(ref.v)
        checked += 1
    assert checked >= 30


def test_position_extrema_match_ruckig(program):
    rng = random.Random(14)
    for k in range(120):
        case = draw_case(rng, ("position", "brake", "integer")[k % 3])
        result, trajectory = reference([case])
        if result != ruckig.Result.Working:
            continue
        ref = trajectory.profiles[0][0]
        p = _profile_from_ruckig(program, ref, case)
        for i in range(7):
            p.j[i], p.tSum[i] = ref.j[i], sum(ref.t[: i + 1])
        for i in range(8):
            p.a[i], p.v[i], p.p[i] = ref.a[i], ref.v[i], ref.p[i]
        brake = ref.brake
        p.brake.duration = brake.duration
        for i in range(2):
            p.brake.t[i], p.brake.j[i] = brake.t[i], brake.j[i]
            p.brake.a[i], p.brake.v[i], p.brake.p[i] = brake.a[i], brake.v[i], brake.p[i]
        r = program.call("RuckigProfileGetPositionExtrema", profile=p)
        bound = trajectory.position_extrema[0]
        assert (r["pMin"], r["pMax"]) == pytest.approx((bound.min, bound.max), abs=1e-12), case
        assert (r["tMin"], r["tMax"]) == pytest.approx((bound.t_min, bound.t_max), abs=1e-9), case


def test_set_boundary_variants(program):
    src = program.new("typeRuckigProfile")
    src.p[0], src.v[0], src.a[0], src.pf, src.vf, src.af = 1.0, 2.0, 3.0, 4.0, 5.0, 6.0
    src.brake.duration, src.brake.t[0] = 0.25, 0.25
    dst = program.call("RuckigProfileSetBoundaryFromProfile", source=src, profile=program.new("typeRuckigProfile"))["profile"]
    assert (dst.p[0], dst.v[0], dst.a[0], dst.pf, dst.vf, dst.af) == (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
    assert (dst.brake.duration, dst.brake.t[0]) == (0.25, 0.25)
    dst = program.call("RuckigProfileSetBoundary", p0=1.0, v0=2.0, a0=3.0, pf=4.0, vf=5.0, af=6.0,
                       profile=program.new("typeRuckigProfile"))["profile"]
    assert (dst.p[0], dst.v[0], dst.a[0], dst.pf, dst.vf, dst.af) == (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
    prior = program.new("typeRuckigProfile")
    prior.pf = 9.0
    dst = program.call("RuckigProfileSetBoundaryForVelocity", p0=1.0, v0=2.0, a0=3.0, vf=5.0, af=6.0, profile=prior)["profile"]
    assert (dst.p[0], dst.v[0], dst.a[0], dst.pf, dst.vf, dst.af) == (1.0, 2.0, 3.0, 9.0, 5.0, 6.0)
    assert program.call("RuckigProfileDuration", profile=src)["RET_VAL"] == 0.25


def _lower_order_reference(rng, order, interface=ruckig.ControlInterface.Position):
    """A ruckig profile without jerk limit (order 2) or also without acceleration limit (order 1)."""
    inp = ruckig.InputParameter(1)
    inp.control_interface = interface
    inp.current_position, inp.target_position = [rng.gauss(0, 4)], [rng.gauss(0, 4)]
    inp.current_velocity = [rng.gauss(0, 0.8) if rng.random() < 0.9 else 0.0]
    inp.target_velocity = [rng.gauss(0, 0.8) if rng.random() < 0.7 else 0.0]
    inp.max_velocity = [rng.uniform(0.08, 16) + abs(inp.target_velocity[0]) + abs(inp.current_velocity[0])]
    inp.max_acceleration = [rng.uniform(0.08, 16) if order == 2 else float("inf")]
    inp.max_jerk = [float("inf")]
    if order == 1:
        inp.current_velocity, inp.target_velocity = [0.0], [0.0]
    trajectory = ruckig.Trajectory(1)
    if ruckig.Ruckig(1).calculate(inp, trajectory) != ruckig.Result.Working:
        return None, None
    return inp, trajectory.profiles[0][0]


def _profile_like(program, ref, inp):
    p = program.new("typeRuckigProfile")
    for i in range(7):
        p.t[i] = ref.t[i]
    p.p[0], p.v[0], p.a[0] = ref.p[0], ref.v[0], ref.a[0]
    p.pf, p.vf, p.af = inp.target_position[0], inp.target_velocity[0], 0.0
    return p


def _direction_and_limits(ref):
    direction, rest = str(ref).split("_", 1)
    return direction, _limit(rest.rsplit("_", 1)[0])


def test_second_order_check_reproduces_ruckig(program):
    rng = random.Random(15)
    checked = 0
    for _ in range(80):
        inp, ref = _lower_order_reference(rng, 2)
        if ref is None or ref.brake.duration > 0:
            continue
        direction, limits = _direction_and_limits(ref)
        v_max, v_min, a_max, a_min = inp.max_velocity[0], -inp.max_velocity[0], inp.max_acceleration[0], -inp.max_acceleration[0]
        if direction == "DOWN":
            v_max, v_min, a_max, a_min = v_min, v_max, a_min, a_max
        r = program.call("RuckigProfileCheckForSecondOrder", controlSigns=UDDU, limits=limits, aUp=a_max, aDown=a_min,
                         vMax=v_max, vMin=v_min, profile=_profile_like(program, ref, inp))
        assert r["RET_VAL"], str(ref)
        p = r["profile"]
        assert [(p.a[i], p.v[i], p.p[i]) for i in range(8)] == list(zip(ref.a, ref.v, ref.p)), str(ref)
        timed = program.call("RuckigProfileCheckForSecondOrderWithTiming", controlSigns=UDDU, limits=limits, tf=0.0,
                             aUp=a_max, aDown=a_min, vMax=v_max, vMin=v_min,
                             aMax=inp.max_acceleration[0], aMin=-inp.max_acceleration[0],   # the bound is direction-free
                             profile=_profile_like(program, ref, inp))
        assert timed["RET_VAL"]
        checked += 1
    assert checked >= 50


def test_second_order_with_timing_bounds_the_acceleration(program):
    p = program.new("typeRuckigProfile")
    p.t[0], p.t[2], p.pf = 1.0, 1.0, 1.0   # +1 for 1 s, -1 for 1 s: rest to rest over distance 1
    base = dict(controlSigns=UDDU, limits=_limit("NONE"), tf=2.0, aDown=-1.0, vMax=2.0, vMin=-2.0, aMin=-1.0)
    assert program.call("RuckigProfileCheckForSecondOrderWithTiming", aUp=1.0, aMax=1.0, profile=p, **base)["RET_VAL"]
    r = program.call("RuckigProfileCheckForSecondOrderWithTiming", aUp=1.0, aMax=1.0 - 2e-12, profile=p, **base)
    assert not r["RET_VAL"] and r["profile"].tSum[6] == 0.0


def test_first_order_check_reproduces_ruckig(program):
    rng = random.Random(16)
    checked = 0
    for _ in range(40):
        inp, ref = _lower_order_reference(rng, 1)
        if ref is None:
            continue
        direction, limits = _direction_and_limits(ref)
        v_up = inp.max_velocity[0] if direction == "UP" else -inp.max_velocity[0]
        r = program.call("RuckigProfileCheckForFirstOrder", controlSigns=UDDU, limits=limits, vUp=v_up,
                         profile=_profile_like(program, ref, inp))
        assert r["RET_VAL"], str(ref)
        assert [r["profile"].p[i] for i in range(8)] == list(ref.p)
        assert [r["profile"].v[i] for i in range(8)] == list(ref.v)
        timed = program.call("RuckigProfileCheckForFirstOrderWithTiming", controlSigns=UDDU, limits=limits, tf=0.0,
                             vUp=v_up, vMax=inp.max_velocity[0], vMin=-inp.max_velocity[0],
                             profile=_profile_like(program, ref, inp))
        assert timed["RET_VAL"]
        too_fast = program.call("RuckigProfileCheckForFirstOrderWithTiming", controlSigns=UDDU, limits=limits, tf=0.0,
                                vUp=v_up, vMax=abs(v_up) / 2, vMin=-abs(v_up) / 2, profile=_profile_like(program, ref, inp))
        assert not too_fast["RET_VAL"]
        checked += 1
    assert checked >= 30


def test_second_order_velocity_check_reproduces_ruckig(program):
    rng = random.Random(17)
    checked = 0
    for _ in range(40):
        inp, ref = _lower_order_reference(rng, 2, ruckig.ControlInterface.Velocity)
        if ref is None or ref.brake.duration > 0:
            continue
        direction, limits = _direction_and_limits(ref)
        a_up = inp.max_acceleration[0] if direction == "UP" else -inp.max_acceleration[0]
        r = program.call("RuckigProfileCheckForSecondOrderVelocity", controlSigns=UDDU, limits=limits, aUp=a_up,
                         profile=_profile_like(program, ref, inp))
        assert r["RET_VAL"], str(ref)
        assert [r["profile"].v[i] for i in range(8)] == list(ref.v)
        timed = program.call("RuckigProfileCheckForSecondOrderVelocityWithTiming", controlSigns=UDDU, limits=limits,
                             tf=0.0, aUp=a_up, aMax=inp.max_acceleration[0], aMin=-inp.max_acceleration[0],
                             profile=_profile_like(program, ref, inp))
        assert timed["RET_VAL"]
        checked += 1
    assert checked >= 30
