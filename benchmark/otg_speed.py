"""Speed of the SCL OTG (transpiled RuckigOtg through twin.otg.SclRuckig, on the transpiler's C and Python
backends) against ruckig, 1-4 DoFs and every synchronization mode.

    .venv/bin/python benchmark/otg_speed.py [--calls 1000] [--dofs 1 2 3 4] [--sync Time Phase ...]

Two cycles, each timed for all in the same run, taking turns every 50 calls (each runs warm, and a change of
the machine's load hits all alike), in the same loop shape: "recalculating" (set a new target, update,
pass_to_input) and "steady" (update, pass_to_input; no recalculation). ruckig works on a
ruckig.InputParameter / OutputParameter, the SCL FB on its own input and output (`SclRuckig.input` /
`output`, as the twin does). Moves start at rest; for Phase the targets lie on one line through the start,
so phase synchronization really happens. Prints median times per call, the ratios C backend / ruckig and
Python backend / C backend, and the paired ratio C / ruckig: the median (and quartiles) over the turns of
the C turn's median divided by the ruckig turn's median right before it (same targets), which a change of
the host's speed between turns does not bias. --no-python leaves the Python backend out (faster). The last
columns are the C backend's FB call alone (`SclRuckig`'s runner; the target and pass_to_input untimed) and
its ratio to ruckig: the rest of the C column is the Python side of `update` and `pass_to_input`.
"""

from __future__ import annotations

import argparse
import math
import random
import statistics
import sys
import time

# benchmark/ holds a script named twin.py: keep it from shadowing the twin package.
import ruckig  # noqa: E402

from twin.otg import SclRuckig  # noqa: E402

DT = 0.001
BATCH = 50  # calls per turn: each backend runs warm, and load changes hit both alike
SYNCS = ("Time", "TimeIfNecessary", "Phase", "No")


def _input(rng: random.Random, dofs: int, sync: str) -> ruckig.InputParameter:
    inp = ruckig.InputParameter(dofs)
    inp.current_position = [rng.gauss(0.0, 4.0) for _ in range(dofs)]
    inp.target_position = [rng.gauss(0.0, 4.0) for _ in range(dofs)]
    inp.max_velocity = [rng.uniform(0.5, 4.0) for _ in range(dofs)]
    inp.max_acceleration = [rng.uniform(0.5, 4.0) for _ in range(dofs)]
    inp.max_jerk = [rng.uniform(0.5, 8.0) for _ in range(dofs)]
    inp.synchronization = getattr(ruckig.Synchronization, sync)
    return inp


def _targets(rng: random.Random, inp: ruckig.InputParameter, sync: str, calls: int) -> list[list[float]]:
    dofs = len(inp.current_position)
    if sync != "Phase":
        return [[rng.gauss(0.0, 4.0) for _ in range(dofs)] for _ in range(calls)]
    direction = [rng.uniform(-1.0, 1.0) for _ in range(dofs)]
    return [[p + s * d for p, d in zip(inp.current_position, direction)] for s in (rng.uniform(1.0, 8.0) for _ in range(calls))]


BACKENDS = ["ruckig", "scl-c", "scl"]


def _backends(dofs: int, inp: ruckig.InputParameter):
    """(name, otg, input, output) of ruckig and the SCL FB on each transpiler backend, all with `inp`'s fields;
    the SCL FBs work on their own input and output (SclRuckig.input / output, the twin's way)."""
    out = [("ruckig", ruckig.Ruckig(dofs, DT), inp, ruckig.OutputParameter(dofs))]
    for name in BACKENDS[1:]:
        otg = SclRuckig(dofs, DT, backend="c" if name == "scl-c" else "python")
        if name == "scl-c" and otg.backend != "c":
            raise SystemExit("the C backend is not available (no C compiler)")
        otg.input.copy_from(inp)
        out.append((name, otg, otg.input, otg.output))
    return out


def _turns(backends, calls: int, cycle) -> dict[str, list[float]]:
    """Per backend, the time of each `cycle(otg, input, output, k)` (k: the call's index), BATCH calls per turn."""
    samples: dict[str, list[float]] = {name: [] for name, _, _, _ in backends}
    perf = time.perf_counter
    for first in range(0, calls, BATCH):
        for name, otg, inp, out in backends:
            times = samples[name]
            for k in range(first, min(first + BATCH, calls)):
                start = perf()
                cycle(otg, inp, out, k)
                times.append(perf() - start)
    return samples


def _time_recalculating(dofs: int, sync: str, calls: int, seed: int) -> dict[str, list[float]]:
    """Per backend, the time of each cycle with a new target (the same targets for all): set the target,
    update, pass_to_input."""
    rng = random.Random(seed)
    targets = _targets(rng, _input(rng, dofs, sync), sync, calls)
    backends = _backends(dofs, _input(random.Random(seed), dofs, sync))

    def cycle(otg, inp, out, k):
        inp.target_position = targets[k]
        otg.update(inp, out)
        out.pass_to_input(inp)
    samples = _turns(backends, calls, cycle)
    assert all(out.new_calculation for _, _, _, out in backends)
    return samples


