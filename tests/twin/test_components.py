"""Interpolators, encoders and the servo-to-pid mapping, each against its defining property."""

import math

import numpy as np
import pytest

from twin.plant.drives import Interpolator, ServoGains
from twin.plant.encoders import Encoders


def test_cubic_hermite_reproduces_a_cubic_and_its_derivative():
    T, N = 0.004, 8
    poly = lambda t: 0.3 + 0.5 * t - 20 * t**2 + 900 * t**3  # noqa: E731
    dpoly = lambda t: 0.5 - 40 * t + 2700 * t**2  # noqa: E731
    interp = Interpolator("cubic", N, T, [0], 1)
    interp.reset([poly(0)], [dpoly(0)], [0.0])
    interp.next_cycle([poly(T)], [dpoly(T)], [0.0])
    table = interp.table()
    for i in range(N):
        t = i / N * T
        assert table[i, 0] == pytest.approx(poly(t), abs=1e-14)
        assert table[i, 1] == pytest.approx(dpoly(t), abs=1e-12)


def test_linear_interpolation_starts_at_the_previous_setpoint():
    interp = Interpolator("linear", 4, 0.002, [0, 1], 2)
    interp.reset([0.0, 1.0], [0.0, 0.0], [0.0, 0.0])
    interp.next_cycle([0.4, 1.0], [2.0, 0.0], [8.0, 0.0])
    table = interp.table()  # steps at 0, ¼, ½, ¾ of the cycle
    assert table[:, 0].tolist() == pytest.approx([0.0, 0.1, 0.2, 0.3])
    assert table[:, 2].tolist() == pytest.approx([0.0, 0.5, 1.0, 1.5])
    assert table[:, 4].tolist() == pytest.approx([0.0, 2.0, 4.0, 6.0])
    assert table[:, 1].tolist() == [1.0] * 4  # the second drive holds
    interp.next_cycle([0.4, 1.0], [0.0, 0.0], [0.0, 0.0])
    assert interp.table()[0, 0] == 0.4  # the next cycle starts where this one ends


def test_interpolator_maps_one_axis_to_two_drives():
    interp = Interpolator("cubic", 2, 0.001, [0, 1, 1], 2)  # drives: x, y1, y2
    interp.reset([0.1, 0.5], [0.0, 0.0], [0.0, 0.0])
    interp.next_cycle([0.1, 0.6], [0.0, 0.0], [0.0, 0.0])
    table = interp.table()
    assert table.shape == (2, 9)
    assert table[1, 1] == table[1, 2] and 0.5 < table[1, 1] < 0.6  # y1 and y2 follow y
    assert table[1, 0] == pytest.approx(0.1)


def test_encoder_latency_and_quantisation():
    enc = Encoders([0], [1], [1e-3], [2])
    sensors = np.array([0.0, 0.0])
    enc.prime(sensors)
    seen = []
    for k in range(1, 6):
        sensors[:] = [0.0101 * k, float(k)]
        enc.sample(sensors)
        positions, velocities = enc.read()
        seen.append((positions[0], velocities[0]))
    # two steps late; positions rounded to whole millimetres
    assert seen[0] == (0.0, 0.0) and seen[1] == (0.0, 0.0)
    assert seen[2] == (pytest.approx(0.010), 1.0)
    assert seen[4] == (pytest.approx(0.030), 3.0)


@pytest.mark.parametrize("positions, velocities", [([0, 3, 6], [1, 4, 7]), ([7, 1, 4], [2, 8, 0]), ([5], [2])],
                         ids=["evenly spaced", "scattered", "one drive"])
def test_encoder_without_latency_reads_the_current_sensors_quantised(positions, velocities):
    """Each sensor address layout (strided views, or picked from the list) reads each drive's
    current position rounded to its resolution and its current velocity, as plain floats."""
    resolution = [1e-3, 2.5e-4, 1e-6][: len(positions)]
    enc = Encoders(positions, velocities, resolution, [0] * len(positions))
    sensors = np.random.default_rng(3).uniform(-1.0, 1.0, 9)
    enc.prime(sensors)
    sensors[:] = np.random.default_rng(4).uniform(-1.0, 1.0, 9)  # read without sampling: the current values
    measured, speed = enc.read()
    assert measured == [math.floor(float(sensors[a]) / r + 0.5) * r for a, r in zip(positions, resolution)]
    assert speed == [float(sensors[a]) for a in velocities]
    assert all(type(x) is float for x in measured + speed)


def test_pid_mapping_equals_the_cascade():
    g = ServoGains(kv=150.0, kpv=2e4, tn=0.008, velocity_feedforward=1.0, acceleration_feedforward=1.0,
                   force_limit=1885.0)
    pid = g.pid()
    assert pid.kp == pytest.approx(2e4 * (150 + 1 / 0.008))
    assert pid.kv == 2e4
    assert pid.ki == pytest.approx(2e4 * 150 / 0.008)
    assert pid.ki * pid.imax == pytest.approx(1885.0)
    assert math.isfinite(pid.imax)
