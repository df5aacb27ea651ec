"""Drives with dynamic servo control: the PLC's setpoint per cycle, interpolated at physics rate, into
a cascaded position P (kv) + velocity PI (kpv, tn) loop with velocity and acceleration feed-forward,
a force limit and anti-windup. A drive with a `MotorLimits` also clamps at its motor's peak torque
against speed (the torque–speed curve above the corner speed).

Two fidelity modes with the same setpoint path:
- `NativeDrives`: MuJoCo `<pid input="pos vel ff">` actuators (kp = kpv(kv + 1/tn), kv = kpv,
  ki = kpv·kv/tn), which see the true joint state and integrate their damping implicitly;
- `PythonDrives`: the loop computed here from the encoder readings (latency, quantisation), into a
  `<motor>` actuator.
Interpolation and feed-forward are linear in the two cycle-boundary states, so each is one matrix
applied once per PLC cycle; the physics steps only copy rows.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

import numpy as np

from twin.plant.models import PidGains


@dataclass(frozen=True)
class MotorLimits:
    """A motor seen through its transmission. Its peak torque is constant up to `corner_speed`, then
    falls linearly to `torque_at_max_speed` at `max_speed` (and on towards zero beyond)."""

    gear: float  # motor angle per load travel [rad/m]
    rated_torque: float  # [N·m]
    peak_torque: float  # [N·m]
    max_speed: float  # [rad/s]
    corner_speed: float  # [rad/s]
    torque_at_max_speed: float  # [N·m]

    @property
    def falls(self) -> bool:
        """Whether the peak torque depends on speed at all."""
        return self.corner_speed < self.max_speed

    def peak_torque_at(self, speed):
        """Peak torque [N·m] at motor speed(s) [rad/s] (float or array)."""
        if not self.falls:
            return np.full_like(np.asarray(speed, dtype=float), self.peak_torque)
        slope = (self.peak_torque - self.torque_at_max_speed) / (self.max_speed - self.corner_speed)
        return np.clip(self.peak_torque - slope * (np.abs(speed) - self.corner_speed), 0.0, self.peak_torque)

    def force_limit(self, velocity: float) -> float:
        """Largest force [N] at the load at load velocity [m/s]; plain floats (per physics step)."""
        speed = abs(velocity) * self.gear
        if speed <= self.corner_speed:
            return self.peak_torque * self.gear
        slope = (self.peak_torque - self.torque_at_max_speed) / (self.max_speed - self.corner_speed)
        return max(self.peak_torque - slope * (speed - self.corner_speed), 0.0) * self.gear


@dataclass(frozen=True)
class ServoGains:
    kv: float  # position loop [1/s]
    kpv: float  # velocity loop [N·s/m]
    tn: float  # integral time [s]
    velocity_feedforward: float  # 0..1
    acceleration_feedforward: float  # 0..1 of the drive-space inertia
    force_limit: float  # [N]

    def pid(self) -> PidGains:
        """The equivalent MuJoCo `<pid>` gains; `imax` bounds the integral to the force limit."""
        ki = self.kpv * self.kv / self.tn
        return PidGains(kp=self.kpv * (self.kv + 1.0 / self.tn), kv=self.kpv, ki=ki, imax=self.force_limit / ki)


class Interpolator:
    """Setpoints at the physics steps 0…N−1 of a cycle (times t_k + i·dt) from the OTG states
    (p, v, a) at its two ends t_k and t_k + N·dt, mapped from axes to drives (`drive_axis`).

    `cubic`: Hermite on position and velocity (velocity is its derivative), linear acceleration.
    `linear`: position, velocity and acceleration each linear.
    `table()` gives an (N, 3·drives) array of rows [positions, velocities, accelerations]."""

    def __init__(self, kind: str, steps_per_cycle: int, cycle_time: float, drive_axis: list[int], dofs: int):
        self.kind = kind
        n, T = len(drive_axis), cycle_time
        eye = np.eye(n)
        select = np.zeros((n, dofs))  # drive ← axis
        select[np.arange(n), drive_axis] = 1.0
        to_drives = np.kron(np.eye(6), select)  # (6n, 6·dofs): [p0 v0 a0 p1 v1 a1] of the axes → drives
        blocks = []
        for i in range(steps_per_cycle):
            s = i / steps_per_cycle
            if kind == "cubic":
                h = (2 * s**3 - 3 * s**2 + 1, (s**3 - 2 * s**2 + s) * T, -2 * s**3 + 3 * s**2, (s**3 - s**2) * T)
                dh = ((6 * s**2 - 6 * s) / T, 3 * s**2 - 4 * s + 1, (-6 * s**2 + 6 * s) / T, 3 * s**2 - 2 * s)
            else:
                h = (1 - s, 0.0, s, 0.0)
                dh = (0.0, 1 - s, 0.0, s)
            # columns: p0, v0, a0, p1, v1, a1 (each n wide); rows: pos, vel, acc
            row_p = [h[0], h[1], 0.0, h[2], h[3], 0.0]
            row_v = [dh[0], dh[1], 0.0, dh[2], dh[3], 0.0]
            row_a = [0.0, 0.0, 1 - s, 0.0, 0.0, s]
            blocks.append(np.block([[c * eye for c in row] for row in (row_p, row_v, row_a)]) @ to_drives)
        self.basis = np.concatenate(blocks)  # (N·3n, 6·dofs)
        self.steps = steps_per_cycle
        self.n = n
        self.previous: list[float] = [0.0] * (3 * dofs)
        self.current: list[float] = [0.0] * (3 * dofs)
        self._state_bytes = bytearray(6 * dofs * 8)  # `state()`: packed in place (cheaper than from a list)
        self._state = np.frombuffer(self._state_bytes, "<f8")
        self._pack_state = struct.Struct(f"<{6 * dofs}d").pack_into

    def reset(self, p: list[float], v: list[float], a: list[float]) -> None:
        """Axis states at rest before the first cycle."""
        self.previous = self.current = list(p) + list(v) + list(a)

    def next_cycle(self, p: list[float], v: list[float], a: list[float]) -> None:
        """The OTG's new axis state, for the end of the next cycle."""
        self.previous, self.current = self.current, [*p, *v, *a]

    def state(self) -> np.ndarray:
        """[previous p, v, a, current p, v, a] of the axes; one array, refilled by each call."""
        self._pack_state(self._state_bytes, 0, *self.previous, *self.current)
        return self._state

    def table(self) -> np.ndarray:
        return self.basis.dot(self.state()).reshape(self.steps, 3 * self.n)  # dot: less call overhead than @


