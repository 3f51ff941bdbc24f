"""The load comparison of thesis Ch. 6: table predictions along the plan, Table 6.2, the freeze split.

- :func:`table_histories`: the six coefficients about the manoeuvre's CG along the plan from
  the static tables (rates zero) and from the tables plus the dynamic derivatives, by the
  same load model as the planner and the simulation
  (:meth:`saccon_fdm.dynamics.eom.RigidBodyModel.loads`: Eq. 3.47, the q and r derivatives
  moved to the CG, moments transferred to the CG).
- :func:`evaluate`: a row of thesis Table 6.2, ``Delta_max C_j = max_t |C_j,tables - C_j,replay|``
  for CL, CD, Cm, each as a percentage of its normalising value, and the rating of the
  largest percentage (:data:`RATINGS`).  The normalisations are the thesis's: CL 0.541 and
  CD 0.063 (SLE at 12.5 deg, where linearity breaks), and for Cm the magnitude of Cm at
  12.5 deg about the manoeuvre's CG (the thesis: |Cm| 0.183 about 0.4 m, 0.015 about 0.55 m;
  :func:`cm_norm` computes it from our tables for our CG).
- :data:`THESIS_TABLE_6_2`: the thesis's table, for the comparison.
- :func:`step_independence`: the time-step check of a replay segment: the largest change of
  each coefficient between a replay and one with half the step, at the coarse replay's
  times, as a fraction of the coefficient's range over the segment (the criterion: < 1 %).
- :func:`freeze_split`: the decomposition of thesis Fig. 6.13 of the difference between the
  static tables and the replay at a frozen state: fusion (steady RANS minus static table,
  Delta C1), unsteady topology (settled replay minus steady RANS, Delta C2), vortex
  transient (replay at the freeze minus settled replay, Delta C3, with its 1/e decay time)
  and the dynamic-derivative increment at the freeze instant.

References
----------
Ghoreyshi, thesis (SACCON: CFD tables and manoeuvre replay), Table 6.2 and its text (Sec. 6.6),
Sec. 6.4 and Fig. 6.13 (freeze run), Eq. 3.47 (table model).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["COEFFS", "NORMS", "RATINGS", "THESIS_TABLE_6_2", "rating", "evaluate", "table_histories", "cm_norm",
           "freeze_split", "step_independence"]

COEFFS = ("CL", "CD", "CY", "Cl", "Cm", "Cn")
NORMS = {"CL": 0.541, "CD": 0.063}
"""Thesis normalisations of Delta_max CL and CD (CL and CD at 12.5 deg)."""
THESIS_CM_NORMS = {0.4: 0.183, 0.55: 0.015}
"""Thesis |Cm| at 12.5 deg about the CG [m aft of the apex, model scale] -> value."""
RATINGS = (("Good", 10.0), ("Adequate", 30.0), ("Poor", math.inf))
"""Rating by the largest percentage: Good <= 10 %, Adequate 10-30 %, Poor > 30 %."""

THESIS_TABLE_6_2 = {
    "pull-up": {"alpha_max_deg": 4.0, "q_deg_s": 10.0, "CL": (0.011, 2.0), "CD": (0.002, 3.2), "Cm": (0.002, 1.1),
                "rating": "Good"},
    "immelmann": {"alpha_max_deg": 9.0, "q_deg_s": 10.0, "CL": (0.018, 3.3), "CD": (0.002, 3.2),
                  "Cm": (0.016, 8.7), "rating": "Good"},
    "turn-90": {"alpha_max_deg": 20.0, "q_deg_s": 20.0, "CL": (0.078, 14.4), "CD": (0.014, 22.2),
                "Cm": (0.054, 360.0), "rating": "Poor"},
    "lazy-eight-slow": {"alpha_max_deg": 12.0, "q_deg_s": 20.0, "CL": (0.122, 22.6), "CD": (0.016, 25.3),
                        "Cm": (0.006, 40.0), "rating": "Poor"},
    "lazy-eight-fast": {"alpha_max_deg": 12.0, "q_deg_s": 25.0, "CL": (0.037, 6.8), "CD": (0.009, 14.3),
                        "Cm": (0.004, 26.7), "rating": "Adequate"},
}
"""Thesis Table 6.2: alpha_max, |q| bound, (Delta_max C, percentage) for CL, CD, Cm, and the rating."""


def rating(percent: float) -> str:
    """The thesis's rating of a percentage (:data:`RATINGS`)."""
    if not percent >= 0:
        raise ValueError(f"percentage = {percent!r}: must be a number >= 0")
    for name, upper in RATINGS:
        if percent <= upper:
            return name
    return RATINGS[-1][0]


