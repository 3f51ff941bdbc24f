"""Table 6.2 metrics, ratings and the freeze split on synthetic histories with known answers.

Reference: thesis Table 6.2 and its text (Delta_max C_j = largest |table - replay| over the
manoeuvre; percentages of CL 0.541, CD 0.063 and |Cm| at the CG; Good <= 10 %, Adequate
10-30 %, Poor > 30 %) and Fig. 6.13 (freeze split).  Tolerances: 1e-12 on constructed
values, 1e-3 s on a decay time sampled every 1e-3 s.
"""
from __future__ import annotations

import numpy as np
import pytest

from saccon_fdm.replay.compare import THESIS_TABLE_6_2, evaluate, freeze_split, rating


def test_ratings_at_the_thesis_boundaries():
    """10 % is still Good, 30 % still Adequate; above is Poor; negative input refused."""
    assert rating(0.0) == "Good" and rating(10.0) == "Good"
    assert rating(10.0001) == "Adequate" and rating(30.0) == "Adequate"
    assert rating(30.0001) == "Poor" and rating(360.0) == "Poor"
    with pytest.raises(ValueError, match="percentage"):
        rating(-1.0)


def test_thesis_table_ratings_follow_from_its_percentages():
    """Each thesis row's rating is the rating of its largest percentage (the rule reproduces the table)."""
    for name, row in THESIS_TABLE_6_2.items():
        worst = max(row[c][1] for c in ("CL", "CD", "Cm"))
        assert rating(worst) == row["rating"], name


def test_evaluate_finds_the_largest_difference_and_normalises_it():
    """Replay = table + a bump of known height at a known time (on a different time grid)."""
    tt = np.linspace(0.0, 15.0, 301)
    tr = np.linspace(0.0, 15.0, 97)
    table = {"CL": 0.1 + 0.01 * tt, "CD": 0.01 + 0.0 * tt, "Cm": -0.02 + 0.001 * tt}
    bump = np.exp(-((tr - 6.25) / 0.5) ** 2)          # peak 1 at t = 6.25 s (a replay sample)
    replay = {"CL": 0.1 + 0.01 * tr + 0.04869 * bump, "CD": 0.01 - 0.00567 * bump, "Cm": -0.02 + 0.001 * tr}
    row = evaluate(tr, replay, tt, table, cm_reference=0.015)
    assert row["CL"][0] == pytest.approx(0.04869, abs=1e-12) and row["CL"][1] == pytest.approx(9.0, abs=1e-9)
    assert row["CL"][2] == pytest.approx(6.25, abs=1e-12)
    assert row["CD"][1] == pytest.approx(9.0, abs=1e-9)
    assert row["Cm"][0] == pytest.approx(0.0, abs=1e-12)
    assert row["rating"] == "Good"
    replay["Cm"] = replay["Cm"] + 0.006 * bump        # 40 % of |Cm| 0.015: Poor, as the slow lazy eight
    row = evaluate(tr, replay, tt, table, cm_reference=0.015)
    assert row["Cm"][1] == pytest.approx(40.0, abs=1e-9) and row["rating"] == "Poor" and row["worst"] == "Cm"
    # a window excluding the bump
    row = evaluate(tr, replay, tt, table, cm_reference=0.015, window=(10.0, 15.0))
    assert row["CL"][1] < 1e-3 and row["rating"] == "Good"


def test_evaluate_refuses_uncovered_times_and_bad_norm():
    t = np.linspace(0, 1, 5)
    h = {"CL": t, "CD": t, "Cm": t}
    with pytest.raises(ValueError, match="does not cover"):
        evaluate(t + 0.5, h, t, h, 0.1)
    with pytest.raises(ValueError, match="cm_reference"):
        evaluate(t, h, t, h, 0.0)


def test_freeze_split_of_an_exponential_transient():
    """c(t) = settled + A exp(-(t - tf) / T) after the freeze: transient A, decay time T, and the
    fusion, topology and dynamic parts from the given static, dynamic and steady values.
    """
    tf, T, A, settled = 5.6, 0.3, 0.052, 0.60
    t = np.arange(0.0, 10.0 + 1e-9, 1e-3)
    c = np.where(t < tf, 0.5, settled + A * np.exp(-(t - tf) / T))
    out = freeze_split(t, c, tf, static=0.56, dynamic=0.562, steady=0.588, settled_window=0.5)
    assert out["transient"] == pytest.approx(A, abs=1e-5)       # settled mean includes exp(-14) tails
    assert out["decay_time_s"] == pytest.approx(T, abs=1e-3)
    assert out["fusion"] == pytest.approx(0.028, abs=1e-12)
    assert out["topology"] == pytest.approx(settled - 0.588, abs=1e-5)
    assert out["dynamic"] == pytest.approx(0.002, abs=1e-12)
    # a step with no transient after the freeze: zero transient and decay time
    flat = freeze_split(t, np.where(t < tf, 0.0, 1.0), tf, 0.0, 0.0, 0.0, 0.5)
    assert flat["transient"] == 0.0 and flat["decay_time_s"] == 0.0
    assert out["settled_flow"] and flat["settled_flow"]
    # a flow still drifting at the end (a ramp) is not settled
    assert not freeze_split(t, np.where(t < tf, 0.0, t), tf, 0.0, 0.0, 0.0, 0.5)["settled_flow"]


def test_step_independence_measures_the_change_against_the_range():
    """Fine history = coarse + 0.5 % (then 2 %) of the range at one coarse step: passes the 1 %
    criterion, then fails it; fine times that miss a coarse step are refused.
    """
    from saccon_fdm.replay.compare import step_independence

    tc = np.linspace(0.0, 2.0, 11)
    tf = np.linspace(0.0, 2.0, 21)
    base = {c: 0.5 * tf for c in ("CL", "CD", "Cm")}              # range over [0, 2]: 1.0
    coarse = {c: v[::2].copy() for c, v in base.items()}
    fine = {c: v.copy() for c, v in base.items()}
    fine["Cm"][8] += 0.005                                        # at t = 0.8, a coarse step
    r = step_independence(tc, coarse, tf, fine)
    assert r["Cm"] == pytest.approx(0.005, rel=1e-9) and r["CL"] == 0.0 and r["passed"] and r["worst"] == "Cm"
    fine["CD"][12] += 0.02
    r = step_independence(tc, coarse, tf, fine)
    assert not r["passed"] and r["worst"] == "CD" and r["CD"] == pytest.approx(0.02, rel=1e-9)
    fine["Cm"][9] += 1.0                                          # between coarse steps: not compared
    assert step_independence(tc, coarse, tf, fine)["Cm"] == pytest.approx(0.005, rel=1e-9)
    with pytest.raises(ValueError, match="include every coarse step"):
        step_independence(tc, coarse, np.linspace(0.0, 2.0, 15), {c: np.zeros(15) for c in coarse})