class NativeDrives:
    """Input: the interpolated setpoint rows. Output: the (pos, vel, ff) control inputs of each `<pid>`.

    With `motors`, each cycle sets the `<pid>` force range to the peak torque at the drive's speed at
    the cycle's start (MuJoCo clamps the force; `imax` bounds the integral)."""

    def __init__(self, ctrl_adr: list[int], gains: list[ServoGains], inertia: list[list[float]],
                 motors: list[MotorLimits | None] | None = None):
        n = len(gains)
        self.curves = [(k, m) for k, m in enumerate(motors or []) if m is not None and m.falls]
        self.bound: tuple | None = None
        self.share = [1.0] * n  # of each torque-speed limit, set by a `PowerStage` (0: torque off)
        self.ctrl_index = np.array([adr + k for adr in ctrl_adr for k in range(3)], dtype=np.intp)
        # ctrl row = [p_k, vff_k·v_k, Σ_j aff_k·Λ_kj·a_j] for each drive k, from [pos, vel, acc]
        G = np.zeros((3 * n, 3 * n))
        for k, g in enumerate(gains):
            G[3 * k, k] = 1.0
            G[3 * k + 1, n + k] = g.velocity_feedforward
            G[3 * k + 2, 2 * n: 3 * n] = g.acceleration_feedforward * np.asarray(inertia[k])
        self.gain = G
        self.cycle_matrix: np.ndarray | None = None

    def attach(self, interpolator: Interpolator) -> None:
        """Fold the gain into the interpolation basis: one matrix from the cycle-boundary axis
        states to every substep's controls."""
        steps, n3 = interpolator.steps, 3 * interpolator.n
        per_step = interpolator.basis.reshape(steps, n3, -1)
        self.cycle_matrix = np.concatenate([self.gain @ b for b in per_step])
        self._controls = np.empty(steps * n3)  # `controls()`, computed in place
        self._rows = list(self._controls.reshape(steps, n3))  # views of its rows

    def bind(self, model, data, actuator_ids: list[int]) -> None:
        """The model and data whose force ranges follow the torque–speed curves."""
        self.bound = (model.actuator_forcerange, data.actuator_velocity, actuator_ids)

    def controls(self, interpolator: Interpolator) -> list[np.ndarray]:
        """The N control rows (3n each, in `ctrl_index` order) for the interpolator's current
        cycle: views of one array that the next call overwrites."""
        if self.curves:
            assert self.bound is not None, "bind() the model before the first cycle"
            forcerange, velocity, ids = self.bound
            for k, motor in self.curves:
                limit = motor.force_limit(float(velocity[ids[k]])) * self.share[k]
                forcerange[ids[k]] = (-limit, limit)
        assert self.cycle_matrix is not None, "attach() the interpolator before the first cycle"
        np.dot(self.cycle_matrix, interpolator.state(), self._controls)
        return self._rows


