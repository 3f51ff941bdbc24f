"""Steady RANS polar: alpha lists, settings, the incremental and resumable CSV, the plot, the CLI.

The solver factory is injected: a fake returning fixed SteadyResult-like objects (counting its
calls), or the NACA 0012 TMR case for a handful of iterations where a real solver is needed.
"""
from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from saccon_fdm.plots.fields import write_fields
from saccon_fdm.rans import polar as P
from saccon_fdm.rans.polar import FieldsRequest, PolarSettings, parse_alpha_list, polar_stem, read_polar, run_polar

GRIDS = Path(__file__).resolve().parents[1] / "data" / "grids"
PNG = b"\x89PNG\r\n\x1a\n"


# ----------------------------------------------------------------------------- alpha lists
@pytest.mark.parametrize("text, expected", [
    ("0:20:2.5", [0.0, 2.5, 5.0, 7.5, 10.0, 12.5, 15.0, 17.5, 20.0]),
    ("0:1:0.1", [round(0.1 * k, 10) for k in range(11)]),        # the end survives float noise
    ("0:10:4", [0.0, 4.0, 8.0]),                                  # the end is not on a step
    ("12.5", [12.5]),
    ("0, 5,12.5", [0.0, 5.0, 12.5]),
    ("-5:5:5,12.5,15", [-5.0, 0.0, 5.0, 12.5, 15.0]),
    ("15,10,5", [15.0, 10.0, 5.0]),                               # order kept
])
def test_parse_alpha_list(text, expected):
    assert parse_alpha_list(text) == pytest.approx(tuple(expected), abs=1e-12)
    assert parse_alpha_list(text)[-1] == expected[-1]


@pytest.mark.parametrize("text, match", [
    ("", "start:stop:step"), ("   ", "start:stop:step"), ("abc", "'abc' is not a number"),
    ("0:10", "three numbers"), ("0:10:2:3", "three numbers"), ("0:10:0", "step must be > 0"),
    ("0:10:-1", "step must be > 0"), ("10:0:1", "start 10 > stop 0"), ("0,0", "appears twice"),
    ("0:10:5,10", "appears twice"), ("nan", "not finite"), ("0,,5", "empty item"), ("95", "outside"),
    ("0:x:1", "stop 'x' is not a number"),
])
def test_parse_alpha_list_rejects(text, match):
    with pytest.raises(ValueError, match=match):
        parse_alpha_list(text)


@pytest.mark.parametrize("kw, match", [
    ({"config": "xle"}, "config"), ({"span": "quarter"}, "span"), ({"mach": 1.2}, "mach"),
    ({"reynolds": -1.0}, "reynolds"), ({"beta_deg": 20.0}, "beta_deg"), ({"max_iterations": 0}, "max_iterations"),
    ({"model": "a,b"}, "model"), ({"delta_ail_deg": math.inf}, "delta_ail_deg"),
])
def test_polar_settings_validation(kw, match):
    with pytest.raises(ValueError, match=match):
        PolarSettings(**kw)


# ----------------------------------------------------------------------------- fake solver
def _forces(a):
    return {"CL": 0.043 * a, "CD": 0.01 + 0.0015 * a * a / 10, "Cm": -0.002 * a, "CY": 0.0, "Cl": 0.0, "Cn": 0.0,
            "CD_p": 0.005 + 0.0015 * a * a / 10, "CD_v": 0.005}


class FakeSolver:
    """A SteadySolver stand-in: ``run()`` returns fixed results; 15 deg does not converge."""

    def __init__(self, calls, alpha_deg, check=None, **kw):
        self.alpha_deg, self.kw, self.calls, self.check = alpha_deg, kw, calls, check
        self.residual_drop = 1e-9

    def run(self, callback=None):
        self.calls.append(self.alpha_deg)
        if self.check:
            self.check(self)
        ok = self.alpha_deg != 15.0
        hist = SimpleNamespace(residuals=[np.ones(5), np.full(5, 1e-9)])
        return SimpleNamespace(converged=ok, reason="residual drop" if ok else "max_iterations", iterations=7,
                               wall_time=0.01, forces=_forces(self.alpha_deg), history=hist)


