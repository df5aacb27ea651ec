"""Differential check of the transpiler's C backend against its Python backend on the shipped RuckigOtg.

    .venv/bin/python benchmark/backend_differential.py [--cases 100000] [--seed 1] [--state-every 10]
        [--temps kept|reset|poison] [--base DIR]

Random multi-axis OTG cases of every category of tests/parity/parity_multi.py run on one instance per
backend: the case is written into both inputs, the FB is called disabled, then enabled for the new plan and
0-4 further cycles. After every call the status word and every output member must agree in every bit
(IEEE doubles compared as their 64-bit patterns); every `--state-every`-th case compares the whole instance
(all statics, trajectories, profiles) bit for bit too. Prints the counts and the first differences; exit
code 1 on any difference.

`--base DIR` compares other SCL sources (the product files directly in DIR, e.g. an earlier commit's
`git archive <commit> scl | tar -x -C /tmp/base` -> /tmp/base/scl) with the shipped ones instead, both on the
C backend: a change meant to keep every result bit for bit (an operation-count reduction) must show 0
differences. The instance of DIR's RuckigOtg must have the same layout.
"""

from __future__ import annotations

import argparse
import random
import struct
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "parity"))

import parity_multi  # noqa: E402

from twin.resources import scl_sources  # noqa: E402
from twin.transpiler import load_program  # noqa: E402
from twin.transpiler import types as T


def state(obj, t):
    """A value of type `t` as nested tuples; reals as their IEEE bit patterns (NaN payloads included)."""
    if isinstance(t, T.ElemType):
        return struct.pack("<d", obj) if t.kind == "real" else obj
    if isinstance(t, T.StructType):
        return tuple(state(getattr(obj, f.slot), f.type) for f in t.fields.values())
    return tuple(state(obj[i], t.elem) for i in range(t.size))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=100_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--state-every", type=int, default=10, help="compare the whole instance every N cases")
    parser.add_argument("--show", type=int, default=5)
    parser.add_argument("--temps", choices=("kept", "reset", "poison"), default="kept",
                        help="the VAR_TEMP policy of both programs (SclRuckig runs kept)")
    parser.add_argument("--base", type=Path, help="compare the SCL sources in this directory with the shipped "
                                                  "ones (both C backend) instead of the two backends")
    args = parser.parse_args(argv)
    sources = [str(f) for f in scl_sources()]   # the product sources (scl/bench times with RUNTIME)
    if args.base is not None:
        if not args.base.is_dir():
            print(f"--base: {args.base} is not a directory", file=sys.stderr)
            return 2
        base = [str(f) for f in scl_sources(args.base)]
        reference = load_program(*base, temps=args.temps, backend="c")
    else:
        reference = load_program(*sources, temps=args.temps)
    c = load_program(*sources, temps=args.temps, backend="c")
    if c.backend != "c" or args.base is not None and reference.backend != "c":
        print("the C backend is not available", file=sys.stderr)
        return 2
    fbs = [reference.instance("RuckigOtg"), c.instance("RuckigOtg")]
    raws = [fb.raw for fb in fbs]
    instance_type = reference.blocks["RuckigOtg"].instance
    output_type = instance_type.field("output").type
    rng = random.Random(args.seed)
    calls = differences = states = 0
    start = time.perf_counter()
    for index in range(args.cases):
        case = parity_multi.draw(rng, parity_multi.category_of(index))
        extra = rng.randint(0, 4)
        for raw in raws:
            parity_multi.write_scl_input(raw.input, case)
        seen = []
        for raw, fb in zip(raws, fbs):
            trace = []
            raw.enable, raw.reset = False, False
            fb.run()
            raw.enable, raw.cycleTime = True, float(case["dt"])
            for _ in range(1 + extra):
                fb.run()
                trace.append((raw.status, raw.busy, raw.done, raw.error, state(raw.output, output_type)))
            seen.append(trace)
        calls += 2 + extra
        full = args.state_every and index % args.state_every == 0
        if full:
            states += 1
        if seen[0] != seen[1] or full and state(raws[0], instance_type) != state(raws[1], instance_type):
            differences += 1
            if differences <= args.show:
                print(f"  DIFFERENT case {index}: {case!r}")
    elapsed = time.perf_counter() - start
    print(f"{args.cases} cases, {calls} FB calls per backend, {states} whole-instance comparisons: "
          f"{differences} differences ({elapsed:.0f} s)")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
