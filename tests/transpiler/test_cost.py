"""twin.transpiler.cost: operation counts of executed SCL by class, the S7-1500 estimate, memory sizes."""

from __future__ import annotations

import textwrap

import pytest

from twin.transpiler import load_program
from twin.transpiler.cost import CPUS, estimate_seconds, instrumented_program
from twin.transpiler.cost.memory import size_of
from twin.transpiler.cost.resources import block_resources

SOURCE = """
FUNCTION "F" : LReal
VERSION : 0.1
   VAR_INPUT
      a : Array[0..2] of Real;
      n : Int;
   END_VAR
   VAR_TEMP
      i : Int;
      s : LReal;
   END_VAR
BEGIN
   #s := 0.0;
   FOR #i := 0 TO #n - 1 DO
       #s := #s + #a[#i] * 2.0;
   END_FOR;
   IF #s > 100.0 THEN
       #s := 100.0;
   ELSIF #s < 1.0 THEN
       RETURN;
   END_IF;
   #F := SQRT(#s) / INT_TO_LREAL(#n);
END_FUNCTION

TYPE "T"
VERSION : 0.1
   STRUCT
      x : LReal;
      on : Bool;
      k : Int;
      v : Array[0..2] of Real;
   END_STRUCT;
END_TYPE

FUNCTION_BLOCK "B"
VERSION : 0.1
   VAR_INPUT
      t : "T";
   END_VAR
   VAR
      last : "T";
      count : DInt;
   END_VAR
   VAR_TEMP
      copy : "T";
   END_VAR
BEGIN
   #copy := #t;
   #last := #copy;
   #count += 1;
END_FUNCTION_BLOCK

FUNCTION_BLOCK "Top"
VERSION : 0.1
   VAR
      inner : "B";
      t : "T";
      r : LReal;
   END_VAR
BEGIN
   #inner(t := #t);
   #r := "F"(a := #t.v, n := 3);
END_FUNCTION_BLOCK
"""


@pytest.fixture(scope="module")
def counted(tmp_path_factory):
    d = tmp_path_factory.mktemp("cost")
    (d / "f.scl").write_text(textwrap.dedent(SOURCE).lstrip("\n"))
    return instrumented_program(str(d))


def _run(ip, *args):
    f = ip.program.function("F")
    with ip.counting():
        result = f(*args)
    return result, {k: v for k, v in ip.last_counts.items() if v}


def test_each_executed_line_counts_its_operations(counted):
    # 3 passes: FOR header 4 times (2 fixed-point each), 2 float ops, one array access and the implicit
    # Real -> LReal conversion per pass; two compares, SQRT, division, INT_TO_LREAL; the ELSIF is evaluated,
    # the RETURN not taken
    result, counts = _run(counted, [2.0, 3.0, 5.0], 3)
    assert result == pytest.approx((20.0 ** 0.5) / 3)
    assert counts == {"word": 1, "fixed": 8, "float": 8, "array_access": 3, "sqrt": 1, "division": 1,
                      "conversion": 4}


def test_a_branch_not_taken_costs_nothing(counted):
    _, counts = _run(counted, [0.1, 0.1, 0.1], 3)   # s < 1: RETURN, no SQRT
    assert counts == {"word": 2, "fixed": 8, "float": 8, "array_access": 3, "conversion": 3}
    _, counts = _run(counted, [90.0, 90.0, 90.0], 2)   # s > 100: clipped, ELSIF not evaluated
    assert counts == {"word": 2, "fixed": 6, "float": 5, "array_access": 2, "sqrt": 1, "division": 1,
                      "conversion": 3}


def test_fb_calls_copy_structured_inputs_and_struct_assignments(counted):
    top = counted.program.instance("Top")
    with counted.counting():
        top.run()
    c = counted.last_counts
    t_bytes = size_of(counted.program._c.udts["t"])
    assert t_bytes == 24   # LReal 8 + Bool 1 + Int 2 + 3 Real 12 = 23, rounded up to 8
    assert c["call"] == 2 and c["copy"] == 3 and c["copy_bytes"] == 3 * t_bytes
    assert c["fixed"] == 2 * 4 + 1   # F's FOR header 4 times and #count += 1


def test_block_seconds_split_the_last_call_by_the_block_each_line_is_in(counted):
    top = counted.program.instance("Top")
    with counted.counting():
        top.run()
    blocks = counted.block_seconds("1516-3")
    assert set(blocks) == {"Top", "B", "F"}
    assert sum(blocks.values()) == pytest.approx(estimate_seconds(counted.last_counts, "1516-3"))
    # F's loop over 3 elements costs more than B's three assignments; the order is costliest first
    assert list(blocks) == sorted(blocks, key=lambda name: -blocks[name]) and blocks["F"] > blocks["B"]


def test_the_counting_program_computes_as_the_optimized_one(counted, tmp_path):
    (tmp_path / "f.scl").write_text(textwrap.dedent(SOURCE).lstrip("\n"))
    fast = load_program(str(tmp_path)).function("F")
    plain = instrumented_program(str(tmp_path)).program.function("F")
    for values, n in (([1.5, 2.5, 3.5], 3), ([40.0, 50.0, 60.0], 3), ([0.01] * 3, 2)):
        assert plain(values, n) == fast(values, n)


def test_estimate_uses_the_published_and_the_assumed_times():
    assert estimate_seconds({"float": 1000}, "1516-3") == pytest.approx(64e-6)
    assert estimate_seconds({"bit": 10, "word": 10, "fixed": 10, "float": 10}, "1511-1") == \
        pytest.approx((60 + 72 + 96 + 384) * 10e-9)
    assert estimate_seconds({"sqrt": 1}, "1515-2") == pytest.approx(10 * 192e-9)
    assert [estimate_seconds({"float": 1}, c) for c in ("1511-1", "1513-1", "1515-2", "1516-3", "1518-4")] == \
        sorted((estimate_seconds({"float": 1}, c) for c in CPUS), reverse=True)
    with pytest.raises(KeyError):
        estimate_seconds({"float": 1}, "1517-9")
    with pytest.raises(KeyError):
        estimate_seconds({"flops": 1}, "1516-3")


def test_resources_of_blocks(counted):
    res = block_resources(counted.checked)
    assert res["b"].instance_bytes == 56 and res["b"].static_bytes == 24 + 4 and res["b"].temp_bytes == 24   # 52 -> 56
    assert res["top"].call_depth == 2 and res["f"].call_depth == 1
    assert res["f"].parameter_bytes == 8 + 2 + 8   # array reference, Int, LReal return value
    assert res["top"].chain_local_bytes == max(res["b"].temp_bytes, res["f"].temp_bytes + res["f"].parameter_bytes)
