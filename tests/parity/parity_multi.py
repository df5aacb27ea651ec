"""Multi-DoF parity of the SCL OTG (transpiled RuckigOtg) with the `ruckig` package, over the categories of
Ruckig's own test suite (test/test_target.cpp) plus the interface options of issue 4.

A case is a plain dict (lists per DoF, repr-reproducible). Per case: same result class (the SCL may only
succeed alone with a valid trajectory), duration within 1e-9 * max(1, T), every enabled DoF independently
valid for its order and interface, each DoF ends where ruckig's does (both by the segment times their
profiles play), a DoF playing only part of its copied phase times still meets its target at their end,
synchronized DoFs end together, independentMinDurations agree, samples agree when every DoF chose ruckig's profile family, and Phase-
synchronized DoFs are collinear at every sample when both sides phase-synchronized a collinear input.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, field

import parity_harness
import ruckig
from parity_harness import LIMITS, SclCalculator, ruckig_class, scl_class
from parity_validator import A_TOL, P_TOL, V_TOL, Limits, Pieces, integrate, state_at, validate

INF = math.inf
TOL = 1e-9
EPS = 2.220446049250313e-16
CYCLE_TIMES = (0.001, 0.004, 0.005)
CATEGORIES = ("position", "phase", "discrete", "high", "integer", "directional", "beyond-limits", "second",
              "velocity", "velocity-integer", "velocity-second", "first", "mixed", "enabled", "minimum-duration",
              "phase-line", "scaled-up", "scaled-down")
STATE_KEYS = ("p0", "v0", "a0", "pf", "vf", "af")
LIMIT_KEYS = ("v_max", "a_max", "j_max")


def _zero_or(rng: random.Random, keep: float, sigma: float = 0.8) -> float:
    return rng.gauss(0.0, sigma) if rng.random() < keep else 0.0


def _dof(rng: random.Random, low: float = 0.08, high: float = 16.0) -> dict:
    vf, af = _zero_or(rng, 0.7), _zero_or(rng, 0.6)
    return {"p0": rng.gauss(0.0, 4.0), "v0": _zero_or(rng, 0.9), "a0": _zero_or(rng, 0.8), "pf": rng.gauss(0.0, 4.0),
            "vf": vf, "af": af, "v_max": rng.uniform(low, high) + abs(vf), "a_max": rng.uniform(low, high) + abs(af),
            "j_max": rng.uniform(low, high)}


def _integer_dof(rng: random.Random) -> dict:
    vf, af = float(rng.randint(-1, 1)), float(rng.randint(-1, 1))
    return {"p0": float(rng.randint(-1, 1)), "v0": float(rng.randint(-1, 1)), "a0": float(rng.randint(-1, 1)),
            "pf": float(rng.randint(-1, 1)), "vf": vf, "af": af, "v_max": rng.randint(1, 2) + abs(vf),
            "a_max": rng.randint(1, 2) + abs(af), "j_max": float(rng.randint(1, 2))}


def _beyond_limits_dof(rng: random.Random) -> dict:
    d = _dof(rng)
    which = rng.randrange(3)
    if which in (0, 2):
        d["v0"] = rng.choice((-1.0, 1.0)) * d["v_max"] * rng.uniform(1.0, 3.0)
    if which in (1, 2):
        d["a0"] = rng.choice((-1.0, 1.0)) * d["a_max"] * rng.uniform(1.0, 3.0)
    return d


def _case(n: int, dofs: list[dict], category: str, rng: random.Random, **options) -> dict:
    case = {"category": category, "n": n, "dt": rng.choice(CYCLE_TIMES), "sync": 0, "per_dof_sync": None,
            "interface": 0, "per_dof_interface": None, "enabled": [True] * n, "minimum_duration": None,
            "discrete": False, "v_min": None, "a_min": None}
    for key in STATE_KEYS + LIMIT_KEYS:
        case[key] = [d[key] for d in dofs]
    case.update(options)
    return case


def _phase_line(rng: random.Random, n: int) -> list[dict]:
    """States on one line through the origin of the DoF space (collinear within DBL_EPSILON)."""
    base = _dof(rng)
    scales = [rng.choice((1.0, -1.0, 0.5, 2.0, -0.25, 0.0)) if d else 1.0 for d in range(n)]
    dofs = []
    for s in scales:
        d = {"p0": rng.gauss(0.0, 4.0)}
        d["pf"] = d["p0"] + s * (base["pf"] - base["p0"])
        for key in ("v0", "a0", "vf", "af"):
            d[key] = s * base[key]
        d["v_max"] = rng.uniform(0.08, 16.0) + abs(d["vf"])
        d["a_max"] = rng.uniform(0.08, 16.0) + abs(d["af"])
        d["j_max"] = rng.uniform(0.08, 16.0)
        dofs.append(d)
    return dofs


def _scaled(case: dict, factor: float, category: str) -> dict:
    """Positions, velocities, accelerations and their limits scaled alike: the same durations."""
    out = dict(case, category=category)
    for key in STATE_KEYS + LIMIT_KEYS:
        out[key] = [x * factor for x in case[key]]
    for key in ("v_min", "a_min"):
        if case[key] is not None:
            out[key] = [x * factor for x in case[key]]
    return out


def draw(rng: random.Random, category: str) -> dict:
    n = rng.randint(1, 4)
    if category in ("position", "phase", "discrete", "minimum-duration"):
        c = _case(n, [_dof(rng) for _ in range(n)], category, rng)
        if category == "phase":
            c["sync"] = 2
        elif category == "discrete":
            c["discrete"] = True
            c["sync"] = rng.choice((0, 2))
        elif category == "minimum-duration":
            c["minimum_duration"] = rng.uniform(0.0, 12.0)
            c["sync"] = rng.choice((0, 1, 2, 3))
        return c
    if category == "high":
        return _case(n, [_dof(rng, 10.0, 1e6) for _ in range(n)], category, rng, sync=rng.choice((0, 2)))
    if category == "integer":
        return _case(n, [_integer_dof(rng) for _ in range(n)], category, rng, sync=rng.choice((0, 2)))
    if category == "directional":
        c = _case(n, [_dof(rng) for _ in range(n)], category, rng, sync=rng.choice((0, 2)))
        c["v_min"] = [rng.uniform(-16.0, -0.08) - abs(x) for x in c["vf"]]
        c["a_min"] = [rng.uniform(-16.0, -0.08) - abs(x) for x in c["af"]]
        return c
    if category == "beyond-limits":
        return _case(n, [_beyond_limits_dof(rng) for _ in range(n)], category, rng, sync=rng.choice((0, 2)))
    if category == "second":
        c = _case(n, [_dof(rng) for _ in range(n)], category, rng, sync=rng.choice((0, 2)), discrete=rng.random() < 0.1)
        c["j_max"] = [INF] * n
        return c
    if category in ("velocity", "velocity-integer", "velocity-second"):
        dofs = [_integer_dof(rng) if category == "velocity-integer" else _dof(rng) for _ in range(n)]
        c = _case(n, dofs, category, rng, interface=1, sync=rng.choice((0, 2)), discrete=rng.random() < 0.1)
        c["p0"] = [0.0] * n
        if category == "velocity-second":
            c["j_max"] = [INF] * n
        return c
    if category == "first":
        c = _case(n, [_dof(rng) for _ in range(n)], category, rng, sync=rng.choice((0, 2)))
        for key in ("v0", "a0", "vf", "af"):
            c[key] = [0.0] * n
        c["a_max"] = [INF] * n
        c["j_max"] = [INF] * n
        return c
    if category == "mixed":
        c = _case(n, [_dof(rng) for _ in range(n)], category, rng)
        c["per_dof_sync"] = [rng.choice((0, 1, 2, 3)) for _ in range(n)]
        c["per_dof_interface"] = [rng.choice((0, 0, 1)) for _ in range(n)]
        for d in range(n):
            if rng.random() < 0.2:
                c["j_max"][d] = INF
        c["minimum_duration"] = rng.uniform(0.0, 8.0) if rng.random() < 0.2 else None
        return c
    if category == "enabled":
        c = _case(n, [_dof(rng) for _ in range(n)], category, rng, sync=rng.choice((0, 1, 2, 3)))
        c["enabled"] = [rng.random() < 0.6 for _ in range(n)]
        return c
    if category == "phase-line":
        n = max(n, 2)
        return _case(n, _phase_line(rng, n), category, rng, sync=2, discrete=rng.random() < 0.1,
                     interface=1 if rng.random() < 0.25 else 0)
    if category in ("scaled-up", "scaled-down"):
        base = draw(rng, rng.choice(("position", "phase", "directional", "second")))
        return _scaled(base, 1e3 if category == "scaled-up" else 1e-3, category)
    raise ValueError(f"unknown category {category!r}")


def category_of(index: int) -> str:
    return CATEGORIES[index % len(CATEGORIES)]


# -- both sides --------------------------------------------------------------------------------------------

def ruckig_input(case: dict) -> ruckig.InputParameter:
    inp = ruckig.InputParameter(case["n"])
    for name, key in (("current_position", "p0"), ("current_velocity", "v0"), ("current_acceleration", "a0"),
                      ("target_position", "pf"), ("target_velocity", "vf"), ("target_acceleration", "af"),
                      ("max_velocity", "v_max"), ("max_acceleration", "a_max"), ("max_jerk", "j_max")):
        setattr(inp, name, list(case[key]))
    if case["v_min"] is not None:
        inp.min_velocity = list(case["v_min"])
    if case["a_min"] is not None:
        inp.min_acceleration = list(case["a_min"])
    inp.enabled = list(case["enabled"])
    inp.synchronization = ruckig.Synchronization(case["sync"])
    inp.control_interface = ruckig.ControlInterface(case["interface"])
    if case["per_dof_sync"] is not None:
        inp.per_dof_synchronization = [ruckig.Synchronization(s) for s in case["per_dof_sync"]]
    if case["per_dof_interface"] is not None:
        inp.per_dof_control_interface = [ruckig.ControlInterface(s) for s in case["per_dof_interface"]]
    if case["minimum_duration"] is not None:
        inp.minimum_duration = case["minimum_duration"]
    if case["discrete"]:
        inp.duration_discretization = ruckig.DurationDiscretization.Discrete
    return inp


def _plc(x: float) -> float:
    """PLCopen convention of the FB: a limit that is not limited is written as 0."""
    return 0.0 if math.isinf(x) else x


_INPUT_ARRAYS = (("currentPosition", "p0"), ("currentVelocity", "v0"), ("currentAcceleration", "a0"),
                 ("targetPosition", "pf"), ("targetVelocity", "vf"), ("targetAcceleration", "af"),
                 ("maxVelocity", "v_max"))


def write_scl_input(fi, case: dict) -> None:
    """The case into the FB's input, given as its generated object (`raw`: flat 0-based lists, unchecked
    writes, so every value is converted to the member's Python type here)."""
    n = case["n"]
    fi.nDofs = int(n)
    for member, key in _INPUT_ARRAYS:
        getattr(fi, member)[0:n] = [float(x) for x in case[key]]
    fi.maxAcceleration[0:n] = [float(_plc(x)) for x in case["a_max"]]
    fi.maxJerk[0:n] = [float(_plc(x)) for x in case["j_max"]]
    fi.disabled[0:n] = [not x for x in case["enabled"]]
    fi.useMinVelocity = case["v_min"] is not None
    fi.useMinAcceleration = case["a_min"] is not None
    if case["v_min"] is not None:
        fi.minVelocity[0:n] = [float(x) for x in case["v_min"]]
    if case["a_min"] is not None:
        fi.minAcceleration[0:n] = [float(_plc(x)) for x in case["a_min"]]
    fi.synchronization = int(case["sync"])
    fi.controlInterface = int(case["interface"])
    fi.usePerDofSynchronization = case["per_dof_sync"] is not None
    fi.usePerDofControlInterface = case["per_dof_interface"] is not None
    if case["per_dof_sync"] is not None:
        fi.perDofSynchronization[0:n] = [int(x) for x in case["per_dof_sync"]]
    if case["per_dof_interface"] is not None:
        fi.perDofControlInterface[0:n] = [int(x) for x in case["per_dof_interface"]]
    fi.minimumDuration = -1.0 if case["minimum_duration"] is None else float(case["minimum_duration"])
    fi.durationDiscretization = 1 if case["discrete"] else 0


