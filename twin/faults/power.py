"""The drives' power stages as a system: what switches each drive's torque and sets its limit."""

from __future__ import annotations

from collections.abc import Callable

from twin.faults.record import FaultRecord
from twin.faults.spec import FaultSpec
from twin.plant.drives import PowerStage
from twin.sim.system import Signal, System


class PowerGate(System):
    """Inputs: `torque_enable` and `brake_request` per drive (the PLC program's), `drive_status` (the drive monitor's
    trips, from the previous cycle), `estop` (category 0 removes the torque at once, as safe torque
    off wired past the PLC; category 1 with `ss1_time` [s] removes it that long after the E-stop, as a
    time-controlled safe stop 1 does, at the first PLC cycle from then on), `active` (reduced torque
    limits). Output: `torque_on` per drive. Runs before the plant, so a change acts from the first
    physics step of the cycle.

    A trip or safe torque off removes the torque at once and the brake closes after its delay (a
    vertical axis drops meanwhile), as does the PLC's `torque_enable` False; on a `brake_request` the
    drive closes its brake first and keeps its torque until the brake holds, as a drive's brake
    control does."""

    name = "power"

    def __init__(self, stage: PowerStage, faults: list[FaultSpec], drive_names: list[str],
                 log: Callable[[float, str, str], None], record: FaultRecord, ss1_time: float | None = None):
        super().__init__()
        placeholder = Signal("unwired", "-", None)  # every input is wired by `FaultBench.connect`
        self.torque_enable = self.input("torque_enable", placeholder)
        self.brake_request = self.input("brake_request", placeholder)
        self.drive_status = self.input("drive_status", placeholder)
        self.estop = self.input("estop", placeholder)
        self.active = self.input("active", placeholder)
        self.torque_on = self.output("torque_on", "bool", [True] * len(drive_names))
        self.stage, self.names, self.log, self.record = stage, drive_names, log, record
        self.ss1_time = ss1_time
        self.ss1_since: float | None = None  # [s] when the category 1 E-stop came
        self.ss1_over = False
        self.limits = {i: (drive_names.index(f.spec.drive), f.spec.torque_limit)
                       for i, f in enumerate(faults) if f.kind == "drive_fault" and f.spec.kind == "torque_limit"}

    def update(self, t: float) -> None:
        enable, status, sto = self.torque_enable.value, self.drive_status.value, self._safe_torque_off(t)
        request, braked = self.brake_request.value, self.stage.braked
        on = [bool(e) and s == 0 and not sto and not (r and b) for e, s, r, b in zip(enable, status, request, braked)]
        share = [1.0] * len(on)
        for i in self.active.value:
            if i in self.limits:
                k, limit = self.limits[i]
                share[k] = min(share[k], limit)
        self.torque_on.value = on
        for k, change in self.stage.apply(t, on, share, request):
            name = self.names[k]
            if change == "torque off":
                self.record.torque_off.setdefault(name, t)
                self.log(t, "warning", f"drive {name}: torque off")
            elif change == "brake holds":
                self.record.brake.setdefault(name, t)
                self.log(t, "warning", f"drive {name}: holding brake closed")
            else:
                self.log(t, "warning", f"drive {name}: torque limit {share[k]:g} of its force limit")

    def _safe_torque_off(self, t: float) -> bool:
        """Safe torque off: a category 0 E-stop, or the SS1 time over after a category 1 one."""
        category = self.estop.value
        if category == 1 and self.ss1_time is not None and not self.ss1_over:
            if self.ss1_since is None:
                self.ss1_since = t
            # the timer runs in whole PLC cycles: 1e-9 s absorbs the sum of cycle times
            if t - self.ss1_since >= self.ss1_time - 1e-9:
                self.ss1_over = True
                self.log(t, "warning", f"safety: SS1 time {self.ss1_time:g} s over since the E-stop: safe torque off")
        return category == 0 or self.ss1_over
