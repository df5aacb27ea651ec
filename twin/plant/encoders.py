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
        self._n = n
        self._step = 0

    def prime(self, sensordata: np.ndarray) -> None:
        """Bind the sensors and fill the delay line with the current state (at rest before t = 0)."""
        self._sensordata = sensordata
        self._ring[:] = sensordata[self._index]
        self._step = 0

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
        raw = self._delayed().tolist() if self.delayed else self._pick(self._sensordata.tolist())
        n, floor = self._n, math.floor
        positions = [floor(x / r + 0.5) * r for x, r in zip(raw[:n], self._resolution_list)]
        return positions, list(raw[n:])
