"""ruckig's own floating-point arithmetic on the worst calls of the `scl cost` corpus, against the SCL's.

For the `--top` most expensive calculating calls of `ruckig-twin scl cost`'s corpus (by the estimate on
`--cpu`), the same input goes to `ruckig.Ruckig.update` (validation, calculation, the first setpoint) plus
`trajectory.position_extrema` — what the FB's calculating call computes — in a Python process under
valgrind's callgrind. Every executed instruction of the ruckig extension module is counted and classed by
its mnemonic (objdump): scalar double add/sub/mul/min/max and compares as floating-point operations
(packed ones per lane), divsd as division, sqrtsd as square root, cvt* as conversion. A run that builds the
same input but does not call ruckig is subtracted. Not counted for ruckig: integer work, memory traffic,
calls, the sign/mask instructions (andpd, xorpd, orpd, andnpd) and libm (cbrt, acos, cos, pow …), so the
ruckig column is a lower bound of the arithmetic any implementation of Ruckig's calculation performs.
Both columns are weighed with the cost model's per-class times (twin.transpiler.cost.timing).

    benchmark/ruckig_arithmetic.py [--dofs 4] [--cases 160] [--seed 1] [--top 5] [--cpu 1516-3]

Needs valgrind and objdump (binutils) on the PATH. Counts instructions, not time: the same numbers on
every run of the same ruckig build.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

import ruckig

from twin.otg.cost_corpus import run_corpus
from twin.transpiler.cost import estimate_seconds
from twin.transpiler.cost.timing import CPU_NAMES, CPUS

ARITHMETIC = {"addsd": 1, "subsd": 1, "mulsd": 1, "minsd": 1, "maxsd": 1, "comisd": 1, "ucomisd": 1,
              "addpd": 2, "subpd": 2, "mulpd": 2, "minpd": 2, "maxpd": 2}
DIVISION = {"divsd": 1, "divpd": 2}
SQUARE_ROOT = {"sqrtsd": 1, "sqrtpd": 2}
SIGN_MASK = {"andpd", "andnpd", "orpd", "xorpd"}
COMPARE_MASK = re.compile(r"^cmp(n?(eq|lt|le|unord|ord))?sd$")
CONVERSION = re.compile(r"^(cvt|cvtt)\w*(sd|si2sd|ss2sd)\w*$|^roundsd$")

DRIVER = """
import json, sys, ruckig
from twin.otg.contract import set_input
record, call = json.load(open(sys.argv[1])), sys.argv[2] == "update"
n = len(record["target_position"])
inp = ruckig.InputParameter(n)
set_input(inp, record)
otg, out = ruckig.Ruckig(n, float(sys.argv[3])), ruckig.OutputParameter(n)
if call:
    result = otg.update(inp, out)
    extrema = out.trajectory.position_extrema
    print(int(result), out.trajectory.duration)
