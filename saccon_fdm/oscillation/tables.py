"""CFD dynamic derivatives into a table set (``saccon-fdm derivatives build``).

Each forced-oscillation run directory (:func:`saccon_fdm.oscillation.run.run_oscillation`:
``DIR/derivatives.json``) gives, at its mean angle ``alpha0``, the combined derivatives of one
rate (thesis Eq. 5.1: pitch ``CLq_bar``, ``Cmq_bar``, ``CDq_bar``; roll ``Clp_bar``,
``Cnp_bar``, ``CYp_bar``; yaw ``Clr_bar``, ``Cnr_bar``, ``CYr_bar``) by three methods.  The
chosen method's values replace the base table set's dynamic terms (thesis Eq. 3.47: ``C_jq``,
``C_jp``, ``C_jr`` against alpha) inside the alpha range the runs cover: on the union of the
base breakpoints and the run angles, a term takes the CFD values (linear between run angles)
from the smallest to the largest run angle, and keeps the base (low-fidelity) values outside
it.  A term no run gives stays the base one.

Provenance: the set keeps the base provenance for the static tables; its settings gain
``dynamic_sources``, per term the CFD points (alpha, value, source ``rans``, method, k, mode,
Mach, level, periodicity, run directory name) and the alpha breakpoints that kept the base
source; ``dynamic_sources.csv`` in the table directory lists every breakpoint of every
dynamic term with its source.

The combined derivative of a forced oscillation about the MRP is the derivative with respect
to the non-dimensional rate of the tables (``q c_ref / 2V`` for pitch, ``p b_ref / 2V`` and
``r b_ref / 2V`` for roll and yaw: the reduced frequency of the runs uses the same lengths),
with the alpha-dot (beta-dot) part included, as the thesis's tables hold them.  The tables'
rate derivatives are about the MRP: a run about another pivot (the thesis rotated about the CG)
gives its derivatives moved to the MRP by the quasi-steady transfer of
:mod:`saccon_fdm.oscillation.pivot` (``about_mrp`` of its summary), and its points record the
pivot and ``rate_centre = "moved to the MRP (quasi-steady)"``.

References
----------
Ghoreyshi, thesis (SACCON dynamic derivatives from RANS), Eq. 3.47, 5.1-5.4, Sec. 5.3.
"""
from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np

from saccon_fdm.provenance import code_version, utc_now
from saccon_fdm.tables.model import AeroTableModel
from saccon_fdm.tables.table import Table, TableAxis

__all__ = ["TERMS", "METHODS", "read_run", "cfd_points", "build_dynamic_tables", "write_sources"]

TERMS = {"CLq_bar": "CL_q", "Cmq_bar": "Cm_q", "CDq_bar": "CD_q", "Clp_bar": "Cl_p", "Cnp_bar": "Cn_p",
         "CYp_bar": "CY_p", "Clr_bar": "Cl_r", "Cnr_bar": "Cn_r", "CYr_bar": "CY_r"}
"""Oscillation derivative name -> dynamic term of the table set (:data:`saccon_fdm.tables.model.DYNAMIC_TERMS`)."""

METHODS = ("fourier", "lrm", "single_point")
"""Derivative methods of a run (:mod:`saccon_fdm.oscillation.derivatives`)."""


def read_run(directory) -> dict:
    """The summary of one oscillation run (``DIR/derivatives.json``).

    Raises
    ------
    FileNotFoundError
        No ``derivatives.json`` in the directory.
    ValueError
        The summary lacks the fields of a run (mode, alpha0_deg, k, settings).
    """
    path = Path(directory) / "derivatives.json"
    if not path.is_file():
        raise FileNotFoundError(f"--from {str(directory)!r}: no derivatives.json (run 'saccon-fdm cfd oscillate "
                                f"--out {directory}' first)")
    run = json.loads(path.read_text())
    missing = [k for k in ("mode", "alpha0_deg", "k", "settings") if k not in run]
    if missing:
        raise ValueError(f"{path}: missing {missing}; not the summary of an oscillation run")
    return run


def _about_mrp(run, where, mrp_x):
    """The run's derivatives for rotations and moments about the MRP: its own (a run about the MRP) or
    the quasi-steady transfer its summary holds (``about_mrp``, :mod:`saccon_fdm.oscillation.pivot`);
    also the pivot [m] (None: the MRP).
    """
    px = run["settings"].get("pivot_x")
    if px is None or math.isclose(float(px), mrp_x, abs_tol=1e-9):
        return run, None
    moved = run.get("about_mrp")
    if not isinstance(moved, dict) or not math.isclose(float(moved.get("x", math.nan)), mrp_x, abs_tol=1e-9):
        raise ValueError(f"{where}: pivot_x = {px!r} m and no derivatives about the MRP (x = {mrp_x:g} m) in its "
                         f"summary; rerun 'saccon-fdm cfd oscillate' on it (the summary then gives about_mrp)")
    return moved, float(px)


