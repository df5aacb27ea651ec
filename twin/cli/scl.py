"""Check or transpile SCL sources (TIA Portal classic external sources).

  ruckig-twin scl check [--tia] PATH...      print every error (file:line:col), exit 1 if any
                                              (--tia: also the strict TIA Portal rules, docs/scl-dialect.md)
  ruckig-twin scl bundle PATH... -o F.scl    one source, blocks in dependency order, for a one-step import
        [--bench]                             with the benchmark blocks of scl/bench/
  ruckig-twin scl cost [--cpu 1516-3] [--dofs 4] [--cases N] [--seed S] [--budget SECONDS] [PATH...]
                                              estimated S7-1500 execution time of one RuckigOtg call
                                              (--budget: measured and proven stagesPerCycle; exit 1 when
                                              not even one stage per call fits by the measured corpus)
        [--bound] [--continuous]              the proven bound of every stage next to the measured worst
                                              (--continuous: premise durationDiscretization = Continuous)
        [--write-bench-cases F.db]            write DB RuckigBenchCases (scl/bench/) from the corpus instead
  ruckig-twin scl transpile PATH... -o F.py  write the generated Python module
        [--temps reset|kept|poison]           what VAR_TEMP holds when a call starts (docs/scl-dialect.md)
"""

from __future__ import annotations

import sys
from pathlib import Path

from twin.transpiler import SclError, check_paths
from twin.transpiler.bundle import bundle
from twin.transpiler.codegen import TEMP_POLICIES
from twin.transpiler.program import collect_files, compile_paths


def add_arguments(parser) -> None:
    sub = parser.add_subparsers(dest="scl_command", required=True)
    check = sub.add_parser("check", help="report all errors of the given SCL files and directories")
    check.add_argument("paths", nargs="+", help=".scl/.udt/.db/.csv files or directories")
    check.add_argument("--tia", action="store_true",
                       help="also apply the strict TIA Portal rules (reserved words, array bounds, order, headers, ...)")
    bundle = sub.add_parser("bundle", help="write one source with every block in dependency order (passes --tia)")
    bundle.add_argument("paths", nargs="+", help=".scl/.udt/.db/.csv files or directories")
    bundle.add_argument("-o", "--output", required=True, help="output .scl file ('-' for stdout)")
    bundle.add_argument("--bench", action="store_true",
                        help="include the benchmark blocks of a bench/ folder (scl/bench/: FB RuckigBench)")
    transpile = sub.add_parser("transpile", help="write the Python module generated from the sources")
    transpile.add_argument("paths", nargs="+", help=".scl/.udt/.db/.csv files or directories")
    transpile.add_argument("-o", "--output", required=True, help="output .py file ('-' for stdout)")
    transpile.add_argument("--temps", choices=TEMP_POLICIES, default="reset",
                           help="VAR_TEMP at the start of a call: start values (reset, the default), what the "
                                "previous call left in a structured temp (kept), or poison values (poison)")
    cost = sub.add_parser("cost", help="estimate the S7-1500 execution time of RuckigOtg calls on a worst-case corpus")
    cost.add_argument("paths", nargs="*", help="the OTG's SCL sources (default: the shipped scl/)")
    cost.add_argument("--cpu", default="1516-3", help="CPU whose operation counts are listed (default 1516-3)")
    cost.add_argument("--dofs", type=int, default=4, help="degrees of freedom of the corpus (default 4)")
    cost.add_argument("--cases", type=int, default=160, help="corpus cases (default 160)")
    cost.add_argument("--seed", type=int, default=1, help="corpus seed (default 1)")
    cost.add_argument("--budget", type=float, metavar="SECONDS",
                      help="bounded-cost mode: find the stagesPerCycle whose every call fits this budget [s] "
                           "(e.g. 0.25e-3) and report the calls of the corpus with it, and the largest one whose "
                           "proven bound fits; exit code 1 when not even one stage per call fits the corpus")
    cost.add_argument("--bound", action="store_true",
                      help="print the proven (static) bound of every stage of the bounded-cost mode on --cpu next "
                           "to the worst measured call at one stage per call")
    cost.add_argument("--continuous", action="store_true",
                      help="proven bounds under the premise that every input has durationDiscretization = "
                           "Continuous (the rounding to discrete durations is otherwise bounded only by the "
                           "LREAL exponent range)")
    cost.add_argument("--write-bench-cases", metavar="PATH",
                      help="write the source of DB RuckigBenchCases (scl/bench/) from the corpus instead")
    parser.set_defaults(run=run)


def _empty_folders(paths: list[str]) -> list[str]:
    """The given directories that hold no SCL source (a typo'd folder must not check as OK)."""
    return [p for p in paths if Path(p).is_dir() and not collect_files([p])]


def run(args) -> int:
    empty = _empty_folders(args.paths)
    if empty:
        for folder in empty:
            print(f"error: {folder}: no SCL sources (.scl, .udt, .db, .csv) in this folder", file=sys.stderr)
        return 2
    try:
        return {"check": run_check, "transpile": run_transpile, "bundle": run_bundle,
                "cost": run_cost}[args.scl_command](args)
    except Exception as exc:   # a transpiler bug must still not show a traceback to the user
        print(f"internal error in twin.transpiler: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2


def run_check(args) -> int:
    try:
        errors = check_paths(*args.paths, tia=args.tia)
    except SclError as err:
        print(err, file=sys.stderr)
        return 2
    for found in errors:
        print(found.format(), file=sys.stderr)
    if errors:
        print(f"{len(errors)} error{'s' if len(errors) != 1 else ''}", file=sys.stderr)
        return 1
    print(f"ok: {', '.join(args.paths)}")
    return 0


def run_cost(args) -> int:
    from twin.cli.scl_cost import run_cost as run

    return run(args)


def run_bundle(args) -> int:
    try:
        text, names = bundle(*args.paths, bench=args.bench)
    except SclError as err:
        print(err, file=sys.stderr)
        return 2 if not err.line else 1
    return _write(args.output, text, f"{len(names)} blocks in dependency order")


def _write(output: str, text: str, what: str) -> int:
    """`text` to stdout ('-') or, whole or not at all, to the file `output`."""
    if output == "-":
        sys.stdout.write(text)
        return 0
    target = Path(output)
    tmp = target.with_name(f".{target.name}.tmp")
    try:
        tmp.write_text(text)
        tmp.replace(target)
    except OSError as err:
        tmp.unlink(missing_ok=True)
        print(f"cannot write {output}: {err}", file=sys.stderr)
        return 2
    print(f"wrote {output} ({what})")
    return 0


def run_transpile(args) -> int:
    try:
        compiled = compile_paths(*args.paths, temps=args.temps)
    except SclError as err:
        print(err, file=sys.stderr)
        return 2 if not err.line else 1
    if args.output == "-":
        sys.stdout.write(compiled.source)
    else:
        try:
            Path(args.output).write_text(compiled.source)
        except OSError as err:
            print(f"cannot write {args.output}: {err}", file=sys.stderr)
            return 2
        print(f"wrote {args.output} ({len(compiled.source.splitlines())} lines)")
    return 0