def _factory(calls, check=None):
    def make(**kw):
        return FakeSolver(calls, check=check, **kw)
    return make


def test_rows_are_written_as_each_angle_completes(tmp_path):
    csv = tmp_path / "polar.csv"
    seen = []

    def check(solver):        # when an angle starts, every earlier angle's row is on disk already
        seen.append(sorted(float(r["alpha_deg"]) for r in read_polar(csv)))

    calls = []
    res = run_polar(PolarSettings(), [0.0, 5.0, 10.0], csv, _factory(calls, check), plot=False)
    assert calls == [0.0, 5.0, 10.0]
    assert seen == [[], [0.0], [0.0, 5.0]]
    rows = read_polar(csv)
    assert [float(r["alpha_deg"]) for r in rows] == [0.0, 5.0, 10.0]
    assert tuple(rows[0]) == P.COLUMNS
    r = rows[2]
    assert float(r["CL"]) == pytest.approx(0.43) and r["converged"] == "True" and r["reason"] == "residual drop"
    assert float(r["residual_drop"]) == 1e-9 and len(r["residual_norms"].split()) == 5
    assert (r["config"], r["level"], r["model"], float(r["mach"]), float(r["reynolds"])) == (
        "sle",
        "coarse",
        "bsl",
        0.17,
        1.6e6,
    )
    assert csv.read_text().startswith("# saccon_fdm steady RANS polar; code_version ")
    assert res.ran == [0.0, 5.0, 10.0] and res.resumed == [] and res.all_converged


def test_resume_skips_angles_with_the_same_settings(tmp_path):
    csv = tmp_path / "polar.csv"
    calls = []
    run_polar(PolarSettings(), parse_alpha_list("0:10:5"), csv, _factory(calls), plot=False)
    calls.clear()
    res = run_polar(PolarSettings(), parse_alpha_list("0:15:5"), csv, _factory(calls), plot=False)
    assert calls == [15.0]                                  # only the new angle
    assert res.resumed == [0.0, 5.0, 10.0] and res.ran == [15.0]
    assert [float(r["alpha_deg"]) for r in res.rows] == [0.0, 5.0, 10.0, 15.0]
    assert not res.all_converged                            # the fake's 15 deg
    calls.clear()
    run_polar(PolarSettings(), [0.0, 15.0], csv, _factory(calls), plot=False)
    assert calls == []                                      # unconverged rows count as done ...
    run_polar(PolarSettings(), [0.0, 15.0], csv, _factory(calls), plot=False, retry_unconverged=True)
    assert calls == [15.0]                                  # ... unless asked to retry
    calls.clear()
    res = run_polar(PolarSettings(model="sst", mach=0.2), [0.0, 5.0], csv, _factory(calls), plot=False)
    assert calls == [0.0, 5.0]                              # other settings: run again, same file
    assert len(read_polar(csv)) == 4 + 1 + 2


def test_foreign_csv_is_refused(tmp_path):
    csv = tmp_path / "other.csv"
    csv.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not those of a polar"):
        run_polar(PolarSettings(), [0.0], csv, _factory([]), plot=False)
    with pytest.raises(ValueError, match="must end in .csv"):
        run_polar(PolarSettings(), [0.0], tmp_path / "x.txt", _factory([]), plot=False)


def test_divergence_is_recorded_and_the_polar_goes_on(tmp_path):
    from cfd.solver.steady import DivergenceError

    calls = []

    def check(solver):
        if solver.alpha_deg == 5.0:
            raise DivergenceError("diverged at iteration 3", 0, (1, 2, 3), 3, "negative pressure")

    res = run_polar(PolarSettings(), [0.0, 5.0, 10.0], tmp_path / "p.csv", _factory(calls, check), plot=False)
    assert calls == [0.0, 5.0, 10.0]
    r = res.rows[1]
    assert r["converged"] == "False" and r["reason"] == "diverged: negative pressure" and r["iterations"] == "3"
    assert math.isnan(float(r["CL"]))