def family(prof) -> str:
    return ("UP_" if prof.direction == 0 else "DOWN_") + LIMITS[prof.limits] + ("_UDDU" if prof.controlSigns == 0 else "_UDUD")


def order(case: dict, d: int) -> int:
    return 3 if not math.isinf(case["j_max"][d]) else 2 if not math.isinf(case["a_max"][d]) else 1


def dof_interface(case: dict, d: int) -> int:
    return case["interface"] if case["per_dof_interface"] is None else case["per_dof_interface"][d]


def dof_sync(case: dict, d: int) -> int:
    return case["sync"] if case["per_dof_sync"] is None else case["per_dof_sync"][d]


def played_durations(t, dof_order: int, velocity: bool, uddu: bool) -> list[float]:
    """The seven segment durations a profile plays. Ruckig's profile checks (profile.hpp) time a second- or
    first-order velocity-interface profile by t[1] alone and a first-order UDDU position profile by t[3] alone
    (their t_sum), whatever the other entries hold: phase synchronization copies all seven durations of the
    limiting DoF into them."""
    if dof_order < 3 and velocity:
        played = 1
    elif dof_order == 1 and uddu:
        played = 3
    else:
        return list(t)
    return [x if i == played else 0.0 for i, x in enumerate(t)]


def pieces_of(prof, dof_order: int, velocity: bool) -> Pieces:
    """A profile (the generated object: arrays are lists, brake t/j/a have 2, t/j 7, p/v/a 8 entries) as
    plain numbers, copied, with the segment durations it plays."""
    brake = prof.brake
    braking = brake.duration > 0.0
    t = played_durations(prof.t, dof_order, velocity, prof.controlSigns == 0)
    return Pieces(list(brake.t) if braking else [0.0, 0.0], list(brake.j), t, list(prof.j),
                  list(prof.p), list(prof.v), list(prof.a), (brake.duration if braking else 0.0) + prof.tSum[6],
                  brake_a=list(brake.a) if dof_order < 3 and braking else None)


