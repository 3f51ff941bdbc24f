"""The grid motion of a replay: the planned manoeuvre as a pose table of the CFD grid.

The CFD free stream is fixed along +x of the CFD frame (x aft, y starboard, z up; alpha
and beta of the stream 0) at the initial Mach number (:mod:`saccon_fdm.replay.scale`), and
the grid moves; the pivot is the manoeuvre's CG.  Two kinematics, by name
(:data:`KINEMATICS`):

``full`` (default): the body's complete rigid motion.  With ``F0`` the wind axes of the
initial state (``R_nb(0) C_wb(0)^T``, ``C_wb = Ry(alpha) Rz(-beta)`` body <- wind), the
attitude of the grid is ``R(t) = P F0^T R_nb(t) P`` (``R_nb`` body -> north-east-down from
the planned Euler angles, ``P = diag(-1, 1, -1)`` the flight axes in the CFD frame) and the
pivot displacement ``d(tau) = lam P F0^T (x_ned(t) - x_ned(0)) + tau e_x``: the path through
still air seen from a frame that drifts with the free stream.  The path ``x_ned`` is the
integral of the planned velocity ``R_nb C_wb^T (V, 0, 0)`` (from V, alpha, beta and the
attitude), so the relative wind of the grid is the plan's to the spline's accuracy; the
planned positions are the same integral to the plan's discretisation error.  The body rates p, q, r, the
flight-path curvature and the speed changes all come out of the motion; the angles of the
relative wind at the CG, ``(u, v, w) = P R^T (d_dot - e_x)`` in body axes, are the plan's alpha
and beta to the spline's accuracy (tested).

``thesis`` (thesis App. B, Eq. B.1-B.4): the grid rotated by alpha and beta against the fixed
stream, ``R = P Rz(-beta) Ry(alpha) P`` (Euler angles (-beta, alpha, 0) of
:func:`cfd.motion.rigid.attitude_matrix`), and the speed changes as translations along x,
``x_dot = -(V / V0 - 1)`` (Eq. B.4 integrates the same with the trapezoidal rule; here the
spline's exact integral).  Its rotation rates are alpha-dot and -beta-dot, not the body rates:
the pitch rate of the flight path and the roll and yaw rates are missing, which is what
comparing the two shows.

Both are :class:`cfd.motion.attitude.AttitudeTable` motions through the spline of the plan
(:class:`saccon_fdm.replay.plan_input.PlanSpline`) sampled at its nodes and 8 points between
each two (splined again by the motion: attitudes as quaternions, so loops pass theta = 90 deg).
On a plan replayed on the half span (:func:`saccon_fdm.replay.plan_input.symmetry`) the
lateral states are set to zero so the grid moves exactly in its symmetry plane.

Time step (thesis Sec. 5.4: at most 1 deg of attitude change per step): the largest
angular speed of the motion on a fine sample gives ``dt <= max_attitude_step / |omega|_max``,
rounded down to a whole number of steps over the replayed interval.

The aileron history (``delta_ail`` of the plan) deflects the grid by the transfinite
interpolation of :func:`saccon_fdm.grids.grid.deflect_nodes` each step, as a
``deformation(t)`` of :class:`cfd.motion.grid.MovingGrid` (full span only).

References
----------
Ghoreyshi, thesis (SACCON: CFD tables and manoeuvre replay), App. B, Eq. B.1-B.4; Sec. 5.4.
B. L. Stevens, F. L. Lewis, E. N. Johnson, Aircraft Control and Simulation, 3rd ed., Wiley,
2016, Sec. 1.3 and 2.3 (Euler angles, wind axes).
"""
from __future__ import annotations

import math

import numpy as np

from cfd.motion.attitude import AttitudeTable
from cfd.motion.rigid import P, attitude_matrix, rot_x, rot_y, rot_z
from saccon_fdm.replay.plan_input import PlanSpline, ReplayPlan
from saccon_fdm.replay.scale import ModelScale

__all__ = ["KINEMATICS", "replay_motion", "earth_from_body", "time_step", "relative_wind"]

KINEMATICS = ("full", "thesis")
_LATERAL = ("y", "beta", "p", "r", "phi", "delta_ail")


def earth_from_body(phi, theta, psi):
    """Rotation body -> north-east-down of the 3-2-1 Euler angles [rad], (3, 3)."""
    return rot_z(psi) @ rot_y(theta) @ rot_x(phi)


def body_from_wind(alpha, beta):
    """Rotation wind -> body axes, (3, 3): its first column is the body velocity direction."""
    return (rot_z(-beta) @ rot_y(alpha)).T


class _Symmetric(PlanSpline):
    """A plan spline with the lateral states zero and the heading held (half-span replays)."""

    def __init__(self, base: PlanSpline):
        self.t0, self.t1, self._base = base.t0, base.t1, base
        self.psi0 = float(base.value("psi", base.t0))
        self.y0 = float(base.value("y", base.t0))

    def value(self, name, t):
        if name in _LATERAL:
            return np.zeros_like(np.asarray(t, float)) + (self.y0 if name == "y" else 0.0)
        if name == "psi":
            return np.zeros_like(np.asarray(t, float)) + self.psi0
        return self._base.value(name, t)

    def rate(self, name, t):
        if name in _LATERAL or name == "psi":
            return np.zeros_like(np.asarray(t, float))
        return self._base.rate(name, t)

    def integral(self, name, t):
        return self._base.integral(name, t)


