"""The CasADi interpolants are built once per distinct table set and method, and rebuilt when the values change.

Reference: a cache miss (a fresh ``casadi.interpolant`` from the same tables); tolerance: the
coefficients equal to the bit at a probe point, and identical Function objects on a hit.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from saccon_fdm.dynamics.aero import InterpolantAero, clear_interpolant_cache, interpolant_cache_info
from saccon_fdm.tables.table import Table

_PROBE = (0.2, math.radians(4.0), math.radians(2.0), math.radians(3.0), 0.001, 0.002, -0.001)


def _values(model) -> np.ndarray:
    c = model.coefficients(*_PROBE)
    return np.array([float(c[k]) for k in sorted(c)])


def test_same_tables_reuse_the_interpolants(tables):
    first = InterpolantAero(tables, "bspline")
    before = interpolant_cache_info()
    second = InterpolantAero(tables, "bspline")
    after = interpolant_cache_info()
    assert after["misses"] == before["misses"] and after["hits"] == before["hits"] + 3
    assert all(a[1] is b[1] for a, b in zip(first._base + first._ail + first._dyn,
                                            second._base + second._ail + second._dyn))
    clear_interpolant_cache()
    rebuilt = InterpolantAero(tables, "bspline")
    assert rebuilt._base[0][1] is not first._base[0][1]
    np.testing.assert_array_equal(_values(rebuilt), _values(first))


def test_changed_values_or_method_build_new_interpolants(tables):
    base = InterpolantAero(tables, "bspline")
    linear = InterpolantAero(tables, "linear")
    assert linear._base[0][1] is not base._base[0][1]
    name = next(iter(tables.baseline))
    table = tables.baseline[name]
    scaled = Table(table.name, table.axes, np.asarray(table.values) * 1.01, table.unit)
    changed = dataclasses.replace(tables, baseline={**tables.baseline, name: scaled})
    other = InterpolantAero(changed, "bspline")
    assert other._base[0][1] is not base._base[0][1] and other._ail[0][1] is base._ail[0][1]
    assert float(other.coefficients(*_PROBE)[name]) != float(base.coefficients(*_PROBE)[name])


def test_capacity_zero_builds_every_time(tables):
    try:
        clear_interpolant_cache(max_entries=0)
        before = interpolant_cache_info()
        InterpolantAero(tables, "linear")
        InterpolantAero(tables, "linear")
        after = interpolant_cache_info()
        assert after["misses"] - before["misses"] == 6 and after["hits"] == before["hits"] and after["size"] == 0
    finally:
        clear_interpolant_cache(max_entries=64)
