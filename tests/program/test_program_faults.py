"""Faults with the user's SCL program in the loop: an E-stop fault reaches the program's `estop`
input and a drive trip its `driveReady` input, and the program's own interlock stops the machine
(ExPickPlace: a jerk-limited stop to standstill, then hold); the drives' safety reactions (torque
off) come from the fault systems, as with the YAML sequence."""

from __future__ import annotations

import numpy as np
import pytest
from program_cases import SCENARIOS

import twin

PROGRAM = SCENARIOS / "xyz_pick_place_scl_program.yaml"
AT = 1.2  # [s] during the traverse


def _run(fault: dict, **checks):
    return twin.run_scenario(PROGRAM, otg="scl", overrides={"faults": [{"at": AT, **fault}], **checks})


def _stops_by_itself(r) -> float:
    """When the program's setpoints come to rest after the fault [s] (no motion left after it)."""
    speed = np.abs(r.setpoint[:, 1, :]).max(axis=1)
    after = np.flatnonzero(r.time > AT)
    moving = after[speed[after] > 1e-9]
    return float(r.time[moving[-1]]) if moving.size else AT


@pytest.mark.parametrize("category", [1, 2])
def test_an_estop_fault_reaches_the_program_and_its_stop_passes_the_stop_check(category):
    r = _run({"estop": {"category": category}}, **{"checks.stop_reaction": {"time": 0.25, "distance": 0.12}})
    (stop,) = [c for c in r.checks if c.name == "stop_reaction"]
    assert stop.passed, stop.detail
    assert AT < _stops_by_itself(r) < AT + 0.25
    assert np.abs(r.setpoint[-1, 1, :]).max() < 1e-9  # at rest (the OTG leaves ~1e-15 m/s)
    assert any("E-stop" in m for _, _, m in r.events)


def test_a_drive_trip_is_a_drive_fault_the_program_reacts_to():
    r = _run({"drive_fault": {"drive": "y"}})
    assert any("drive y" in m and "trip" in m for _, _, m in r.events)
    stopped = _stops_by_itself(r)
    assert AT < stopped < AT + 0.25  # driveReady[y] FALSE: the program's interlock stops every axis
    untouched = twin.run_scenario(PROGRAM, otg="scl")
    assert not np.array_equal(r.setpoint, untouched.setpoint)


def test_a_program_fault_needs_a_time_and_an_estop_input():
    with pytest.raises(twin.ScenarioError, match="not at a sequence step"):
        twin.load_scenario(PROGRAM, {"faults": [{"at_step": 2, "estop": {"category": 1}}]})
    with pytest.raises(twin.ScenarioError, match="map an FB input to input.estop"):
        twin.load_scenario(PROGRAM, {"faults": [{"at": 1.0, "estop": {"category": 1}}], "plc.io.inputs.estop": "input.part_present",
                                     "plc.inputs": [{"at": 0.0, "set": {"part_present": True}}]})


def _torque_off_times(r) -> dict[str, float]:
    """The time [s] each drive's torque went off, from the run's events."""
    out: dict[str, float] = {}
    for t, _, m in r.events:
        if m.startswith("drive ") and m.endswith(": torque off"):
            out.setdefault(m.split()[1].rstrip(":"), t)
    return out


def test_a_category_1_estop_with_an_ss1_time_takes_the_torque_off_after_it_whatever_the_program_does():
    """ExPickPlace requests no brake: without an SS1 timer its category 1 stop keeps the torque on (as category 2);
    with `monitoring.ss1_time` the safety function takes it off that long after the E-stop, at the cycle it runs out,
    and the holding brakes close `brake_delay` later; the program's own stop was done by then."""
    kept = _run({"estop": {"category": 1}})
    assert _torque_off_times(kept) == {}
    ss1 = 0.3  # [s]
    r = _run({"estop": {"category": 1}}, **{"monitoring.ss1_time": ss1})
    off = _torque_off_times(r)
    drives = {m.split()[1].rstrip(":") for _, _, m in kept.events if m.startswith("drive ")} | set(off)
    assert off and set(off) == drives
    cycle = float(r.time[1] - r.time[0])
    first_estop = min(t for t, _, m in r.events if "E-stop" in m)
    assert all(first_estop + ss1 - 1e-9 <= t < first_estop + ss1 + cycle + 1e-9 for t in off.values()), off
    assert any(m.startswith("safety: SS1 time 0.3 s over") for _, _, m in r.events)
    assert _stops_by_itself(r) < min(off.values())
    # until the timer ran out the run is the one without it
    before = r.time < min(off.values())
    assert np.array_equal(r.setpoint[before], kept.setpoint[before])
