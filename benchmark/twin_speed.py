"""Twin speed: real-time factor per model and OTG backend, with and without MCAP logging, against
raw MuJoCo stepping of the same compiled model in the same run; optionally against the twin of an
earlier revision (`--reference REV`) in the same run, turn about.

    .venv/bin/python benchmark/twin_speed.py [--backends ruckig scl] [--models …] [--reference REV --turns 3]

Shares of the run's wall time (measured inside the run): physics = `mj_step1` + `mj_step2`;
drives = the rest of the plant task (encoders, interpolation, control writes); OTG = the `update`
calls (with an SCL program in the loop: the program's call, which calls "RuckigOtg"); logging = the
recorder feed (with CDR: each cycle's capture and the batches' encoding and log calls, the last
batch included); loop = everything else in the PLC cycle. The "plc" column says what commands the
OTG: the YAML sequence or the SCL program (`plc:`, scl backend only); after the table, the RTF of
the SCL program against the YAML sequence of the same moves, each backend and log alike. RTF is
simulated time / wall time of the cycle loop; "raw RTF" is plain `mj_step` of the same compiled
model for the same number of steps in the same process; "ratio" = RTF / raw RTF. "CPU µs" is the
main thread's CPU time per PLC cycle over the whole `Twin.run` (it barely moves with other jobs'
load on a shared machine), the recorder's start (metadata, attachments, scene: ~3 ms) and close
included; "cycles CPU µs" is the same without those (1000 / it is the real-time factor of a run
that has a core to itself). A run whose sequence did not complete is marked INVALID.

With `--reference REV`, `git archive REV` is unpacked into a temporary folder and each case runs
there (in a subprocess) and here in turn, `--turns` times; the table gives the median RTF and CPU µs
of both and their ratio (this tree ÷ reference), and both sides' cycles CPU µs.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = [  # (model, scenario): one per model, all at 0.5 ms physics
    ("stage_1axis", "stage_retarget"),
    ("gantry_xy", "xy_contour"),
    ("gantry_xyz", "xyz_pick_place"),
    ("gantry_xyz", "xyz_pick_place_scl_program"),  # the same moves from the SCL program ExPickPlace (scl only)
    ("gantry_dual", "dual_racking"),
    ("gantry_xyz_belt", "belt_pick_place"),  # machine description: compliant belt X/Y, motor signals
]


def _runs_on(scenario: str, backend: str, root: Path = ROOT) -> bool:
    """Whether the scenario exists in the tree and runs on the backend (an SCL program: scl only)."""
    path = root / "scenarios" / f"{scenario}.yaml"
    return path.exists() and (backend == "scl" or "\nplc:" not in path.read_text())


def _plc(scenario: str) -> str:
    return "scl" if "\nplc:" in (ROOT / "scenarios" / f"{scenario}.yaml").read_text() else "yaml"


def _build(scenario_path: Path, backend: str):
    """The twin of this tree or of an older one (before the systems redesign: twin.run)."""
    from twin.scenario import load_scenario

    try:
        from twin.sim.loop import build_twin
    except ImportError:
        from twin.run import build_twin  # type: ignore[no-redef]
    return build_twin(load_scenario(scenario_path), backend)


def measure(scenario: str, backend: str, logging: str | None, profile: bool = True) -> dict:
    """One run; `logging` is None (no recorder) or the MCAP per-cycle encoding ("cdr" or "json")."""
    import mujoco

    twin = _build(ROOT / "scenarios" / f"{scenario}.yaml", backend)
    recorders = []
    if logging:
        from twin.logging import McapRecorder

        recorders = [McapRecorder(Path(tempfile.mkdtemp()) / "bench.mcap", encoding=logging)]
    plant = getattr(twin, "plant", None) or twin.physics
    plant.profile = profile
    outside = [0.0]  # CPU time in the recorders' start and close [s]
    for recorder in recorders:
        for name in ("start", "close"):
            setattr(recorder, name, _timed(getattr(recorder, name), outside))
    cpu_start = time.thread_time()
    result = twin.run(recorders)
    cpu = time.thread_time() - cpu_start
    steps = result.cycles * twin.scenario.steps_per_cycle
    data = mujoco.MjData(twin.model)
    start = time.perf_counter()
    mujoco.mj_step(twin.model, data, nstep=steps)
    raw = time.perf_counter() - start
    wall, t = result.wall_time, result.timing
    errors = [m for _, level, m in result.events if level == "error"]
    physics = plant.physics_time if profile else 0.0
    return {
        "scenario": scenario, "complete": result.sequence_complete, "error": errors[0] if errors else "",
        "cycles": result.cycles, "rtf": result.simulated_time / wall, "raw_rtf": result.simulated_time / raw,
        "physics": physics / wall, "drives": max(t["physics_and_drives"] - physics, 0.0) / wall,
        "otg": t["otg"] / wall, "logging": t["recording"] / wall,
        "loop": max(wall - t["otg"] - t["physics_and_drives"] - t["recording"], 0.0) / wall,
        "cpu_us": cpu / result.cycles * 1e6, "loop_cpu_us": (cpu - outside[0]) / result.cycles * 1e6,
    }


def _timed(method, spent: list[float]):
    """`method`, adding the main thread's CPU time inside it to `spent[0]`."""
    def timed(*args):
        start = time.thread_time()
        try:
            return method(*args)
        finally:
            spent[0] += time.thread_time() - start
    return timed