class PythonDrives:
    """Input: one interpolated setpoint row and the encoder readings. Output: one force per `<motor>`.

    Plain Python floats: for up to four drives that is several times faster than numpy."""

    def __init__(self, ctrl_adr: list[int], gains: list[ServoGains], inertia: list[list[float]], physics_step: float,
                 motors: list[MotorLimits | None] | None = None):
        self.n = len(gains)
        motors = motors or [None] * self.n
        self.curves = [m.force_limit if m is not None and m.falls else None for m in motors]
        self.ctrl_index = np.array(ctrl_adr, dtype=np.intp)
        self.gains = [(g.kv, g.kpv, g.tn, g.velocity_feedforward, g.force_limit) for g in gains]
        self.inertia = [[g.acceleration_feedforward * x for x in row] for g, row in zip(gains, inertia)]
        self.dt = physics_step
        self.integral = [0.0] * self.n  # ∫ velocity error dt [m]

    def preload(self, forces: list[float]) -> None:
        """Start with the integrators holding `forces` (e.g. the axes' weight)."""
        self.integral = [f * tn / kpv for f, (_, kpv, tn, _, _) in zip(forces, self.gains)]

    def force(self, setpoint: list[float], measured_pos: list[float], measured_vel: list[float]) -> list[float]:
        """`setpoint`: [positions, velocities, accelerations] of all drives, flat."""
        n, dt, integral = self.n, self.dt, self.integral
        acc = setpoint[2 * n:]
        out = []
        for k, (kv, kpv, tn, vff, limit) in enumerate(self.gains):
            curve = self.curves[k]
            if curve is not None:
                limit = curve(measured_vel[k])
            ev = kv * (setpoint[k] - measured_pos[k]) + vff * setpoint[n + k] - measured_vel[k]
            i_new = integral[k] + ev * dt
            ff = 0.0
            for m_kj, a_j in zip(self.inertia[k], acc):
                ff += m_kj * a_j
            force = kpv * (ev + i_new / tn) + ff
            # anti-windup: keep integrating only while the output is free or the error pulls it back
            if force > limit:
                force = limit
                if ev < 0.0:
                    integral[k] = i_new
            elif force < -limit:
                force = -limit
                if ev > 0.0:
                    integral[k] = i_new
            else:
                integral[k] = i_new
            out.append(force)
        return out


class PowerStage:
    """Each drive's power stage and holding brake, applied to the model once per PLC cycle:
    torque enable, a torque limit (a share of the drive's force limit, set as its actuator's force
    range) and the brake, which holds from `brake_delay` after it was commanded (with the torque
    going off, or before a controlled torque off). The brake is a dry friction of `brake_force` [N]
    on the drive's joint or tendon (MuJoCo's frictionloss: it holds the axis still below that force,
    as a closed brake does)."""

    def __init__(self, model, actuator_ids: list[int], brake_force: list[float], brake_delay: float,
                 native: NativeDrives | None = None):
        import mujoco

        self.model, self.ids, self.native = model, list(actuator_ids), native
        self.brake_force, self.brake_delay = list(brake_force), brake_delay
        self.base = [float(np.max(np.abs(model.actuator_forcerange[i]))) if model.actuator_forcelimited[i]
                     else np.inf for i in actuator_ids]
        self.friction = []  # (frictionloss array, its solref array, index) of each drive's joint or tendon
        for i in actuator_ids:
            kind, target = int(model.actuator_trntype[i]), int(model.actuator_trnid[i, 0])
            if kind == mujoco.mjtTrn.mjTRN_TENDON:
                self.friction.append((model.tendon_frictionloss, model.tendon_solref_fri, target))
            else:
                dof = int(model.jnt_dofadr[target])
                self.friction.append((model.dof_frictionloss, model.dof_solref, dof))
        # a closed brake's friction is stiff: the shortest time constant MuJoCo integrates stably
        self.brake_solref = (2.0 * float(model.opt.timestep), 1.0)
        n = len(self.ids)
        self.share = [1.0] * n
        self.off = [False] * n
        self.brake_since: list[float | None] = [None] * n
        self.braked = [False] * n

    def apply(self, t: float, torque_on: list[bool], share: list[float], brake: list[bool]) -> list[tuple[int, str]]:
        """Set cycle `t`'s torque enable, torque-limit share and brake command per drive (a drive
        without torque is braked anyway); returns the changes as (drive index, "torque off" |
        "torque limit" | "brake holds")."""
        changes = []
        for k, i in enumerate(self.ids):
            target = share[k] if torque_on[k] else 0.0
            if not torque_on[k] and not self.off[k]:
                self.off[k] = True
                changes.append((k, "torque off"))
            if (brake[k] or not torque_on[k]) and self.brake_since[k] is None:
                self.brake_since[k] = t
            if target != self.share[k]:
                if torque_on[k]:
                    changes.append((k, "torque limit"))
                self.share[k] = target
                self._limit(k, i, target)
            since = self.brake_since[k]
            if since is not None and not self.braked[k] and t - since >= self.brake_delay - 1e-12:
                self.braked[k] = True
                friction, solref, index = self.friction[k]
                friction[index] = self.brake_force[k]
                solref[index] = self.brake_solref
                changes.append((k, "brake holds"))
        return changes

    def _limit(self, k: int, actuator: int, share: float) -> None:
        base = self.base[k]
        if not np.isfinite(base):
            if share != 0.0:
                raise ValueError(f"actuator {actuator} has no force limit to reduce")
            base = 1.0
        self.model.actuator_forcelimited[actuator] = 1
        self.model.actuator_forcerange[actuator] = (-base * share, base * share)
        if self.native is not None:
            self.native.share[k] = share
