"""twin.otg.params: `SclRuckig.input` / `output` behave as ruckig's InputParameter / OutputParameter (the same
values read back, values not aliases), write the FB's own input with its conventions, and an update through
them gives what the slow path over a `ruckig.InputParameter` gives, on both transpiler backends."""

import math
import random
import struct

import pytest
import ruckig

from twin.otg import OutputParameter, SclRuckig
from twin.otg.backends import make_otg
from twin.otg.contract import INPUT_FIELDS, input_to_dict
from twin.otg.groups import GroupedOtg
from twin.otg.params import LengthError

INF = math.inf
DT = 0.001
BACKENDS = ("python", "c")
SYNCS = list(ruckig.Synchronization.__members__.values())
INTERFACES = list(ruckig.ControlInterface.__members__.values())


@pytest.fixture(scope="module", params=BACKENDS)
def backend(request):
    return request.param


def random_fields(rng: random.Random, n: int) -> dict:
    """Every input field, as a caller may set it: infinities, None, ints for floats, enum members."""
    def vector(scale=4.0):
        return [rng.choice([rng.gauss(0.0, scale), float(rng.randint(-3, 3)), rng.randint(-3, 3)]) for _ in range(n)]

    def limits(unlimited):
        return [rng.choice([rng.uniform(0.5, 5.0), rng.randint(1, 4), unlimited]) for _ in range(n)]

    window = rng.random() < 0.5
    return {
        "current_position": vector(), "current_velocity": vector(0.5), "current_acceleration": vector(0.5),
        "target_position": vector(), "target_velocity": vector(0.3), "target_acceleration": vector(0.2),
        "max_velocity": [rng.uniform(0.5, 5.0) for _ in range(n)],
        "max_acceleration": limits(INF), "max_jerk": limits(INF),
        "min_position": [rng.choice([-INF, rng.uniform(-20.0, -10.0)]) for _ in range(n)] if window else [-INF] * n,
        "max_position": [rng.choice([INF, rng.uniform(10.0, 20.0)]) for _ in range(n)] if window else [INF] * n,
        "min_velocity": rng.choice([None, [-rng.uniform(0.5, 5.0) for _ in range(n)]]),
        "min_acceleration": rng.choice([None, [-x if x != INF else -INF for x in limits(INF)]]),
        "control_interface": rng.choice(INTERFACES),
        "synchronization": rng.choice(SYNCS),
        "duration_discretization": rng.choice(list(ruckig.DurationDiscretization.__members__.values())),
        "per_dof_control_interface": rng.choice([None, [rng.choice(INTERFACES) for _ in range(n)]]),
        "per_dof_synchronization": rng.choice([None, [rng.choice(SYNCS) for _ in range(n)]]),
        "enabled": [rng.random() < 0.8 for _ in range(n)],
        "minimum_duration": rng.choice([None, rng.uniform(0.0, 3.0), -1.0]),
    }


def test_every_field_reads_back_what_ruckig_reads_back(backend):
    rng = random.Random(17)
    for n in (1, 3, 4):
        otg = SclRuckig(n, DT, backend=backend)
        assert input_to_dict(otg.input) == input_to_dict(ruckig.InputParameter(n))   # the same defaults
        for _ in range(40):
            reference = ruckig.InputParameter(n)
            for name, value in random_fields(rng, n).items():
                setattr(reference, name, value)
                setattr(otg.input, name, value)
            assert input_to_dict(otg.input) == input_to_dict(reference)
            for name in INPUT_FIELDS:   # the same types too (floats, bools, enum members, None)
                assert repr(getattr(otg.input, name)) == repr(getattr(reference, name)), name
            assert input_to_dict(otg.input.to_ruckig()) == input_to_dict(reference)


def test_fields_are_written_into_the_fb_with_its_conventions(backend):
    otg = SclRuckig(2, DT, backend=backend)
    inp, raw = otg.input, otg.fb.raw.input
    inp.max_acceleration, inp.max_jerk = [2.0, INF], [INF, INF]
    inp.min_acceleration = [-INF, -3.0]
    inp.minimum_duration = None
    inp.enabled = [True, False]
    inp.synchronization = ruckig.Synchronization.No
    inp.per_dof_control_interface = [ruckig.ControlInterface.Velocity, ruckig.ControlInterface.Position]
    assert list(raw.maxAcceleration[0:2]) == [2.0, 0.0] and list(raw.maxJerk[0:2]) == [0.0, 0.0]
    assert raw.useMinAcceleration and list(raw.minAcceleration[0:2]) == [0.0, -3.0]
    assert raw.minimumDuration == -1.0 and list(raw.disabled[0:2]) == [False, True]
    assert raw.synchronization == 3 and raw.usePerDofControlInterface and list(raw.perDofControlInterface[0:2]) == [1, 0]
    assert not raw.usePositionLimits
    inp.max_position = [INF, 5.0]   # one finite side switches the window on, the open sides at ±LREAL_MAX
    assert raw.usePositionLimits
    assert list(raw.minPosition[0:2]) == [-1.7976931348623157e308] * 2
    assert list(raw.maxPosition[0:2]) == [1.7976931348623157e308, 5.0]
    inp.max_position = [INF, INF]
    assert not raw.usePositionLimits
    inp.min_acceleration, inp.per_dof_control_interface = None, None
    assert not raw.useMinAcceleration and not raw.usePerDofControlInterface