def test_plot_is_written_next_to_the_csv(tmp_path):
    csv = tmp_path / "sle.csv"
    from saccon_fdm.plots.polar import plot_polar

    res = run_polar(PolarSettings(), parse_alpha_list("0:15:5"), csv, _factory([]), plot=plot_polar)
    assert res.plot_path == tmp_path / "sle.png"
    assert res.plot_path.read_bytes()[:8] == PNG


def test_lowfi_overlay_data():
    from saccon_fdm.cli.common import load_tables
    from saccon_fdm.plots.polar import lowfi_polar

    tables = load_tables(None)                              # the embedded SLE vortex-lattice set
    lf = lowfi_polar("sle", 0.17, [0.0, 12.5])
    for c in ("CL", "CD", "Cm"):
        assert lf[c] == pytest.approx(tables.baseline[c](0.17, np.array([0.0, 12.5]), 0.0), rel=1e-12)
    assert lf["CL"][1] > lf["CL"][0] and "low fidelity" in lf["label"]
    assert lowfi_polar("rle", 0.17, [0.0]) is None          # no embedded RLE tables
    assert lowfi_polar("sle", 0.5, [0.0]) is None           # outside the table envelope


def test_warm_start_uses_the_previous_converged_state(tmp_path):
    shapes = [(5, 6, 5, 5)]

    class Warm(FakeSolver):
        def __init__(self, calls, alpha_deg, **kw):
            super().__init__(calls, alpha_deg)
            self.system = SimpleNamespace(nvar=5, pad_shapes=[s[1:] for s in shapes])
            self.W, self.started = [np.full(shapes[0], alpha_deg)], None
            self.ctl = P.dataclasses.make_dataclass("Ctl", [("max_iterations", int)], frozen=True)(500)

        def initialise(self, W):
            self.started = W[0].copy()
            self.W = W

    made = []

    def factory(**kw):
        made.append(Warm([], **kw))
        return made[-1]

    run_polar(PolarSettings(warm_start=True, max_iterations=9), [10.0, 15.0, 20.0], tmp_path / "w.csv", factory,
              plot=False)
    assert made[0].started is None
    assert np.all(made[1].started == 10.0)                 # from the 10 deg state
    assert np.all(made[2].started == 10.0)                 # 15 deg did not converge: still the 10 deg state
    assert all(m.ctl.max_iterations == 9 for m in made)


# ----------------------------------------------------------------------------- real solver
def _naca_factory(calls):
    from cfd.verification.tmr import naca0012, rans_control

    def make(alpha_deg, **kw):
        calls.append(alpha_deg)
        return naca0012(GRIDS / "n0012_113-33.p2dfmt", model="sa", alpha_deg=alpha_deg,
                        control=rans_control(max_iterations=50))
    return make


def test_naca_polar_with_fields_and_restart(tmp_path):
    calls = []
    settings = PolarSettings(max_iterations=2)
    fields = FieldsRequest(tmp_path / "fields", write_fields, alphas_deg=(4.0,), stations=(0.25, 0.5))
    res = run_polar(settings, [0.0, 4.0], tmp_path / "n.csv", _naca_factory(calls), fields=fields, plot=False)
    assert [r["iterations"] for r in res.rows] == ["2", "2"]      # max_iterations replaced the control's 50
    assert float(res.rows[1]["CL"]) > float(res.rows[0]["CL"])
    assert list(res.fields) == [4.0]
    f = res.fields[4.0]
    for k in ("cp", "vorticity"):
        assert f[k].read_bytes()[:8] == PNG
    assert f["restart"].name == "sle_coarse_bsl_M0.17_a4_restart.npz"
    # the restart redraws the pictures without running
    for p in (f["cp"], f["vorticity"]):
        p.unlink()
    calls.clear()
    again = P.fields_from_restart(
        f["restart"], tmp_path / "redraw", write_fields, stations=(0.5,), solver_factory=_naca_factory(calls)
    )
    assert calls == [4.0] and again["vorticity"].exists() and again["cp"].exists()
    # a resumed angle whose pictures are gone is redrawn from its restart
    calls.clear()
    res = run_polar(settings, [0.0, 4.0], tmp_path / "n.csv", _naca_factory(calls), fields=fields, plot=False)
    assert res.resumed == [0.0, 4.0] and calls == [4.0] and res.fields[4.0]["cp"].exists()


