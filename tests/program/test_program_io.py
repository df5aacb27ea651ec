"""The PLC-program component's signals: digital inputs from the timeline, digital outputs per cycle in
the RunResult and the summary, the drive enable command and its feedback, the cycle time, the end
when the program reports done."""

from __future__ import annotations

import json

import numpy as np
import pytest

import twin


@pytest.fixture(scope="module")
def probe(cases):
    return cases()


@pytest.fixture(scope="module")
def run(probe):
    return twin.run_scenario(probe)


def test_digital_inputs_reach_the_program_and_outputs_are_recorded_per_cycle(run):
    r = run
    # the button is TRUE in the cycles starting at 10 ms .. 18 ms (2 ms cycle): calls 5..9
    lamp = np.zeros(r.cycles, dtype=bool)
    lamp[5:10] = True
    np.testing.assert_array_equal(r.digital_outputs["lamp"], lamp)
    summary = r.summary()
    assert summary["digital_outputs"][0] == {
        "name": "lamp", "final": False,
        "changes": [{"time": r.time[5], "value": True}, {"time": r.time[10], "value": False}]}


def test_the_digital_io_is_an_mcap_channel_at_each_change(probe, tmp_path):
    """`/plc/io` carries every digital input and output by name, at the end of the first cycle and of each
    cycle in which one changed, with the values of that cycle; the log validates."""
    from twin.logging.layout import write_for_log
    from twin.logging.reader import read_run
    from twin.logging.validate import validate

    path = tmp_path / "probe.mcap"
    r = twin.run_scenario(probe, mcap=path)
    assert validate(path) == []
    messages = read_run(path).io
    cycles = [int(round((m["timestamp"]["sec"] - 946684800 + m["timestamp"]["nsec"] * 1e-9) / r.cycle_time)) - 1
              for m in messages]
    names = list(r.digital_outputs)
    for k, m in zip(cycles, messages):
        assert m["outputs"] == {n: bool(r.digital_outputs[n][k]) for n in names}
    assert set(messages[0]["inputs"]) == {"button", "overrun"} and cycles[0] == 0
    # the button: TRUE in the cycles starting at 10 .. 18 ms (calls 5 .. 9); the lamp echoes it in the same cycle
    button = [(k, m["inputs"]["button"]) for k, m in zip(cycles, messages)]
    assert [(k, b) for (k, b), (_, before) in zip(button[1:], button) if b != before] == [(5, True), (10, False)]
    every_change = [k for k in range(1, r.cycles) if any(r.digital_outputs[n][k] != r.digital_outputs[n][k - 1]
                                                         for n in names)]
    assert set(every_change) <= set(cycles)
    states = [(m["inputs"], m["outputs"]) for m in messages]
    assert all(a != b for a, b in zip(states, states[1:]))   # a message is a change
    layout_path = tmp_path / "probe.layout.json"
    write_for_log(path, layout_path)
    panel = json.loads(layout_path.read_text())["configById"]["StateTransitions!io"]
    assert [p["value"] for p in panel["paths"]] == [f"/plc/io.inputs.{n}" for n in ("button", "overrun")] + [
        f"/plc/io.outputs.{n}" for n in names]


def test_the_enable_command_comes_back_as_drive_enabled_one_cycle_later(run):
    r = run
    seen = r.digital_outputs["enabled_seen"]
    # commanded in call index 2 (the third call), read back by the program in the next cycle
    assert not seen[:3].any() and seen[3:].all()


def test_the_cycle_time_signal_is_the_scenarios(run, probe):
    assert run.digital_outputs["long_cycle"].all()  # 2 ms > 1 ms
    assert not twin.run_scenario(probe, overrides={"cycle_time": 0.001}).digital_outputs["long_cycle"].any()


def test_the_run_ends_when_the_program_reports_done_plus_hold(run, probe):
    assert run.cycles == 39  # done in the 40th call, hold 0: that cycle is not recorded
    r = twin.run_scenario(probe, overrides={"hold": 0.01})
    assert r.cycles == 39 + 5 and r.sequence_complete and r.passed
    assert ("info", "program TpProbe done") in [(lvl, m) for _, lvl, m in r.events]


def test_the_setpoint_is_what_the_program_writes(run):
    r = run
    np.testing.assert_array_equal(r.setpoint[:, 0, 0][1:], r.measured[:-1, 0])  # p := last encoder reading
    assert not r.setpoint[:, 1:3].any()
