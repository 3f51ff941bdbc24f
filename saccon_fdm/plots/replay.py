"""Figures of a replay: coefficient histories (thesis Fig. 6.5 onward), hysteresis against alpha
(Figs. 6.9, 6.15, 6.21, 6.24) and Delta-Cp maps (Figs. 6.14, 6.20, 6.23).

Drawing only: the data come from :mod:`saccon_fdm.replay.report` and
:mod:`saccon_fdm.replay.snapshots`.  Sources are drawn as in the thesis: the static tables
(line), the tables with the dynamic derivatives (dashed), the replay (red) and the steady
samples (green squares).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from saccon_fdm.replay.compare import COEFFS

__all__ = ["plot_histories", "plot_hysteresis", "plot_delta_cp"]


def _finish_axes(ax, ylabel: str, first: bool) -> None:
    """Label and grid one coefficient panel; the first panel carries the legend."""
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    if first:
        ax.legend(fontsize=7)


def _save(fig, path, title: str, tight: bool = True) -> Path:
    """Give ``fig`` its title and write it as a PNG at ``path``."""
    fig.suptitle(title)
    if tight:
        fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path


def _steady(rec):
    return (rec or {}).get("steady_samples") or {}


def plot_histories(cmp: dict, path, record=None, title: str = "") -> Path:
    """Six panels: each coefficient against the plan time from the sources (PNG at ``path``)."""
    fig = Figure(figsize=(11, 10))
    ss = _steady(record)
    for i, c in enumerate(COEFFS):
        ax = fig.add_subplot(3, 2, i + 1)
        t = cmp["t_s"]
        ax.plot(t, cmp[f"{c}_static"], "b-", lw=1.2, label="static tables")
        ax.plot(t, cmp[f"{c}_dynamic"], "k--", lw=1.0, label="tables + dynamic derivatives")
        ax.plot(t, cmp[f"{c}_replay"], "r-", lw=1.5, label="replay")
        if c in ss:
            ax.plot(ss["t_s"], ss[c], "gs", ms=6, label="steady RANS")
        ax.set_xlabel("t [s]")
        _finish_axes(ax, c, first=i == 0)
    return _save(fig, path, title)


def plot_hysteresis(cmp: dict, path, record=None, title: str = "") -> Path:
    """CL, CD and Cm against alpha: the replay's loop over the tables' curves (PNG)."""
    fig = Figure(figsize=(13, 4))
    ss = _steady(record)
    for i, c in enumerate(("CL", "CD", "Cm")):
        ax = fig.add_subplot(1, 3, i + 1)
        a = cmp["alpha_deg"]
        ax.plot(a, cmp[f"{c}_static"], "b-", lw=1.0, label="static tables")
        ax.plot(a, cmp[f"{c}_dynamic"], "k--", lw=1.0, label="tables + dyn. derivatives")
        ax.plot(a, cmp[f"{c}_replay"], "r-", lw=1.5, label="replay")
        if len(a) > 1:
            ax.annotate("", xy=(a[1], cmp[f"{c}_replay"][1]), xytext=(a[0], cmp[f"{c}_replay"][0]),
                        arrowprops={"arrowstyle": "->", "color": "r"})
        if c in ss and "alpha_deg" in ss:
            ax.plot(ss["alpha_deg"], ss[c], "gs", ms=6, label="steady RANS")
        ax.set_xlabel("alpha [deg]")
        _finish_axes(ax, c, first=i == 0)
    return _save(fig, path, title)


def plot_delta_cp(x, upper, dcp, path, title: str = "Delta Cp", vmax=None) -> Path:
    """Delta-Cp on the upper and lower surface in planform (face centres of the body at rest)."""
    fig = Figure(figsize=(11, 5))
    x, upper, dcp = np.asarray(x), np.asarray(upper, bool), np.asarray(dcp)
    v = vmax or max(float(np.abs(dcp).max()), 1e-12)
    for i, (sel, name) in enumerate(((upper, "upper surface"), (~upper, "lower surface"))):
        ax = fig.add_subplot(1, 2, i + 1)
        sc = ax.scatter(x[sel, 1], -x[sel, 0], c=dcp[sel], cmap="RdBu_r", vmin=-v, vmax=v, s=6)
        ax.set_aspect("equal")
        ax.set_title(name)
        ax.set_xlabel("y [m]")
        ax.set_ylabel("-x [m]")
        fig.colorbar(sc, ax=ax, shrink=0.8)
    return _save(fig, path, title, tight=False)
