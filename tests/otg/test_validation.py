"""Validation status codes of "RuckigValidate" / "RuckigOtg": one code per cause, and the causes Ruckig
rejects are rejected by the `ruckig` package too."""

from __future__ import annotations

import math

import pytest
import ruckig
from otg_helpers import program, set_move, status_codes

NAN = math.nan
INF = math.inf


def _set(inp, field, value, index=0):
    target = getattr(inp, field)
    if isinstance(value, (int, float, bool)) and not hasattr(target, "__setitem__"):
        setattr(inp, field, value)
    else:
        target[index] = value


# (status name, changes to a valid 1-DoF move, the same input for ruckig or None when ruckig accepts it)
CASES = [
    ("CYCLE_TIME_INVALID", {"cycleTime": 0.0}, None),
    ("CYCLE_TIME_INVALID", {"cycleTime": -0.001}, None),
    ("CYCLE_TIME_INVALID", {"cycleTime": NAN}, None),
    ("CYCLE_TIME_INVALID", {"cycleTime": INF}, None),
    ("NDOFS_INVALID", {"nDofs": 0}, None),
    ("NDOFS_INVALID", {"nDofs": 5}, None),
    ("CURRENT_POSITION_INVALID", {"currentPosition": NAN}, {"current_position": [NAN]}),
    ("CURRENT_POSITION_INVALID", {"currentPosition": INF}, None),
    ("CURRENT_VELOCITY_INVALID", {"currentVelocity": NAN}, {"current_velocity": [NAN]}),
    ("CURRENT_ACCELERATION_INVALID", {"currentAcceleration": -INF}, None),
    ("CURRENT_ACCELERATION_INVALID", {"currentAcceleration": NAN}, {"current_acceleration": [NAN]}),
    ("TARGET_POSITION_INVALID", {"targetPosition": NAN}, {"target_position": [NAN]}),
    ("TARGET_VELOCITY_INVALID", {"targetVelocity": NAN}, {"target_velocity": [NAN]}),
    ("TARGET_ACCELERATION_INVALID", {"targetAcceleration": NAN}, {"target_acceleration": [NAN]}),
    ("MAX_VELOCITY_INVALID", {"maxVelocity": -1.0}, {"max_velocity": [-1.0]}),
    ("MAX_VELOCITY_INVALID", {"maxVelocity": NAN}, {"max_velocity": [NAN]}),
    ("MAX_VELOCITY_INVALID", {"maxVelocity": INF}, None),
    ("MAX_ACCELERATION_INVALID", {"maxAcceleration": -1.0}, {"max_acceleration": [-1.0]}),
    ("MAX_ACCELERATION_INVALID", {"maxAcceleration": INF}, None),
    ("MAX_JERK_INVALID", {"maxJerk": -1.0}, {"max_jerk": [-1.0]}),
    ("MAX_JERK_INVALID", {"maxJerk": NAN}, {"max_jerk": [NAN]}),
    ("MIN_VELOCITY_INVALID", {"useMinVelocity": True, "minVelocity": 0.5}, {"min_velocity": [0.5]}),
    ("MIN_ACCELERATION_INVALID", {"useMinAcceleration": True, "minAcceleration": 0.5}, {"min_acceleration": [0.5]}),
    ("TARGET_VELOCITY_ABOVE_MAX", {"targetVelocity": 1.5}, {"target_velocity": [1.5]}),
    ("TARGET_VELOCITY_BELOW_MIN", {"targetVelocity": -1.5}, {"target_velocity": [-1.5]}),
    ("TARGET_ACCELERATION_ABOVE_MAX", {"targetAcceleration": 1.5}, {"target_acceleration": [1.5]}),
    ("TARGET_ACCELERATION_BELOW_MIN", {"targetAcceleration": -1.5}, {"target_acceleration": [-1.5]}),
    ("TARGET_VELOCITY_WILL_EXCEED_MAX", {"targetVelocity": 0.9, "targetAcceleration": -1.0},
     {"target_velocity": [0.9], "target_acceleration": [-1.0]}),
    ("TARGET_VELOCITY_WILL_UNDERCUT_MIN", {"targetVelocity": -0.9, "targetAcceleration": 1.0},
     {"target_velocity": [-0.9], "target_acceleration": [1.0]}),
    ("MINIMUM_DURATION_INVALID", {"minimumDuration": NAN}, None),
    ("MINIMUM_DURATION_INVALID", {"minimumDuration": INF}, None),
    ("CONTROL_INTERFACE_UNKNOWN", {"controlInterface": 2}, None),
    ("PER_DOF_CONTROL_INTERFACE_UNKNOWN", {"usePerDofControlInterface": True, "perDofControlInterface": -1}, None),
    ("SYNCHRONIZATION_UNKNOWN", {"synchronization": 4}, None),
    ("PER_DOF_SYNCHRONIZATION_UNKNOWN", {"usePerDofSynchronization": True, "perDofSynchronization": 7}, None),
    ("DURATION_DISCRETIZATION_UNKNOWN", {"durationDiscretization": 2}, None),
    ("CURRENT_STATE_TOLERANCE_INVALID", {"currentStateTolerance": -1e-3}, None),
    ("CURRENT_STATE_TOLERANCE_INVALID", {"currentStateTolerance": NAN}, None),
    ("POSITION_LIMITS_INVALID", {"usePositionLimits": True, "minPosition": 1.0, "maxPosition": -1.0}, None),
    ("ACCELERATION_NOT_LIMITED_JERK_LIMITED", {"maxAcceleration": 0.0}, None),
    ("MIN_ACCELERATION_CONFLICT", {"useMinAcceleration": True, "minAcceleration": 0.0}, None),
    ("MIN_ACCELERATION_CONFLICT", {"maxAcceleration": 0.0, "maxJerk": 0.0, "useMinAcceleration": True,
                                   "minAcceleration": -1.0}, None),
    ("VELOCITY_ACCELERATION_NOT_LIMITED", {"controlInterface": 1, "maxAcceleration": 0.0, "maxJerk": 0.0}, None),
]


