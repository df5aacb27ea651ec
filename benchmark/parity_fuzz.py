"""Parity fuzzing of the SCL OTG against ruckig on any number of random cases.

    .venv/bin/python benchmark/parity_fuzz.py --cases 100000 [--kind step1|step2|both|multi|states|bounded|bounded-cost|all]
        [--seed 1] [--backend python|c]

step1/step2: single-DoF cases (parity_harness.py). multi: 1-4 DoFs over all categories of issue 4
(parity_multi.py), --cases in total (split evenly, the first categories get the remainder; category i
draws with seed S + i), reported per category. states: the trajectory-state pool (--cases
states, 5 per reference trajectory; --libm-cbrt swaps the C library's cube root into the generated code
as a diagnostic). bounded: the bounded-cost mode against ruckig's delayed plan (parity_bounded.py; not part of
"all"). bounded-cost: the estimated CPU 1516-3 time of every call of that mode at one stage per call (exit code 1
above 0.25 ms; not part of "all"). Prints cases, failures on either side, duration mismatches, identical-family share,
cases per second, and the first failing inputs (repr, reproducible). Exit code 1 when any case fails.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

# benchmark/ holds a script named twin.py: keep it from shadowing the twin package.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "parity"))

import math  # noqa: E402

import parity_bounded  # noqa: E402
import parity_multi  # noqa: E402
from parity_harness import SclCalculator, run  # noqa: E402


def _table_row(name: str, s: parity_multi.CategoryStats, elapsed: float) -> str:
    share = f"{s.same_family / s.compared_family:.2%}" if s.compared_family else "-"
    return (f"| {name} | {s.cases} | {s.failures} | {s.ruckig_failed} | {s.scl_failed} | {s.duration_mismatches} | "
            f"{share} | {s.phase_checked} | {s.cases / elapsed:.0f} |")


def _multi(args, states: bool) -> bool:
    calc = parity_multi.MultiCalculator(backend=args.backend)
    if args.libm_cbrt:
        calc.program._ns["F_RuckigRootsCbrt"] = math.cbrt
    print("| Category | Cases | Failures | ruckig failed | SCL failed | Duration mismatches | Identical families "
          "| Phase checked | Cases/s |")
    print("|---|---|---|---|---|---|---|---|---|")
    start = time.perf_counter()
    if states:
        stats = {"trajectory-state": parity_multi.run_trajectory_states(calc, max(1, args.cases // 5), 5, args.seed)}
    else:
        stats = {}
        share, extra = divmod(args.cases, len(parity_multi.CATEGORIES))
        for index, category in enumerate(parity_multi.CATEGORIES):
            t0 = time.perf_counter()
            stats[category] = parity_multi.run(calc, share + (index < extra), args.seed + index,
                                               categories=(category,))[category]
            print(_table_row(category, stats[category], time.perf_counter() - t0), flush=True)
    elapsed = time.perf_counter() - start
    total = parity_multi.CategoryStats()
    for s in stats.values():
        for key in ("cases", "failures", "ruckig_failed", "scl_failed", "duration_mismatches", "compared_family",
                    "same_family", "phase_checked", "scl_only_success"):
            setattr(total, key, getattr(total, key) + getattr(s, key))
    print(_table_row("**all**" if not states else "trajectory-state", total, elapsed))
    print(f"({elapsed:.1f} s, SCL-only successes {total.scl_only_success})")
    for s in stats.values():
        for outcome in s.examples[: args.show]:
            print(f"  FAIL {outcome.case!r}\n       {outcome.failures[:3]}")
    return bool(total.failures)


BUDGET = 0.25e-3  # [s] per call on a CPU 1516-3, the goal of the bounded-cost mode


def _bounded(args) -> bool:
    start = time.perf_counter()
    outcomes, stats = parity_bounded.run(parity_bounded.BoundedRunner(backend=args.backend), args.cases, args.seed)
    elapsed = time.perf_counter() - start
    print(f"bounded: {args.cases} calculations, {stats}, {args.cases / elapsed:.0f} cases/s ({elapsed:.1f} s)")
    for outcome in [o for o in outcomes if o.failures][: args.show]:
        print(f"  FAIL {parity_bounded.describe(outcome)}")
    return bool(stats["failures"])


def _bounded_cost(args) -> bool:
    """Estimated time on a CPU 1516-3 of every call of bounded calculations at one stage per call (the Python
    backend's instrumented run); fails when a call exceeds 0.25 ms."""
    start = time.perf_counter()
    bounded, one_call = parity_bounded.call_costs(args.cases, args.seed, "1516-3")
    elapsed = time.perf_counter() - start
    over = sum(t > BUDGET for t in bounded)
    print(f"bounded-cost: {args.cases} calculations at 1 stage per call, {len(bounded)} calls, worst "
          f"{max(bounded) * 1e3:.3f} ms on a CPU 1516-3 ({over} above {BUDGET * 1e3:.2f} ms); one-call FB worst "
          f"{max(one_call) * 1e3:.3f} ms ({elapsed:.1f} s)")
    return over > 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10_000, help="cases per kind")
    parser.add_argument("--kind", choices=("step1", "step2", "both", "multi", "states", "bounded", "bounded-cost", "all"),
                        default="both")
    parser.add_argument("--libm-cbrt", action="store_true", help="multi/states: C library cbrt in the SCL (diagnostic)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--backend", choices=("python", "c"), default="python", help="the transpiler's backend")
    parser.add_argument("--show", type=int, default=5, help="failing inputs to print")
    args = parser.parse_args(argv)
    if args.libm_cbrt and args.backend != "python":
        parser.error("--libm-cbrt swaps a function of the Python backend's module: use --backend python")
    if args.cases < 1:
        parser.error("--cases must be at least 1")

    if args.kind == "bounded":
        return 1 if _bounded(args) else 0
    if args.kind == "bounded-cost":
        return 1 if _bounded_cost(args) else 0
    failed = False
    if args.kind in ("multi", "states", "all"):
        if args.kind in ("multi", "all"):
            failed |= _multi(args, states=False)
        if args.kind in ("states", "all"):
            failed |= _multi(args, states=True)
        if args.kind != "all":
            return 1 if failed else 0
    calc = SclCalculator(backend=args.backend)
    for kind in ("step1", "step2") if args.kind in ("both", "all") else (args.kind,):
        start = time.perf_counter()
        summary = run(calc, kind, args.cases, args.seed + (kind == "step2"))
        elapsed = time.perf_counter() - start
        durations = sum(any(f.startswith("duration") for f in o.failures) for o in summary.failures)
        print(f"{kind}: {summary.report()}, duration mismatches {durations}, "
              f"{summary.cases / elapsed:.0f} cases/s ({elapsed:.1f} s)")
        for outcome in summary.failures[: args.show]:
            print(f"  FAIL {outcome.case!r}\n       {outcome.failures[:3]}")
        failed |= bool(summary.failures)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
