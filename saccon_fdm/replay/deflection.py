"""The aileron history of a replay as a grid deformation in time.

``AileronDeformation(grid, delta_ail)`` is a ``deformation(t)`` of
:class:`cfd.motion.grid.MovingGrid`: at CFD time t the wall nodes of the rest grid are
deflected by ``delta_ail(t)`` [rad] (antisymmetric, positive starboard trailing edge up;
:func:`saccon_fdm.geometry.deflect_points`) and the displacement is carried into the
volume by the transfinite interpolation of :func:`saccon_fdm.grids.deform.deform_blocks`
(thesis Sec. 3.1.8), the same deflection as a steady grid of that angle
(:func:`saccon_fdm.grids.saccon_grid` with ``delta_ail``), on top of which the rigid
motion acts.  The last few times are cached: a dual-time step asks for the nodes of
t^{n-1}, t^n and t^{n+1} more than once.

References
----------
Ghoreyshi, thesis (SACCON: CFD tables and manoeuvre replay), Sec. 3.1.8 (TFI deformation).
"""
from __future__ import annotations

from collections import OrderedDict

import numpy as np

from saccon_fdm.geometry import SacconGeometry, SacconParameters, deflect_points
from saccon_fdm.grids.deform import deform_blocks, face_nodes

__all__ = ["AileronDeformation"]


class AileronDeformation:
    """Node coordinates of the rest grid with the aileron at ``delta_ail(t)``.

    Parameters
    ----------
    grid : saccon_fdm.grids.SacconGrid
        The undeflected grid (full span for an antisymmetric deflection).
    delta_ail : callable
        ``delta_ail(t) -> float`` [rad] at CFD time t.
    cache : int
        Node sets kept.
    """

    def __init__(self, grid, delta_ail, cache: int = 6):
        if grid.delta_ail != 0.0:
            raise ValueError(f"grid.delta_ail = {grid.delta_ail!r}: the rest grid must be undeflected")
        self.geometry = SacconGeometry(SacconParameters.from_name(grid.config))
        self.x0 = [np.asarray(b.xyz, float) for b in grid.grid.blocks]
        self.walls = [(b, face) for b, labels in enumerate(grid.boundaries.values())
                      for face, v in labels.items() if v == "wall"]
        self.delta_ail = delta_ail
        self._cache = OrderedDict()
        self._size = int(cache)

    def at_angle(self, delta: float) -> list:
        """Deflected node coordinates per block for the angle ``delta`` [rad]."""
        key = round(float(delta), 15)
        if key in self._cache:
            return self._cache[key]
        if key == 0.0:
            x = self.x0
        else:
            walls = {}
            for b, face in self.walls:
                p = face_nodes(self.x0[b], face)
                pts = np.moveaxis(p, 0, -1)
                walls.setdefault(b, {})[face] = np.moveaxis(deflect_points(self.geometry, pts, key) - pts, -1, 0)
            x = [a + d for a, d in zip(self.x0, deform_blocks(self.x0, walls))]
        self._cache[key] = x
        while len(self._cache) > self._size:
            self._cache.popitem(last=False)
        return x

    def __call__(self, t):
        """Node coordinates per block at CFD time t."""
        return self.at_angle(float(self.delta_ail(t)))