def cfd_points(runs: dict, method: str = "fourier", mrp_x: float = 0.6) -> dict:
    """The CFD points of every dynamic term: ``{term: [point dict, ...]}`` sorted by alpha.

    Parameters
    ----------
    runs : dict
        ``{name: summary}`` (:func:`read_run`).
    method : {"fourier", "lrm", "single_point"}
    mrp_x : float
        Moment reference point of the tables [m, model scale]; a run about another pivot gives its
        derivatives moved to the MRP (``about_mrp`` of its summary; the point records its pivot).

    Raises
    ------
    ValueError
        Unknown method, a run about another pivot without ``about_mrp``, a non-finite derivative, or two runs with
        the same term at the same alpha.
    """
    if method not in METHODS:
        raise ValueError(f"method = {method!r}: allowed values are {list(METHODS)}")
    out: dict = {}
    for name, run in runs.items():
        values, pivot = _about_mrp(run, name, mrp_x)
        st = run["settings"]
        for key, term in TERMS.items():
            if key not in values:
                continue
            v = float(values[key][method])
            if not math.isfinite(v):
                raise ValueError(f"{name}: {key} by {method} = {v!r}: not a finite number")
            a = float(run["alpha0_deg"])
            pts = out.setdefault(term, [])
            if any(math.isclose(p["alpha_deg"], a, abs_tol=1e-9) for p in pts):
                raise ValueError(f"{name}: a second run gives {term} at alpha {a:g} deg")
            pts.append({"alpha_deg": a, "value": v, "source": "rans", "method": method, "k": float(run["k"]),
                        "mode": run["mode"], "mach": st.get("mach"), "level": st.get("level"),
                        "amplitude_deg": st.get("amplitude_deg"), "periodic": bool(run.get("periodic")),
                        "run": Path(str(name)).name, "pivot_x": mrp_x if pivot is None else pivot,
                        "rate_centre": "run" if pivot is None else "moved to the MRP (quasi-steady)"})
    for pts in out.values():
        pts.sort(key=lambda p: p["alpha_deg"])
    return out


def build_dynamic_tables(base: AeroTableModel, points: dict) -> tuple[AeroTableModel, list]:
    """The table set ``base`` with its dynamic terms replaced by the CFD ``points`` where they exist.

    Returns
    -------
    model : AeroTableModel
    rows : list of dict
        One row per breakpoint of every dynamic term: coefficient, alpha_deg, value, source.
    """
    dynamic = dict(base.dynamic)
    sources = {}
    lowfi = base.provenance.source
    for term, pts in points.items():
        ca = np.array([p["alpha_deg"] for p in pts])
        cv = np.array([p["value"] for p in pts])
        old = base.dynamic.get(term)
        grid = np.unique(np.concatenate([ca, [] if old is None else old.axes[0].array]))
        inside = (grid >= ca[0] - 1e-9) & (grid <= ca[-1] + 1e-9)
        vals = np.interp(grid, ca, cv)
        if old is not None and (~inside).any():
            vals[~inside] = old(grid[~inside])
        elif old is None:
            grid, vals, inside = ca, cv, np.ones(len(ca), bool)
        dynamic[term] = Table(term, [TableAxis("alpha_deg", "deg", tuple(float(a) for a in grid))], vals)
        sources[term] = {"cfd": pts, "low_fidelity_source": lowfi,
                         "low_fidelity_alpha_deg": [float(a) for a in grid[~inside]],
                         "cfd_interpolated_alpha_deg": [float(a) for a in grid[inside] if not np.isclose(ca, a).any()]}
    rows = []
    for term in sorted(dynamic):
        t = dynamic[term]
        for a, v in zip(t.axes[0].array, np.asarray(t.values)):
            if term not in sources:
                src = lowfi
            elif np.isclose([p["alpha_deg"] for p in sources[term]["cfd"]], a).any():
                src = "rans"
            elif a in sources[term]["low_fidelity_alpha_deg"]:
                src = lowfi
            else:
                src = "rans (interpolated)"
            rows.append({"coefficient": term, "alpha_deg": float(a), "value": float(v), "source": src})
    p = base.provenance
    settings = dict(p.settings or {})
    settings["dynamic_sources"] = sources
    terms = ", ".join(sorted(points))
    prov = dataclasses.replace(
        p, settings=settings, code_version=code_version(), created=utc_now(),
        notes=(p.notes + "; " if p.notes else "") + f"dynamic terms {terms} from time-accurate RANS forced "
              f"oscillations (saccon-fdm derivatives build) inside their alpha range; {lowfi} elsewhere")
    return dataclasses.replace(base, dynamic=dynamic, provenance=prov), rows


def write_sources(rows: list, directory) -> Path:
    """``DIR/dynamic_sources.csv``: every breakpoint of every dynamic term with its source."""
    path = Path(directory) / "dynamic_sources.csv"
    with open(path, "w") as fh:
        fh.write("# dynamic terms of this table set and where each breakpoint comes from (saccon-fdm derivatives "
                 "build)\ncoefficient,alpha_deg,value,source\n")
        for r in rows:
            fh.write(f"{r['coefficient']},{r['alpha_deg']:.12g},{r['value']:.12g},{r['source']}\n")
    return path


def build_from_runs(run_dirs, out, base: AeroTableModel, method: str = "fourier") -> dict:
    """Read the runs, build the table set, write it to ``out``; returns a summary (JSON-serialisable)."""
    from saccon_fdm.tables.io import write_tables

    runs = {str(d): read_run(d) for d in run_dirs}
    if not runs:
        raise ValueError("--from: give at least one oscillation run directory")
    pts = cfd_points(runs, method, base.reference.mrp_x)
    if not pts:
        raise ValueError(f"--from {list(runs)}: no dynamic derivative in the runs")
    model, rows = build_dynamic_tables(base, pts)
    write_tables(model, out)
    write_sources(rows, out)
    return {"out": str(out), "method": method, "runs": list(runs),
            "terms": {t: [(p["alpha_deg"], p["value"]) for p in v] for t, v in pts.items()},
            "low_fidelity_source": base.provenance.source}