def _nodes(rp: ReplayPlan, t0, t1, per_interval=8):
    """Table times in [t0, t1]: the plan's nodes inside it, the interval ends, and ``per_interval``
    points in every gap between them (samples of the plan's spline, so the motion's own spline
    reproduces it between the nodes however short the interval).
    """
    t = rp.time[(rp.time > t0 + 1e-9) & (rp.time < t1 - 1e-9)]
    t = np.unique(np.concatenate([[t0], t, [t1]]))
    fill = [np.linspace(a, b, per_interval + 1, endpoint=False)[1:] for a, b in zip(t[:-1], t[1:])]
    return np.unique(np.concatenate([t, *fill]))


def replay_motion(rp: ReplayPlan, scale: ModelScale, kinematics: str = "full", symmetric: bool = False,
                  interval=None) -> AttitudeTable:
    """The grid motion of a plan (module docstring).

    Parameters
    ----------
    rp : ReplayPlan
    scale : ModelScale
        Its ``v0`` must be the plan's speed at the start of ``interval``.
    kinematics : {"full", "thesis"}
    symmetric : bool
        Zero the lateral states (a half-span replay).
    interval : (float, float), optional
        Full-scale times [s] replayed (default the whole plan); CFD time 0 is its start.

    Returns
    -------
    AttitudeTable
        Times in CFD units from the start of ``interval``; pivot at the CG.
    """
    from scipy.interpolate import CubicSpline

    if kinematics not in KINEMATICS:
        raise ValueError(f"kinematics = {kinematics!r}: allowed values are {list(KINEMATICS)}")
    sp = rp.spline()
    sp = _Symmetric(sp) if symmetric else sp
    a, b = interval if interval is not None else (sp.t0, sp.t1)
    if not sp.t0 - 1e-9 <= a < b <= sp.t1 + 1e-9:
        raise ValueError(f"interval = ({a}, {b}): must lie within the plan [{sp.t0}, {sp.t1}] s with start < end")
    t = _nodes(rp, a, b)
    tau = scale.cfd_time(t - a)
    v = {k: np.asarray(sp.value(k, t), float) for k in ("x", "y", "z", "V", "alpha", "beta", "phi", "theta", "psi")}
    lam = scale.length_ratio
    if kinematics == "full":
        F0 = earth_from_body(v["phi"][0], v["theta"][0], v["psi"][0]) @ body_from_wind(v["alpha"][0], v["beta"][0])
        rot = np.array([P @ F0.T @ earth_from_body(ph, th, ps) @ P
                        for ph, th, ps in zip(v["phi"], v["theta"], v["psi"])])
        # the path: the integral of the velocity of the planned V, alpha, beta and attitude
        vel = np.array([earth_from_body(ph, th, ps) @ body_from_wind(al, be)[:, 0] * vv for ph, th, ps, al, be, vv
                        in zip(v["phi"], v["theta"], v["psi"], v["alpha"], v["beta"], v["V"])])
        x = CubicSpline(t, vel, axis=0).antiderivative()(t)
        pos = lam * ((x - x[0]) @ (P @ F0.T).T) + tau[:, None] * np.array([1.0, 0.0, 0.0])
    else:
        rot = np.array([attitude_matrix(-be, al, 0.0) for al, be in zip(v["alpha"], v["beta"])])
        s = sp.integral("V", t) - sp.integral("V", a)      # integral of V from the interval's start [m]
        pos = np.zeros((t.size, 3))
        pos[:, 0] = -(lam * s - lam * scale.v0 * (t - a))   # -(integral of (V / V0 - 1) d tau)
    pivot = (rp.cg_x_model, 0.0, 0.0)
    return AttitudeTable(tau, pos, rot, pivot, name=f"replay_{kinematics}")


def relative_wind(pose):
    """Airspeed over V_inf, alpha and beta [rad] of the relative wind at the pivot of a pose."""
    u, vv, w = P @ pose.R.T @ (pose.d_dot - np.array([1.0, 0.0, 0.0]))
    speed = math.sqrt(u * u + vv * vv + w * w)
    return speed, math.atan2(w, u), math.asin(max(-1.0, min(1.0, vv / speed)))


def time_step(motion, duration, max_attitude_step_deg: float = 1.0, samples: int = 2000, min_steps: int = 1):
    """Physical time step and step count of a replay: at most ``max_attitude_step_deg`` of
    attitude change per step (module docstring).

    Returns
    -------
    dt : float
        [CFD time units]
    steps : int
    max_rate : float
        Largest angular speed of the motion [rad per CFD time unit].
    """
    if not max_attitude_step_deg > 0:
        raise ValueError(f"max_attitude_step_deg = {max_attitude_step_deg!r}: must be > 0")
    ts = np.linspace(motion.t0, motion.t0 + duration, samples)
    w = max(float(np.linalg.norm(motion.pose(float(t)).omega)) for t in ts)
    n = max(int(min_steps), 1)
    if w > 0:
        n = max(n, math.ceil(duration * w / math.radians(max_attitude_step_deg) - 1e-9))
    return duration / n, n, w