def test_lists_read_are_values_not_views(backend):
    otg = SclRuckig(2, DT, backend=backend)
    inp, out = otg.input, otg.output
    given = [1.0, 2.0]
    inp.target_position, inp.max_velocity, inp.max_acceleration, inp.max_jerk = given, [1.0] * 2, [1.0] * 2, [1.0] * 2
    given[0] = 99.0
    assert inp.target_position == [1.0, 2.0]
    inp.max_acceleration[0] = 7.0
    assert inp.max_acceleration == [1.0, 1.0]
    otg.update(inp, out)
    position, time = out.new_position, out.time
    out.pass_to_input(inp)
    otg.update(inp, out)
    assert position != out.new_position and time < out.time   # the output moved on, the list did not
    assert out.new_position is not out.new_position


def test_bad_values_are_named_errors(backend):
    inp = SclRuckig(2, DT, backend=backend).input
    with pytest.raises(LengthError, match="target_position"):
        inp.target_position = [1.0]
    with pytest.raises(LengthError, match="max_jerk"):
        inp.max_jerk = [1.0, 2.0, 3.0]
    with pytest.raises(LengthError, match="current_velocity"):
        inp.current_velocity = ["a", 1.0]
    with pytest.raises(LengthError, match="current_acceleration"):
        inp.current_acceleration = 1.0
    with pytest.raises(LengthError, match="enabled"):
        inp.enabled = [True]
    with pytest.raises(ValueError, match="synchronization"):
        inp.synchronization = 9
    assert inp.target_position == [0.0, 0.0]


def _outputs(out) -> tuple:
    """Every output field, reals as bit patterns."""
    traj = out.trajectory
    vectors = (out.new_position + out.new_velocity + out.new_acceleration + out.new_jerk
               + traj.independent_min_durations + traj.position_min + traj.position_max)
    return (tuple(struct.pack("<d", x) for x in vectors + [out.time, traj.duration]), out.new_calculation,
            out.recalculation_count, out.status)


def test_update_through_its_own_input_and_output_is_the_slow_path(backend):
    """A random walk of inputs (replans, errors and the stop after them, disabled axes, a disable call): the
    FB's own input and output give, cycle by cycle, what a ruckig.InputParameter and an OutputParameter give."""
    rng = random.Random(5)
    n = 3
    fast, slow = SclRuckig(n, DT, backend=backend), SclRuckig(n, DT, backend=backend)
    reference, out = ruckig.InputParameter(n), OutputParameter(n)
    statuses = set()
    for cycle in range(1500):
        if cycle % 150 == 0:
            fields = random_fields(rng, n)
            fields["max_velocity"] = [rng.uniform(0.5, 3.0) for _ in range(n)]
            if cycle:   # keep the state the FB reached
                for name in ("current_position", "current_velocity", "current_acceleration"):
                    del fields[name]
            for name, value in fields.items():
                setattr(fast.input, name, value)
                setattr(reference, name, value)
        if cycle == 1000:
            fast.disable()
            slow.disable()
        if cycle == 1100:
            fast.reset()
            slow.reset()
        results = fast.update(fast.input, fast.output), slow.update(reference, out)
        assert results[0] == results[1]
        assert _outputs(fast.output) == _outputs(out), cycle
        statuses.add(out.status)
        assert input_to_dict(slow.input) == input_to_dict(reference)   # the slow path copied it in
        fast.output.pass_to_input(fast.input)
        out.pass_to_input(reference)
        assert input_to_dict(fast.input) == input_to_dict(reference)
    assert len(statuses) > 2   # working, done and errors


def test_pass_to_input_copies_the_dofs_in_use_only(backend):
    otg = SclRuckig(2, DT, backend=backend)
    inp, raw = otg.input, otg.fb.raw
    inp.target_position, inp.max_velocity, inp.max_acceleration, inp.max_jerk = [1.0, 2.0], [1.0] * 2, [1.0] * 2, [1.0] * 2
    otg.update(inp, otg.output)
    raw.output.newPosition[2] = 42.0   # beyond the DoFs in use: stays where it is
    otg.output.pass_to_input(inp)
    assert inp.current_position == otg.output.new_position and inp.current_velocity == otg.output.new_velocity
    assert inp.current_acceleration == otg.output.new_acceleration != [0.0, 0.0]
    assert raw.input.currentPosition[2] == 0.0
    other = ruckig.InputParameter(2)   # any other input: through its attributes
    otg.output.pass_to_input(other)
    assert other.current_acceleration == otg.output.new_acceleration


@pytest.mark.parametrize("name", ["scl", "scl-c", "ruckig"])
def test_grouped_input_writes_each_groups_slice_and_reads_them_merged(name):
    groups = [[0, 2], [1]]
    otg = GroupedOtg(name, 3, [(g, make_otg(name, len(g), DT)) for g in groups])
    inp = otg.input
    inp.target_position = [1.0, 2.0, 3.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [1.0] * 3, [1.0] * 3, [1.0] * 3
    inp.min_velocity = [-1.0, -2.0, -3.0]
    inp.synchronization = ruckig.Synchronization.Phase
    first, second = (otg.input for _, otg in otg.groups)
    assert first.target_position == [1.0, 3.0] and second.target_position == [2.0]
    assert second.min_velocity == [-2.0] and second.synchronization == ruckig.Synchronization.Phase
    assert inp.target_position == [1.0, 2.0, 3.0] and inp.min_velocity == [-1.0, -2.0, -3.0]
    inp.min_velocity = None
    assert inp.min_velocity is None and first.min_velocity is None
    for _ in range(3):
        otg.update()
        otg.output.pass_to_input(inp)
    assert inp.current_position == otg.output.new_position
    assert inp.current_velocity == otg.output.new_velocity != [0.0] * 3
    with pytest.raises(ValueError, match="target_velocity"):
        inp.target_velocity = [0.0, 0.0]
