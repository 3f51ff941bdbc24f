"""The ``trim`` manoeuvre end to end, against its known optimum (zero effector rates, the trim
state held), with its outputs, its JSBSim script and its JSBSim check.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from saccon_fdm.cli.main import main
from saccon_fdm.manoeuvres import PlanSettings, check_plan, plan, write_outputs
from saccon_fdm.manoeuvres.plots import draw_plan


@pytest.fixture(scope="module")
def trim_plan():
    """The trim plan with the (opt-in) polish on the exact linear tables, which converges here (no
    active bound, no kink at the optimum): the known optimum is checked on JSBSim's own tables.
    """
    return plan("trim", settings=PlanSettings(polish=True))


def test_trim_manoeuvre_reaches_the_known_optimum(trim_plan):
    s = trim_plan.solution
    assert s.status == "optimal"
    assert s.objective < 1e-10
    x0 = trim_plan.problem.initial_state
    assert np.abs(s.states[:, 3:] - x0[3:]).max() < 1e-6
    assert np.abs(s.controls).max() < 1e-6
    assert s.states[-1, 0] == pytest.approx(80.0 * 10.0, rel=1e-6)
    assert [h["aero_method"] for h in trim_plan.history] == ["bspline", "linear"]


def test_outputs_are_written(trim_plan, tmp_path):
    paths = write_outputs(trim_plan, tmp_path, draw=draw_plan)
    for key in ("nodes_csv", "history_csv", "plan_json", "trajectory_png", "history_png", "jsbsim_script"):
        assert (tmp_path / paths[key].split(str(tmp_path) + "/")[-1]).exists(), key
    rows = np.loadtxt(paths["history_csv"], delimiter=",")
    assert rows.shape[1] == 21 and rows[-1, 0] == pytest.approx(10.0)
    record = json.loads(open(paths["plan_json"]).read())
    assert record["summary"]["status"] == "optimal" and record["spec"]["name"] == "trim"


def _fly_trim_script(root, latitude_deg=None):
    """Run the trim plan's script (optionally with the IC moved to ``latitude_deg``); (dh [m], dV [m/s])."""
    from saccon_fdm.sim.jsbsim_session import FT, run_script

    if latitude_deg is not None:
        ic = Path(root) / "aircraft" / "SACCON" / "plan_trim.xml"
        text = re.sub(r"<latitude unit=\"DEG\">[^<]*</latitude>", f'<latitude unit="DEG"> {latitude_deg} </latitude>',
                      ic.read_text())
        ic.write_text(text)
    log = run_script(root, "scripts/saccon_plan_trim.xml", ["position/h-sl-ft", "velocities/vt-fps"])
    assert log["end_time"] == pytest.approx(10.0, abs=0.02)
    return log["final"]["position/h-sl-ft"] * FT - 305.0, log["final"]["velocities/vt-fps"] * FT - 80.0


def test_jsbsim_script_flies_the_plan(trim_plan, tmp_path):
    """The generated script holds the trim for its 10 s on JSBSim's default rotating WGS84 Earth:
    within 0.3 m of the planned altitude and 0.03 m/s of the speed (measured +0.04 m, -0.004 m/s).

    The script's initial conditions are our model's: the engine is started at the planned throttle
    before JSBSim's initialisation (an IC file's ``<running>`` starts it at full throttle and the
    spool-down transient gives +0.6 m/s, then a phugoid climb of 4.5 m in 10 s), and the IC lies at
    the latitude where WGS84's normal gravity at 305 m equals our g0 = 9.80665 m/s^2 (46.54 deg).
    What remains of the rotating Earth is the Coriolis acceleration, horizontal for this northward
    heading (2 Omega V sin(lat) = 0.008 m/s^2), and the transport rate V^2 / R (1e-3 m/s^2).
    """
    paths = write_outputs(trim_plan, tmp_path)
    dh, dv = _fly_trim_script(paths["jsbsim_root"])
    assert abs(dh) < 0.3 and abs(dv) < 0.03, (dh, dv)


def test_jsbsim_script_at_the_equator_climbs_by_the_gravity_deficit(trim_plan, tmp_path):
    """The same script with its IC moved to the equator: WGS84's normal gravity there (9.7803 m/s^2
    on the ellipsoid, 9.7794 at 305 m: gravitation 9.8133 less the centrifugal Omega^2 R = 0.0339)
    is 0.28 % below the g0 the plan is trimmed with, so the lift exceeds the weight by 0.027 m/s^2
    and the aircraft climbs: 0.5 a t^2 = 1.4 m at constant excess, less as the phugoid trades speed
    for height.  Bounded: 0.5 m < dh < 1.4 m and -0.3 m/s < dV < 0 (measured +0.95 m, -0.10 m/s).
    """
    paths = write_outputs(trim_plan, tmp_path)
    dh, dv = _fly_trim_script(paths["jsbsim_root"], latitude_deg=0.0)
    assert 0.5 < dh < 1.4 and -0.3 < dv < 0.0, (dh, dv)


def test_jsbsim_check_passes(trim_plan):
    chk = check_plan(trim_plan)
    assert chk.passed, chk.failures
    assert chk.max_derivative_rel_error < 2e-3
    assert chk.max_state_error["position_m"] < 0.05 and chk.open_loop_state_error["angles_deg"] < 0.05


def test_cli_plan_list_and_plan(tmp_path, capsys):
    assert main(["plan", "--list", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert "lazy-eight-fast" in listed["manoeuvres"]
    assert main(["plan", "trim", "--json", "--no-plots", "--out", str(tmp_path / "trim")]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "optimal" and out["final_time_s"] == pytest.approx(10.0)
    assert {"solve_time_s", "nodes"} <= set(out)
    assert main(["plan", "no-such"]) == 2


def test_trim_plan_reports_its_discretisation_error(trim_plan):
    """The trim is an equilibrium: the EOM integrated between the nodes stay on the plan."""
    err = trim_plan.summary()["discretisation_error"]
    assert set(err) == {"position_m", "V_mps", "angles_deg", "rates_deg_s"}
    assert err["angles_deg"] < 1e-6 and err["rates_deg_s"] < 1e-6 and err["position_m"] < 1e-4
    assert all(h["max_normalised_error"] <= PlanSettings().refine_target for h in trim_plan.history)


def test_stored_plan_is_read_back_exactly_and_checked_without_planning(trim_plan, tmp_path, capsys):
    """``saccon-fdm check NAME --plan DIR`` flies the written plan (no new solve): the nodes read
    back from NAME_plan.json equal the plan's to the last bit, and the check passes.
    """
    from saccon_fdm.manoeuvres.stored import load_plan

    write_outputs(trim_plan, tmp_path, jsbsim=False)
    stored = load_plan(tmp_path, name="trim")
    assert stored.solution.grid == trim_plan.solution.grid
    assert np.array_equal(stored.solution.states, trim_plan.solution.states)
    assert np.array_equal(stored.solution.controls, trim_plan.solution.controls)
    assert stored.problem.aero_method == trim_plan.problem.aero_method
    capsys.readouterr()
    assert main(["check", "trim", "--plan", str(tmp_path), "--json"]) == 0
    text = capsys.readouterr().out  # JSBSim may write a line of its own before the JSON object
    out = json.loads(text[text.find("{"):])
    assert out["passed"] and out["nodes"] == trim_plan.solution.grid.num_nodes
    with pytest.raises(ValueError, match="pull_up_plan.json"):
        load_plan(tmp_path, name="pull-up")
