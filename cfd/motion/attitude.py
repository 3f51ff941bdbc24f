"""A 6-DoF pose table with attitudes as rotation matrices: any attitude, no gimbal lock.

:class:`cfd.motion.rigid.Trajectory` splines Euler angles, which jump where the pitch
passes +-90 deg (a loop, an Immelmann turn).  :class:`AttitudeTable` takes the attitude
of each entry as a rotation matrix (body -> CFD frame), turns it into a unit quaternion,
makes consecutive quaternions lie in the same hemisphere (``q`` and ``-q`` are the same
rotation), interpolates the four components and the pivot displacement by cubic splines
(not-a-knot) and normalises the interpolated quaternion.  The rates are those of the
interpolant itself: the pivot velocity is the spline derivative and the angular
velocity, in the CFD frame, ``omega = 2 vec(q_dot q*)`` of the normalised quaternion,
so pose and rates are consistent to round-off (the grid fluxes come from the node
positions anyway, :mod:`cfd.motion.grid`).  The flight Euler angles of the pose are
recovered from the matrix for the history (3-2-1, as :func:`cfd.motion.rigid.attitude_matrix`).

References
----------
K. Shoemake, Animating rotation with quaternion curves, SIGGRAPH '85, Comput. Graph. 19
(1985) 245-254 (interpolation of unit quaternions, hemisphere alignment).
B. L. Stevens, F. L. Lewis, E. N. Johnson, Aircraft Control and Simulation, 3rd ed.,
Wiley, 2016, Sec. 1.3 (quaternion kinematics, omega = 2 q_dot q*).
"""
from __future__ import annotations

import numpy as np

from .rigid import P, Pose


def quaternion_from_matrix(R):
    """Unit quaternion (w, x, y, z) of a rotation matrix R (3, 3) (Shepperd's method)."""
    R = np.asarray(R, float)
    t = np.trace(R)
    cand = np.array([t, R[0, 0], R[1, 1], R[2, 2]])
    i = int(np.argmax(cand))
    if i == 0:
        w = 0.5 * np.sqrt(1.0 + t)
        q = [w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)]
    else:
        j, k = (i % 3) + 1, ((i + 1) % 3) + 1
        a, b, c = i - 1, j - 1, k - 1
        s = 0.5 * np.sqrt(1.0 + R[a, a] - R[b, b] - R[c, c])
        q = np.zeros(4)
        q[0] = (R[c, b] - R[b, c]) / (4 * s)
        q[i], q[j], q[k] = s, (R[b, a] + R[a, b]) / (4 * s), (R[c, a] + R[a, c]) / (4 * s)
    q = np.asarray(q, float)
    return q / np.linalg.norm(q)


def matrix_from_quaternion(q):
    """Rotation matrix (3, 3) of a unit quaternion (w, x, y, z)."""
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def euler_from_matrix(R):
    """Flight Euler angles (psi, theta, phi) [rad] of a body -> CFD rotation (inverse of
    :func:`cfd.motion.rigid.attitude_matrix`; theta in [-pi/2, pi/2]).
    """
    C = P @ np.asarray(R, float) @ P                     # body -> reference flight axes
    theta = -np.arcsin(np.clip(C[2, 0], -1.0, 1.0))
    return np.array([np.arctan2(C[1, 0], C[0, 0]), theta, np.arctan2(C[2, 1], C[2, 2])])


class AttitudeTable:
    """Pivot displacement and attitude (rotation matrices) in time, spline interpolated.

    Parameters
    ----------
    time : array_like, shape (n,)
        Strictly increasing times [L / V_inf], n >= 4.
    position : array_like, shape (n, 3)
        Pivot displacement from its rest position in the CFD frame [L].
    rotation : array_like, shape (n, 3, 3)
        Rotation body -> CFD frame of each entry (the grid at rest is the identity).
    pivot : sequence of 3 floats
        Pivot at rest [L].
    name : str
        Label of the motion in checkpoints and provenance.
    """

    def __init__(self, time, position, rotation, pivot=(0.0, 0.0, 0.0), name="attitude_table"):
        from scipy.interpolate import CubicSpline
        t = np.asarray(time, float)
        x = np.asarray(position, float)
        R = np.asarray(rotation, float)
        if t.ndim != 1 or t.size < 4 or not np.all(np.diff(t) > 0):
            raise ValueError(f"motion {name!r}: time must be >= 4 strictly increasing numbers, got {t.size}")
        if x.shape != (t.size, 3) or not np.all(np.isfinite(x)):
            raise ValueError(f"motion {name!r}: position must be finite with shape ({t.size}, 3), got {x.shape}")
        if R.shape != (t.size, 3, 3) or not np.all(np.isfinite(R)):
            raise ValueError(f"motion {name!r}: rotation must be finite with shape ({t.size}, 3, 3), got {R.shape}")
        err = np.abs(np.einsum("nij,nkj->nik", R, R) - np.eye(3)).max()
        if err > 1e-8 or np.any(np.linalg.det(R) < 0):
            raise ValueError(f"motion {name!r}: rotation entries must be proper rotations (|R R^T - I| = {err:.2e})")
        q = np.array([quaternion_from_matrix(r) for r in R])
        for i in range(1, len(q)):                        # same hemisphere as the previous entry
            if q[i] @ q[i - 1] < 0:
                q[i] = -q[i]
        p = np.asarray(pivot, float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"motion {name!r}: pivot = {pivot!r}: must be 3 finite numbers [x, y, z]")
        self.name = name
        self.t0, self.t1 = float(t[0]), float(t[-1])
        self.pivot = p
        self._x = CubicSpline(t, x, axis=0)
        self._q = CubicSpline(t, q, axis=0)
        self.table = (t, x, q)

    def pose(self, t):
        """Pose at time ``t`` [L/V_inf]; ValueError outside the table's time range."""
        if not self.t0 - 1e-12 <= t <= self.t1 + 1e-12:
            raise ValueError(f"motion {self.name!r}: t = {t} outside the table [{self.t0}, {self.t1}]")
        q, dq = self._q(t), self._q(t, 1)
        n = np.linalg.norm(q)
        qn = q / n
        dqn = (dq - qn * (qn @ dq)) / n                   # derivative of q / |q|
        w0, v0 = qn[0], -qn[1:]                           # q* (conjugate)
        # vector part of q_dot q*
        vec = dqn[0] * v0 + w0 * dqn[1:] + np.cross(dqn[1:], v0)
        R = matrix_from_quaternion(qn)
        return Pose(R, self._x(t), self.pivot, 2.0 * vec, self._x(t, 1), euler_from_matrix(R))

    def state(self):
        """The motion's parameters (checkpoint provenance): name, table, pivot."""
        t, x, q = self.table
        return {"name": self.name, "time": t.tolist(), "position": x.tolist(), "quaternion": q.tolist(),
                "pivot": self.pivot.tolist()}
