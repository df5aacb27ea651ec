"""`SclRuckig`: the transpiled SCL FB "RuckigOtg" with the `update` surface of `ruckig.Ruckig`.

The FB's status word stays on the output as `status`; `update` maps it to the matching
`ruckig.Result` and, unlike the `ruckig` package, never raises for an invalid input.
"""

from __future__ import annotations

import ruckig

from twin.resources import scl_sources

# Status words of "RuckigConst" (scl/RuckigConst.db), by name.
STATUS = {
    "DONE": 0x0000,
    "BUSY": 0x7000,
    "CALCULATING": 0x7001,
    "STEP1_FAILED": 0x8601,
    "SYNCHRONIZATION_FAILED": 0x8602,
    "STEP2_FAILED": 0x8603,
    "DURATION_TOO_LONG": 0x8604,
    "POSITION_LIMITS_EXCEEDED": 0x8605,
    "POSITION_LIMITS_STOP_EXCEEDED": 0x8606,
}

_EXECUTION_RESULTS = {
    0x8601: ruckig.Result.ErrorExecutionTimeCalculation,
    0x8602: ruckig.Result.ErrorSynchronizationCalculation,
    0x8603: ruckig.Result.ErrorSynchronizationCalculation,
    # Ruckig's ErrorTrajectoryDuration (-101) has no Python binding.
    0x8604: ruckig.Result.Error,
    0x8605: ruckig.Result.ErrorPositionalLimits,
    0x8606: ruckig.Result.ErrorPositionalLimits,
}


def result_of_status(status: int, done: bool) -> ruckig.Result:
    """The `ruckig.Result` a status word of "RuckigOtg" stands for."""
    if status in (0x7000, 0x7001):
        return ruckig.Result.Working
    if status == 0x0000:
        return ruckig.Result.Finished if done else ruckig.Result.Working
    if status & 0xFF00 == 0x8200:
        return ruckig.Result.ErrorInvalidInput
    return _EXECUTION_RESULTS.get(status, ruckig.Result.Error)


class Trajectory:
    """What the FB reports about its current trajectory."""

    __slots__ = ("duration", "independent_min_durations", "position_min", "position_max")

    def __init__(self, dofs: int):
        self.duration = 0.0
        self.independent_min_durations = [0.0] * dofs
        self.position_min = [0.0] * dofs
        self.position_max = [0.0] * dofs


class OutputParameter:
    """Mirror of `ruckig.OutputParameter` filled by `SclRuckig.update`."""

    def __init__(self, dofs: int):
        self.degrees_of_freedom = dofs
        self.new_position = [0.0] * dofs
        self.new_velocity = [0.0] * dofs
        self.new_acceleration = [0.0] * dofs
        self.new_jerk = [0.0] * dofs
        self.time = 0.0
        self.new_calculation = False
        self.recalculation_count = 0
        self.status = 0
        self.calculating = False  # bounded-cost mode: a calculation is in progress
        self.calculation_cycles = 0  # bounded-cost mode: calls from the start of the last calculation to its takeover
        self.trajectory = Trajectory(dofs)

    def pass_to_input(self, inp: ruckig.InputParameter) -> None:
        inp.current_position = self.new_position
        inp.current_velocity = self.new_velocity
        inp.current_acceleration = self.new_acceleration


_ARRAY_FIELDS = ("currentPosition", "currentVelocity", "currentAcceleration", "targetPosition", "targetVelocity",
                 "targetAcceleration", "maxVelocity", "maxAcceleration", "maxJerk", "disabled")
_OPTIONAL_FIELDS = (("useMinVelocity", "minVelocity"), ("useMinAcceleration", "minAcceleration"),
                    ("usePerDofControlInterface", "perDofControlInterface"),
                    ("usePerDofSynchronization", "perDofSynchronization"))
_SETPOINT_FIELDS = ("newPosition", "newVelocity", "newAcceleration", "newJerk")
_LREAL_MAX = 1.7976931348623157e308  # SCL has no infinity literal: an open side of a position window
_INF = float("inf")
# The FB's Int of each ruckig enumeration member (a dict lookup is cheaper than the binding's `.value`).
_ENUM_VALUES = {member: member.value for enum in (ruckig.ControlInterface, ruckig.Synchronization,
                                                   ruckig.DurationDiscretization)
                for member in enum.__members__.values()}