def holds_target(case: dict, d: int, prof, after: float) -> bool:
    """The profile's final state, continued with constant acceleration (Ruckig's sampling past a profile's
    end) for `after` seconds, still meets DoF d's target: position (position interface), velocity (second
    and third order) and acceleration (third order), within the validator's tolerances."""
    p, v, a = integrate(after, prof.p[7], prof.v[7], prof.a[7], 0.0)
    o = order(case, d)
    wanted = [(p, case["pf"][d], P_TOL)] if dof_interface(case, d) == 0 else []
    if o >= 2:
        wanted.append((v, case["vf"][d], V_TOL))
    if o == 3:
        wanted.append((a, case["af"][d], A_TOL))
    return all(abs(x - y) <= tol * max(1.0, abs(y)) for x, y, tol in wanted)


@dataclass
class Outcome(parity_harness.Outcome):
    phase_checked: bool = False


def _close(x: float, y: float, tol: float = TOL) -> bool:
    return abs(x - y) <= tol * max(1.0, abs(x), abs(y))


def _phase_taken(profiles: list, dofs: list[int]) -> bool:
    """Every listed DoF runs the segment times of the first one (phase synchronization happened)."""
    first = list(profiles[dofs[0]].t)
    return all(list(profiles[d].t) == first for d in dofs[1:])


