"""A forced oscillation branched from another run's checkpoint (saccon_fdm.oscillation.branch).

Reference: the parent run's own third period (the branch starts from the checkpoint it kept at
the end of its second, ``oscillation_period2.npz``).  Branched with the parent's
settings, the branched run's force history must repeat it to round-off (CL, CD, Cm of every
step within 1e-12: the same steps from the same state, factors renewed at the start in both).
Branched with twice the steps per period, its first step is a variable-step BDF2 step (the GCL
and the weights are tested in tests/cfd/unsteady/test_gcl.py) and its times are the parent's
branch time plus multiples of the new step.  Case: the tiny SLE level, alpha0 0 (the committed
steady start), pitch 2 deg, k 0.05, 8 steps per period, 2 inner iterations.
"""
from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import numpy as np
import pytest

from cfd.fields import SettingsError
from cfd.unsteady.history import read_history
from saccon_fdm.oscillation.branch import START
from saccon_fdm.oscillation.run import OscillationSettings, run_oscillation

DATA = Path(__file__).resolve().parents[1] / "data" / "unsteady" / "saccon_tiny_sle_a0_steady.npz"
CASE = OscillationSettings(mode="pitch", alpha0_deg=0.0, amplitude_deg=2.0, k=0.05, mach=0.1743, level="tiny",
                           periods=3, steps_per_period=8, inner_iterations=2)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("branch")
    parent = root / "parent"
    parent.mkdir()
    shutil.copy(DATA, parent / "steady_restart.npz")
    cont = run_oscillation(CASE, parent)                  # 3 periods; the checkpoint of step 16 kept as period 2
    p2 = str(parent / "oscillation_period2.npz")
    same = run_oscillation(dataclasses.replace(CASE, branch_from=p2), root / "same")
    fine = run_oscillation(dataclasses.replace(CASE, steps_per_period=16, branch_from=p2), root / "fine")
    return root, same, fine, cont


def test_branch_with_the_parents_settings_repeats_the_parent(runs):
    root, same, _, cont = runs
    a, b = read_history(root / "parent" / "history.csv"), read_history(root / "same" / "history.csv")
    assert list(a["step"]) == list(b["step"]) == list(range(1, 25))
    for k in ("CL", "CD", "Cm", "time"):
        assert np.abs(a[k] - b[k]).max() <= 1e-12, k
    assert same["Cmq_bar"] == cont["Cmq_bar"] or all(
        abs(same["Cmq_bar"][m] - cont["Cmq_bar"][m]) < 1e-9 for m in cont["Cmq_bar"])
    assert (root / "same" / START).exists() and same["steps"] == 24
    again = run_oscillation(dataclasses.replace(CASE, steps_per_period=16), root / "fine")   # rerun, no branch_from
    assert again["steps"] == 32


def test_branch_with_a_new_time_step(runs):
    root, _, fine, cont = runs
    h = read_history(root / "fine" / "history.csv")
    parent = read_history(root / "parent" / "history.csv")
    assert fine["steps"] == 32 and list(h["step"][16:]) == list(range(17, 33))
    t_b, dt = parent["time"][15], parent["time"][0]
    assert np.allclose(h["time"][16:], t_b + dt / 2 * np.arange(1, 17), rtol=0, atol=1e-9)
    assert np.array_equal(h["CL"][:16], parent["CL"][:16])            # the parent's history is kept
    # the derivatives of the last (fine) period and the periodicity against the parent's coarse period
    assert np.isfinite(fine["Cmq_bar"]["fourier"]) and set(fine["periodicity"]) == {"CL", "Cm", "CD"}
    assert fine["Cmq_bar"]["fourier"] != cont["Cmq_bar"]["fourier"]


def test_bad_branches_are_refused(runs, tmp_path):
    root = runs[0]
    with pytest.raises(SettingsError, match="periods"):               # not beyond the branch point (3 periods)
        run_oscillation(dataclasses.replace(CASE, periods=3, branch_from=str(root / "parent")), tmp_path / "a")
    with pytest.raises(SettingsError, match="mach"):
        run_oscillation(dataclasses.replace(CASE, periods=4, mach=0.2, branch_from=str(root / "parent")),
                        tmp_path / "b")
    with pytest.raises(SettingsError, match="no checkpoint"):
        run_oscillation(dataclasses.replace(CASE, periods=4, branch_from=str(tmp_path / "none")), tmp_path / "c")


def test_a_checkpoint_inside_a_period_is_refused():
    from saccon_fdm.oscillation.branch import _check
    s = dataclasses.replace(CASE, periods=4, branch_from="parent")
    with pytest.raises(SettingsError, match="not the end of a period"):
        _check({"time": 2.5 * 10.0, "step": 20, "provenance": ""}, s, 10.0, "parent/oscillation.npz")
    assert _check({"time": 2 * 10.0 * (1 + 1e-12), "step": 16, "provenance": ""}, s, 10.0, "x") == (16, 2)