def evaluate(t_replay, replay: dict, t_table, table: dict, cm_reference: float, window=None) -> dict:
    """One row of Table 6.2 (module docstring).

    Parameters
    ----------
    t_replay, t_table : array_like
        Times [s] of the two histories; the tables are interpolated linearly to the replay's
        times (both must cover them).
    replay, table : dict
        ``{"CL": array, "CD": array, "Cm": array, ...}``.
    cm_reference : float
        |Cm| normalising Delta_max Cm (> 0).
    window : (float, float), optional
        Only replay times within it (e.g. after the start-up transient).

    Returns
    -------
    dict
        ``{"CL": (delta_max, percent, t_at_max), "CD": ..., "Cm": ..., "rating": str, "worst": str}``.
    """
    if not cm_reference > 0:
        raise ValueError(f"cm_reference = {cm_reference!r}: must be > 0")
    tr, tt = np.asarray(t_replay, float), np.asarray(t_table, float)
    if tr.size == 0:
        raise ValueError("replay history is empty")
    if tr.min() < tt.min() - 1e-9 or tr.max() > tt.max() + 1e-9:
        raise ValueError(f"table history [{tt.min()}, {tt.max()}] s does not cover the replay "
                         f"[{tr.min()}, {tr.max()}] s")
    sel = np.ones(tr.size, bool) if window is None else (tr >= window[0]) & (tr <= window[1])
    if not sel.any():
        raise ValueError(f"window = {window!r}: no replay step inside it")
    norms = dict(NORMS, Cm=float(cm_reference))
    out = {}
    for c in ("CL", "CD", "Cm"):
        d = np.abs(np.interp(tr, tt, np.asarray(table[c], float)) - np.asarray(replay[c], float))[sel]
        i = int(np.argmax(d))
        out[c] = (float(d[i]), float(100.0 * d[i] / norms[c]), float(tr[sel][i]))
    worst = max(("CL", "CD", "Cm"), key=lambda c: out[c][1])
    out.update(rating=rating(out[worst][1]), worst=worst)
    return out


def _model(plan):
    from saccon_fdm.dynamics.aero import TableAero
    from saccon_fdm.dynamics.eom import RigidBodyModel
    return RigidBodyModel(plan.problem.aircraft, TableAero(plan.problem.tables, on_outside="clamp"))


def table_histories(rp, t_s) -> dict:
    """Static and static + dynamic table coefficients about the CG along the plan.

    Parameters
    ----------
    rp : saccon_fdm.replay.plan_input.ReplayPlan
    t_s : array_like, shape (m,)
        Plan times [s].

    Returns
    -------
    dict
        ``{"static": {coef: (m,)}, "dynamic": {coef: (m,)}}`` (CL, CD, CY about the wind axes,
        Cl, Cm, Cn about the CG).
    """
    model = _model(rp.plan)
    x = rp.spline().all(np.asarray(t_s, float))
    out = {"static": {c: [] for c in COEFFS}, "dynamic": {c: [] for c in COEFFS}}
    for row in x:
        for kind in ("static", "dynamic"):
            st = row[:12].copy()
            if kind == "static":
                st[6:9] = 0.0
            c = model.loads(st, row[12:16]).coefficients
            for k in COEFFS:
                out[kind][k].append(float(c[{"Cl": "Cl_cg", "Cm": "Cm_cg", "Cn": "Cn_cg"}.get(k, k)]))
    return {kind: {k: np.asarray(v) for k, v in d.items()} for kind, d in out.items()}


