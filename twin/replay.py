"""Replay a recorded run: feed its logged OTG inputs, cycle by cycle, into an OTG backend and
compare every logged output field.

Replaying a run recorded on the SCL backend against `ruckig` is that run's parity evidence;
replaying against the current SCL is a regression check after changing it. On cycles where both
the log and the replay report an OTG error, only the result is compared: the twin logs the setpoint
it held, not the OTG's output.

A run recorded in the FB's bounded-cost mode replays only into the SCL backends, in the same mode (the
`ruckig` package plans at once, not over PLC cycles).

A run recorded with the FB's `currentStateTolerance` (feedback `encoder_tolerance`) replays into a
backend without it (the `ruckig` package) by the FB's rule: when every DoF's current position lies
within the tolerance of the backend's own last setpoint (velocity and acceleration equal), that
setpoint is the current state — as the FB substitutes it — so such cycles continue the trajectory.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

from twin.logging.channels import EPOCH_NS
from twin.logging.reader import Run
from twin.otg import contract as otg_fields
from twin.otg.groups import make_otg_for

STATE_TOLERANCE_KEY = "current_state_tolerance"  # RunInfo.metadata key of the FB's tolerance, if used
VECTOR_FIELDS = otg_fields.OUTPUT_VECTORS
SCALAR_FIELDS = otg_fields.OUTPUT_SCALARS + ("new_calculation", "result")


@dataclass(frozen=True)
class FieldDeviation:
    field: str
    max_deviation: float
    max_cycle: int | None  # cycle of the largest deviation (None: no deviation at all)
    first_diverging_cycle: int | None  # first cycle above the tolerance (None: within it)


@dataclass(frozen=True)
class ReplayReport:
    against: str
    recorded_backend: str
    cycles: int
    tolerance: float
    fields: tuple[FieldDeviation, ...]
    error_cycles: int  # cycles where log and replay both report an OTG error
    state_tolerance: float = 0.0  # the recorded currentStateTolerance [m] (0: none)
    tolerance_emulated: bool = False  # applied by the replay (the backend lacks it), not by the backend

    @property
    def passed(self) -> bool:
        return all(f.first_diverging_cycle is None for f in self.fields)

    @property
    def first_diverging_cycle(self) -> int | None:
        cycles = [f.first_diverging_cycle for f in self.fields if f.first_diverging_cycle is not None]
        return min(cycles) if cycles else None

    def as_dict(self) -> dict:
        """The report as a JSON document (`ruckig-twin replay --json`)."""
        return {
            "schema": "ruckig-twin/replay/1",
            "against": self.against,
            "recorded_backend": self.recorded_backend,
            "cycles": self.cycles,
            "tolerance": self.tolerance,
            "state_tolerance": self.state_tolerance,
            "state_tolerance_emulated": self.tolerance_emulated,
            "error_cycles": self.error_cycles,
            "passed": self.passed,
            "first_diverging_cycle": self.first_diverging_cycle,
            "fields": [{"field": f.field, "max_deviation": f.max_deviation if np.isfinite(f.max_deviation) else None,
                        "max_cycle": f.max_cycle, "first_diverging_cycle": f.first_diverging_cycle}
                       for f in self.fields],
        }


def deviation(replayed: np.ndarray, logged: np.ndarray) -> np.ndarray:
    """|replayed − logged|; equal values (also equal infinities, both NaN) deviate by 0, a NaN
    against a number by inf."""
    replayed, logged = np.asarray(replayed, dtype=float), np.asarray(logged, dtype=float)
    with np.errstate(invalid="ignore"):
        diff = np.abs(replayed - logged)
    same = (replayed == logged) | (np.isnan(replayed) & np.isnan(logged))
    return np.where(same, 0.0, np.where(np.isnan(diff), np.inf, diff))


def _summarize(name: str, dev: np.ndarray, tolerance: float) -> FieldDeviation:
    per_cycle = dev.max(axis=1) if dev.ndim == 2 else dev
    if per_cycle.size == 0 or not per_cycle.any():
        return FieldDeviation(name, 0.0, None, None)
    worst = int(np.argmax(per_cycle))
    above = np.flatnonzero(per_cycle > tolerance)
    return FieldDeviation(name, float(per_cycle[worst]), worst, int(above[0]) if above.size else None)


def replay(run: Run, against: str = "ruckig", tolerance: float = 1e-9) -> ReplayReport:
    """Raises `twin.otg.backends.OtgUnavailable` when `against` cannot be constructed here."""
    groups = json.loads(run.info["otg_groups"]) if "otg_groups" in run.info else None
    otg = make_otg_for(against, run.dofs, run.cycle_time, groups,
                       stages_per_cycle=int(run.info.get("otg_stages_per_cycle", 0)))
    state_tolerance = float(run.info.get(STATE_TOLERANCE_KEY, 0.0))
    emulate = state_tolerance > 0 and not otg.supports_state_tolerance
    if state_tolerance > 0 and not emulate:
        otg.set_state_tolerance(state_tolerance)
    cycles = run.cycles
    vectors = {name: np.empty((cycles, run.dofs)) for name in VECTOR_FIELDS}
    scalars = {name: np.empty(cycles) for name in SCALAR_FIELDS}
    statuses = np.empty(cycles)
    last_setpoint = None  # (p, v, a) of the replay's last successful cycle, for the emulated tolerance
    for cycle in range(cycles):
        otg_input = run.otg_input(cycle)
        if emulate and last_setpoint is not None and _state_kept(otg_input, last_setpoint, state_tolerance):
            otg_input["current_position"] = list(last_setpoint[0])
        otg_fields.set_input(otg.input, otg_input)
        result = otg.update()
        out = otg.output
        last_setpoint = (list(out.new_position), list(out.new_velocity), list(out.new_acceleration)) if result >= 0 else None
        for name in VECTOR_FIELDS:
            vectors[name][cycle] = getattr(out, name)
        scalars["time"][cycle] = out.time
        scalars["trajectory_duration"][cycle] = otg_fields.trajectory_duration(out)
        scalars["new_calculation"][cycle] = bool(out.new_calculation)
        scalars["result"][cycle] = result
        statuses[cycle] = otg.status(result)

    logged = run.output[:cycles]
    both_failed = (logged["result"] < 0) & (scalars["result"] < 0)
    fields = []
    for name in VECTOR_FIELDS:
        dev = deviation(vectors[name], logged[name])
        dev[both_failed] = 0.0
        fields.append(_summarize(name, dev, tolerance))
    for name in SCALAR_FIELDS:
        dev = deviation(scalars[name], logged[name])
        if name != "result":
            dev[both_failed] = 0.0
        fields.append(_summarize(name, dev, tolerance))
    if against == run.otg_backend:  # status words are only comparable within one backend
        fields.append(_summarize("status", deviation(statuses, logged["status"]), tolerance))
    return ReplayReport(against, run.otg_backend, cycles, tolerance, tuple(fields), int(both_failed.sum()),
                        state_tolerance, emulate)


def _state_kept(otg_input: dict, setpoint: tuple, tolerance: float) -> bool:
    """The FB's rule: every current position within `tolerance` of the setpoint, velocity and
    acceleration equal to it."""
    p, v, a = setpoint
    return (all(abs(x - y) <= tolerance for x, y in zip(otg_input["current_position"], p))
            and list(otg_input["current_velocity"]) == v and list(otg_input["current_acceleration"]) == a)


def format_report(report: ReplayReport) -> str:
    lines = [
        f"replayed {report.cycles} cycles recorded on {report.recorded_backend!r} against {report.against!r} "
        f"(tolerance {report.tolerance:g})",
        f"{'field':<22} {'max deviation':>14} {'at cycle':>9} {'first > tol':>12}",
    ]
    for f in report.fields:
        at = "-" if f.max_cycle is None else str(f.max_cycle)
        first = "-" if f.first_diverging_cycle is None else str(f.first_diverging_cycle)
        lines.append(f"{f.field:<22} {f.max_deviation:>14.3e} {at:>9} {first:>12}")
    if report.tolerance_emulated:
        lines.append(f"the recorded currentStateTolerance ({report.state_tolerance:g} m) applied by the replay "
                     f"(the {report.against!r} backend has none)")
    if report.error_cycles:
        lines.append(f"{report.error_cycles} cycles with an OTG error in both: only the result compared")
    lines.append("PASS" if report.passed else f"FAIL: first divergence at cycle {report.first_diverging_cycle}")
    return "\n".join(lines)


def format_events(run: Run) -> str:
    """The log's warning and error events (faults, trips, fault reactions, OTG errors), one a line
    with its simulated time; empty when there are none."""
    levels = {3: "warning", 4: "error"}
    lines = []
    for line in run.logs:
        level = levels.get(int(line.get("level", 0)))
        if level is None:
            continue
        stamp = line.get("timestamp", {})
        t = (stamp.get("sec", 0) * 1_000_000_000 + stamp.get("nsec", 0) - EPOCH_NS) * 1e-9
        lines.append(f"{t:10.3f} s  {level:<7}  {line.get('message', '')}")
    if not lines:
        return ""
    return "\n".join([f"{len(lines)} warning and error events in the log:", *lines])
