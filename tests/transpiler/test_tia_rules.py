"""`scl check --tia`: the shipped SCL passes the strict TIA Portal rules; one small source per rule fails with
that rule's message at the right line; `scl bundle` writes one source that loads and behaves as scl/."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from twin.cli import main
from twin.transpiler import check_paths, load_program
from twin.transpiler.bundle import bundle
from twin.transpiler.tia_rules import RULES

REPO = Path(__file__).resolve().parents[2]
SCL = REPO / "scl"

FC_HEAD = 'FUNCTION "F" : Void\n{ S7_Optimized_Access := \'TRUE\' }\nVERSION : 0.1\n'


def _tia_errors(tmp_path, files: dict[str, str], constants: str | None = None):
    for name, text in files.items():
        (tmp_path / name).write_text(textwrap.dedent(text).lstrip("\n"))
    if constants:
        (tmp_path / "c.csv").write_text("Name,Data Type,Value,Comment\n" + constants + "\n")
    return check_paths(str(tmp_path), tia=True)


def test_every_shipped_source_passes_tia():
    sources = sorted(p for p in SCL.iterdir() if p.suffix in (".scl", ".udt", ".db"))
    assert len(sources) > 30
    errors = check_paths(str(SCL), tia=True)
    assert [e.format() for e in errors] == []


# (rule, files, (file, line) of the error); every source is otherwise valid SCL for the transpiler
BROKEN = [
    ("reserved-name", {"a.scl": FC_HEAD + "   VAR_TEMP\n      time : LReal;\n   END_VAR\nBEGIN\n"
                                "   #time := 1.0;\nEND_FUNCTION\n"}, ("a.scl", 5)),
    ("reserved-name", {"a.scl": FC_HEAD + "   VAR_TEMP\n      runtime : Bool;\n   END_VAR\nBEGIN\n"
                                "   #runtime := TRUE;\nEND_FUNCTION\n"}, ("a.scl", 5)),
    ("reserved-name", {"t.udt": 'TYPE "T"\nVERSION : 0.1\n   STRUCT\n      x : LReal;\n      Date : Int;\n'
                                "   END_STRUCT;\nEND_TYPE\n"}, ("t.udt", 5)),
    ("array-bound", {"a.scl": FC_HEAD + '   VAR_TEMP\n      x : Array[0.."N"-1] of LReal;\n   END_VAR\nBEGIN\n'
                              "   #x[0] := 1.0;\nEND_FUNCTION\n"}, ("a.scl", 5)),
    ("array-bound", {"a.scl": FC_HEAD + "   VAR_TEMP\n      x : Array[0..2 * 3] of LReal;\n   END_VAR\nBEGIN\n"
                              "   #x[0] := 1.0;\nEND_FUNCTION\n"}, ("a.scl", 5)),
    ("declaration-order", {"a.scl": FC_HEAD + "BEGIN\n   \"G\"();\nEND_FUNCTION\n\n"
                                    'FUNCTION "G" : Void\nVERSION : 0.1\nBEGIN\n   RETURN;\nEND_FUNCTION\n'},
     ("a.scl", 5)),
    ("declaration-order", {"a.scl": 'FUNCTION "F" : Void\nVERSION : 0.1\nBEGIN\n   "G"();\nEND_FUNCTION\n',
                           "b.scl": 'FUNCTION "G" : Void\nVERSION : 0.1\nBEGIN\n   "F"();\nEND_FUNCTION\n'},
     ("a.scl", 1)),
    ("header", {"a.scl": "// a comment before the block\n" + FC_HEAD + "BEGIN\n   RETURN;\nEND_FUNCTION\n"},
     ("a.scl", 1)),
    ("header", {"t.udt": 'TYPE "T"\nTITLE = A type\nVERSION : 0.1\n   STRUCT\n      x : LReal;\n'
                         "   END_STRUCT;\nEND_TYPE\n"}, ("t.udt", 2)),
    ("header", {"t.udt": 'TYPE "T"\nVERSION : 0.1\n// what it is\n   STRUCT\n      x : LReal;\n'
                         "   END_STRUCT;\nEND_TYPE\n"}, ("t.udt", 3)),
    ("header", {"a.scl": 'FUNCTION "F" : Void\nTITLE = Ruckig\'s helper\nVERSION : 0.1\nBEGIN\n   RETURN;\n'
                         "END_FUNCTION\n"}, ("a.scl", 2)),
    ("header", {"a.scl": 'FUNCTION "F" : Void\nVERSION : 0.1\nTITLE = late\nBEGIN\n   RETURN;\nEND_FUNCTION\n'},
     ("a.scl", 3)),
    ("constant-db", {"d.db": 'DATA_BLOCK "K"\nVERSION : 0.1\n   VAR\n      ONE : Int := 1;\n   END_VAR\n'
                             "BEGIN\nEND_DATA_BLOCK\n",
                     "a.scl": FC_HEAD + "   VAR_TEMP\n      i : Int;\n   END_VAR\nBEGIN\n"
                                        '   #i := "K".ONE;\nEND_FUNCTION\n'}, ("d.db", 1)),
    ("constant-db", {"d.db": 'DATA_BLOCK "K"\nVERSION : 0.1\nREAD_ONLY\n   VAR\n      ONE : Int := 1;\n'
                             "   END_VAR\nBEGIN\nEND_DATA_BLOCK\n",
                     "a.scl": FC_HEAD + 'BEGIN\n   "K".ONE := 2;\nEND_FUNCTION\n'}, ("a.scl", 5)),
    ("constant-start-value", {"t.udt": 'TYPE "T"\nVERSION : 0.1\n   STRUCT\n'
                                       '      on : Array[0.."N"] of Bool := [TRUE, TRUE, TRUE];\n'
                                       "   END_STRUCT;\nEND_TYPE\n"}, ("t.udt", 4)),
    ("literal-range", {"a.scl": FC_HEAD + "   VAR_TEMP\n      r : Real;\n   END_VAR\nBEGIN\n"
                                "   #r := 1.0E39;\nEND_FUNCTION\n"}, ("a.scl", 8)),
    ("literal-range", {"a.scl": FC_HEAD + "   VAR_TEMP\n      x : LReal;\n   END_VAR\nBEGIN\n"
                                "   #x := 1.0E-310;\nEND_FUNCTION\n"}, ("a.scl", 8)),
]


@pytest.mark.parametrize("rule,files,where", BROKEN, ids=[f"{b[0]}-{i}" for i, b in enumerate(BROKEN)])
def test_a_source_breaking_one_rule_fails_with_it(tmp_path, rule, files, where):
    assert check_paths(*(_write(tmp_path, files)), tia=False) == []   # valid for the transpiler
    errors = _tia_errors(tmp_path, files, "N,Int,2,")
    assert [(e.rule, Path(e.path).name, e.line) for e in errors] == [(rule, *where)]
    assert errors[0].format().startswith(f"{tmp_path / where[0]}:{where[1]}:") and RULES[rule]


def _write(tmp_path, files):
    for name, text in files.items():
        (tmp_path / name).write_text(textwrap.dedent(text).lstrip("\n"))
    (tmp_path / "c.csv").write_text("Name,Data Type,Value,Comment\nN,Int,2,\n")
    return [str(tmp_path)]


def test_limits_of_the_documented_ranges_pass(tmp_path):
    files = {"a.scl": FC_HEAD + "   VAR_TEMP\n      x : LReal;\n      r : Real;\n      i : Int;\n"
                                "      y : Array[-1..\"N\"] of Int;\n   END_VAR\nBEGIN\n"
                                "   #x := 1.7976931348623157E308;\n   #x := -2.2250738585072014E-308;\n"
                                "   #r := 3.4028234E38;\n   #y[-1] := 0;\nEND_FUNCTION\n"}
    assert _tia_errors(tmp_path, files, "N,Int,2,") == []


def test_cli_check_tia_reports_the_rule_and_exits_1(tmp_path):
    files = BROKEN[0][1]
    _write(tmp_path, files)
    run = subprocess.run([sys.executable, "-m", "twin.cli", "scl", "check", "--tia", str(tmp_path)],
                         capture_output=True, text=True, cwd=REPO)
    assert run.returncode == 1 and "a.scl:5:7: TIA rule reserved-name: 'time' is reserved" in run.stderr
    plain = subprocess.run([sys.executable, "-m", "twin.cli", "scl", "check", str(tmp_path)],
                           capture_output=True, text=True, cwd=REPO)
    assert plain.returncode == 0


@pytest.mark.slow
def test_bundle_orders_types_then_callees_and_behaves_as_the_sources(tmp_path):
    text, names = bundle(str(SCL))
    position = {n.lower(): i for i, n in enumerate(names)}
    product = [str(f) for f in sorted(SCL.iterdir()) if f.is_file()]
    program = load_program(*product)
    assert sorted(position) == sorted(n.lower() for n in [*program.blocks, *program._c.udts, *program._c.dbs])
    assert "ruckigbench" not in position and "RuckigBench" in bundle(str(SCL), bench=True)[1]
    types = [n for n in names if n.startswith("type")]
    assert len(types) == len(program._c.udts) and names[:len(types)] == types   # the UDTs first
    assert position["ruckigcalculate"] < position["ruckigotg"]   # the --tia check below checks every pair
    out = tmp_path / "Ruckig.scl"
    out.write_text(text)
    assert check_paths(str(out), str(SCL / "RuckigUserConstants.csv"), tia=True) == []
    bundled = load_program(str(out), str(SCL / "RuckigUserConstants.csv"))
    results = []
    for prog in (program, bundled):
        fb = prog.instance("RuckigOtg")
        fb.input.nDofs = 2
        for d in range(2):
            fb.input.targetPosition[d] = 1.0 + d
            fb.input.maxVelocity[d] = fb.input.maxAcceleration[d] = fb.input.maxJerk[d] = 1.0
        trace = []
        for _ in range(50):
            fb(enable=True, cycleTime=0.01)
            trace.append((fb.output.newPosition[0], fb.output.newPosition[1], int(fb.status)))
        results.append(trace)
    assert results[0] == results[1] and results[0][-1][0] > 0.0


def test_cli_bundle_writes_nothing_for_a_broken_source(tmp_path, capsys):
    _write(tmp_path, BROKEN[0][1])
    out = tmp_path / "out.scl"
    assert main(["scl", "bundle", str(tmp_path), "-o", str(out)]) == 1
    assert "TIA rule reserved-name" in capsys.readouterr().err and not out.exists()
