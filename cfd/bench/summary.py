"""The one-line JSON summary every convergence benchmark prints last.

Keys: ``case``, ``cells``, ``iterations``, ``wall_time_s``, ``cpu_time_s`` (process CPU time
of the iterations, all threads), ``cpu_s_per_iteration``, ``CL``, ``CD``, ``Cm``,
``peak_memory_mb`` (peak resident set size of the process, ``getrusage``), ``converged``,
``residual_drop`` and ``load_average`` (the 1-minute load average of the machine when the
run ended: the figures of a shared machine depend on it).
"""
from __future__ import annotations

import json
import os
import resource
import sys

__all__ = ["peak_memory_mb", "summary", "summary_line"]


def peak_memory_mb():
    """Peak resident set size of this process [MiB] (``ru_maxrss``; kB on Linux, bytes on macOS)."""
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return rss / (1024.0 * 1024.0) if sys.platform == "darwin" else rss / 1024.0


def summary(case, cells, iterations, wall_time_s, cpu_time_s, forces, converged, residual_drop):
    """The summary dict (see the module docstring); ``forces`` holds CL, CD, Cm."""
    try:
        load = os.getloadavg()[0]
    except OSError:                        # pragma: no cover - no load average on this platform
        load = float("nan")
    return {"case": case, "cells": int(cells), "iterations": int(iterations), "wall_time_s": float(wall_time_s),
            "cpu_time_s": float(cpu_time_s), "cpu_s_per_iteration": float(cpu_time_s) / max(int(iterations), 1),
            "CL": float(forces["CL"]), "CD": float(forces["CD"]), "Cm": float(forces["Cm"]),
            "peak_memory_mb": peak_memory_mb(), "converged": bool(converged), "residual_drop": float(residual_drop),
            "load_average": load}


def summary_line(info):
    """The summary as one line of JSON."""
    return json.dumps(info, sort_keys=True)
