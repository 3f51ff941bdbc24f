"""Branching a forced oscillation from another run's checkpoint (independence studies).

A time-step or inner-iteration study needs the periodic state, which costs the steady start and
two periods; a branched run takes W^n, W^{n-1}, the time, the step, the force history and the
per-cell CFL factors from the checkpoint of a parent run at the end of a period
(:func:`cfd.io.checkpoint.branch`) and continues with its own steps per period and inner
settings into its own run directory; its derivatives are those of its last period.  With a new
time step the first branched step is a variable-step BDF2 step over the parent's last step
(:func:`cfd.motion.grid.bdf_weights`), second order like the others; with the parent's settings
the branched run repeats the parent's continuation to round-off.

The parent's checkpoint is copied to ``DIR/branch_start.npz`` when the branch starts, so a rerun
of the branched run (which continues from its own ``DIR/oscillation.npz``) does not depend on
the parent run moving on.  Refused, naming the field: a checkpoint that is not at the end of a
period, a branched run that does not go beyond it, and a parent with another case (mode,
angles, frequency, Mach and Reynolds numbers, pivot, configuration, level, turbulence model).
"""
from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

from cfd.fields import SettingsError

__all__ = ["CASE_FIELDS", "START", "branch_point"]

CASE_FIELDS = ("mode", "alpha0_deg", "amplitude_deg", "mach", "reynolds", "pivot_x", "config", "level", "model",
               "temperature_k")
"""Settings a branched run shares with its parent (besides the motion, which the checkpoint checks)."""

START = "branch_start.npz"
"""The copy of the parent's checkpoint in the branched run's directory."""


def _parent_checkpoint(source) -> Path:
    p = Path(source)
    ck = p / "oscillation.npz" if p.is_dir() else p
    if not ck.is_file():
        raise SettingsError(f"oscillation.branch_from = {str(source)!r}: no checkpoint ({ck} does not exist)")
    return ck


def branch_point(settings, out_dir, period: float) -> tuple[Path, int, int]:
    """The start of a branched run: ``(checkpoint, step, periods)`` of the branch point.

    Copies the parent's checkpoint (``settings.branch_from``: a run directory or a checkpoint
    file) to ``out_dir / START`` the first time; afterwards that copy is the branch point.

    Parameters
    ----------
    settings : saccon_fdm.oscillation.run.OscillationSettings
    out_dir : path
        The branched run's directory.
    period : float
        The motion's period [m / V_inf].

    Raises
    ------
    SettingsError
        No checkpoint, not at the end of a period, ``periods`` not beyond it, or a parent case
        that differs in one of :data:`CASE_FIELDS`.
    """
    from cfd.io.checkpoint import read_checkpoint

    start = Path(out_dir) / START
    if not start.exists():
        ck = _parent_checkpoint(settings.branch_from)
        _check(read_checkpoint(ck), settings, period, ck)
        shutil.copyfile(ck, start)
    c = read_checkpoint(start)
    step, periods = _check(c, settings, period, start)
    return start, step, periods


def _check(c, settings, period, where):
    p = c["time"] / period
    if abs(p - round(p)) > 1e-6 or round(p) < 1:
        raise SettingsError(f"oscillation.branch_from = {settings.branch_from!r}: the checkpoint {where} is at step "
                            f"{c['step']}, t = {c['time']:.6g} = {p:.4f} periods: not the end of a period")
    p = int(round(p))
    if settings.periods <= p:
        raise SettingsError(f"oscillation.periods = {settings.periods}: the branch starts after {p} periods; give "
                            f"more (the periods count from the parent's start)")
    try:
        parent = json.loads(c["provenance"])["oscillation"]
    except (ValueError, KeyError, TypeError):
        return c["step"], p
    for name in CASE_FIELDS:
        mine, theirs = getattr(settings, name), parent.get(name)
        same = mine == theirs or (isinstance(mine, float) and isinstance(theirs, (int, float))
                                  and math.isclose(mine, theirs, rel_tol=1e-12))
        if not same:
            raise SettingsError(f"oscillation.{name} = {mine!r}: the parent run {settings.branch_from!r} has "
                                f"{theirs!r}; a branched run keeps the parent's case")
    return c["step"], p
