"""The samples of a table space in a store, split by their role, and hold-out errors.

Shared by the fused campaign (:mod:`~saccon_fdm.surrogate.fused_campaign`) and the table build
from a finished or partial store (:mod:`~saccon_fdm.surrogate.store_tables`); this module
imports no campaign machinery, so fitting a store does not load the sampling loop.
"""
from __future__ import annotations

import numpy as np

from saccon_fdm.sources.base import COEFFICIENTS
from saccon_fdm.store.sqlite_store import SampleStore
from saccon_fdm.surrogate.envelope import TableSpace

__all__ = ["HOLDOUT", "load_samples", "holdout_errors", "excluded_rows", "regular_grid"]

HOLDOUT = "holdout-"
"""Prefix of the campaign label of hold-out samples (``holdout-baseline``, ``holdout-control``)."""


def load_samples(store: SampleStore, space: TableSpace, *, source: str, configuration: str, level: int):
    """The store's rows of ``source`` in ``space``, split into fitted, hold-out and excluded.

    Returns
    -------
    dict
        ``{"fit": (X, Y, ids), "holdout": (X, Y, ids), "excluded": DataFrame}``: fitted rows are
        done, converged (or without a convergence flag) and not hold-out; hold-out rows are the
        converged ones labelled :data:`HOLDOUT` + a space name (a hold-out sample of one space
        that lies in the other, at zero sideslip and deflection, is never fitted either);
        excluded are failed or non-converged rows (hold-out or not) and pending/running ones.
        ``X (n, 3)`` in table units, ``Y (n, 6)`` in :data:`COEFFICIENTS` order.
    """
    df = space.select(store.to_dataframe(source=source, configuration=configuration, level=level))
    ok = (df.status == "done") & (df.converged.to_numpy(dtype=float) != 0.0)
    hold = df.campaign.fillna("").str.startswith(HOLDOUT).to_numpy()     # a hold-out of either space

    def arrays(mask):
        sub = df[mask]
        return (sub[list(space.variables)].to_numpy(dtype=float), sub[list(COEFFICIENTS)].to_numpy(dtype=float),
                sub.id.astype(int).tolist())

    return {"fit": arrays(ok & ~hold), "holdout": arrays(ok & hold), "excluded": df[~ok]}


def holdout_errors(pred: np.ndarray, Y: np.ndarray) -> dict:
    """RMS and largest absolute error of each coefficient: ``pred``, ``Y`` of shape (n, 6), n >= 1."""
    d = pred - Y
    return {c: {"rms": float(np.sqrt(np.mean(d[:, j] ** 2))), "max_abs": float(np.max(np.abs(d[:, j])))}
            for j, c in enumerate(COEFFICIENTS)}


def excluded_rows(df, space: TableSpace) -> list:
    """JSON-ready list of the excluded rows of :func:`load_samples`: id, status, convergence,
    reason (or the last line of the error), campaign label and the space's inputs.
    """
    out = []
    for r in df.itertuples():
        reason = (
            r.reason
            if isinstance(r.reason, str)
            else (r.error.strip().splitlines()[-1][:200] if isinstance(r.error, str) and r.error.strip() else None)
        )
        out.append(
            {
                "id": int(r.id),
                "status": r.status,
                "converged": None if r.converged != r.converged else bool(r.converged),
                "reason": reason,
                "campaign": r.campaign,
                **{v: float(getattr(r, v)) for v in space.variables},
            }
        )
    return out


def regular_grid(space: TableSpace, n: tuple) -> np.ndarray:
    """The regular grid of ``n[j]`` points along each variable of ``space``, shape (prod(n), d)."""
    axes = [np.linspace(lo, hi, int(k)) for (lo, hi), k in zip(space.bounds, n)]
    g = np.meshgrid(*axes, indexing="ij")
    return np.column_stack([a.ravel() for a in g])