def cm_norm(rp, alpha_deg: float = 12.5) -> float:
    """|Cm| about the plan's CG at ``alpha_deg`` from the static tables at the initial Mach and altitude."""
    model = _model(rp.plan)
    st = rp.states[0, :12].copy()
    st[4], st[5], st[6:9] = math.radians(alpha_deg), 0.0, 0.0
    return abs(float(model.loads(st, np.zeros(4)).coefficients["Cm_cg"]))


def _decay_time(t, c, c_end):
    """Time for |c - c_end| to fall to 1/e of its first value (NaN if it never does)."""
    d = np.abs(np.asarray(c, float) - c_end)
    if d[0] == 0:
        return 0.0
    below = np.nonzero(d <= d[0] / math.e)[0]
    if below.size == 0:
        return math.nan
    i = int(below[0])
    if i == 0:
        return 0.0
    # linear between the two samples around the crossing
    f = (d[i - 1] - d[0] / math.e) / (d[i - 1] - d[i])
    return float(t[i - 1] + f * (t[i] - t[i - 1]) - t[0])


def freeze_split(t, c, t_freeze: float, static: float, dynamic: float, steady: float, settled_window: float) -> dict:
    """Thesis Fig. 6.13 decomposition of one coefficient at a frozen state.

    Parameters
    ----------
    t, c : array_like
        Replay history of the freeze run [s] and the coefficient.
    t_freeze : float
        Freeze time [s].
    static, dynamic : float
        Static table and table + dynamic derivatives at the frozen state.
    steady : float
        Steady RANS at the frozen state.
    settled_window : float
        The settled value is the mean over the last ``settled_window`` seconds.

    Returns
    -------
    dict
        ``fusion`` (steady - static), ``topology`` (settled - steady), ``transient``
        (replay at the freeze - settled), ``decay_time_s``, ``dynamic`` (dynamic - static),
        ``drift`` (change over the settled window) and ``settled_flow`` (drift below 5 % of the
        transient, or below 1e-6 without one).
    """
    t, c = np.asarray(t, float), np.asarray(c, float)
    after = t >= t_freeze - 1e-9
    if after.sum() < 2:
        raise ValueError(f"freeze run: fewer than 2 steps after t_freeze = {t_freeze}")
    ta, ca = t[after], c[after]
    last = ta >= ta[-1] - settled_window
    settled = float(ca[last].mean())
    drift = float(abs(ca[-1] - ca[last][0]))
    transient = float(ca[0]) - settled
    return {"drift": drift, "settled_flow": bool(drift <= max(0.05 * abs(transient), 1e-6)),
            "fusion": steady - static, "topology": settled - steady, "transient": transient,
            "decay_time_s": _decay_time(ta, ca, settled), "dynamic": dynamic - static, "settled": settled,
            "at_freeze": float(ca[0])}


def step_independence(t_coarse, coarse: dict, t_fine, fine: dict, limit: float = 0.01,
                      coefficients=("CL", "CD", "Cm")) -> dict:
    """Change of the loads when the time step is halved, as a fraction of their range.

    Parameters
    ----------
    t_coarse, t_fine : array_like
        Step times [s] of the replay and of the replay with half the step (the fine times must
        include the coarse ones to 1e-9 s).
    coarse, fine : dict
        Coefficient histories.
    limit : float
        Largest allowed fraction (the issue's 1 %).

    Returns
    -------
    dict
        ``{coef: fraction}``, ``worst`` and ``passed``.
    """
    tc, tf = np.asarray(t_coarse, float), np.asarray(t_fine, float)
    idx = np.searchsorted(tf, tc - 1e-9)
    if np.any(idx >= tf.size) or np.any(np.abs(tf[np.minimum(idx, tf.size - 1)] - tc) > 1e-9):
        raise ValueError("step independence: the fine replay's times must include every coarse step time")
    out = {}
    for c in coefficients:
        yc, yf = np.asarray(coarse[c], float), np.asarray(fine[c], float)[idx]
        span = float(max(yc.max(), yf.max()) - min(yc.min(), yf.min()))
        out[c] = float(np.abs(yc - yf).max() / span) if span > 0 else 0.0
    worst = max(coefficients, key=lambda c: out[c])
    return {**out, "worst": worst, "passed": bool(out[worst] < limit)}