class MultiCalculator(SclCalculator):
    """The transpiled FB, one calculation per case, with the cycle time of the case. Results are the
    generated objects (twin.transpiler's zero-copy `raw`): the trajectory and output of the FB instance itself."""

    def calculate_case(self, case: dict):
        raw = self.raw
        write_scl_input(raw.input, case)
        raw.enable = False
        self.fb.run()
        raw.enable, raw.cycleTime, raw.reset = True, float(case["dt"]), False
        self.fb.run()
        return int(raw.status), raw.trajectories[raw.active], raw.output

    def sample(self, trajectory, t: float, n: int) -> list[tuple[float, float, float]]:
        """p, v, a of the first n DoFs of a trajectory (generated object) at t, by the SCL sampler."""
        out = self.raw_sample_output
        self.trajectory_at_time(float(t), trajectory, out)
        return list(zip(out.newPosition[0:n], out.newVelocity[0:n], out.newAcceleration[0:n]))


def compare(calc: MultiCalculator, case: dict, rng: random.Random) -> Outcome:
    n = case["n"]
    traj = ruckig.Trajectory(n)
    try:
        ruckig.Ruckig(n, case["dt"]).calculate(ruckig_input(case), traj)
        ref_cls = "ok"
    except (ruckig.RuckigError, ValueError) as exc:
        ref_cls = ruckig_class(exc)
    status, scl, scl_out = calc.calculate_case(case)
    out = Outcome(case, ref_cls, scl_class(status))
    bad = out.failures
    enabled = [d for d in range(n) if case["enabled"][d]]

    valid = True
    pieces = {}
    if out.scl_cls == "ok":
        for d in enabled:
            o = order(case, d)
            velocity = dof_interface(case, d) == 1
            v_min = case["v_min"][d] if case["v_min"] is not None else -case["v_max"][d]
            a_min = case["a_min"][d] if case["a_min"] is not None else -case["a_max"][d]
            lim = Limits(INF if velocity else case["v_max"][d], -INF if velocity else v_min, case["a_max"][d], a_min,
                         case["j_max"][d])
            pieces[d] = pieces_of(scl.profiles[d], o, velocity)
            verdict = validate((case["p0"][d], case["v0"][d], case["a0"][d]), (case["pf"][d], case["vf"][d], case["af"][d]),
                               lim, pieces[d], order=o, position_target=not velocity)
            if not verdict.ok:
                valid = False
                bad.append(f"DoF {d} invalid: {verdict.problems[:2]}")
    if ref_cls != out.scl_cls:
        if ref_cls != "ok" and out.scl_cls == "ok" and valid:
            out.scl_only_success = True
        else:
            bad.append(f"result class: ruckig {ref_cls}, SCL {out.scl_cls} (status {status:#06x})")
        return out
    if ref_cls != "ok":
        return out

    if not _close(traj.duration, scl.duration):
        bad.append(f"duration: ruckig {traj.duration!r}, SCL {scl.duration!r}")
        return out
    for d in enabled:
        if not _close(traj.independent_min_durations[d], scl_out.independentMinDurations[d]):
            bad.append(f"DoF {d} independent min duration: ruckig {traj.independent_min_durations[d]!r}, "
                       f"SCL {scl_out.independentMinDurations[d]!r}")
    ends = {}
    for d in enabled:
        ref_prof = traj.profiles[0][d]
        played = played_durations(ref_prof.t, order(case, d), dof_interface(case, d) == 1, str(ref_prof).endswith("_UDDU"))
        ref_end = ref_prof.brake.duration + math.fsum(played)
        ends[d] = (scl.profiles[d].brake.duration if scl.profiles[d].brake.duration > 0.0 else 0.0) + scl.profiles[d].tSum[6]
        if not _close(ref_end, ends[d]):
            bad.append(f"DoF {d} ends at {ends[d]!r}, ruckig's at {ref_end!r}")
        # A lower-order phase DoF plays only some of the limiting DoF's segment times it copied; it must
        # still meet its target when they are over.
        unplayed = math.fsum(scl.profiles[d].t) - math.fsum(pieces[d].t)
        if unplayed > 0.0 and not holds_target(case, d, scl.profiles[d], unplayed):
            bad.append(f"DoF {d} plays {ends[d]!r} s of its copied segment times and misses its target "
                       f"{unplayed!r} s later, at their end")
    if not case["discrete"]:
        for d in enabled:
            s = dof_sync(case, d)
            synchronized = s in (0, 2) or s == 1 and (abs(case["vf"][d]) >= EPS or abs(case["af"][d]) >= EPS)
            prof = scl.profiles[d]
            # A DoF may end earlier at rest (a phase DoF with zero motion copies the limiting DoF's times
            # without its brake, as in Ruckig): its state then stays the target state until the common end.
            at_rest = prof.v[7] == 0.0 and prof.a[7] == 0.0 and ends[d] < scl.duration
            if synchronized and ends[d] > 0.0 and not at_rest and not _close(ends[d], scl.duration):
                limiting_none = any(dof_sync(case, k) == 3 and _close(ends[k], scl.duration) for k in enabled)
                if not limiting_none:  # a None DoF may extend the duration past the synchronized one
                    bad.append(f"DoF {d} (sync {s}) ends at {ends[d]!r}, trajectory at {scl.duration!r}")

    out.same_family = all(family(scl.profiles[d]) == str(traj.profiles[0][d]) for d in enabled)
    if not out.same_family:
        return out
    phase = [d for d in enabled if dof_sync(case, d) == 2 and dof_interface(case, d) == 0]
    scl_phase = len(phase) > 1 and _phase_taken(scl.profiles, phase)
    if scl_phase and not _phase_taken([traj.profiles[0][d] for d in range(n)], phase):
        bad.append("SCL phase-synchronized, ruckig did not")
    # Equal segment times of a non-collinear input are a coincidence of time synchronization (integer inputs).
    out.phase_checked = scl_phase and collinear_input(case, phase)
    horizon = traj.duration
    times = [horizon * k / 6 for k in range(6)] + [horizon * rng.random(), horizon + rng.uniform(0.0, 0.5)]
    for t in times:
        pr, vr, ar = traj.at_time(t)
        scl_states = calc.sample(scl, t, n)
        for d in range(n):
            for name, r, s in (("p", pr[d], scl_states[d][0]), ("v", vr[d], scl_states[d][1]), ("a", ar[d], scl_states[d][2])):
                if case["enabled"][d] and not _close(r, s):
                    bad.append(f"DoF {d} {name}({t!r}): ruckig {r!r}, SCL {s!r}")
        for d in enabled:
            o = order(case, d)
            if o < 3:
                continue  # the independent sampler integrates third-order joints only
            indep = state_at((case["p0"][d], case["v0"][d], case["a0"][d]), pieces[d], t)
            if not _close(indep[0], scl_states[d][0]):
                bad.append(f"DoF {d} p({t!r}): SCL sampler {scl_states[d][0]!r}, independent {indep[0]!r}")
        if out.phase_checked and t <= horizon:
            _check_collinear(case, phase, scl_states, t, bad)
    return out


