"""Encoders: sampled at physics rate between `mj_step1` and `mj_step2`, delayed by a number of
physics steps and quantised to the encoder resolution.

Positions are quantised (`resolution` metres per count); velocities come from the velocity sensor,
delayed like the positions (a drive's speed estimate; not quantised). Without latency the readings
are the current sensor values, and `sample` need not be called.
"""

from __future__ import annotations

import math
import operator

import numpy as np


class Encoders:
    """Input: `sensordata` after `mj_step1`. Output: delayed, quantised position and velocity per drive."""

    def __init__(self, position_adr: list[int], velocity_adr: list[int], resolution: list[float], latency: list[int]):
        n = len(position_adr)
        self._index = np.array(position_adr + velocity_adr, dtype=np.intp)
        self._columns = np.arange(n)
        self._resolution_list = [float(r) for r in resolution]
        self._latency = np.array(latency, dtype=np.intp)
        self._depth = int(self._latency.max()) + 1
        self.delayed = self._depth > 1  # whether `sample` must run every physics step
        self._ring = np.zeros((self._depth, 2 * n))
        self._slots = [self._ring[i] for i in range(self._depth)]  # views, reused every step
        self._sensordata = np.zeros(0)
        self._pick = operator.itemgetter(*(position_adr + velocity_adr))  # from sensordata.tolist()
        self._addresses = (position_adr, velocity_adr)
        self._views: tuple[np.ndarray, np.ndarray] | None = None  # see `prime`
        self._n = n
        self._step = 0

    def prime(self, sensordata: np.ndarray) -> None:
        """Bind the sensors and fill the delay line with the current state (at rest before t = 0)."""
        self._sensordata = sensordata
        self._ring[:] = sensordata[self._index]
        self._step = 0
        views = [_strided(sensordata, adr) for adr in self._addresses]
        self._views = (views[0], views[1]) if views[0] is not None and views[1] is not None else None

    def sample(self, sensordata: np.ndarray) -> None:
        self._step += 1
        np.take(sensordata, self._index, out=self._slots[self._step % self._depth])

    def _delayed(self) -> np.ndarray:
        """Positions and velocities as sampled `latency` physics steps ago."""
        rows = (self._step - self._latency) % self._depth
        return np.concatenate((self._ring[rows, self._columns], self._ring[rows, self._columns + self._n]))

    def read(self) -> tuple[list[float], list[float]]:
        """(positions, velocities) as Python lists: the PLC cycle's read and the Python drive loop's
        per-step read (plain floats are faster than numpy for a few drives)."""
        n, floor = self._n, math.floor
        if self.delayed:
            raw = self._delayed().tolist()
            measured, velocities = raw[:n], raw[n:]
        elif self._views is not None:  # the sensors at evenly spaced addresses: two strided views
            measured, velocities = self._views[0].tolist(), self._views[1].tolist()
        else:
            picked = self._pick(self._sensordata.tolist())
            measured, velocities = picked[:n], list(picked[n:])
        return [floor(x / r + 0.5) * r for x, r in zip(measured, self._resolution_list)], velocities


def _strided(array: np.ndarray, addresses: list[int]) -> np.ndarray | None:
    """`array[addresses]` as a view when the addresses are evenly spaced and ascending, else None."""
    step = addresses[1] - addresses[0] if len(addresses) > 1 else 1
    if step < 1 or addresses != list(range(addresses[0], addresses[0] + step * len(addresses), step)):
        return None
    return array[addresses[0]: addresses[-1] + 1: step]