def _reference_tree(rev: str) -> Path:
    folder = Path(tempfile.mkdtemp(prefix="twin-reference-"))
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev], capture_output=True, check=True).stdout
    with tarfile.open(fileobj=__import__("io").BytesIO(archive)) as tar:
        tar.extractall(folder, filter="data")
    return folder


def _measure_in(tree: Path, scenario: str, backend: str, logging: str | None) -> dict:
    """`measure` in another source tree (a subprocess with that tree first on the import path)."""
    code = (f"import json, sys; sys.path.insert(0, {str(ROOT / 'benchmark')!r}); import twin_speed; "
            f"twin_speed.ROOT = __import__('pathlib').Path({str(tree)!r}); "
            f"print(json.dumps(twin_speed.measure({scenario!r}, {backend!r}, {logging!r}, profile=False)))")
    env = {**os.environ, "PYTHONPATH": str(tree)}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tree)
    if done.returncode != 0:
        raise RuntimeError(done.stderr.strip().splitlines()[-1])
    return json.loads(done.stdout.strip().splitlines()[-1])


def _here(scenario: str, backend: str, logging: str | None) -> dict:
    """`measure` in this tree, in a subprocess like the reference (same process start, same imports)."""
    return _measure_in(ROOT, scenario, backend, logging)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--backends", nargs="+", default=["ruckig", "scl"])
    parser.add_argument("--models", nargs="+", default=[m for m, _ in CASES], choices=[m for m, _ in CASES])
    parser.add_argument("--encodings", nargs="+", default=["cdr", "json"], choices=["cdr", "json"],
                        help="MCAP per-cycle encodings to measure with full logging")
    parser.add_argument("--reference", metavar="REV", help="also run the twin of this git revision, turn about")
    parser.add_argument("--turns", type=int, default=3,
                        help="with --reference: runs of each side per case; without: runs of each SCL-program case "
                             "and its YAML sequence, turn about")
    args = parser.parse_args(argv)
    cases = [(m, s) for m, s in CASES if m in args.models]
    if args.reference:
        return _compare(args, cases)
    header = (f"{'model':15} {'plc':4} {'otg':6} {'log':4} {'cycles':>6} {'RTF':>7} {'raw RTF':>8} {'ratio':>6} "
              f"{'physics':>8} {'drives':>7} {'otg':>6} {'logging':>8} {'loop':>6} {'CPU µs':>7} {'cycles CPU µs':>14}")
    print(header)
    print("-" * len(header))
    rows: dict[tuple[str, str, str | None], list[dict]] = {}
    for model_name, scenario in cases:
        for backend in args.backends:
            if not _runs_on(scenario, backend):
                continue
            for logging in (None, *args.encodings):
                row = measure(scenario, backend, logging)
                rows[scenario, backend, logging] = [row]
                print(f"{model_name:15} {_plc(scenario):4} {backend:6} {logging or 'no':4} {row['cycles']:6d} "
                      f"{row['rtf']:7.1f} {row['raw_rtf']:8.1f} {row['rtf'] / row['raw_rtf']:6.3f} "
                      f"{row['physics']:8.0%} {row['drives']:7.0%} {row['otg']:6.0%} {row['logging']:8.0%} "
                      f"{row['loop']:6.0%} {row['cpu_us']:7.1f} {row['loop_cpu_us']:14.1f}"
                      + ("" if row["complete"] else f"  INVALID: {row['error']}"))
                sys.stdout.flush()
    _program_against_sequence(rows, args.turns)
    return 0


