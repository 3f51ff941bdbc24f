"""Space models for table sets built from few high-fidelity samples: a corrected low-fidelity
source, and the low-fidelity source alone.

When the high-fidelity samples of a table space do not vary every variable of the space (a
polar at one Mach number and zero sideslip, the first samples of a campaign), multi-fidelity
Kriging has nothing to learn the discrepancy along the missing variables from, and its
prediction there is arbitrary.  :class:`CorrectedLowFidelity` is then the well-posed fusion:

    y_hf(x) ~= y_lf(x) + delta(x_a),

the low-fidelity source evaluated exactly at ``x`` plus a Kriging of the discrepancy
``delta = y_hf - y_lf`` over the *active* variables ``x_a`` (those the samples vary), constant
along the others and held at its value on the edge of the sampled box outside it.  This is
the additive bridge-function correction of variable-fidelity modelling: co-Kriging with a
scale factor rho = 1 and a discrepancy independent of the unsampled variables.

:class:`LowFidelitySpace` is the low-fidelity source alone in a space with too few
high-fidelity samples (labelled so in the provenance).

References
----------
A. I. J. Forrester, A. Sóbester, A. J. Keane, *Engineering Design via Surrogate Modelling*,
Wiley, 2008, Sec. 8.1 (bridge functions, additive correction).  M. S. Eldred, A. A. Giunta,
S. S. Collis, "Second-order corrections for surrogate-based optimization with model
hierarchies", AIAA 2004-4457.
"""

from __future__ import annotations

import numpy as np

from saccon_fdm.sources.base import COEFFICIENTS, AeroConditions, AeroSource
from saccon_fdm.surrogate.envelope import TableSpace
from saccon_fdm.surrogate.fit import usable_kriging_settings
from saccon_fdm.surrogate.kriging import Kriging, KrigingSettings

__all__ = ["evaluate_in_space", "active_variables", "CorrectedLowFidelity", "LowFidelitySpace"]


def evaluate_in_space(source: AeroSource, space: TableSpace, X: np.ndarray) -> np.ndarray:
    """The six coefficients of ``source`` at points ``X (n, d)`` of ``space`` (table units), shape (n, 6)."""
    X = np.atleast_2d(np.asarray(X, dtype=float))
    cond = AeroConditions.from_degrees(**{v: X[:, j] for j, v in enumerate(space.variables)})
    out = source.evaluate(cond).as_dict()
    return np.column_stack([out[c] for c in COEFFICIENTS])


def active_variables(X: np.ndarray, space: TableSpace, tol: float = 1e-6) -> tuple[int, ...]:
    """Indices of the variables of ``space`` that the points ``X (n, d)`` vary (unit-cube spread > tol)."""
    U = space.to_unit(np.atleast_2d(X))
    return tuple(int(j) for j in np.flatnonzero(U.max(axis=0) - U.min(axis=0) > tol))


class CorrectedLowFidelity:
    """Low-fidelity source plus a Kriging of the high-minus-low discrepancy (module docstring).

    Parameters
    ----------
    low : AeroSource
        The low-fidelity source (evaluated exactly, not through a surrogate).
    space : TableSpace
    X_high : ndarray, shape (n, d)
        High-fidelity sample points in table units (n >= 3, distinct).
    Y_high : ndarray, shape (n, 6)
        Their coefficients in :data:`COEFFICIENTS` order.
    settings : KrigingSettings, optional
        Kriging of the discrepancy (the regression order is lowered when the samples do not
        determine it).
    """

    method = "correction"

    def __init__(self, low: AeroSource, space: TableSpace, X_high, Y_high, settings: KrigingSettings | None = None):
        X = np.atleast_2d(np.asarray(X_high, dtype=float))
        Y = np.atleast_2d(np.asarray(Y_high, dtype=float))
        self.low, self.space = low, space
        self.active = active_variables(X, space)
        if not self.active:
            raise ValueError("CorrectedLowFidelity: the high-fidelity samples are all at one point")
        self.lower = X[:, self.active].min(axis=0)
        self.upper = X[:, self.active].max(axis=0)
        self.discrepancy = Y - evaluate_in_space(low, space, X)
        bounds = np.column_stack([self.lower, self.upper])
        base = settings or KrigingSettings()
        self.settings = usable_kriging_settings(base, X[:, self.active], bounds)
        self.kriging = Kriging(self.settings).fit(X[:, self.active], self.discrepancy, bounds=bounds)
        self.theta_ = self.kriging.theta_

    def predict(self, X, return_std: bool = False):
        """Prediction at ``X (m, d)``, shape (m, 6) (and the discrepancy's standard deviation)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        Xa = np.clip(X[:, self.active], self.lower, self.upper)   # the edge correction outside the samples
        low = evaluate_in_space(self.low, self.space, X)
        if not return_std:
            return low + self.kriging.predict(Xa)
        mean, std = self.kriging.predict(Xa, return_std=True)
        return low + mean, std

    def describe(self) -> dict:
        """JSON-ready description: method, active variables and their sampled range, Kriging settings."""
        names = [self.space.variables[j] for j in self.active]
        return {"method": self.method, "model": "low fidelity + Kriging of the discrepancy",
                "active_variables": names,
                "sampled_range": {n: [float(lo), float(hi)] for n, lo, hi in zip(names, self.lower, self.upper)},
                "kriging": self.settings.as_dict(),
                "theta": np.where(np.isnan(self.theta_), None, self.theta_).tolist()}


class LowFidelitySpace:
    """The low-fidelity source alone over a table space (too few high-fidelity samples)."""

    method = "low"

    def __init__(self, low: AeroSource, space: TableSpace):
        self.low, self.space = low, space

    def predict(self, X, return_std: bool = False):
        """The low-fidelity coefficients at ``X (m, d)``, shape (m, 6) (and a zero std)."""
        y = evaluate_in_space(self.low, self.space, X)
        return (y, np.zeros_like(y)) if return_std else y

    def describe(self) -> dict:
        """JSON-ready description of the model."""
        return {"method": self.method, "model": f"{self.low.name} alone"}
