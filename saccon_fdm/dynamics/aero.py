"""Aerodynamic coefficients for the equations of motion: the JSBSim tables, exact or smooth.

Two implementations of one interface, ``coefficients(mach, alpha, beta, delta_ail, p_hat, q_hat,
r_hat) -> dict`` of CL, CD, CY, Cl, Cm, Cn about the model-scale MRP (thesis Eq. 3.47):

- :class:`TableAero` (numpy): :class:`~saccon_fdm.tables.model.AeroTableModel` itself,
  multilinear like JSBSim's ``FGTable``; raises outside the envelope (or clamps like JSBSim).
- :class:`InterpolantAero` (CasADi): one ``casadi.interpolant`` per table over the same
  breakpoints.  ``method="linear"`` reproduces the tables (and JSBSim) to round-off but has kinks
  at the breakpoints; ``method="bspline"`` (the optimiser's default) is a cubic B-spline through
  the same values (linear in Mach, which has only three breakpoints): smooth for IPOPT's second
  derivatives, equal to the tables at every breakpoint and different between them by at most
  :func:`table_difference`.  CasADi interpolants extrapolate outside the breakpoints, so the
  optimiser keeps Mach, alpha and beta inside :func:`envelope_bounds`.

Building a B-spline interpolant fits its coefficients (about 0.35 s for the three-dimensional
baseline tables of the fused RANS set), and every NLP build (each refinement pass, the exact
tables of the check, the rate derivatives moved to each CG) asks for the same tables again, so
the interpolants are cached per process: keyed by the method, the options, the breakpoints and a
SHA-256 of the values, a table set that changes gets new ones (:func:`interpolant_cache_info`,
:func:`clear_interpolant_cache`).

References
----------
CasADi 3.x ``interpolant`` (``linear``; ``bspline`` with ``algorithm="not_a_knot"``):
Andersson, J. A. E. et al., "CasADi: a software framework for nonlinear optimization and optimal
control", Math. Prog. Comp. 11, 2019.
"""

from __future__ import annotations

import hashlib
import math
import time
from collections import OrderedDict

import casadi as ca
import numpy as np

from saccon_fdm.sources.base import COEFFICIENTS, AeroConditions
from saccon_fdm.tables.model import DYNAMIC_TERMS, AeroTableModel

__all__ = ["METHODS", "TableAero", "InterpolantAero", "aero_model", "envelope_bounds", "table_difference",
           "interpolant_cache_info", "clear_interpolant_cache"]

METHODS = ("linear", "bspline")
"""Interpolation methods of :class:`InterpolantAero`."""

_RATE_INDEX = {"p_hat": 0, "q_hat": 1, "r_hat": 2}

_CACHE: OrderedDict = OrderedDict()
_CACHE_STATS = {"hits": 0, "misses": 0, "build_cpu_s": 0.0, "max_entries": 64}


def _interpolant(name: str, method: str, grid: list, values: np.ndarray, options: dict) -> ca.Function:
    """``casadi.interpolant(name, method, grid, values, options)``, built once per distinct input.

    A bounded least-recently-used cache (``max_entries`` of :func:`clear_interpolant_cache`);
    the key holds everything the interpolant depends on, the values through their SHA-256.
    """
    values = np.ascontiguousarray(values, dtype=float)
    key = (name, method, tuple(tuple(map(float, g)) for g in grid), repr(sorted(options.items())),
           hashlib.sha256(values.tobytes()).hexdigest())
    fun = _CACHE.get(key)
    if fun is not None:
        _CACHE.move_to_end(key)
        _CACHE_STATS["hits"] += 1
        return fun
    _CACHE_STATS["misses"] += 1
    start = time.process_time()
    fun = ca.interpolant(name, method, grid, values, options)
    _CACHE_STATS["build_cpu_s"] += time.process_time() - start
    _CACHE[key] = fun
    while len(_CACHE) > _CACHE_STATS["max_entries"]:
        _CACHE.popitem(last=False)
    return fun


def interpolant_cache_info() -> dict:
    """The interpolant cache of this process.

    Returns
    -------
    dict
        hits, misses (builds), build_cpu_s (CPU spent building [s]), max_entries and size.
    """
    return {**_CACHE_STATS, "size": len(_CACHE)}


def clear_interpolant_cache(max_entries: int | None = None) -> None:
    """Empty the interpolant cache; ``max_entries`` (if given) sets its capacity (0: no caching)."""
    _CACHE.clear()
    if max_entries is not None:
        if max_entries < 0:
            raise ValueError(f"max_entries = {max_entries!r}: allowed an integer >= 0")
        _CACHE_STATS["max_entries"] = int(max_entries)


