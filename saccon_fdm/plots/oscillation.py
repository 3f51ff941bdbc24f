"""Figures of the SACCON forced oscillations (:mod:`saccon_fdm.oscillation.run`).

- :func:`plot_loops`: the hysteresis loops of one run (pitch: CL and Cm against alpha; roll and
  yaw: Cl and Cn against the angle), every period (the last one bold), the LRM reconstruction of
  the last period (``C0 + A C_bar_alpha sin + A k C_bar_q cos``, thesis Eq. 5.4, Figs. 5.20-5.21)
  and the steady polar over them (thesis Figs. 4.22, 5.17);
- :func:`plot_derivatives`: the combined derivatives against alpha0 by the three methods and per
  reduced frequency (thesis Fig. 5.19);
- :func:`steady_polar`: the steady RANS points of a campaign store (beta 0, no aileron, no rates,
  converged; the Mach number nearest the run's), read-only.

Moments are drawn about the MRP (a run about another pivot has its history moved there,
:func:`saccon_fdm.oscillation.pivot.moments_about`), as the store's steady points are.

References
----------
Ghoreyshi, thesis (SACCON dynamic derivatives from RANS), Figs. 4.22, 5.17-5.21, Eq. 5.4.
"""
from __future__ import annotations

import json
import math
import sqlite3
from pathlib import Path

import numpy as np

__all__ = ["steady_polar", "plot_loops", "plot_derivatives", "plot_run"]

ANGLE = {"pitch": "theta_deg", "roll": "phi_deg", "yaw": "psi_deg"}
LOOPS = {"pitch": ("CL", "Cm"), "roll": ("Cl", "Cn"), "yaw": ("Cl", "Cn")}
METHOD_MARKERS = {"single_point": "o", "lrm": "^", "fourier": "s"}


def steady_polar(store, mach: float, config: str = "sle") -> dict | None:
    """Steady RANS points of a campaign store at beta 0 and the Mach number nearest ``mach``.

    Returns ``{"mach", "alpha_deg", "CL", "CD", "Cm"}`` (arrays sorted by alpha; Cm about the MRP)
    or None when the store is missing or has no such point.  The store is opened read-only.
    """
    path = Path(store)
    if not path.is_file():
        return None
    con = sqlite3.connect(f"file:{path.resolve()}?mode=ro", uri=True)
    try:
        rows = con.execute("SELECT mach, alpha_deg, c_lift, c_drag, c_pitch FROM samples WHERE status = 'done' AND "
                           "source = 'rans' AND configuration = ? AND abs(beta_deg) < 1e-9 AND "
                           "abs(delta_ail_deg) < 1e-9 AND abs(p_hat) + abs(q_hat) + abs(r_hat) < 1e-12 AND "
                           "converged = 1", (config,)).fetchall()
    finally:
        con.close()
    if not rows:
        return None
    a = np.array(rows, float)
    m = a[np.argmin(np.abs(a[:, 0] - mach)), 0]
    a = a[np.isclose(a[:, 0], m)]
    a = a[np.argsort(a[:, 1])]
    return {"mach": float(m), "alpha_deg": a[:, 1], "CL": a[:, 2], "CD": a[:, 3], "Cm": a[:, 4]}


def _about_mrp(h, settings):
    from saccon_fdm.oscillation.pivot import moments_about
    from saccon_fdm.rans.case import B_REF, C_REF, MRP
    px = settings.get("pivot_x")
    if px is None or math.isclose(float(px), MRP[0], abs_tol=1e-9) or "CX" not in h:
        return h
    return moments_about(h, MRP[0] - float(px), C_REF, B_REF)


