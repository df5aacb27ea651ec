"""A search for the most expensive call of RuckigOtg's bounded-cost mode: optuna (TPE) over 4-DoF inputs.

Random corpora sample the inputs evenly; the cost of a stage peaks in corners (long root searches, many
candidate profiles). This search asks optuna for the inputs — per DoF the current and target state and the
limits over wide log/linear ranges; the synchronization, discrete durations, position limits, the cycle time —
that maximise the estimated time of the most expensive call of one bounded calculation at one stage per call
on `--cpu`, with the setpoints fed back (tests/parity/parity_bounded.CostedFB). It prints the worst calls found, with the stage and the blocks
that cost most, and exits 1 when a call exceeds `--budget`.

    benchmark/stage_cost_search.py [--trials 300] [--seed 0] [--cpu 1516-3] [--budget 0.25e-3]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import optuna

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "parity"))

from parity_bounded import CostedFB  # noqa: E402

from twin.transpiler.cost.timing import CPU_NAMES, CPUS  # noqa: E402

DOFS = 4


def _case(trial: optuna.Trial) -> dict:
    """A 4-DoF case in parity_multi's format from the trial's parameters."""
    case: dict = {"category": "search", "n": DOFS, "per_dof_sync": None, "interface": 0, "per_dof_interface": None,
                  "enabled": [True] * DOFS, "minimum_duration": None, "discrete": False, "v_min": None, "a_min": None}
    case["dt"] = trial.suggest_categorical("dt", [0.001, 0.004])
    case["sync"] = trial.suggest_categorical("sync", [0, 1, 2])   # Time, TimeIfNecessary, Phase
    case["discrete"] = trial.suggest_categorical("discrete", [False, True])
    if trial.suggest_categorical("limits", [False, True]):   # a position window beyond every state
        case["position_window"] = trial.suggest_float("window", 10.0, 100.0)
    for key in ("p0", "v0", "a0", "pf", "vf", "af", "v_max", "a_max", "j_max"):
        case[key] = []
    for d in range(DOFS):
        v_max = trial.suggest_float(f"v_max{d}", 0.05, 50.0, log=True)
        a_max = trial.suggest_float(f"a_max{d}", 0.05, 50.0, log=True)
        j_max = trial.suggest_float(f"j_max{d}", 0.05, 500.0, log=True)
        case["v_max"].append(v_max)
        case["a_max"].append(a_max)
        case["j_max"].append(j_max)
        case["p0"].append(trial.suggest_float(f"p0{d}", -10.0, 10.0))
        case["pf"].append(trial.suggest_float(f"pf{d}", -10.0, 10.0))
        # the current state may be beyond the limits (a brake pre-phase); the target within them
        case["v0"].append(trial.suggest_float(f"v0{d}", -2.0, 2.0) * v_max)
        case["a0"].append(trial.suggest_float(f"a0{d}", -2.0, 2.0) * a_max)
        vf = trial.suggest_float(f"vf{d}", -0.9, 0.9) * v_max
        # a target acceleration whose braking (af² / 2j) stays within the velocity limit: ruckig's validation
        reachable = min(a_max, (2.0 * j_max * (v_max - abs(vf))) ** 0.5)
        case["vf"].append(vf)
        case["af"].append(trial.suggest_float(f"af{d}", -0.9, 0.9) * reachable)
    return case


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--trials", type=int, default=300)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--cpu", default="1516-3", choices=sorted(CPUS))
    parser.add_argument("--budget", type=float, default=0.25e-3, help="[s] per call")
    parser.add_argument("--show", type=int, default=5)
    args = parser.parse_args()
    if args.trials < 1 or not args.budget > 0:
        print("--trials must be >= 1 and --budget > 0 [s]", file=sys.stderr)
        return 2
    costed = CostedFB(args.cpu)
    worst: list[tuple[float, int, dict]] = []   # (time [s], call index, case)

    def objective(trial: optuna.Trial) -> float:
        case = _case(trial)
        times = costed.calculation(case, 1)
        k = max(range(len(times)), key=times.__getitem__)
        worst.append((times[k], k, case))
        return times[k]

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(direction="maximize", sampler=optuna.samplers.TPESampler(seed=args.seed))
    start = time.perf_counter()
    study.optimize(objective, n_trials=args.trials)
    elapsed = time.perf_counter() - start
    worst.sort(key=lambda w: -w[0])
    over = sum(t > args.budget for t, _, _ in worst)
    print(f"{args.trials} trials ({elapsed:.0f} s), {DOFS} DoFs at one stage per call on {CPU_NAMES[args.cpu]}: "
          f"worst call {worst[0][0] * 1e3:.3f} ms; {over} trials with a call above {args.budget * 1e3:.3f} ms")
    for t, k, case in worst[:args.show]:
        print(f"  {t * 1e3:.3f} ms in call {k} (stage {k - 1}): {case!r}")
    t, k, case = worst[0]
    times = costed.calculation(case, 1, until=k)
    blocks = costed.ip.block_seconds(args.cpu)
    print(f"where the {times[-1] * 1e3:.3f} ms of that call go [ms]: "
          + ", ".join(f"{name} {s * 1e3:.3f}" for name, s in list(blocks.items())[:8]))
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