"""


def _disassembly(library: str) -> dict[int, tuple[str, str]]:
    """{file address: (mnemonic, operands)} of every instruction of `library`."""
    text = subprocess.run(["objdump", "-d", "--no-show-raw-insn", library], check=True, capture_output=True,
                          text=True).stdout
    out = {}
    for line in text.splitlines():
        m = re.match(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if m:
            out[int(m.group(1), 16)] = (m.group(2), m.group(3))
    return out


def _executions(profile: Path, library: str) -> tuple[Counter, Counter]:
    """({instruction address: executions} inside `library`, {libm function: calls from it}) of a callgrind
    profile written with --dump-instr=yes --dump-line=no --compress-strings=no --compress-pos=no."""
    executed: Counter = Counter()
    libm: Counter = Counter()
    inside = skip_next = False
    callee_object = callee = ""
    for line in profile.read_text().splitlines():
        if line.startswith("ob="):
            inside = line[3:] == library
        elif line.startswith("cob="):
            callee_object = line[4:]
        elif line.startswith("cfn="):
            callee = line[4:]
        elif line.startswith("calls="):
            skip_next = True
            if inside and "libm" in callee_object:
                libm[callee] += int(line.split("=")[1].split()[0])
            callee_object = ""   # a cob= line holds for one call
        elif line.startswith("0x"):
            if skip_next:
                skip_next = False
                continue
            if inside:
                address, count = line.split()[:2]
                executed[int(address, 16)] += int(count)
    return executed, libm


def _run(record: dict, mode: str, cycle: float, workdir: Path) -> tuple[Counter, Counter]:
    """Instruction executions inside ruckig's module of one driver run (callgrind gives the addresses of a
    shared object relative to its load address, as objdump lists them) and its libm calls."""
    case = workdir / "input.json"
    case.write_text(json.dumps(record))
    profile = workdir / f"callgrind.{mode}"
    done = subprocess.run(
        ["valgrind", "--tool=callgrind", "--dump-instr=yes", "--dump-line=no", "--compress-strings=no",
         "--compress-pos=no", f"--callgrind-out-file={profile}", sys.executable, "-c", DRIVER, str(case), mode,
         repr(cycle)], capture_output=True, text=True, env={**os.environ, "PYTHONHASHSEED": "0"})
    if done.returncode != 0:
        raise SystemExit(f"valgrind run failed ({done.returncode}):\n{done.stderr[-2000:]}")
    return _executions(profile, ruckig.__file__)


def _classify(executed: Counter, code: dict[int, tuple[str, str]]) -> Counter:
    """Operation classes (the cost model's) of ruckig's executed instructions."""
    out: Counter = Counter()
    for address, n in executed.items():
        mnemonic, operands = code.get(address, ("?", ""))
        if mnemonic in ARITHMETIC or COMPARE_MASK.match(mnemonic):
            out["float"] += n * ARITHMETIC.get(mnemonic, 1)
        elif mnemonic in DIVISION:
            out["division"] += n * DIVISION[mnemonic]
        elif mnemonic in SQUARE_ROOT:
            out["sqrt"] += n * SQUARE_ROOT[mnemonic]
        elif CONVERSION.match(mnemonic):
            out["conversion"] += n
        elif mnemonic in SIGN_MASK:
            a, _, b = operands.partition(",")
            if a.strip() != b.strip():   # `xorpd %xmm0,%xmm0` is a register zeroing
                out["sign/mask"] += n
        elif mnemonic == "?":
            out["unknown address"] += n
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--dofs", type=int, default=4)
    parser.add_argument("--cases", type=int, default=160)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--top", type=int, default=5)
    parser.add_argument("--cpu", default="1516-3", choices=sorted(CPUS))
    args = parser.parse_args()
    for tool in ("valgrind", "objdump"):
        if shutil.which(tool) is None:
            print(f"{tool} is not on the PATH (Debian: apt-get install valgrind binutils)", file=sys.stderr)
            return 2
    calls = [c for c in run_corpus(args.dofs, args.cases, args.seed) if c.input is not None]
    ranked = sorted(calls, key=lambda c: -estimate_seconds(c.counts, args.cpu))[:args.top]
    code = _disassembly(ruckig.__file__)
    cycle = 0.001
    print(f"{args.dofs} DoFs, the {len(ranked)} most expensive of {len(calls)} calculating calls of the scl cost "
          f"corpus (seed {args.seed}) on {CPU_NAMES[args.cpu]}; counts per call")
    header = (f"{'case':>5} {'kind':<18} {'side':<7} {'float':>7} {'division':>8} {'sqrt':>5} {'conv':>5} "
              f"{'trans':>5} {'sign/mask':>9} {'libm calls':>10} {'arithmetic [ms]':>15} {'whole call [ms]':>15}")
    print(header)
    classes = ("float", "division", "sqrt", "conversion", "transcendental")
    for call in ranked:
        with tempfile.TemporaryDirectory() as tmp:
            work = Path(tmp)
            base_run, base_libm = _run(call.input, "baseline", cycle, work)
            full_run, full_libm = _run(call.input, "update", cycle, work)
        ours = _classify(full_run, code)
        ours.subtract(_classify(base_run, code))
        libm = full_libm - base_libm
        scl = {k: call.counts.get(k, 0) for k in classes}
        scl_ms = estimate_seconds(scl, args.cpu) * 1e3
        ruckig_ms = estimate_seconds({k: max(0, ours[k]) for k in classes if k in ours}, args.cpu) * 1e3
        print(f"{call.case:>5} {call.kind:<18} {'SCL':<7} {scl['float']:>7} {scl['division']:>8} {scl['sqrt']:>5} "
              f"{scl['conversion']:>5} {scl['transcendental']:>5} {'':>9} {'':>10} {scl_ms:>15.3f} "
              f"{estimate_seconds(call.counts, args.cpu) * 1e3:>15.3f}")
        print(f"{'':>5} {'':<18} {'ruckig':<7} {ours['float']:>7} {ours['division']:>8} {ours['sqrt']:>5} "
              f"{ours['conversion']:>5} {'-':>5} {ours['sign/mask']:>9} {sum(libm.values()):>10} {ruckig_ms:>15.3f} "
              f"{'':>15}")
        if ours["unknown address"]:
            print(f"      ({ours['unknown address']} executions at addresses objdump does not list)")
        if libm:
            print("      ruckig's libm calls: " + ", ".join(f"{k} {v}" for k, v in sorted(libm.items())))
    print(f"\n'arithmetic [ms]': floating-point, division, square root and conversion operations (and the SCL's "
          f"EXP/LN/trig) weighed with the cost model's times on {CPU_NAMES[args.cpu]}; for ruckig a lower bound "
          f"(no libm, no sign/mask instructions, no integer work, memory or calls)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
