"""Reading a plan for a replay: refusals with a message naming what is wrong, symmetry, spline.

Data: ``tests/data/replay/pull_up/pull_up_plan.json`` (``saccon-fdm plan pull-up``, see
tests/data/SOURCES.md).  Each refusal test edits one field of a copy.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from saccon_fdm.replay.plan_input import read_plan, symmetry
from saccon_fdm.replay.run import ReplaySettings, build_replay

PLAN = Path(__file__).resolve().parents[1] / "data" / "replay" / "pull_up"


def _edited(tmp_path, edit):
    d = tmp_path / "plan"
    d.mkdir()
    rec = json.loads((PLAN / "pull_up_plan.json").read_text())
    edit(rec)
    (d / "pull_up_plan.json").write_text(json.dumps(rec))
    return d


@pytest.fixture(scope="module")
def pull_up():
    return read_plan(PLAN, "pull-up")


def test_missing_plan_is_refused(tmp_path):
    with pytest.raises(ValueError, match="no such directory"):
        read_plan(tmp_path / "nothing", "pull-up")
    with pytest.raises(ValueError, match="expected one pull_up_plan.json"):
        read_plan(tmp_path, "pull-up")
    with pytest.raises(ValueError, match="immelmann_plan.json"):
        read_plan(PLAN, "immelmann")


def test_plan_of_other_tables_is_refused(tmp_path):
    d = _edited(tmp_path, lambda r: r.update(tables="rans coarse fused 2026"))
    with pytest.raises(ValueError, match="planned on tables 'rans coarse fused 2026'"):
        read_plan(d, "pull-up")


def test_plan_outside_the_envelope_is_refused(tmp_path):
    """alpha of one node pushed to 40 deg (the tables stop at 30 deg)."""
    def edit(r):
        r["solution"]["states"][10][4] = math.radians(40.0)
    with pytest.raises(ValueError, match=r"alpha_deg = 4\d.* outside the table envelope \[-15, 30\]"):
        read_plan(_edited(tmp_path, edit), "pull-up")


def test_plan_of_another_aircraft_is_refused(tmp_path):
    d = _edited(tmp_path, lambda r: r["aircraft"].update(mass_kg=r["aircraft"]["mass_kg"] * 1.5))
    with pytest.raises(ValueError, match="aircraft mass_kg .* another aircraft"):
        read_plan(d, "pull-up")


def test_pull_up_is_symmetric_and_replays_on_the_half_span(pull_up):
    """The symmetric pull-up (lateral states below 1e-10) gets the half span; its spline passes the nodes."""
    sym = symmetry(pull_up)
    assert sym["symmetric"] and sym["beta"] < 1e-10 and sym["p"] < 1e-10
    sp = pull_up.spline()
    assert np.abs(sp.all(pull_up.time) - pull_up.states).max() < 1e-9
    assert pull_up.time[0] == 0.0 and pull_up.time[-1] == pytest.approx(15.0)
    assert np.all(np.diff(pull_up.time) > 0)


def test_half_span_is_refused_for_an_asymmetric_plan(tmp_path):
    """A sideslip of 1 deg at one node: the half span is refused, naming beta."""
    def edit(r):
        r["solution"]["states"][12][5] = math.radians(1.0)
    d = _edited(tmp_path, edit)
    with pytest.raises(ValueError, match="span = 'half': plan 'pull-up' is not symmetric .*'beta'"):
        build_replay(ReplaySettings(level="tiny", span="half"), d)