def test_warm_start_from_the_restart_of_a_resumed_converged_angle(tmp_path):
    """A rerun with warm start: the angle after a converged, resumed one starts from that
    angle's restart file (its interior state exactly).
    """
    from cfd.io.restart import read_restart

    settings = PolarSettings(max_iterations=2, warm_start=True)
    fields = FieldsRequest(tmp_path / "fields", write_fields, alphas_deg=(4.0,), stations=(0.5,))
    csv = tmp_path / "n.csv"
    run_polar(settings, [4.0], csv, _naca_factory([]), fields=fields, plot=False)
    rst = tmp_path / "fields" / "sle_coarse_bsl_M0.17_a4_restart.npz"
    assert rst.exists()
    # 2 iterations do not converge: mark the row converged, as a longer run would have left it
    text = csv.read_text()
    assert ",False," in text
    csv.write_text(text.replace(",False,", ",True,"))
    started = {}

    def factory(alpha_deg, **kw):
        sol = _naca_factory([])(alpha_deg, **kw)
        run = sol.run

        def recording_run(callback=None):
            if sol.W is None:
                sol.initialise()
            started[alpha_deg] = [sol.sys.interior(sol.W, b).copy() for b in range(len(sol.W))]
            return run(callback)
        sol.run = recording_run
        return sol
    res = run_polar(settings, [4.0, 6.0], csv, factory, fields=fields, plot=False)
    assert res.resumed == [4.0] and res.ran == [6.0]
    saved = read_restart(rst)["W"]
    assert all(np.array_equal(a, b) for a, b in zip(started[6.0], saved))
    # without warm start the 6 deg angle starts from the free stream
    started.clear()
    run_polar(PolarSettings(max_iterations=2), [4.0, 7.0], csv, factory, fields=fields, plot=False)
    assert not np.array_equal(started[7.0][0], saved[0])


def test_an_interrupted_angle_continues_from_its_checkpoint(tmp_path):
    """run_polar writes the running angle's state every ``checkpoint_every`` iterations; after
    an interruption (Ctrl-C in the third iteration) the rerun starts that angle from the last
    checkpoint (state and CFL), and removes the checkpoint once the row is written.
    """
    from cfd.io.restart import read_restart

    csv = tmp_path / "c.csv"
    settings = PolarSettings(max_iterations=6)

    def interrupt(solver):
        if len(solver.history.iteration) == 3:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        run_polar(settings, [4.0], csv, _naca_factory([]), plot=False, checkpoint_every=2, iteration_callback=interrupt)
    ck = tmp_path / "c_checkpoints" / "sle_coarse_bsl_M0.17_a4.npz"
    assert ck.exists() and read_polar(csv) == []
    saved = read_restart(ck)
    assert saved["iteration"] == 1 and saved["cfl"] > 0            # written after the second iteration
    started = {}

    def factory(alpha_deg, **kw):
        sol = _naca_factory([])(alpha_deg, **kw)
        run = sol.run

        def recording_run(callback=None):
            started["W"] = [sol.sys.interior(sol.W, b).copy() for b in range(len(sol.W))]
            started["cfl"] = sol.cfl
            return run(callback)
        sol.run = recording_run
        return sol
    res = run_polar(settings, [4.0], csv, factory, plot=False, checkpoint_every=2)
    assert res.ran == [4.0] and len(read_polar(csv)) == 1
    assert all(np.array_equal(a, b) for a, b in zip(started["W"], saved["W"])) and started["cfl"] == saved["cfl"]
    assert not ck.exists()
    with pytest.raises(ValueError, match="checkpoint_every"):
        run_polar(settings, [4.0], csv, factory, plot=False, checkpoint_every=-1)


