"""Every shipped scenario, run in the twin with an MCAP log: the log is structurally valid, holds
one message per cycle on every per-cycle channel, matches the run's own result, and replays
bit-exactly against the ruckig package."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from twin.logging import McapRecorder, read_run
from twin.logging.channels import PER_CYCLE_TOPICS
from twin.logging.validate import validate
from twin.replay import replay
from twin.scenario import load_scenario
from twin.sim.loop import build_twin

SCENARIOS = sorted(p for p in (Path(__file__).parents[2] / "scenarios").glob("*.yaml") if not p.name.startswith("."))


@pytest.mark.parametrize("scenario", SCENARIOS, ids=[s.stem for s in SCENARIOS])
def test_scenario_log(scenario, tmp_path):
    path = tmp_path / f"{scenario.stem}.mcap"
    loaded = load_scenario(scenario)
    # an SCL program, an execution-time estimate and the bounded-cost mode need the SCL FB
    plc, bounded = loaded.scenario.plc, loaded.scenario.otg.stages_per_cycle > 0
    twin = build_twin(loaded, "scl" if plc.program is not None or plc.cpu is not None or bounded else "ruckig")
    result = twin.run([McapRecorder(path, encoding="json")], None, {"feedback": twin.scenario.otg.feedback})

    assert validate(path) == []
    run = read_run(path)
    assert run.encoding == "json"
    assert [run.counts[t] for t in PER_CYCLE_TOPICS] == [result.cycles] * 4
    assert run.closed == {"cycles": str(result.cycles), "events": str(len(result.events))}
    assert [line["message"] for line in run.logs] == [message for _, _, message in result.events]
    np.testing.assert_array_equal(run.output["new_position"], result.setpoint[:, 0, :])
    np.testing.assert_array_equal(run.output["new_jerk"], result.setpoint[:, 3, :])
    np.testing.assert_array_equal(run.output["result"], result.result)
    np.testing.assert_array_equal(run.output["recalculated"], result.recalculated)
    np.testing.assert_array_equal(run.axes["following_error"], result.following_error)
    np.testing.assert_array_equal(run.axes["effort"], result.effort)
    assert run.axis_names == result.drive_names and run.info["feedback"] == twin.scenario.otg.feedback
    assert run.attachments[scenario.name] == scenario.read_bytes()

    report = replay(run, "scl" if bounded else "ruckig", 0.0)   # a bounded run replays into the FB's mode only
    assert report.passed, [f for f in report.fields if f.first_diverging_cycle is not None]

    doctor = shutil.which("pymcap-cli")
    if doctor:  # optional second opinion (PyPI pymcap-cli); the checks above do not depend on it
        done = subprocess.run([doctor, "doctor", str(path)], capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, done.stdout + done.stderr


def test_a_run_on_the_scl_backend_replays_against_ruckig_and_itself(tmp_path):
    """The parity evidence the log exists for: the transpiled SCL's run, replayed into ruckig (logged
    as CDR, the default; the shipped scenarios above are logged as JSON)."""
    scenario = SCENARIOS[0].with_name("stage_retarget.yaml")
    path = tmp_path / "scl.mcap"
    twin = build_twin(load_scenario(scenario), "scl")
    result = twin.run([McapRecorder(path)], None, {})
    assert validate(path) == []
    run = read_run(path)
    assert run.otg_backend == "scl" and run.cycles == result.cycles and run.encoding == "cdr"
    against_ruckig = replay(run, "ruckig", 1e-9)
    assert against_ruckig.passed, [f for f in against_ruckig.fields if f.first_diverging_cycle is not None]
    assert "status" not in {f.field for f in against_ruckig.fields}  # SCL status words are not ruckig's
    against_scl = replay(run, "scl", 0.0)
    assert against_scl.passed and "status" in {f.field for f in against_scl.fields}