def _reference_dof(case: dict, dofs: list[int]) -> tuple[int, float]:
    ref = max(dofs, key=lambda d: abs(case["pf"][d] - case["p0"][d]))
    return ref, case["pf"][ref] - case["p0"][ref]


def collinear_input(case: dict, dofs: list[int]) -> bool:
    """The position differences of the DoFs are not all ~0 and their v0, a0, vf, af are in the same proportion
    (within 1e-8): the inputs Ruckig phase-synchronizes (its own test uses DBL_EPSILON)."""
    ref, pd_ref = _reference_dof(case, dofs)
    if abs(pd_ref) <= 1e-9:
        return False
    for d in dofs:
        ratio = (case["pf"][d] - case["p0"][d]) / pd_ref
        for key in ("v0", "a0", "vf", "af"):
            x, x_ref = case[key][d], case[key][ref]
            if not abs(x - ratio * x_ref) <= 1e-8 * max(1.0, abs(x), abs(x_ref)):
                return False
    return True


def _check_collinear(case: dict, phase: list[int], states, t: float, bad: list[str]) -> None:
    """Displacements from the start, of phase-synchronized DoFs, stay proportional to their position differences."""
    ref, pd_ref = _reference_dof(case, phase)
    progress = (states[ref][0] - case["p0"][ref]) / pd_ref
    for d in phase:
        pd = case["pf"][d] - case["p0"][d]
        expected = case["p0"][d] + progress * pd
        if not abs(states[d][0] - expected) <= 1e-8 * max(1.0, abs(pd), abs(case["p0"][d])):
            bad.append(f"DoF {d} leaves the phase line at t={t!r}: {states[d][0]!r}, expected {expected!r}")