def plot_loops(run_dir, out_path=None, polar=None):
    """The hysteresis loops of a run directory (``history.csv``, ``derivatives.json``) as a PNG.

    Parameters
    ----------
    run_dir : path
    out_path : path, optional
        Default ``run_dir / "loops.png"``.
    polar : dict, optional
        :func:`steady_polar` (pitch only).
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from cfd.unsteady.history import read_history

    run_dir = Path(run_dir)
    summ = json.loads((run_dir / "derivatives.json").read_text())
    st, mode = summ["settings"], summ["mode"]
    h = _about_mrp(read_history(run_dir / "history.csv"), st)
    derivs = summ.get("about_mrp", summ)              # the derivatives of the moments drawn
    base = st["alpha0_deg"] if mode == "pitch" else 0.0
    ang = base + np.asarray(h[ANGLE[mode]], float)
    t = np.asarray(h["time"], float)
    k = float(summ["k"])
    from saccon_fdm.rans.case import B_REF, C_REF
    omega = 2 * k / (C_REF if mode == "pitch" else B_REF)
    T = 2 * math.pi / omega
    period = np.floor((t - 1e-9 * T) / T).astype(int)
    last = period == period.max()
    A = math.radians(st["amplitude_deg"])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
    for ax, c in zip(axes, LOOPS[mode]):
        y = np.asarray(h[c], float)
        for p in range(period.max()):
            sel = period == p
            ax.plot(ang[sel], y[sel], color="0.75", lw=0.8, label="earlier periods" if p == 0 else None)
        sel = np.flatnonzero(last)
        sel = np.concatenate([[sel[0] - 1], sel]) if sel[0] > 0 else sel      # close the loop
        ax.plot(ang[sel], y[sel], "b-", lw=1.8, label="last period")
        for j in range(1, len(sel) - 1, max(1, len(sel) // 4)):         # the sense of the loop
            ax.annotate("", xy=(ang[sel[j + 1]], y[sel[j + 1]]), xytext=(ang[sel[j]], y[sel[j]]),
                        arrowprops={"arrowstyle": "-|>", "color": "b", "lw": 1.2})
        key_q = {"pitch": "q", "roll": "p", "yaw": "r"}[mode]
        ca, cq = derivs.get(f"{c}a_bar"), derivs.get(f"{c}{key_q}_bar")
        if ca and cq and mode == "pitch":
            ph = np.linspace(0, 2 * math.pi, 181)
            c0 = float(np.mean(y[last]))
            fit = c0 + A * ca["lrm"] * np.sin(ph) + A * k * cq["lrm"] * np.cos(ph)
            ax.plot(base + math.degrees(A) * np.sin(ph), fit, "k--", lw=1.0, label="LRM reconstruction (Eq. 5.4)")
        if polar is not None and mode == "pitch" and c in polar:
            lo, hi = ang.min() - 2.5, ang.max() + 2.5
            s = (polar["alpha_deg"] >= lo) & (polar["alpha_deg"] <= hi)
            ax.plot(polar["alpha_deg"][s], polar[c][s], "ks", ms=5,
                    label=f"steady RANS, M {polar['mach']:.2f}")
        ax.set_xlabel("alpha [deg]" if mode == "pitch" else ANGLE[mode].replace("_deg", " [deg]"))
        ax.set_ylabel(c + (" (about the MRP)" if c.startswith("C") and c[1] in "mln" else ""))
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"SACCON {mode}, alpha0 {st['alpha0_deg']:g} deg, {st['amplitude_deg']:g} deg, k {k:.4f}, "
                 f"M {st['mach']:g}, {st['steps_per_period']} steps/period (arrows: the sense of the loop)",
                 fontsize=9)
    fig.tight_layout()
    out = Path(out_path) if out_path is not None else run_dir / "loops.png"
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def plot_derivatives(run_dirs, out_path, about="mrp"):
    """C_bar_Lq and C_bar_mq (pitch runs) against alpha0 by the three methods, one colour per k.

    ``about``: ``"mrp"`` (rotations and moments about the MRP: the run's own values or its
    ``about_mrp``), ``"cg"`` (``about_cg``; runs without it are left out) or ``"pivot"``.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pts = []
    for d in run_dirs:
        s = json.loads((Path(d) / "derivatives.json").read_text())
        if s["mode"] != "pitch":
            continue
        src = s if about == "pivot" else s.get(f"about_{about}", s if about == "mrp" else None)
        if src is not None:
            pts.append((s["alpha0_deg"], round(float(s["k"]), 4), src))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    ks = sorted({p[1] for p in pts})
    colours = dict(zip(ks, ("tab:blue", "tab:red", "tab:green", "tab:purple")))
    for ax, name in zip(axes, ("CLq_bar", "Cmq_bar")):
        for method, mk in METHOD_MARKERS.items():
            for kk in ks:
                sel = sorted((a, src[name][method]) for a, k, src in pts if k == kk and name in src)
                if sel:
                    a, v = zip(*sel)
                    ax.plot(a, v, mk + "-", color=colours.get(kk, "k"), mfc="none" if method != "fourier" else None,
                            label=f"{method}, k {kk:g}")
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_xlabel("alpha0 [deg]")
        ax.set_ylabel(name.replace("_bar", " (combined)") + f" about the {about.upper()}")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_path, dpi=110)
    plt.close(fig)
    return Path(out_path)


def plot_run(run_dir, store=None, out_dir=None) -> list:
    """The figures of one finished run directory: ``loops.png`` and ``derivatives.png`` (into
    ``out_dir``, default the run directory); ``store`` the campaign store of the steady polar.
    """
    run_dir = Path(run_dir)
    out_dir = Path(out_dir) if out_dir is not None else run_dir
    out_dir.mkdir(parents=True, exist_ok=True)
    summ = json.loads((run_dir / "derivatives.json").read_text())
    polar = steady_polar(store, summ["settings"]["mach"], summ["settings"].get("config", "sle")) if store else None
    out = [plot_loops(run_dir, out_dir / "loops.png", polar)]
    if summ["mode"] == "pitch":
        out.append(plot_derivatives([run_dir], out_dir / "derivatives.png"))
    return out
