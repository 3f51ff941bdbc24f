"""One settings idiom: fields declared with :func:`cfd.fields.setting`, checked by :func:`cfd.fields.check_fields`.

Guards that a bad value raises a ``ValueError`` naming the class, the field, the value and what is
allowed (the range, or the choices), for the solver's helper itself and for the ``saccon_fdm``
settings classes that declare their fields with it; and that the helper imports without the solver.
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import pytest

from cfd.fields import SettingsError, check_fields, describe, setting

ROOT = Path(__file__).resolve().parents[1]


@dataclasses.dataclass(frozen=True)
class _Example:
    n: int = setting(10, lo=2, hi=60, integer=True, doc="panels")
    x: float = setting(0.5, lo=0.0, hi=1.0, lo_open=True, hi_open=True)
    kind: str = setting("a", choices=("a", "b"))
    free: float = 3.0

    def __post_init__(self):
        check_fields(self, "Example")


@pytest.mark.parametrize("kw, message", [
    ({"n": 1}, r"Example\.n = 1: must be >= 2 \(allowed \[2, 60\]\)"),
    ({"n": 61}, r"Example\.n = 61: must be <= 60 \(allowed \[2, 60\]\)"),
    ({"n": 10.0}, r"Example\.n = 10\.0: must be an integer"),
    ({"n": True}, r"Example\.n = True: must be an integer"),
    ({"x": 0.0}, r"Example\.x = 0\.0: must be > 0\.0 \(allowed \(0, 1\)\)"),
    ({"x": 1.0}, r"Example\.x = 1\.0: must be < 1\.0 \(allowed \(0, 1\)\)"),
    ({"x": float("nan")}, r"Example\.x = nan: must be a finite number"),
    ({"x": "0.5"}, r"Example\.x = '0\.5': must be a finite number"),
    ({"kind": "c"}, r"Example\.kind = 'c': allowed values are \['a', 'b'\]"),
])
def test_check_fields_names_field_value_and_what_is_allowed(kw, message):
    with pytest.raises(SettingsError, match=message):
        _Example(**kw)


def test_valid_values_pass_and_undeclared_fields_are_free():
    e = _Example(n=2, x=0.999, kind="b", free=-1e9)
    assert (e.n, e.x, e.kind, e.free) == (2, 0.999, "b", -1e9)
    assert issubclass(SettingsError, ValueError)


def test_a_field_with_default_none_is_optional():
    @dataclasses.dataclass(frozen=True)
    class Optional_:
        limit: int | None = setting(None, lo=1, integer=True)

        def __post_init__(self):
            check_fields(self, "Optional_")

    assert Optional_().limit is None and Optional_(3).limit == 3
    with pytest.raises(SettingsError, match=r"Optional_\.limit = 0: must be >= 1"):
        Optional_(0)


def test_describe_lists_the_declarations():
    rows = {r["name"]: r for r in describe(_Example)}
    assert rows["n"] == {"name": "n", "default": 10, "choices": None, "lo": 2, "hi": 60, "doc": "panels"}
    assert rows["kind"]["choices"] == ("a", "b")


def test_the_helper_imports_without_the_solver():
    """``cfd.fields`` is cheap: importing it (and the saccon_fdm settings classes) loads no solver module."""
    code = ("import sys, cfd.fields, saccon_fdm.lowfi.settings, saccon_fdm.aircraft.fullscale; "
            "print(sorted(m for m in sys.modules if m.startswith(('cfd.solver', 'cfd.settings', 'cfd.case'))))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def _classes():
    from saccon_fdm.aircraft.fullscale import ControlLimits, FullScaleAircraft
    from saccon_fdm.campaign.executors import ExecutorSettings
    from saccon_fdm.campaign.runner import CampaignSettings
    from saccon_fdm.conventions.reference import ReferenceGeometry
    from saccon_fdm.export.daveml.shots import ShotSettings
    from saccon_fdm.geometry.parameters import (
        AileronParameters,
        LeadingEdgeParameters,
        PlanformParameters,
        SectionParameters,
    )
    from saccon_fdm.grids.settings import GridLevel, GridSettings
    from saccon_fdm.lowfi.settings import VLMSettings
    from saccon_fdm.rans.case import RansSettings
    from saccon_fdm.rans.polar import PolarSettings
    from saccon_fdm.rans.source import RansSourceSettings
    from saccon_fdm.replay.scale import ModelScale
    from saccon_fdm.surrogate.adaptive import AdaptiveSettings
    from saccon_fdm.surrogate.fused_campaign import FusedSettings
    from saccon_fdm.surrogate.kriging import KrigingSettings
    from saccon_fdm.surrogate.store_tables import StoreTableSettings
    from saccon_fdm.tables.build import TableBreakpoints

    level = {"name": "t", "n_chord": 8, "n_wake": 8, "n_normal": 8, "n_span": 8, "n_tip_span": 4, "n_tip_thickness": 4,
             "tip_spacing": 0.05}
    return [
        (ControlLimits, {}, "tv_pitch_deg", 0.0),
        (FullScaleAircraft, {}, "cg_x_model", 5.0),
        (FullScaleAircraft, {}, "thrust_weight_ratio", 5.0),
        (ReferenceGeometry, {"area": 1.0, "chord": 1.0, "span": 1.0, "mrp_x": 0.0}, "chord", -1.0),
        (PlanformParameters, {}, "le_sweep_deg", 85.0),
        (SectionParameters, {}, "washout_deg", 40.0),
        (LeadingEdgeParameters, {}, "nose_length", 0.5),
        (AileronParameters, {}, "chord_fraction", 0.9),
        (GridLevel, level, "n_chord", 3),
        (GridLevel, level, "tip_spacing", 0.2),
        (GridSettings, {}, "farfield_chords", 2.0),
        (GridSettings, {}, "normal_smoothing", 51),
        (VLMSettings, {}, "n_span", 4),
        (VLMSettings, {}, "reynolds", 1e3),
        (AdaptiveSettings, {"budget": 10}, "batch_size", 0),
        (KrigingSettings, {}, "nugget", 1.0),
        (KrigingSettings, {}, "n_start", 0),
        (TableBreakpoints, {}, "dynamic_mach", 1.0),
        (CampaignSettings, {}, "batch_size", 0),
        (CampaignSettings, {}, "max_in_flight", 0),
        (ExecutorSettings, {}, "max_workers", 0),
        (RansSettings, {}, "mach", 0.7),
        (RansSettings, {}, "alpha_deg", 31.0),
        (RansSettings, {}, "corner_radius", -0.01),
        (RansSourceSettings, {}, "reynolds", 1e3),
        (RansSourceSettings, {}, "max_iterations", 0),
        (RansSourceSettings, {}, "threads", -1),
        (StoreTableSettings, {}, "min_samples", 2),
        (ShotSettings, {}, "n_random", -1),
        (ShotSettings, {}, "rel_tol", 0.0),
        (ShotSettings, {}, "rate_max_rad_s", 2.5),
        (ModelScale, {"v0": 80.0}, "v0", 0.0),
        (ModelScale, {"v0": 80.0}, "reynolds", 1e3),
        (FusedSettings, {}, "holdout", -1),
        (FusedSettings, {}, "batch_size", 0),
        (FusedSettings, {}, "n_candidates", 0),
        (PolarSettings, {}, "max_iterations", 0),
    ]


def _choice_classes():
    from saccon_fdm.report import ReportSettings

    return [
        (ReportSettings, {}, "config", "xle"),
    ]


@pytest.mark.parametrize("cls, base, name, bad", _choice_classes(), ids=lambda v: getattr(v, "__name__", None))
def test_saccon_settings_reject_values_outside_their_choices(cls, base, name, bad):
    """A choice field is declared with its choices, and a bad value names class, field, value and the choices."""
    declared = {f.name: f.metadata for f in dataclasses.fields(cls)}
    assert declared[name].get("choices")
    cls(**base)                                      # the defaults are valid
    with pytest.raises(SettingsError, match=rf"{cls.__name__}\.{name} = {bad!r}: allowed values are"):
        cls(**{**base, name: bad})


@pytest.mark.parametrize("cls, base, name, bad", _classes(), ids=lambda v: getattr(v, "__name__", None))
def test_saccon_settings_reject_out_of_range_values(cls, base, name, bad):
    """Each class names itself, the field and the value; the field is declared with a range."""
    declared = {f.name: f.metadata for f in dataclasses.fields(cls)}
    assert declared[name].get("lo") is not None or declared[name].get("hi") is not None
    cls(**base)                                      # the defaults are valid
    with pytest.raises(ValueError, match=rf"{cls.__name__}\.{name} = {bad!r}: must be"):
        cls(**{**base, name: bad})


def _cross_field_cases():
    from saccon_fdm.aircraft.fullscale import FullScaleAircraft
    from saccon_fdm.campaign.executors import ExecutorSettings
    from saccon_fdm.export.daveml.writer import DavemlSettings
    from saccon_fdm.export.jsbsim.package import ExportSettings
    from saccon_fdm.geometry.parameters import PlanformParameters
    from saccon_fdm.manoeuvres.spec import ManoeuvreSpec
    from saccon_fdm.rans.case import RansSettings
    from saccon_fdm.rans.polar import PolarSettings
    from saccon_fdm.surrogate.adaptive import AdaptiveSettings
    from saccon_fdm.surrogate.fused_campaign import FusedSettings
    from saccon_fdm.surrogate.kriging import KrigingSettings
    from saccon_fdm.surrogate.store_tables import StoreTableSettings
    from saccon_fdm.tables.build import TableBreakpoints

    spec = {"name": "t", "description": "t"}
    return [
        (lambda: FullScaleAircraft(inertia=(1.0, 1.0, 0.0, 0.0)), "FullScaleAircraft.inertia"),
        (lambda: ExecutorSettings(kind="dask"), "ExecutorSettings.scheduler"),
        (lambda: PlanformParameters(y_kink=1.0), "PlanformParameters.y_kink"),
        (lambda: ManoeuvreSpec(**spec, duration_s=(10.0, 5.0)), "ManoeuvreSpec.duration_s"),
        (lambda: ManoeuvreSpec(**spec, final={"w": (0.0, 1.0)}), r"ManoeuvreSpec.final\['w'\]"),
        (lambda: ManoeuvreSpec(**spec, objective="min_effort", effort_weight=0.0), "ManoeuvreSpec.effort_weight"),
        (lambda: RansSettings(beta_deg=2.0), "RansSettings.beta_deg"),
        (lambda: RansSettings(level="huge"), "RansSettings.level"),
        (lambda: PolarSettings(alpha_deg=5.0), "PolarSettings.alpha_deg"),
        (lambda: PolarSettings(warm_start=1), "PolarSettings.warm_start"),
        (lambda: AdaptiveSettings(budget=4, n_candidates=1000), "AdaptiveSettings.n_candidates"),
        (lambda: FusedSettings(budget={"baseline": 2}), r"FusedSettings.budget\['baseline'\]"),
        (lambda: FusedSettings(low_grid=(3, 1, 7)), "FusedSettings.low_grid"),
        (lambda: KrigingSettings(theta_bounds=(1.0, 0.5)), "KrigingSettings.theta_bounds"),
        (lambda: KrigingSettings(blas_threads=0), "KrigingSettings.blas_threads"),
        (lambda: StoreTableSettings(low_grid=(3, 19)), "StoreTableSettings.low_grid"),
        (lambda: TableBreakpoints(delta_ail_deg=(1.0, 2.0)), "TableBreakpoints.delta_ail_deg"),
        (lambda: DavemlSettings(created="2 Jan 2026"), "DavemlSettings.created"),
        (lambda: ExportSettings(name="my plane"), "ExportSettings.name"),
    ]


@pytest.mark.parametrize("make, key", _cross_field_cases())
def test_hand_written_checks_raise_settings_errors_of_the_same_form(make, key):
    """Checks the declarations cannot express (cross-field, tuples, mappings) raise :class:`SettingsError`
    as ``"Class.field = value: ..."``, like the declared ones.
    """
    with pytest.raises(SettingsError, match=rf"^{key} = .+: "):
        make()
