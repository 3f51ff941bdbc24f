"""Motions derived from a replay motion: the freeze run of thesis Fig. 6.13.

:class:`Frozen` follows a motion up to ``t_freeze`` and then holds its state: the attitude
and the relative velocity of that instant (the grid keeps translating at the pivot velocity
of ``t_freeze``, so the relative wind, alpha, beta and V stay those of the instant and the
rates are zero), while the time-accurate solution continues until the flow settles.  The
thesis froze "the state angles and velocities" of the 90 deg turn at 5.6 s (thesis Sec. 6.4).

References
----------
Ghoreyshi, thesis (SACCON: CFD tables and manoeuvre replay), Sec. 6.4, Fig. 6.13.
"""
from __future__ import annotations

import numpy as np

from cfd.motion.rigid import Pose

__all__ = ["Frozen"]


class Frozen:
    """``motion`` until ``t_freeze`` [CFD time], its frozen state after (module docstring)."""

    def __init__(self, motion, t_freeze: float):
        if not motion.t0 <= t_freeze <= motion.t1:
            raise ValueError(f"freeze time {t_freeze!r} outside the motion [{motion.t0}, {motion.t1}]")
        self.base = motion
        self.t_freeze = float(t_freeze)
        self.t0, self.t1 = motion.t0, np.inf
        self.pivot = motion.pivot
        self.name = f"{getattr(motion, 'name', 'motion')}_frozen"
        self._p = motion.pose(self.t_freeze)

    def pose(self, t):
        """The base motion's pose up to the freeze time, the frozen one after."""
        if t <= self.t_freeze:
            return self.base.pose(t)
        p = self._p
        return Pose(p.R, p.d + p.d_dot * (t - self.t_freeze), p.pivot, np.zeros(3), p.d_dot, p.euler)

    def state(self):
        """The base motion's parameters and the freeze time (checkpoint provenance)."""
        return {**self.base.state(), "name": self.name, "t_freeze": self.t_freeze}