def _program(scl_paths: tuple[str, ...], temps: str, backend: str):
    """A program of its own (module-level temps and global DBs are per instance, so two OTGs can run
    in two threads at once); the transpiled code itself is cached once per process."""
    from twin.transpiler import load_program

    return load_program(*scl_paths, temps=temps, backend=backend)


def _head(values, n: int) -> list:
    return values[:n]


def _default_scl_paths() -> tuple[str, ...]:
    return tuple(str(f) for f in scl_sources())


class SclRuckig:
    """One RuckigOtg instance; `update(input, output)` is one PLC cycle.

    `current_state_tolerance` (position units, default 0 = Ruckig's exact comparison) is the FB's
    `currentStateTolerance`: a current position within it of the last setpoint (velocity and
    acceleration equal) continues the trajectory instead of replanning. `input.min_position` /
    `max_position` with any finite entry switch the FB's position limits on (±inf: that side open).

    `temps` is the transpiler's VAR_TEMP policy. The default "kept" (a structured temp holds what the
    previous call left, as the PLC's local data may) gives the same results as "reset" because the shipped
    SCL writes every temp before reading it (tests/parity/test_temp_independence.py runs it with "poison" to
    show that).

    `instrument=True` counts the operations of every update by class (twin.transpiler.cost, some 3-5 times
    slower): `last_counts` holds those of the last update, `last_call_seconds(cpu)` their estimated
    execution time on an S7-1500 CPU ("1516-3", ...) (Python backend only).

    `backend` is the transpiler's: "python" or "c" (the same results bit for bit, faster; without a C
    compiler it warns and runs the Python backend).

    `stages_per_cycle` > 0 is the FB's bounded-cost mode (docs/otg.md, "Bounded-cost mode"): a calculation
    runs that many stages per update while the setpoints bridge it; 0 calculates in one update."""

    def __init__(self, dofs: int, delta_time: float, scl_paths: tuple[str, ...] | None = None,
                 current_state_tolerance: float = 0.0, temps: str = "kept", instrument: bool = False,
                 backend: str = "python", stages_per_cycle: int = 0):
        self.degrees_of_freedom = dofs
        self.delta_time = delta_time
        paths = tuple(scl_paths) if scl_paths else _default_scl_paths()
        self._instrumented = None
        if instrument:
            from twin.transpiler.cost import instrumented_program

            self._instrumented = instrumented_program(*paths, temps=temps)
        self.program = (self._instrumented.program if self._instrumented is not None
                        else _program(paths, temps, backend))
        self.backend = self.program.backend
        # the first n elements of a raw array as a list: a slice of the Python backend's list, a copy of C memory
        self._head = getattr(self.program, "unpack", _head)
        self.last_counts: dict[str, int] = {}
        self.fb = self.program.instance("RuckigOtg")
        # The hot path works on the generated objects (twin.transpiler's zero-copy `raw` access): flat lists for
        # arrays, Python float/int/bool members, written in place.
        self._raw = self.fb.raw
        raw_in = self._raw.input
        raw_in.nDofs = dofs
        self._arrays = [getattr(raw_in, name) for name in _ARRAY_FIELDS]
        self._optional = [(flag, getattr(raw_in, name)) for flag, name in _OPTIONAL_FIELDS]
        self._setpoints = [getattr(self._raw.output, name) for name in _SETPOINT_FIELDS]
        self._raw.cycleTime = float(delta_time)
        self._raw.stagesPerCycle = int(stages_per_cycle)
        self._position_window = (raw_in.minPosition, raw_in.maxPosition)
        self._open_low, self._open_high = [-_INF] * dofs, [_INF] * dofs
        self._run = self.fb.runner()
        self.current_state_tolerance = current_state_tolerance

    @property
    def current_state_tolerance(self) -> float:
        return self._raw.input.currentStateTolerance

    @current_state_tolerance.setter
    def current_state_tolerance(self, value: float) -> None:
        self._raw.input.currentStateTolerance = float(value)

    def reset(self) -> None:
        """Calculate anew in the next update, as `ruckig.Ruckig.reset`."""
        self._raw.reset = True

    def disable(self) -> None:
        """One FB call with enable FALSE: idle, setpoints kept; the next update plans anew."""
        raw = self._raw
        raw.enable, raw.reset = False, False
        self.fb.run()
        raw.output.newCalculation = False

    def _write_input(self, inp: ruckig.InputParameter) -> None:
        n = self.degrees_of_freedom
        (current_p, current_v, current_a, target_p, target_v, target_a, max_v, max_a, max_j,
         disabled) = self._arrays
        current_p[0:n] = inp.current_position
        current_v[0:n] = inp.current_velocity
        current_a[0:n] = inp.current_acceleration
        target_p[0:n] = inp.target_position
        target_v[0:n] = inp.target_velocity
        target_a[0:n] = inp.target_acceleration
        max_v[0:n] = inp.max_velocity
        # ruckig's infinite acceleration/jerk limit is the FB's "0 = not limited" (docs/otg.md, Orders).
        values = inp.max_acceleration
        max_a[0:n] = [0.0 if x == _INF else x for x in values] if _INF in values else values
        values = inp.max_jerk
        max_j[0:n] = [0.0 if x == _INF else x for x in values] if _INF in values else values
        disabled[0:n] = [not e for e in inp.enabled]
        raw_in = self._raw.input
        min_acceleration = inp.min_acceleration
        if min_acceleration is not None and -_INF in min_acceleration:
            min_acceleration = [0.0 if x == -_INF else x for x in min_acceleration]
        (v_flag, min_v), (a_flag, min_a), (c_flag, per_dof_c), (s_flag, per_dof_s) = self._optional
        values = inp.min_velocity
        setattr(raw_in, v_flag, values is not None)
        if values is not None:
            min_v[0:n] = values
        setattr(raw_in, a_flag, min_acceleration is not None)
        if min_acceleration is not None:
            min_a[0:n] = min_acceleration
        for flag, target, values in ((c_flag, per_dof_c, inp.per_dof_control_interface),
                                     (s_flag, per_dof_s, inp.per_dof_synchronization)):
            setattr(raw_in, flag, values is not None)
            if values is not None:
                target[0:n] = [_ENUM_VALUES[x] for x in values]
        low, high = inp.min_position, inp.max_position
        limited = low != self._open_low or high != self._open_high
        raw_in.usePositionLimits = limited
        if limited:
            self._position_window[0][0:n] = [max(x, -_LREAL_MAX) for x in low]
            self._position_window[1][0:n] = [min(x, _LREAL_MAX) for x in high]
        minimum_duration = inp.minimum_duration
        raw_in.minimumDuration = -1.0 if minimum_duration is None else float(minimum_duration)
        raw_in.controlInterface = _ENUM_VALUES[inp.control_interface]
        raw_in.synchronization = _ENUM_VALUES[inp.synchronization]
        raw_in.durationDiscretization = _ENUM_VALUES[inp.duration_discretization]

    def last_call_seconds(self, cpu: str) -> float:
        """Estimated execution time [s] of the last update on S7-1500 `cpu` (needs instrument=True)."""
        if self._instrumented is None:
            raise ValueError("SclRuckig counts operations only with instrument=True")
        from twin.transpiler.cost import estimate_seconds

        return estimate_seconds(self.last_counts, cpu)

    def update(self, inp: ruckig.InputParameter, out: OutputParameter) -> ruckig.Result:
        self._write_input(inp)
        raw = self._raw
        raw.enable = True
        if self._instrumented is None:
            self._run()
        else:
            with self._instrumented.counting() as counted:
                self._run()
            self.last_counts = dict(counted.last_counts)
        raw.reset = False
        o = raw.output
        n = self.degrees_of_freedom
        position, velocity, acceleration, jerk = self._setpoints
        head = self._head
        out.new_position = head(position, n)
        out.new_velocity = head(velocity, n)
        out.new_acceleration = head(acceleration, n)
        out.new_jerk = head(jerk, n)
        out.time = o.currentTime
        out.new_calculation = o.newCalculation
        out.calculating = o.calculating
        out.calculation_cycles = o.calculationCycles
        status = raw.status
        if out.new_calculation or status & 0x8000:  # a new trajectory, or the stop after an error
            out.recalculation_count = o.recalculationCount
            traj = out.trajectory
            traj.duration = o.trajectoryDuration
            traj.independent_min_durations = head(o.independentMinDurations, n)
            traj.position_min = head(o.positionMin, n)
            traj.position_max = head(o.positionMax, n)
        out.status = status
        return result_of_status(status, raw.done)