# ----------------------------------------------------------------------------- CLI
def test_cli_bad_alpha_exits_2(tmp_path, capsys):
    from saccon_fdm.cli.main import main

    rc = main(["cfd", "polar", "--alpha", "0:20:-2.5", "--out", str(tmp_path / "p.csv")])
    assert rc == 2
    err = capsys.readouterr().err
    assert "alpha = '0:20:-2.5'" in err and "step must be > 0" in err
    assert not (tmp_path / "p.csv").exists()
    assert main(["cfd", "polar", "--alpha", "0:10:5", "--out", str(tmp_path / "p.csv"), "--fields-alpha", "5"]) == 2
    assert main(["cfd", "polar", "--alpha", "0:10:5", "--out", str(tmp_path / "p.csv"), "--fields", str(tmp_path),
                 "--fields-alpha", "7"]) == 2
    assert "not in the polar's angles" in capsys.readouterr().err


def _fake_run_sample(calls):
    from saccon_fdm.rans.sample import RansOutcome

    def run_sample(*, alpha_deg, **kw):
        calls.append(alpha_deg)
        f = _forces(alpha_deg)
        ok = alpha_deg != 15.0
        return RansOutcome({c: f[c] for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn")},
                           {"CL_p": f["CL"], "CL_v": 0.0, "CD_p": f["CD_p"], "CD_v": f["CD_v"]}, ok,
                           "residual drop" if ok else "max_iterations", 7, 1e-9, 0.01, "half")
    return run_sample


def test_cli_polar_runs_and_resumes(tmp_path, capsys, monkeypatch):
    """The polar's ledger is the sample store (next to --out); the CSV and the plot are views."""
    from saccon_fdm.cli.main import main
    from saccon_fdm.rans import sample as S

    calls = []
    monkeypatch.setattr(S, "run_sample", _fake_run_sample(calls))
    out = tmp_path / "polar.csv"
    argv = ["cfd", "polar", "--config", "sle", "--mach", "0.17", "--alpha", "0:10:5", "--level", "coarse", "--out",
            str(out), "--model", "bsl", "--max-iterations", "20", "--no-plots"]
    assert main(argv) == 0
    assert calls == [0.0, 5.0, 10.0] and out.exists() and not out.with_suffix(".png").exists()
    assert out.with_suffix(".sqlite").exists()
    text = capsys.readouterr().out
    assert "alpha  10.000 deg: CL  0.43000" in text and "3 run, 0 from the store" in text
    assert main(argv[:7] + ["0:15:5"] + argv[8:-1] + ["--plots"]) == 1    # 15 deg does not converge
    assert calls == [0.0, 5.0, 10.0, 15.0] and out.with_suffix(".png").exists()
    assert "1 run, 3 from the store" in capsys.readouterr().out
    rows = read_polar(out)
    assert [float(r["alpha_deg"]) for r in rows] == [0.0, 5.0, 10.0, 15.0]
    assert [r["converged"] for r in rows] == ["True", "True", "True", "False"]
    assert float(rows[2]["CL"]) == pytest.approx(0.43) and float(rows[2]["CD_v"]) == pytest.approx(0.005)


def test_committed_polar_csv_imports_into_a_store_and_compares(tmp_path, capsys):
    """docs/img/saccon_coarse_bsl_polar.csv into a store: same rows back (values to the
    digit), and ``cfd compare`` gives the same table from the store as from the CSV.
    """
    from saccon_fdm.campaign.polar_store import import_polar_csv, polar_rows
    from saccon_fdm.cli.main import main

    csv = Path(__file__).resolve().parents[2] / "docs" / "img" / "saccon_coarse_bsl_polar.csv"
    store = tmp_path / "polar.sqlite"
    ids = import_polar_csv(csv, store)
    original = {float(r["alpha_deg"]): r for r in read_polar(csv)}
    assert len(ids) == len(original)
    assert import_polar_csv(csv, store) == ids                           # again: nothing new
    for r in polar_rows(store):
        o = original[float(r["alpha_deg"])]
        for c in ("CL", "CD", "Cm", "CD_p", "CD_v", "iterations", "converged", "reason"):
            assert r[c] == o[c] or float(r[c]) == float(o[c]), c
    assert main(["cfd", "compare", str(csv), "--no-lowfi"]) == 0
    from_csv = capsys.readouterr().out
    assert main(["cfd", "compare", str(store), "--no-lowfi"]) == 0
    assert capsys.readouterr().out == from_csv


def test_cli_forwards_other_subcommands(capsys):
    from saccon_fdm.cli.main import main

    assert main(["cfd", "quality", str(GRIDS / "n0012_113-33.p2dfmt")]) == 0
    assert "negative volumes 0" in capsys.readouterr().out
    assert main(["cfd", "--help"]) == 0
    assert "polar" in capsys.readouterr().out


def test_polar_settings_hold_one_rans_case():
    """One set of case fields: a polar's settings are a RansSettings (validated there) plus the
    polar's own options; the factory gets the case's fields at each angle.
    """
    from saccon_fdm.rans import RansSettings

    s = PolarSettings(model="sst", mach=0.2, limiter="minmod", max_iterations=5)
    assert s.case == RansSettings(model="sst", mach=0.2, limiter="minmod")
    assert (s.model, s.mach, s.level) == ("sst", 0.2, "coarse")
    assert PolarSettings(s.case, max_iterations=5) == s
    args = s.solver_arguments(4.0)
    assert args == dict(s.case.as_dict(), alpha_deg=4.0) and args["limiter"] == "minmod"
    with pytest.raises(ValueError, match="alpha_deg"):
        PolarSettings(alpha_deg=5.0)
    with pytest.raises(ValueError, match="mach = 0.9"):      # the case's own range
        PolarSettings(mach=0.9)
    with pytest.raises(TypeError, match="not both"):
        PolarSettings(s.case, model="bsl")


def test_store_polar_warm_starts_and_draws_fields(tmp_path, monkeypatch):
    """A store polar (the CLI's ledger) with warm start and flow-field pictures: each angle
    after a converged one starts from that one's final state (its restart file), the pictures
    of the requested angle are drawn from the finished solver, a rerun reads the angles back
    from the store without computing them, continues the warm-start chain from the stored
    state, and redraws missing pictures from the restart file.  The cases are real tiny-grid
    solvers run for one iteration and declared converged (the machinery, not the physics).
    """
    from saccon_fdm.campaign.polar_store import run_store_polar
    from saccon_fdm.rans import sample as S
    from saccon_fdm.rans.case import saccon_control, saccon_solver

    seen = []

    def run_sample(*, alpha_deg, initial_state=None, on_finish=None, **kw):
        seen.append((alpha_deg, None if initial_state is None else Path(initial_state).name))
        solver = saccon_solver(level="tiny", alpha_deg=alpha_deg, mach=kw["mach"],
                               control=saccon_control(max_iterations=1))
        if initial_state is not None:
            assert S._warm(solver, Path(initial_state))
        solver.run()
        on_finish(solver)
        f = _forces(alpha_deg)
        return S.RansOutcome({c: f[c] for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn")},
                             {"CL_p": f["CL"], "CL_v": 0.0, "CD_p": f["CD_p"], "CD_v": f["CD_v"]}, True,
                             "residual drop", 1, 1e-9, 0.01, "half")

    monkeypatch.setattr(S, "run_sample", run_sample)
    settings = PolarSettings(level="tiny", warm_start=True, max_iterations=1)
    fields = FieldsRequest(tmp_path / "fields", write_fields, alphas_deg=(8.0,), stations=(0.5,))
    store = tmp_path / "p.sqlite"
    drawn = {}
    rows = run_store_polar(settings, [4.0, 8.0], store, fields=fields, on_fields=drawn.__setitem__)
    stem4, stem8 = (polar_stem(settings, a) for a in (4.0, 8.0))
    assert seen == [(4.0, None), (8.0, f"{stem4}_restart.npz")] and [r["converged"] for r in rows] == ["True"] * 2
    assert list(drawn) == [8.0] and drawn[8.0]["cp"].exists() and drawn[8.0]["restart"].exists()
    run_store_polar(settings, [4.0, 8.0, 12.0], store, fields=fields)
    assert seen[2:] == [(12.0, f"{stem8}_restart.npz")]                # 4 and 8 read back, not computed
    drawn[8.0]["cp"].unlink()
    again = {}
    run_store_polar(settings, [8.0], store, fields=fields, on_fields=again.__setitem__)
    assert len(seen) == 3 and again[8.0]["cp"].exists()              # redrawn from the restart file
