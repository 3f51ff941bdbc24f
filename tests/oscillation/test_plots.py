"""Figures of a finished oscillation run directory (saccon_fdm.plots.oscillation, cfd oscillate-plot).

A synthetic run directory (an elliptic CL and Cm loop of known derivatives written as the run
would write it) and a small campaign store with steady points; the command writes the loop and
derivative figures, reads the store read-only (its bytes unchanged) and picks the Mach number
nearest the run's; a directory without derivatives.json is refused with exit status 2.
"""
from __future__ import annotations

import dataclasses
import json
import math
import sqlite3

import numpy as np

from cfd.unsteady.history import write_history
from saccon_fdm.oscillation.run import OscillationSettings, derivatives_from_history
from saccon_fdm.plots.oscillation import steady_polar


def _run_dir(path):
    s = OscillationSettings(k=0.044, amplitude_deg=5.0, steps_per_period=32, periods=3, mach=0.3)
    omega = 2 * s.k / s.l_ref
    t = np.arange(1, 3 * 32 + 1) * (2 * np.pi / omega) / 32
    A = math.radians(5.0)
    recs = [{"step": i + 1, "time": float(tt), "CL": 0.48 + A * 3.0 * math.sin(omega * tt) + A * s.k * 2.5 * math.cos(
             omega * tt), "CD": 0.06, "Cm": 0.035 - A * s.k * 1.2 * math.cos(omega * tt), "CX": 0.0, "CZ": -0.48,
             "theta_deg": 5.0 * math.sin(omega * tt)} for i, tt in enumerate(t)]
    path.mkdir()
    write_history(path / "history.csv", recs, "synthetic")
    h = {k: np.array([r[k] for r in recs]) for k in recs[0]}
    res = derivatives_from_history(h, s, omega)
    (path / "derivatives.json").write_text(json.dumps({"mode": "pitch", "alpha0_deg": 10.0, "k": s.k,
                                                       **res["derivatives"], "settings": dataclasses.asdict(s)}))
    return path


def _store(path):
    con = sqlite3.connect(path)
    con.execute("CREATE TABLE samples (mach REAL, alpha_deg REAL, beta_deg REAL, delta_ail_deg REAL, p_hat REAL, "
                "q_hat REAL, r_hat REAL, status TEXT, source TEXT, configuration TEXT, converged INTEGER, "
                "c_lift REAL, c_drag REAL, c_pitch REAL)")
    rows = [(m, a, 0.0, 0.0, 0.0, 0.0, 0.0, "done", "rans", "sle", 1, 0.04 * a, 0.05, 0.03) for m in (0.17, 0.5)
            for a in (0.0, 5.0, 10.0, 15.0)]
    rows.append((0.17, 10.0, 5.0, 0.0, 0.0, 0.0, 0.0, "done", "rans", "sle", 1, 9.0, 9.0, 9.0))   # beta 5: left out
    con.executemany("INSERT INTO samples VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)", rows)
    con.commit()
    con.close()
    return path


def test_replot_a_run_directory(tmp_path):
    from saccon_fdm.cli.main import main
    run = _run_dir(tmp_path / "run")
    store = _store(tmp_path / "store.sqlite")
    before = store.read_bytes()
    p = steady_polar(store, 0.3)
    assert p["mach"] == 0.17 and list(p["alpha_deg"]) == [0.0, 5.0, 10.0, 15.0] and p["CL"].max() < 1.0
    assert steady_polar(tmp_path / "none.sqlite", 0.3) is None
    assert main(["cfd", "oscillate-plot", str(run), "--store", str(store)]) == 0
    for name in ("loops.png", "derivatives.png"):
        assert (run / name).stat().st_size > 10_000
    assert store.read_bytes() == before
    assert main(["cfd", "oscillate-plot", str(tmp_path)]) == 2