@dataclass
class CategoryStats:
    cases: int = 0
    failures: int = 0
    ruckig_failed: int = 0
    scl_failed: int = 0
    duration_mismatches: int = 0
    compared_family: int = 0
    same_family: int = 0
    scl_only_success: int = 0
    phase_checked: int = 0
    examples: list = field(default_factory=list)

    def add(self, out: Outcome, keep: int = 3) -> None:
        self.cases += 1
        self.ruckig_failed += out.ruckig_cls != "ok"
        self.scl_failed += out.scl_cls != "ok"
        self.scl_only_success += out.scl_only_success
        self.phase_checked += out.phase_checked
        if out.same_family is not None:
            self.compared_family += 1
            self.same_family += out.same_family
        if not out.ok:
            self.failures += 1
            self.duration_mismatches += any(f.startswith("duration") for f in out.failures)
            if len(self.examples) < keep:
                self.examples.append(out)


def run(calc: MultiCalculator, cases: int, seed: int, categories=CATEGORIES) -> dict[str, CategoryStats]:
    rng = random.Random(seed)
    stats = {c: CategoryStats() for c in categories}
    for index in range(cases):
        category = categories[index % len(categories)]
        stats[category].add(compare(calc, draw(rng, category), rng))
    return stats


# -- trajectory-state pool ----------------------------------------------------------------------------------

def trajectory_states(rng: random.Random, base: dict, samples: int) -> list[dict]:
    """States sampled along ruckig's trajectory of base, each replanned to base's target."""
    n = base["n"]
    traj = ruckig.Trajectory(n)
    try:
        ruckig.Ruckig(n, base["dt"]).calculate(ruckig_input(base), traj)
    except (ruckig.RuckigError, ValueError):
        return []
    out = []
    for _ in range(samples):
        p, v, a = traj.at_time(rng.uniform(0.0, traj.duration))
        case = dict(base, category="trajectory-state", p0=list(p), v0=list(v), a0=list(a))
        if any(math.isinf(x) for x in base["j_max"]):
            case["a0"] = [0.0 if math.isinf(j) else x for x, j in zip(a, base["j_max"])]
        out.append(case)
    return out


def run_trajectory_states(calc: MultiCalculator, moves: int, samples: int, seed: int) -> CategoryStats:
    rng = random.Random(seed)
    stats = CategoryStats()
    for index in range(moves):
        base = draw(rng, ("position", "phase", "directional", "second", "velocity", "mixed")[index % 6])
        for case in trajectory_states(rng, base, samples):
            stats.add(compare(calc, case, rng))
    return stats
