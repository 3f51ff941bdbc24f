"""``saccon-fdm derivatives build``: CFD dynamic derivatives into the table set and the JSBSim export.

References: the table model of thesis Eq. 3.47 (dynamic terms against alpha); the derivatives
of a run are those its ``derivatives.json`` states (exact copies, tolerance 1e-9 after the
CSV round trip of the table set, 1e-6 in the JSBSim XML, which prints 6 significant digits or more).

The end-to-end test runs a real forced pitch oscillation on the tiny grid level (1.7k cells, a
few steps: its derivatives test the plumbing, not the aerodynamics) and exports the aircraft.
"""
import json
import math

import numpy as np
import pytest
from lxml import etree

from saccon_fdm.oscillation.tables import build_dynamic_tables, cfd_points, read_run
from saccon_fdm.tables.io import load_tables, read_tables


def _fake_run(path, alpha, cm, cl, mode="pitch", pivot_x=None):
    path.mkdir(parents=True)
    run = {"mode": mode, "alpha0_deg": alpha, "k": 0.015, "periodic": True,
           "CLq_bar": {"single_point": cl + 0.1, "lrm": cl + 0.2, "fourier": cl},
           "Cmq_bar": {"single_point": cm + 0.1, "lrm": cm + 0.2, "fourier": cm},
           "settings": {"mach": 0.3, "level": "coarse", "amplitude_deg": 5.0, "pivot_x": pivot_x}}
    (path / "derivatives.json").write_text(json.dumps(run))
    return path


def test_cfd_values_inside_their_range_low_fidelity_outside(tmp_path):
    base = load_tables()
    runs = {str(d): read_run(d) for d in (_fake_run(tmp_path / "a5", 5.0, -1.5, 2.0),
                                          _fake_run(tmp_path / "a15", 15.0, -2.5, 3.0))}
    model, rows = build_dynamic_tables(base, cfd_points(runs, "fourier"))
    cm = model.dynamic["Cm_q"]
    assert cm(np.array(5.0)) == pytest.approx(-1.5, abs=1e-12)
    assert cm(np.array(15.0)) == pytest.approx(-2.5, abs=1e-12)
    assert cm(np.array(10.0)) == pytest.approx(-2.0, abs=1e-12)          # linear between the runs
    old = base.dynamic["Cm_q"]
    for a in old.axes[0].array:
        if a < 5.0 or a > 15.0:                                          # low fidelity kept outside
            assert cm(np.array(a)) == pytest.approx(float(old(np.array(a))), abs=1e-12)
    assert model.dynamic["Cl_p"] is base.dynamic["Cl_p"]                 # no run: untouched
    src = model.provenance.settings["dynamic_sources"]["Cm_q"]
    assert [p["alpha_deg"] for p in src["cfd"]] == [5.0, 15.0] and src["cfd"][0]["method"] == "fourier"
    assert src["low_fidelity_source"] == base.provenance.source
    by = {(r["coefficient"], r["alpha_deg"]): r["source"] for r in rows}
    assert by[("Cm_q", 5.0)] == "rans" and by[("Cm_q", 10.0)] == "rans (interpolated)"
    assert by[("Cm_q", float(old.axes[0].array[-1]))] == base.provenance.source
    lrm = build_dynamic_tables(base, cfd_points(runs, "lrm"))[0]
    assert lrm.dynamic["CL_q"](np.array(5.0)) == pytest.approx(2.2, abs=1e-12)


def test_bad_runs_are_refused_naming_the_problem(tmp_path):
    with pytest.raises(FileNotFoundError, match="derivatives.json"):
        read_run(tmp_path)
    runs = {"about_cg": read_run(_fake_run(tmp_path / "cg", 5.0, -1.0, 2.0, pivot_x=0.5))}
    with pytest.raises(ValueError, match="pivot_x = 0.5"):
        cfd_points(runs)
    runs = {str(d): read_run(d) for d in (_fake_run(tmp_path / "x", 5.0, -1.0, 2.0),
                                          _fake_run(tmp_path / "y", 5.0, -1.1, 2.1))}
    with pytest.raises(ValueError, match="second run"):
        cfd_points(runs)
    with pytest.raises(ValueError, match="method"):
        cfd_points(runs, "spline")


def _xml_table(root, name):
    doc = etree.parse(str(root / "aircraft" / "SACCON" / "SACCON.xml"))
    fn = doc.find(f".//function[@name='aero/coefficient/{name}']")
    rows = np.array([[float(x) for x in line.split()] for line in fn.find(".//tableData").text.split("\n")
                     if line.strip()])
    return rows


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    """A forced pitch oscillation on the tiny grid: steady start of 10 iterations, two periods of 8 steps."""
    from saccon_fdm.oscillation.run import OscillationSettings, run_oscillation

    out = tmp_path_factory.mktemp("osc") / "pitch_a5"
    s = OscillationSettings(mode="pitch", alpha0_deg=5.0, amplitude_deg=2.0, k=0.05, level="tiny",
                            steady_iterations=10, periods=2, steps_per_period=8, inner_iterations=2)
    return out, run_oscillation(s, out)


def test_tiny_oscillation_into_tables_and_jsbsim(tiny_run, tmp_path):
    from saccon_fdm.cli.main import main
    from saccon_fdm.sim.jsbsim_session import new_fdm

    run_dir, summary = tiny_run
    assert summary["steps"] == 16 and (run_dir / "history.csv").is_file()
    tables = tmp_path / "tables"
    assert main(["derivatives", "build", "--from", str(run_dir), "--out", str(tables), "--json"]) == 0
    model = read_tables(tables)
    for key, term in (("CLq_bar", "CL_q"), ("Cmq_bar", "Cm_q")):
        v = summary[key]["fourier"]
        assert math.isfinite(v)
        assert model.dynamic[term](np.array(5.0)) == pytest.approx(v, abs=1e-9)
    assert (tables / "dynamic_sources.csv").read_text().count(",rans\n") >= 2
    manifest = json.loads((tables / "manifest.json").read_text())
    assert manifest["provenance"]["settings"]["dynamic_sources"]["Cm_q"]["cfd"][0]["run"] == run_dir.name
    root = tmp_path / "jsbsim"
    # the CG at the MRP: the rate derivatives reach the aircraft unchanged
    assert main(["export", "jsbsim", "--tables", str(tables), "--root", str(root), "--cg", "0.6"]) == 0
    for key, term in (("CLq_bar", "CL_q"), ("Cmq_bar", "Cm_q")):
        rows = _xml_table(root, term)
        at = rows[np.isclose(rows[:, 0], 5.0)]
        assert at.shape == (1, 2) and at[0, 1] == pytest.approx(summary[key]["fourier"], rel=1e-6, abs=1e-9)
    fdm = new_fdm(root)
    assert fdm.load_ic("cruise", True)
    fdm.run_ic()
    assert math.isfinite(fdm["position/h-sl-ft"])
