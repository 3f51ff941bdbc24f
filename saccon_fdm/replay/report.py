"""The comparison files of a replay: histories from the sources side by side and the Table 6.2 row.

:func:`write_comparison` reads ``DIR/replay.csv`` (:func:`saccon_fdm.replay.run.run_replay`),
evaluates the static tables and the tables with the dynamic derivatives at the replay's plan
times (:func:`saccon_fdm.replay.compare.table_histories`), adds the steady samples of
``DIR/steady_samples.json`` when present (``{"t_s": [...], "CL": [...], ...}``: steady RANS at
chosen instants), and writes

- ``DIR/comparison.csv``: t_s, alpha_deg, and for each coefficient the replay, static-table
  and dynamic-table values (``CL_replay``, ``CL_static``, ``CL_dynamic``, ...);
- ``DIR/comparison.json``: the Table 6.2 row of the replay against the static tables and
  against the tables with derivatives (:func:`saccon_fdm.replay.compare.evaluate`), the Cm
  normalisation used (|Cm| at 12.5 deg about the plan's CG from our tables), the thesis's
  row of the same manoeuvre and the steady samples.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from saccon_fdm.replay.compare import COEFFS, THESIS_TABLE_6_2, cm_norm, evaluate, table_histories

__all__ = ["write_comparison", "read_comparison", "format_table_6_2"]


def write_comparison(out_dir, rp, window=None) -> dict:
    """Write ``comparison.csv`` and ``comparison.json`` (module docstring); returns the JSON record."""
    from cfd.unsteady.history import read_history

    out = Path(out_dir)
    h = read_history(out / "replay.csv")
    t = np.atleast_1d(h["t_s"])
    tab = table_histories(rp, t)
    cols = {"t_s": t, "alpha_deg": np.atleast_1d(h["alpha_deg"]), "beta_deg": np.atleast_1d(h["beta_deg"])}
    for c in COEFFS:
        cols[f"{c}_replay"] = np.atleast_1d(h[c])
        cols[f"{c}_static"] = tab["static"][c]
        cols[f"{c}_dynamic"] = tab["dynamic"][c]
    names = list(cols)
    np.savetxt(out / "comparison.csv", np.column_stack([cols[k] for k in names]), delimiter=",",
               header=",".join(names), comments="", fmt="%.9g")
    norm = cm_norm(rp)
    replay = {c: cols[f"{c}_replay"] for c in COEFFS}
    rec = {"manoeuvre": rp.name, "cm_reference": norm, "cg_x_model_m": rp.cg_x_model,
           "window_s": None if window is None else list(window),
           "static": evaluate(t, replay, t, tab["static"], norm, window),
           "dynamic": evaluate(t, replay, t, tab["dynamic"], norm, window),
           "thesis": THESIS_TABLE_6_2.get(rp.name),
           "alpha_max_deg": float(np.max(cols["alpha_deg"])), "steps": int(t.size)}
    ss = out / "steady_samples.json"
    if ss.exists():
        rec["steady_samples"] = json.loads(ss.read_text())
    (out / "comparison.json").write_text(json.dumps(rec, indent=1, default=float))
    return rec


def read_comparison(out_dir) -> dict:
    """``comparison.csv`` as {column: ndarray}."""
    path = Path(out_dir) / "comparison.csv"
    with open(path) as fh:
        names = fh.readline().strip().split(",")
    a = np.atleast_2d(np.loadtxt(path, delimiter=",", skiprows=1))
    return {k: a[:, i] for i, k in enumerate(names)}


def format_table_6_2(records) -> str:
    """Markdown table of Table 6.2 rows: ours (against the static tables) beside the thesis's.

    ``records``: ``comparison.json`` records (:func:`write_comparison`), one per manoeuvre.
    """
    lines = ["| manoeuvre | source | alpha_max [deg] | dmax CL | dmax CD | dmax Cm | rating |",
             "|---|---|---|---|---|---|---|"]
    for rec in records:
        st = rec["static"]
        cells = " | ".join(f"{st[c][0]:.3f} ({st[c][1]:.1f} %)" for c in ("CL", "CD", "Cm"))
        lines.append(f"| {rec['manoeuvre']} | replay (Cm ref {rec['cm_reference']:.3f}) | "
                     f"{rec['alpha_max_deg']:.1f} | {cells} | {st['rating']} |")
        th = rec.get("thesis")
        if th:
            cells = " | ".join(f"{th[c][0]:.3f} ({th[c][1]:.1f} %)" for c in ("CL", "CD", "Cm"))
            lines.append(f"| {rec['manoeuvre']} | thesis | {th['alpha_max_deg']:.0f} | {cells} | {th['rating']} |")
    return "\n".join(lines)