def _program_against_sequence(rows: dict, turns: int) -> None:
    """Each SCL-program case against the YAML sequence of the same moves: `turns` runs of each (the
    table's first), turn about; the medians of RTF and CPU µs and of the per-turn RTF ratios."""
    for (scenario, backend, logging), program in rows.items():
        sequence = rows.get((scenario.removesuffix("_scl_program"), backend, logging))
        if not scenario.endswith("_scl_program") or not sequence:
            continue
        for _ in range(turns - 1):
            sequence.append(measure(sequence[0]["scenario"], backend, logging))
            program.append(measure(scenario, backend, logging))
        ratio = statistics.median(p["rtf"] / q["rtf"] for p, q in zip(program, sequence))
        print(f"{scenario} ({backend}, log {logging or 'no'}, {turns} turns): RTF "
              f"{statistics.median(p['rtf'] for p in program):.1f} with the SCL program, "
              f"{statistics.median(q['rtf'] for q in sequence):.1f} with the YAML sequence, median ratio {ratio:.3f}; "
              f"CPU µs per cycle {statistics.median(p['cpu_us'] for p in program):.1f} against "
              f"{statistics.median(q['cpu_us'] for q in sequence):.1f}")


def _compare(args, cases) -> int:
    tree = _reference_tree(args.reference)
    print(f"reference: {args.reference} unpacked in {tree}; {args.turns} turns each, turn about; medians")
    header = (f"{'model':15} {'otg':6} {'log':4} {'RTF here':>9} {'RTF ref':>8} {'ratio':>6} "
              f"{'CPU µs here':>12} {'CPU µs ref':>11} {'ratio':>6} {'cycles CPU µs here':>19} {'ref':>6}")
    print(header)
    print("-" * len(header))
    for model_name, scenario in cases:
        for backend in args.backends:
            if not (_runs_on(scenario, backend) and _runs_on(scenario, backend, tree)):
                continue
            for logging in (None, *args.encodings):
                here, ref = [], []
                for _ in range(args.turns):
                    ref.append(_measure_in(tree, scenario, backend, logging))
                    here.append(_here(scenario, backend, logging))
                rh, rr = (statistics.median(r["rtf"] for r in rows) for rows in (here, ref))
                ch, cr = (statistics.median(r["cpu_us"] for r in rows) for rows in (here, ref))
                lh, lr = (statistics.median(r["loop_cpu_us"] for r in rows) for rows in (here, ref))
                print(f"{model_name:15} {backend:6} {logging or 'no':4} {rh:9.1f} {rr:8.1f} {rh / rr:6.3f} "
                      f"{ch:12.1f} {cr:11.1f} {ch / cr:6.3f} {lh:19.1f} {lr:6.1f}")
                sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
