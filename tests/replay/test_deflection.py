"""The aileron history as a grid deformation equals the deflected steady grid of the same angle.

Reference: :func:`saccon_fdm.grids.saccon_grid` with ``delta_ail`` (the TFI deformation of thesis
Sec. 3.1.8 that builds the aileron table's grids).  Tolerance 1e-12 m on every node.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from saccon_fdm.grids import saccon_grid
from saccon_fdm.replay.deflection import AileronDeformation


@pytest.fixture(scope="module")
def rest():
    return saccon_grid("sle", "tiny", "full")


def test_deformation_in_time_matches_the_deflected_grid(rest):
    d = math.radians(7.5)
    deform = AileronDeformation(rest, lambda t: d * t)
    steady = saccon_grid("sle", "tiny", "full", d)
    got = deform(1.0)
    err = max(float(np.abs(a - b.xyz).max()) for a, b in zip(got, steady.grid.blocks))
    assert err < 1e-12
    moved = max(float(np.abs(a - b.xyz).max()) for a, b in zip(got, rest.grid.blocks))
    assert moved > 1e-3                                     # the aileron did move the grid
    assert all(np.array_equal(a, b.xyz) for a, b in zip(deform(0.0), rest.grid.blocks))
    assert deform(1.0) is got                               # cached


def test_a_deflected_rest_grid_is_refused(rest):
    with pytest.raises(ValueError, match="undeflected"):
        AileronDeformation(saccon_grid("sle", "tiny", "full", math.radians(2.0)), lambda t: 0.0)
