"""The shipped RuckigOtg on the transpiler's C backend against its Python backend: a seeded corpus of the
multi-axis categories gives the same status and outputs after every call and the same whole instance (all
statics, trajectories, profiles) in every bit; `make_otg("scl-c")` runs closed-loop cycles identical to
"scl". The big corpus is benchmark/backend_differential.py."""

import random
import struct
import sys
from pathlib import Path

import pytest
import ruckig

sys.path.insert(0, str(Path(__file__).resolve().parent))

import parity_multi  # noqa: E402

from twin.otg.backends import make_otg  # noqa: E402
from twin.resources import scl_sources
from twin.transpiler import load_program  # noqa: E402
from twin.transpiler import types as T

REPO = Path(__file__).resolve().parents[2]
CASES = 300

pytestmark = pytest.mark.slow   # one C build of the OTG (about 10-20 s) per test session


def state(obj, t):
    """A value of type `t` as nested tuples; reals as their IEEE bit patterns."""
    if isinstance(t, T.ElemType):
        return struct.pack("<d", obj) if t.kind == "real" else (type(obj).__name__, obj)
    if isinstance(t, T.StructType):
        return tuple(state(getattr(obj, f.slot), f.type) for f in t.fields.values())
    return tuple(state(obj[i], t.elem) for i in range(t.size))


@pytest.fixture(scope="module")
def programs():
    return [load_program(*map(str, scl_sources()), temps="kept", backend=b) for b in ("python", "c")]


def test_the_c_backend_is_the_c_backend(programs):
    assert [p.backend for p in programs] == ["python", "c"]


def test_seeded_corpus_is_bit_identical_on_both_backends(programs):
    fbs = [p.instance("RuckigOtg") for p in programs]
    raws = [fb.raw for fb in fbs]
    instance = programs[0].blocks["RuckigOtg"].instance
    output = instance.field("output").type
    rng = random.Random(20261220)
    statuses = set()
    for index in range(CASES):
        case = parity_multi.draw(rng, parity_multi.category_of(index))
        extra = rng.randint(0, 3)
        traces = []
        for raw, fb in zip(raws, fbs):
            parity_multi.write_scl_input(raw.input, case)
            raw.enable, raw.reset = False, False
            fb.run()
            raw.enable, raw.cycleTime = True, float(case["dt"])
            trace = []
            for _ in range(1 + extra):
                fb.run()
                trace.append((raw.status, raw.busy, raw.done, raw.error, state(raw.output, output)))
            traces.append(trace)
        assert traces[0] == traces[1], case
        assert state(raws[0], instance) == state(raws[1], instance), case
        statuses.add(traces[0][0][0])
    assert len(statuses) > 1   # the corpus reaches errors as well as plans


def test_make_otg_scl_c_runs_cycles_identical_to_scl():
    otgs = [make_otg(name, 3, 0.002) for name in ("scl", "scl-c")]
    assert otgs[1].otg.backend == "c" and otgs[1].stops_on_error
    for otg in otgs:
        inp = otg.input
        inp.current_position = [0.0, 0.5, -1.0]
        inp.target_position = [1.0, -0.5, 2.0]
        inp.target_velocity = [0.0, 0.1, 0.0]
        inp.max_velocity = [1.0, 2.0, 1.5]
        inp.max_acceleration = [2.0, 1.0, 3.0]
        inp.max_jerk = [5.0, 4.0, 8.0]
        inp.synchronization = ruckig.Synchronization.Phase
    results = [[], []]
    for step in range(4000):
        for k, otg in enumerate(otgs):
            if step == 700:
                otg.input.target_position = [-1.0, 0.0, 0.5]   # a new plan from a moving state
            result = otg.update()
            out = otg.output
            results[k].append((result, out.time, out.new_calculation, otg.status(result),
                               [struct.pack("<d", x) for x in out.new_position + out.new_velocity
                                + out.new_acceleration + out.new_jerk]))
            out.pass_to_input(otg.input)
    assert results[0] == results[1]
    assert results[1][-1][0] == int(ruckig.Result.Finished)