def envelope_bounds(tables: AeroTableModel, margin_deg: float = 0.0) -> dict[str, tuple[float, float]]:
    """Table envelope as optimiser bounds: mach [-], alpha, beta, delta_ail [rad].

    Parameters
    ----------
    margin_deg : float
        Kept away from the alpha / beta / aileron edges [deg] (Mach edges: 1e-3).
    """
    env = tables.envelope
    out = {"mach": (env["mach"][0] + 1e-3, env["mach"][1] - 1e-3)}
    for key, name in (("alpha_deg", "alpha"), ("beta_deg", "beta"), ("delta_ail_deg", "delta_ail")):
        lo, hi = env[key]
        out[name] = (math.radians(lo + margin_deg), math.radians(hi - margin_deg))
    return out


class TableAero:
    """The table model on numpy floats (JSBSim's multilinear interpolation).

    Inside the envelope the tables are evaluated by :class:`InterpolantAero` with
    ``method="linear"`` (the same multilinear interpolation, equal to round-off, in one compiled
    call instead of 21 table look-ups); outside it, by the tables themselves, which raise or
    clamp as ``on_outside`` says.

    Parameters
    ----------
    tables : AeroTableModel
    on_outside : {"raise", "clamp"}
    """

    backend = "numpy"

    def __init__(self, tables: AeroTableModel, on_outside: str = "raise"):
        self.tables = tables
        self.on_outside = on_outside
        self._fast = None
        env = tables.envelope
        self._bounds = np.array([env["mach"], env["alpha_deg"], env["beta_deg"], env["delta_ail_deg"]], float)

    def _inside(self, mach, alpha, beta, delta_ail) -> bool:
        x = np.array([mach, math.degrees(alpha), math.degrees(beta), math.degrees(delta_ail)])
        return bool(np.all((x >= self._bounds[:, 0]) & (x <= self._bounds[:, 1])))

    def _fast_function(self) -> ca.Function:
        if self._fast is None:
            z = ca.SX.sym("z", 7)
            c = InterpolantAero(self.tables, "linear").coefficients(*ca.vertsplit(z))
            self._fast = ca.Function("table_aero", [z], [ca.vertcat(*[c[k] for k in COEFFICIENTS])])
        return self._fast

    def coefficients(self, mach, alpha, beta, delta_ail, p_hat, q_hat, r_hat) -> dict:
        """Six coefficients [-] at one condition; angles [rad], rates non-dimensional."""
        args = [float(v) for v in (mach, alpha, beta, delta_ail, p_hat, q_hat, r_hat)]
        if self._inside(*args[:4]):
            values = np.asarray(self._fast_function()(args)).ravel()
            return {k: float(v) for k, v in zip(COEFFICIENTS, values)}
        cond = AeroConditions(mach=args[0], alpha=args[1], beta=args[2], delta_ail=args[3],
                              p_hat=args[4], q_hat=args[5], r_hat=args[6])
        c = self.tables.coefficients(cond, on_outside=self.on_outside).as_dict()
        return {k: float(v[0]) for k, v in c.items()}

    def with_tables(self, tables: AeroTableModel) -> "TableAero":
        """The same model on other tables (e.g. with the rate derivatives about the CG)."""
        return TableAero(tables, self.on_outside)


