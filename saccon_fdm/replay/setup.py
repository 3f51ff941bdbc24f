"""The set-up of a replay before any CFD: span, time step, number of steps and estimated cost.

:func:`replay_setup` summarises a :class:`saccon_fdm.replay.run.Replay` built by
:func:`saccon_fdm.replay.run.build_replay` (plan checked, span chosen by the symmetry check,
time step by the attitude rule): what ``saccon-fdm replay ... --dry-run`` prints.  The cost is
an estimate, labelled as such: the number of physical steps times a measured CPU time per
step on the half span (``step_cpu_s``), doubled on the full span (twice the cells), plus the
steady start.
"""
from __future__ import annotations

import math

__all__ = ["STEP_CPU_S", "STEADY_CPU_S", "replay_setup"]

STEP_CPU_S = 38.0
"""CPU time of one coarse half-span physical step of 10 inner iterations [s] (docs/replay.md, Cost)."""

STEADY_CPU_S = 480.0
"""CPU time of the coarse half-span steady start [s] (docs/replay.md, Cost)."""


def replay_setup(replay, step_cpu_s: float = STEP_CPU_S, steady_cpu_s: float = STEADY_CPU_S,
                 full_span_factor: float = 2.0) -> dict:
    """Span, symmetry, time step, steps and estimated CPU cost of a replay.

    Parameters
    ----------
    replay : saccon_fdm.replay.run.Replay
    step_cpu_s, steady_cpu_s : float
        CPU time of a half-span physical step and of the half-span steady start [s].
    full_span_factor : float
        Cost ratio of the full span to the half span.

    Returns
    -------
    dict
        ``name``, ``span``, ``symmetric``, ``symmetry`` (largest lateral values, SI / rad),
        ``cg_x_model_m``, ``interval_s``, ``mach``, ``steps``, ``dt_cfd`` [m / V_inf], ``dt_s``
        (full scale), ``attitude_step_deg`` (largest attitude change per step) and
        ``estimated_cpu_s`` (estimate).
    """
    k = 1.0 if replay.span == "half" else full_span_factor
    sym = {n: (bool(v) if n == "symmetric" else float(v)) for n, v in replay.symmetry.items()}
    return {"name": replay.plan.name, "span": replay.span, "symmetric": sym.pop("symmetric"), "symmetry": sym,
            "kinematics": replay.settings.kinematics, "cg_x_model_m": float(replay.plan.cg_x_model),
            "interval_s": [float(t) for t in replay.interval], "mach": float(replay.scale.mach),
            "steps": int(replay.steps), "dt_cfd": float(replay.dt), "dt_s": float(replay.scale.full_time(replay.dt)),
            "attitude_step_deg": math.degrees(replay.max_rate * replay.dt),
            "estimated_cpu_s": k * (steady_cpu_s + replay.steps * step_cpu_s)}