def _valid_input():
    inp = program().new("typeRuckigInput")
    set_move(inp)
    for i in range(1, 4):  # valid further DoFs
        set_move_dof(inp, i)
    return inp


def set_move_dof(inp, i):
    inp.maxVelocity[i] = inp.maxAcceleration[i] = inp.maxJerk[i] = 1.0
    inp.targetPosition[i] = 1.0


def _validate(changes: dict) -> int:
    inp = _valid_input()
    cycle_time = changes.get("cycleTime", 0.001)
    for field, value in changes.items():
        if field != "cycleTime":
            _set(inp, field, value)
    return int(program().call("RuckigValidate", input=inp, cycleTime=cycle_time)["RET_VAL"])


def test_valid_input_passes():
    assert _validate({}) == status_codes()["DONE"]


def test_several_dofs_with_time_synchronization_pass():
    assert _validate({"nDofs": 4}) == status_codes()["DONE"]
    assert _validate({"nDofs": 1, "synchronization": 2}) == status_codes()["DONE"]


@pytest.mark.parametrize("changes", [
    {"nDofs": 3, "synchronization": 2}, {"controlInterface": 1}, {"disabled": True}, {"durationDiscretization": 1},
    {"maxJerk": 0.0}, {"maxJerk": 0.0, "maxAcceleration": 0.0},
    {"maxJerk": 0.0, "maxAcceleration": 0.0, "useMinAcceleration": True, "minAcceleration": 0.0},
    {"maxJerk": 0.0, "targetVelocity": 0.9, "targetAcceleration": -1.0},  # no jerk limit: no "will exceed"
    {"controlInterface": 1, "targetVelocity": 5.0},  # the velocity interface has no velocity limit, as Ruckig
], ids=str)
def test_issue4_features_pass(changes):
    assert _validate(changes) == status_codes()["DONE"]


@pytest.mark.parametrize("name,changes,ruckig_changes", CASES, ids=[f"{c[0]}-{i}" for i, c in enumerate(CASES)])
def test_status_code(name, changes, ruckig_changes):
    assert _validate(changes) == status_codes()[name]
    if ruckig_changes is not None:
        inp = ruckig.InputParameter(1)
        inp.current_position, inp.target_position = [0.0], [1.0]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [1.0], [1.0], [1.0]
        for field, value in ruckig_changes.items():
            setattr(inp, field, value)
        with pytest.raises(ruckig.RuckigError):
            ruckig.Ruckig(1, 0.001).calculate(inp, ruckig.Trajectory(1))


def test_codes_are_distinct_and_da014_style():
    codes = status_codes()
    assert len(set(codes.values())) == len(codes)
    for name, code in codes.items():
        assert code in (0x0000, 0x7000, 0x7001) or code & 0xFF00 in (0x8200, 0x8600), name


def test_every_parameter_error_is_tested():
    tested = {name for name, _, _ in CASES}
    parameter_errors = {name for name, code in status_codes().items() if code & 0xFF00 == 0x8200}
    assert parameter_errors == tested