class InterpolantAero:
    """The table model as CasADi interpolants (works on SX, MX and DM).

    Parameters
    ----------
    tables : AeroTableModel
    method : {"linear", "bspline"}
    """

    backend = "casadi"

    def __init__(self, tables: AeroTableModel, method: str = "bspline"):
        if method not in METHODS:
            raise ValueError(f"method = {method!r}: allowed {list(METHODS)}")
        self.tables = tables
        self.method = method
        self._base = self._grouped("base", tables.baseline)
        self._ail = self._grouped("ail", tables.aileron)
        self._dyn = self._grouped("dyn", tables.dynamic)

    def with_tables(self, tables: AeroTableModel) -> "InterpolantAero":
        """The same model on other tables (e.g. with the rate derivatives about the CG)."""
        return InterpolantAero(tables, self.method)

    def _grouped(self, prefix: str, tables: dict) -> list:
        """[(names, interpolant)]: one multi-output interpolant per set of tables on the same axes.

        Tables on identical breakpoints share one ``casadi.interpolant`` whose outputs are the
        tables in order: the same values as one interpolant each, with the basis evaluated once
        (about half the cost of a Hessian of the equations of motion; see docs/optimal.md).
        """
        groups: dict = {}
        for name, table in tables.items():
            key = tuple((a.name, tuple(a.breakpoints)) for a in table.axes)
            groups.setdefault(key, []).append(name)
        return [(tuple(names), self._interpolant(f"{prefix}_{'_'.join(names)}", [tables[n] for n in names]))
                for names in groups.values()]

    def _interpolant(self, name, tables):
        axes = tables[0].axes
        grid = [list(a.breakpoints) for a in axes]
        # CasADi: first axis fastest, the outputs fastest of all
        values = np.stack([np.asarray(t.values).ravel(order="F") for t in tables], axis=1).ravel()
        if self.method == "linear":
            return _interpolant(name, "linear", grid, values, {})
        degree = [1 if len(g) < 4 or a.name == "mach" else 3 for g, a in zip(grid, axes)]
        return _interpolant(name, "bspline", grid, values, {"degree": degree})

    @staticmethod
    def _evaluate(groups: list, point) -> dict:
        """Name -> value of every table at ``point`` (CasADi column of the axis values)."""
        out = {}
        for names, fun in groups:
            values = fun(point)
            for i, n in enumerate(names):
                out[n] = values[i]
        return out

    def coefficients(self, mach, alpha, beta, delta_ail, p_hat, q_hat, r_hat) -> dict:
        """Six coefficients [-] at one condition (CasADi expressions); angles [rad]."""
        deg = 180.0 / math.pi
        a, b, d = alpha * deg, beta * deg, delta_ail * deg
        rates = (p_hat, q_hat, r_hat)
        base = self._evaluate(self._base, ca.vertcat(mach, a, b))
        ail = self._evaluate(self._ail, ca.vertcat(mach, a, d))
        out = {c: base[c] + ail[c] for c in COEFFICIENTS}
        for name, value in self._evaluate(self._dyn, a).items():
            coef, rate = DYNAMIC_TERMS[name]
            out[coef] = out[coef] + value * rates[_RATE_INDEX[rate]]
        return out


def aero_model(tables: AeroTableModel, method: str = "bspline"):
    """An aero model by name: ``"table"`` (numpy), ``"linear"`` or ``"bspline"`` (CasADi)."""
    if method == "table":
        return TableAero(tables)
    if method in METHODS:
        return InterpolantAero(tables, method)
    raise ValueError(f"aero method = {method!r}: allowed ['table', 'linear', 'bspline']")


def table_difference(tables: AeroTableModel, method: str = "bspline", points_per_cell: int = 3) -> dict[str, float]:
    """Largest |C_interpolant - C_table| per coefficient and part over a fine grid of the envelope.

    The grid puts ``points_per_cell`` - 1 extra points inside every breakpoint interval of
    alpha, beta and delta_ail at each Mach breakpoint and mid-Mach.

    Returns
    -------
    dict
        ``"<C>_baseline"``, ``"<C>_aileron"`` and ``"<dynamic term>"`` -> max abs difference [-].
    """
    model = InterpolantAero(tables, method)

    def fine(axis):
        bp = axis.array
        pts = [np.linspace(bp[i], bp[i + 1], points_per_cell + 1)[:-1] for i in range(len(bp) - 1)]
        return np.concatenate(pts + [bp[-1:]])

    out = {}
    for group, funs in (("baseline", model._base), ("aileron", model._ail)):
        for names, fun in funs:
            table = getattr(tables, group)[names[0]]
            m = np.unique(
                np.concatenate([table.axes[0].array, 0.5 * (table.axes[0].array[1:] + table.axes[0].array[:-1])])
            )
            grids = np.meshgrid(m, fine(table.axes[1]), fine(table.axes[2]), indexing="ij")
            pts = np.vstack([g.ravel() for g in grids])
            approx = np.asarray(fun(pts))
            for i, c in enumerate(names):
                exact = getattr(tables, group)[c](*pts)
                out[f"{c}_{group}"] = float(np.max(np.abs(approx[i] - exact)))
    for names, fun in model._dyn:
        a = fine(tables.dynamic[names[0]].axes[0])
        approx = np.asarray(fun(a[None, :]))
        for i, name in enumerate(names):
            out[name] = float(np.max(np.abs(approx[i] - tables.dynamic[name](a))))
    return out