def _time_steady(dofs: int, sync: str, calls: int, seed: int) -> dict[str, list[float]]:
    """Per backend, the time of each cycle continuing the trajectory: update, pass_to_input."""
    inp = _input(random.Random(seed), dofs, sync)
    inp.target_position = [p + 1e3 * (k + 1) for k, p in enumerate(inp.current_position)]  # long: no Finished
    inp.max_velocity = [1.0] * dofs
    backends = _backends(dofs, inp)
    for _, otg, inp, out in backends:
        otg.update(inp, out)
        out.pass_to_input(inp)

    def cycle(otg, inp, out, k):
        otg.update(inp, out)
        out.pass_to_input(inp)
    samples = _turns(backends, calls, cycle)
    assert not any(out.new_calculation for _, _, _, out in backends)
    return samples


def _time_fb_alone(dofs: int, sync: str, calls: int, seed: int, recalculating: bool) -> float:
    """Median time of the C backend's FB call alone (`SclRuckig`'s runner): a new target each call, or the
    steady cycle; the target and pass_to_input (C to C) untimed."""
    otg = SclRuckig(dofs, DT, backend="c")
    rng = random.Random(seed)
    start = _input(rng, dofs, sync)
    targets = _targets(rng, start, sync, calls)
    if not recalculating:
        start.target_position = [p + 1e3 * (k + 1) for k, p in enumerate(start.current_position)]
        start.max_velocity = [1.0] * dofs
    inp, out, run = otg.input, otg.output, otg._run
    inp.copy_from(start)
    otg.update(inp, out)
    out.pass_to_input(inp)
    times = []
    perf = time.perf_counter
    for target in targets:
        if recalculating:
            inp.target_position = target
        begin = perf()
        run()
        times.append(perf() - begin)
        out.pass_to_input(inp)
        assert out.new_calculation == recalculating
    return statistics.median(times)


def _paired_ratios(samples: dict[str, list[float]]) -> list[float]:
    """Per turn (BATCH calls of each backend, in the same order), the C backend's median over ruckig's."""
    r, s_ = samples["ruckig"], samples["scl-c"]
    return [statistics.median(s_[i:i + BATCH]) / statistics.median(r[i:i + BATCH]) for i in range(0, len(r), BATCH)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=1000)
    parser.add_argument("--dofs", type=int, nargs="+", default=[1, 2, 3, 4], choices=(1, 2, 3, 4))
    parser.add_argument("--sync", nargs="+", default=list(SYNCS), choices=SYNCS)
    parser.add_argument("--no-python", action="store_true", help="time ruckig and the C backend only")
    args = parser.parse_args(argv)
    if args.no_python:
        BACKENDS.remove("scl")
    if args.calls < 10:
        parser.error("--calls must be at least 10")

    print(f"{args.calls} calls per measurement, median per call; paired: median [quartiles] over turns of {BATCH}")
    print(f"{'DoFs':>4} {'sync':<16} {'cycle':<14} {'ruckig [us]':>12} {'SCL C [us]':>12} {'SCL Py [us]':>12}"
          f" {'C/ruckig':>9} {'Py/C':>7}  {'paired C/ruckig':<22} {'C FB alone [us]':>15} {'FB/ruckig':>9}")
    for dofs in args.dofs:
        for sync in args.sync:
            for name, timer in (("recalculating", _time_recalculating), ("steady", _time_steady)):
                timer(dofs, sync, min(100, args.calls), 1)  # warm-up (transpiled program, caches)
                samples = timer(dofs, sync, args.calls, 2)
                r, c = (statistics.median(samples[backend]) for backend in ("ruckig", "scl-c"))
                alone = _time_fb_alone(dofs, sync, args.calls, 2, name == "recalculating")
                py = statistics.median(samples["scl"]) if "scl" in samples else math.nan
                paired = _paired_ratios(samples)
                q1, q2, q3 = statistics.quantiles(paired, n=4) if args.calls >= 2 * BATCH else [c / r] * 3
                py_time, py_ratio = (f"{py * 1e6:12.2f}", f"{py / c:6.1f}x") if py == py else (f"{'-':>12}", f"{'-':>7}")
                print(f"{dofs:>4} {sync:<16} {name:<14} {r * 1e6:12.2f} {c * 1e6:12.2f} {py_time}"
                      f" {c / r:8.2f}x {py_ratio}  {q2:6.2f}x [{q1:.2f}-{q3:.2f}]"
                      f"{'':>6}{alone * 1e6:9.2f} {alone / r:9.2f}x", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