def test_the_twin_on_scl_c_gives_the_golden_records_of_scl():
    """Every shipped scenario and variant the golden digests pin on "scl" (tests/twin/test_loop_golden.py),
    run on "scl-c": the same records (the OTG input through the FB's own SclInput included) bit for bit."""
    sys.path.insert(0, str(REPO / "tests" / "twin"))
    import json

    from loop_digest import backends_of, cases, digest

    golden = json.loads((REPO / "tests" / "twin" / "golden_loop_digests.json").read_text())
    runs = {name: (path, overrides) for name, (path, overrides, otg) in cases(REPO / "scenarios").items()
            if otg == "scl" and "ruckig" in backends_of(path)}   # a scenario's own SCL program runs on "scl" only
    assert len(runs) >= 15
    different = [name for name, (path, overrides) in sorted(runs.items()) if digest(path, "scl-c", overrides) != golden[name]]
    assert different == []


TIMED = """FUNCTION_BLOCK "Timed"
{ S7_Optimized_Access := 'TRUE' }
   VAR_OUTPUT
      first : LReal;
      second : LReal;
   END_VAR
   VAR
      mem : LReal;
   END_VAR
BEGIN
\t#first := RUNTIME(MEM := #mem);
\t#second := RUNTIME(MEM := #mem);
END_FUNCTION_BLOCK
"""


@pytest.fixture
def timed(tmp_path):
    """The FB on both backends, each a program of its own (its own clock)."""
    path = tmp_path / "Timed.scl"
    path.write_text(TIMED)
    return [load_program(str(path), backend=b) for b in ("python", "c")]


def test_runtime_reads_the_clock_a_program_sets_on_both_backends(timed):
    for program in timed:
        program.set_runtime_clock(iter([10.0, 10.25, 11.0, 13.5]).__next__)
        fb = program.instance("Timed")
        fb.run()
        assert (fb.first, fb.second, fb.mem) == (10.0, 0.25, 10.25)   # MEM starts at 0
        fb.run()
        assert (fb.first, fb.second, fb.mem) == (0.75, 2.5, 13.5)


def test_runtime_reads_the_host_monotonic_clock_by_default(timed):
    import time

    for program in timed:
        fb = program.instance("Timed")
        before = time.perf_counter()
        fb.run()
        after = time.perf_counter()
        assert before <= fb.mem <= after and fb.second >= 0.0   # the clock of time.perf_counter


def test_a_failing_clock_is_the_same_located_error_on_both_backends(timed):
    from twin.transpiler.errors import SclRuntimeError

    errors = []
    for program in timed:
        program.set_runtime_clock(iter([1.0]).__next__)
        with pytest.raises(SclRuntimeError) as info:
            program.instance("Timed").run()
        errors.append((info.value.location(), info.value.message))
    assert errors[0] == errors[1]
    assert errors[1][0].endswith("Timed.scl:12") and "StopIteration" in errors[1][1]


def test_the_bench_block_runs_bit_identical_on_both_backends():
    """scl/bench/RuckigBench (RUNTIME around RuckigOtg) on both backends with one deterministic clock (a
    microsecond per reading): the same results data block (reals by repr, i.e. bit for bit)."""
    programs = [load_program(str(REPO / "scl"), temps="kept", backend=b) for b in ("python", "c")]
    results = []
    for program in programs:
        ticks = iter(range(10**9)).__next__
        program.set_runtime_clock(lambda ticks=ticks: ticks() * 1e-6)
        bench = program.db("RuckigBenchInstance")
        bench(clear=True, run=False)
        for _ in range(400):
            bench(clear=False, run=True)
        results.append((bench.caseIndex, bench.rounds, repr(program.db("RuckigBenchResults").to_dict())))
    assert results[0] == results[1]
    assert results[0][0] > 3   # several cases ran


def test_the_copier_copies_the_first_elements_of_each_array_only(programs):
    """CProgram.copier: one C call for equally spaced arrays (pass_to_input), one memmove each otherwise."""
    c = programs[1]
    raw = c.instance("RuckigOtg").raw
    inp, out = raw.input, raw.output
    for k, name in enumerate(("newPosition", "newVelocity", "newAcceleration", "newJerk")):
        getattr(out, name)[0:5] = [10.0 * k + i for i in range(5)]
    spaced = [inp.currentPosition, inp.currentVelocity, inp.currentAcceleration]
    scattered = [inp.targetVelocity, inp.maxJerk, inp.minVelocity]
    for targets in (spaced, scattered):
        c.copier(targets, [out.newPosition, out.newVelocity, out.newAcceleration], 3)()
        assert [list(t[0:5]) for t in targets] == [[10.0 * k + i if i < 3 else 0.0 for i in range(5)] for k in range(3)]
