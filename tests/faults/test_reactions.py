"""Injected faults in the closed loop and the reactions to them: E-stop categories on the XYZ
pick-and-place, a drive fault on one side of the dual gantry, an encoder freeze caught by the drive's
following-error window, and a scenario without faults that seats nothing."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from fault_paths import SCENARIOS

from twin.api import run_scenario
from twin.scenario import load_scenario
from twin.sim.loop import build_twin

ESTOP = SCENARIOS / "xyz_fault_estop.yaml"


def _check(result, name):
    return next(c for c in result.checks if c.name == name)


@pytest.fixture(scope="module")
def category1():
    return run_scenario(ESTOP, otg="ruckig")


@pytest.fixture(scope="module")
def category0():
    return run_scenario(ESTOP, otg="ruckig", overrides={"faults.0.estop.category": 0})


def test_category1_stops_within_the_configured_time_and_distance_without_a_limit_violated(category1):
    r = category1
    t0 = r.faults.estop[0]
    assert t0 == pytest.approx(1.2)
    speed = np.linalg.norm(r.setpoint[int(round(t0 / r.cycle_time)) - 1, 1, :2])
    assert speed > 0.9  # the E-stop came near the peak speed of the traverse (1.118 m/s)
    for name in ("stop_reaction", "stop_distance", "stop_soft_limits", "setpoint_velocity",
                 "setpoint_acceleration", "setpoint_jerk", "soft_limits", "otg_status"):
        assert _check(r, name).passed, _check(r, name)
    assert 0.05 < _check(r, "stop_reaction").value <= 0.25
    assert 0.01 < _check(r, "stop_distance").value <= 0.12
    # category 1: the torque goes off only once the controlled stop is over
    stop_end = min(r.faults.torque_off.values())
    assert stop_end - t0 > 0.05
    k = int(round(stop_end / r.cycle_time)) - 1
    assert np.abs(r.setpoint[k, 1, :]).max() < 1e-12
    assert not _check(r, "sequence").passed
    assert "E-stop category 1" in _check(r, "sequence").detail
    # the brakes close first, the torque goes off once they hold: the Z quill does not drop
    assert all(r.faults.brake[d] <= r.faults.torque_off[d] for d in r.drive_names)
    z = r.drive_names.index("z")
    assert np.abs(r.actual[k:, z] - r.actual[k, z]).max() < 2e-5  # 20 µm: the brake's slow creep only


def test_an_ss1_time_shorter_than_the_controlled_stop_takes_the_torque_off_while_the_axes_still_move(category1):
    """Safe stop 1 with a time (`monitoring.ss1_time`): safe torque off that long after the E-stop, at the cycle it runs
    out, even though the controlled stop (0.12 s here) is not over; the brakes then stop the axes."""
    ss1 = 0.05  # [s]
    r = run_scenario(ESTOP, otg="ruckig", overrides={"monitoring.ss1_time": ss1})
    t0 = r.faults.estop[0]
    assert all(0 <= t - (t0 + ss1) < r.cycle_time + 1e-9 for t in r.faults.torque_off.values()), r.faults.torque_off
    k = int(round(r.faults.torque_off["x"] / r.cycle_time)) - 1
    assert abs(r.setpoint[k, 1, 0]) > 0.1   # X was still braking under the OTG
    assert min(category1.faults.torque_off.values()) - t0 > 2 * ss1   # without the timer: after the stop
    delay = load_scenario(ESTOP).scenario.monitoring.brake_delay
    assert all(r.faults.brake[d] - r.faults.torque_off[d] == pytest.approx(delay, abs=1e-9) for d in r.drive_names)
    assert _check(r, "stop_reaction").passed


def test_category0_takes_the_torque_off_within_a_cycle_and_the_brake_holds_z_after_its_drop(category0):
    r = category0
    t0 = r.faults.estop[0]
    assert all(t - t0 <= r.cycle_time + 1e-12 for t in r.faults.torque_off.values())
    delay = load_scenario(ESTOP).scenario.monitoring.brake_delay
    assert r.faults.brake["z"] - r.faults.torque_off["z"] == pytest.approx(delay, abs=1e-9)
    z = r.drive_names.index("z")
    k0 = int(round(t0 / r.cycle_time)) - 1
    kb = int(round(r.faults.brake["z"] / r.cycle_time)) - 1
    drop = r.actual[k0, z] - r.actual[kb, z]
    # free fall of the Z slide against its friction for the brake delay: a = (m·g − F_friction) / (m + armature)
    model = mujoco.MjModel.from_xml_path(str(SCENARIOS.parent / "models" / "gantry_xyz.xml"))
    joint = model.joint("z")
    dof = int(joint.dofadr[0])
    mass = float(model.body_subtreemass[int(joint.bodyid[0])])
    a = (mass * 9.81 - model.dof_frictionloss[dof]) / (mass + model.dof_armature[dof])
    assert drop == pytest.approx(0.5 * a * delay**2, rel=0.1)
    assert _check(r, "stop_distance").passed
    held = np.abs(np.diff(r.actual[kb + 5:, z])) / r.cycle_time
    assert held.max() < 1e-3  # the brake holds the 4 kg quill (a slow creep of MuJoCo's soft friction)


def test_a_drive_fault_on_one_side_of_the_gantry_stops_the_other_side_and_the_beam_stays_square():
    r = run_scenario(SCENARIOS / "dual_fault_drive.yaml", otg="ruckig")
    f = r.faults
    assert [d for _, d, _ in f.trips] == ["y1"]
    trip = f.trips[0][0]
    assert f.reaction[0] - trip <= r.cycle_time + 1e-12
    assert f.torque_off["y2"] - f.torque_off["y1"] <= r.cycle_time + 1e-12
    assert "x" not in f.torque_off and "z" not in f.torque_off  # the other axes stop under control
    for name in ("skew", "stop_reaction", "stop_distance", "stop_soft_limits", "fault_detected[1]"):
        assert _check(r, name).passed, _check(r, name)
    k = int(round(trip / r.cycle_time))
    y1, y2 = r.drive_names.index("y1"), r.drive_names.index("y2")
    racking = np.abs(r.actual[k:, y1] - r.actual[k:, y2])
    assert racking.max() <= load_scenario(SCENARIOS / "dual_fault_drive.yaml").scenario.checks.skew.max
    assert np.abs(np.diff(r.actual[k:, y1])).max() > 1e-5  # the beam was moving when it tripped


def test_no_faults_seat_nothing():
    twin = build_twin(load_scenario(SCENARIOS / "xyz_pick_place.yaml"), "ruckig")
    diagram, _ = twin.diagram()
    assert twin.bench is None
    assert [s.name for s in diagram.systems] == ["plc", "plant", "rows"]
    seated = build_twin(load_scenario(ESTOP), "ruckig")
    names = [s.name for s in seated.diagram()[0].systems]
    assert names == ["plc", "faults", "power", "plant", "encoder_faults", "monitor", "rows"]
