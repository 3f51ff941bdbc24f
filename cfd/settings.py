"""Case settings: typed, frozen, validated dataclasses, read from TOML or built in Python.

One section per concern::

    [grid]       file, span, scale, periodic
    [flow]       mach, alpha_deg, beta_deg, reynolds, model, gamma, prandtl, temperature, sutherland_temperature
    [numerics]   limiter, entropy_fix, low_mach_fix, mach_cutoff, linear_entropy_fix, nonorthogonal_limit,
                 threads
    [solver]     the steady controller (:class:`SolverSettings`, also
                 :class:`cfd.solver.steady.SteadyControl`): CFL ramp, stop rule, linear
                 solver and preconditioner, update limit, local CFL, local first order,
                 limiter freezing
    [reference]  area, length, span, point
    [output]     directory, name, vtk, restart_every
    [turbulence] model, vortex_correction, production_limit, freestream_nu_ratio, k_inf, omega_inf
    [[boundary]] block, face, type, range1, range2, params
    [unsteady], [motion]  optional: time-accurate runs (:mod:`cfd.motion.settings`)

Each field is declared once with its default, range or choices and a doc string
(:func:`cfd.fields.setting`); :func:`cfd.fields.check_fields` validates a section against
them when a case file is read (and, for ``[solver]``, when it is built in Python).  Unknown
keys and bad values raise :class:`SettingsError` naming the field, the value and what is
allowed.  :func:`to_dict` gives the complete settings with defaults filled in; every output
file stores it.
"""
from __future__ import annotations

import dataclasses
import typing
from dataclasses import dataclass, field
from pathlib import Path

import tomllib

from .bcs import BCS
from .fields import SettingsError, check_fields, setting  # noqa: F401  (the declarative fields, re-exported)
from .grid.block import FACES
from .motion.settings import MotionSettings, UnsteadySettings
from .numerics.reconstruction import LIMITERS
from .turbulence import MODELS as TURBULENCE_MODELS
from .turbulence import VARIANTS as KOMEGA_MODELS

_f = setting


@dataclass(frozen=True)
class GridSettings:
    """Grid file and its transformation (``[grid]``)."""

    file: str = _f("", doc="PLOT3D grid file (relative to the case file)")
    span: float = _f(1.0, lo=0.0, lo_open=True, doc="extrusion thickness of 2D grids [L]")
    scale: float = _f(1.0, lo=0.0, lo_open=True, doc="factor applied to the coordinates")
    periodic: tuple = _f((), doc="periodic translation vectors [[dx, dy, dz], ...]")


@dataclass(frozen=True)
class FlowSettings:
    """Free-stream conditions and flow model (``[flow]``)."""

    mach: float = _f(0.15, lo=0.0, lo_open=True, hi=5.0)
    alpha_deg: float = _f(0.0, lo=-90.0, hi=90.0)
    beta_deg: float = _f(0.0, lo=-90.0, hi=90.0)
    reynolds: float = _f(0.0, lo=0.0, doc="Reynolds number on the grid length unit; 0 = inviscid")
    model: str = _f("euler", choices=("euler", "navier_stokes"))
    gamma: float = _f(1.4, lo=1.0, lo_open=True, hi=2.0)
    prandtl: float = _f(0.72, lo=0.0, lo_open=True)
    temperature: float = _f(288.15, lo=0.0, lo_open=True, doc="free-stream temperature [K] (Sutherland)")
    sutherland_temperature: float = _f(110.4, lo=0.0, doc="[K]")


@dataclass(frozen=True)
class NumericsSettings:
    """Flux, reconstruction and limiter choices (``[numerics]``)."""

    flux: str = _f("roe", choices=("roe",))
    limiter: str = _f("van_albada", choices=tuple(sorted(LIMITERS)))
    entropy_fix: float = _f(0.1, lo=0.0, hi=1.0)
    low_mach_fix: bool = _f(True)
    mach_cutoff: float = _f(1.0, lo=0.0, doc="low-Mach fix cut-off as a multiple of the free-stream Mach")
    linear_entropy_fix: str = _f("auto", choices=("auto", "on", "off", "stagnation"),
                                 doc="Harten's fix on the entropy and shear waves too (auto: on for Euler, "
                                     "'stagnation' for Navier-Stokes: only where Cp > 0.5)")
    nonorthogonal_limit: float = _f(0.5, doc="turbulence diffusion: largest non-orthogonal correction as a fraction "
                                             "of the two-point part (negative: unlimited)")
    threads: int = _f(1, lo=0, doc="residual worker threads (0 = one per available core); results do not depend on it")


PRECONDITIONERS = ("ilu", "planes", "planes_lines", "lines")
"""Preconditioners of the GMRES linear solver (:class:`cfd.solver.implicit.ImplicitOperator`)."""


@dataclass(frozen=True)
class SolverSettings:
    """The steady controller (``[solver]``; :class:`cfd.solver.steady.SteadyControl` is this class).

    Every option of :class:`cfd.solver.steady.SteadySolver` is a field here, so a case file
    can set any of them; they are validated on construction (:func:`check_fields`).

    CFL: ``cfl_start`` growing by ``cfl_growth`` per iteration up to ``cfl_max``.  The default
    ``cfl_max = 1000`` is the one case files have always had (and the SACCON controller's):
    the defect-correction iteration (first-order Jacobian of the second-order residual) is not
    Newton's method, so a larger bound does not buy quadratic convergence, while a moderate one
    keeps a badly started case from large steps; a case that converges faster with more sets
    it (the NACA 0012 and flat-plate verification cases use 1e4, Newton-Krylov 1e5).

    Local CFL (``local_cfl``): a cell whose mean-flow update had to be clipped (relative
    change of density or pressure above ``max_update``, or of the velocity above
    ``max_update`` times the local speed of sound) halves its own CFL factor, down to
    ``local_cfl_floor``, and the factor recovers by 1.2 per iteration where the update was
    not clipped.  ``local_first_order`` > 0 (with ``local_cfl``): a cell whose factor falls to
    that value or below is switched to first-order reconstruction of the mean flow for the
    rest of the run (:meth:`cfd.solver.system.FlowSystem.set_first_order`), with its
    neighbours to ``local_first_order_layers`` cells.

    Limiter freezing (``freeze_limiter_after`` > 0): from that iteration on (the earliest),
    the MUSCL limiter factors are frozen at their values in the state of the freezing
    iteration (:class:`cfd.numerics.reconstruction.FrozenLimiter`, Venkatakrishnan 1995);
    with ``freeze_limiter_tolerance`` > 0 the freezing waits until the ranges of CL, CD and Cm
    over the last ``cfd.solver.steady.FREEZE_WINDOW`` iterations are all below it.

    Linear solver: ``linear_solver = "gmres"`` with ``preconditioner`` "ilu", "planes" or
    "planes_lines" (:mod:`cfd.solver.planes`), ``gmres_tol`` and ``gmres_iterations`` per
    solve; reused factors are renewed every ``refactor_every`` iterations, when a solve with
    them misses its tolerance, and (``refactor_cfl`` > 1) once the CFL number has changed by
    more than that factor since they were computed (adaptive reuse, which also renews factors
    after a solve with them that took more than half of ``gmres_iterations``).  ``stale_gmres_iterations``
    caps the GMRES iterations of a solve with reused factors (0: ``gmres_iterations``), and
    ``continue_after_miss`` lets the solve with the renewed factors start from the missed
    iterate.  ``line_solver = "thomas"`` factorises the line stage of "planes_lines" by the
    block Thomas algorithm instead of SuperLU (same solves to round-off), and
    ``plane_precision = "single"`` factorises the planes in float32 (GMRES stays in double
    precision).  ``lag_jacobian``: the matrix the reused
    factors were computed from serves the iterations they serve, its diagonal ``V / dt``
    updated (assembly is then done once per factorisation).  With a plane
    preconditioner the turbulence equations are solved by GMRES preconditioned by the LU of
    their in-plane part (and lines) too.
    """

    cfl_start: float = _f(10.0, lo=0.0, lo_open=True)
    cfl_max: float = _f(1000.0, lo=0.0, lo_open=True, doc="largest CFL number (see the class docstring)")
    cfl_growth: float = _f(1.5, lo=1.0, doc="CFL factor per iteration")
    max_iterations: int = _f(500, integer=True, lo=0)
    residual_drop: float = _f(1e-8, lo=0.0, hi=1.0)
    force_tolerance: float = _f(0.0, lo=0.0, doc="range of CL, CD, Cm over force_window; 0 = off")
    force_window: int = _f(50, integer=True, lo=2)
    stop_on: str = _f("residual", choices=("residual", "forces", "either"))
    linear_solver: str = _f("lu", choices=("lu", "gmres"))
    max_update: float = _f(0.2, lo=0.0, lo_open=True, doc="largest relative change of rho and p per cell and step")
    max_retries: int = _f(4, integer=True, lo=0, doc="retries of a failed step with the CFL divided by 10")
    matrix_free: bool = _f(False, doc="Newton-Krylov: GMRES on the finite-difference product of the full "
                                      "residual Jacobian, preconditioned by the first-order matrix")
    krylov_tol: float = _f(0.05, lo=0.0, lo_open=True, hi=1.0, doc="relative tolerance of the Newton-Krylov GMRES")
    krylov_iterations: int = _f(30, integer=True, lo=1, doc="largest number of Newton-Krylov GMRES iterations per step")
    preconditioner: str = _f("ilu", choices=PRECONDITIONERS, doc="of linear_solver = 'gmres'")
    gmres_tol: float = _f(1e-3, lo=0.0, lo_open=True, hi=1.0, doc="relative tolerance of one GMRES solve")
    gmres_iterations: int = _f(20, integer=True, lo=1, doc="largest number of iterations of one GMRES solve")
    refactor_every: int = _f(10, integer=True, lo=1, doc="age limit of reused factors [iterations]")
    stale_gmres_iterations: int = _f(0, integer=True, lo=0, doc="GMRES budget of a solve with reused plane or line "
                                                                "factors before they are renewed; 0 = gmres_iterations")
    line_solver: str = _f("superlu", choices=("superlu", "thomas"),
                          doc="factorisation of the line stage of planes_lines: SuperLU, or block Thomas along "
                              "the ordered lines")
    plane_precision: str = _f("double", choices=("double", "single"),
                              doc="precision of the plane factors (GMRES stays in double precision)")
    continue_after_miss: bool = _f(False, doc="after a solve with reused factors missed its tolerance, continue "
                                              "from its iterate with the fresh factors instead of from zero")
    refactor_cfl: float = _f(0.0, lo=0.0, doc="renew reused factors once the CFL number has changed by more "
                                              "than this factor since they were computed; 0 = off")
    lag_jacobian: bool = _f(False, doc="reuse the first-order matrix with its factors (diagonal V/dt updated "
                                       "every iteration) instead of assembling it every iteration")
    local_cfl: bool = _f(False, doc="per-cell CFL reduction where an update is clipped")
    local_cfl_floor: float = _f(1e-2, lo=0.0, lo_open=True, hi=1.0, doc="smallest per-cell CFL factor")
    local_first_order: float = _f(0.0, lo=0.0, hi=1.0, hi_open=True,
                                  doc="CFL factor at or below which a cell turns first order; 0 = off")
    local_first_order_layers: int = _f(1, integer=True, lo=0, doc="neighbour layers switched with such a cell")
    freeze_limiter_after: int = _f(0, integer=True, lo=0, doc="earliest iteration of the limiter freezing; 0 = never")
    freeze_limiter_tolerance: float = _f(0.0, lo=0.0, doc="CL, CD, Cm ranges below which the limiter freezes; "
                                                          "0 = at freeze_limiter_after")

    def __post_init__(self):
        check_fields(self, "solver")
        if self.local_first_order > 0.0 and not self.local_cfl:
            raise SettingsError(f"solver.local_first_order = {self.local_first_order!r} needs local_cfl = true "
                                f"(it acts on the local CFL factors)")
        if 0.0 < self.refactor_cfl <= 1.0:
            raise SettingsError(f"solver.refactor_cfl = {self.refactor_cfl!r}: must be 0 (off) or above 1 "
                                f"(the factor of the CFL change that renews the factors)")


@dataclass(frozen=True)
class ReferenceSettings:
    """Reference area, length, span and moment point of the force coefficients (``[reference]``), in grid units."""

    area: float = _f(1.0, lo=0.0, lo_open=True)
    length: float = _f(1.0, lo=0.0, lo_open=True)
    span: float = _f(1.0, lo=0.0, lo_open=True)
    point: tuple = _f((0.25, 0.0, 0.0))


@dataclass(frozen=True)
class OutputSettings:
    """Output folder, file names and restart cadence (``[output]``)."""

    directory: str = _f("out", doc="relative to the case file")
    name: str = _f("case")
    vtk: bool = _f(True)
    restart_every: int = _f(0, lo=0, doc="write a restart every n iterations; 0 = only at the end")


@dataclass(frozen=True)
class TurbulenceSettings:
    """RANS turbulence model (:mod:`cfd.turbulence`); ``model = "none"``: laminar / inviscid.

    Options apply to one family only (``TURBULENCE_OPTIONS``); one that does not apply
    to the chosen model must keep its default.
    """

    model: str = _f("none", choices=("none",) + tuple(sorted(TURBULENCE_MODELS)),
                    doc="turbulence model (needs flow.model = 'navier_stokes')")
    vortex_correction: str = _f("default", choices=("default", "on", "off"),
                                doc="k-omega: P_omega vortex correction (default: the model's own choice)")
    production_limit: float = _f(-1.0, doc="k-omega: P_k <= limit beta* rho omega k; -1 = model default, 0 = off")
    freestream_nu_ratio: float = _f(3.0, lo=0.0, lo_open=True, doc="SA: free-stream nu_tilde / nu_inf")
    k_inf: float = _f(9e-9, lo=0.0, lo_open=True, doc="k-omega: free-stream k / a_inf^2")
    omega_inf: float = _f(1e-6, lo=0.0, lo_open=True, doc="k-omega: free-stream omega mu_inf / (rho_inf a_inf^2)")


_SA_OPTIONS = ("freestream_nu_ratio",)
_KOMEGA_OPTIONS = ("vortex_correction", "production_limit", "k_inf", "omega_inf")
TURBULENCE_OPTIONS = {"none": (), **{name: (_KOMEGA_OPTIONS if name in KOMEGA_MODELS else
                                            _SA_OPTIONS if name.startswith("sa") else ())
                                     for name in TURBULENCE_MODELS}}
"""The ``[turbulence]`` options that apply to each model."""


def turbulence_options(t: TurbulenceSettings) -> dict:
    """Keyword arguments of :func:`cfd.turbulence.make_model` for ``t.model`` (its options only)."""
    opts = TURBULENCE_OPTIONS[t.model]
    out = {}
    if "freestream_nu_ratio" in opts:
        out["freestream_ratio"] = t.freestream_nu_ratio
    if "vortex_correction" in opts:
        out["vortex_correction"] = {"default": None, "on": True, "off": False}[t.vortex_correction]
    if "production_limit" in opts:
        out["production_limit"] = None if t.production_limit == -1.0 else t.production_limit
    if "k_inf" in opts:
        out["k_inf"], out["omega_inf"] = t.k_inf, t.omega_inf
    return out


def _check_turbulence(t: TurbulenceSettings, flow: FlowSettings):
    if t.model != "none" and flow.model != "navier_stokes":
        raise SettingsError(f"turbulence.model = {t.model!r}: needs flow.model = 'navier_stokes' "
                            f"(flow.model = {flow.model!r}); use turbulence.model = 'none' for {flow.model!r}")
    if t.production_limit != -1.0 and not t.production_limit >= 0.0:
        raise SettingsError(f"turbulence.production_limit = {t.production_limit!r}: allowed are -1 (the model's "
                            f"default), 0 (off) or a number > 0")
    opts = TURBULENCE_OPTIONS[t.model]
    defaults = TurbulenceSettings()
    for f in dataclasses.fields(TurbulenceSettings):
        if f.name == "model" or f.name in opts:
            continue
        val = getattr(t, f.name)
        if val != getattr(defaults, f.name):
            applies = sorted(m for m, o in TURBULENCE_OPTIONS.items() if f.name in o)
            raise SettingsError(f"turbulence.{f.name} = {val!r}: does not apply to model {t.model!r} (it is an "
                                f"option of {applies}); remove it or keep the default "
                                f"{getattr(defaults, f.name)!r}")


@dataclass(frozen=True)
class BoundarySettings:
    """One boundary patch (``[[boundary]]``): block, face, condition type and index ranges."""

    block: int = _f(0, lo=0)
    face: str = _f("imin", choices=FACES)
    type: str = _f("farfield", choices=tuple(sorted(BCS)))
    range1: tuple = _f(())
    range2: tuple = _f(())
    params: dict = _f(None)


@dataclass(frozen=True)
class CaseSettings:
    """All settings of a case file, one dataclass per TOML table."""

    grid: GridSettings = field(default_factory=GridSettings)
    flow: FlowSettings = field(default_factory=FlowSettings)
    numerics: NumericsSettings = field(default_factory=NumericsSettings)
    solver: SolverSettings = field(default_factory=SolverSettings)
    reference: ReferenceSettings = field(default_factory=ReferenceSettings)
    output: OutputSettings = field(default_factory=OutputSettings)
    turbulence: TurbulenceSettings = field(default_factory=TurbulenceSettings)
    boundary: tuple = ()
    base_dir: str = "."
    unsteady: UnsteadySettings | None = None
    motion: MotionSettings | None = None


SECTIONS = {"grid": GridSettings, "flow": FlowSettings, "numerics": NumericsSettings, "solver": SolverSettings,
            "reference": ReferenceSettings, "output": OutputSettings, "turbulence": TurbulenceSettings}
OPTIONAL_SECTIONS = {"unsteady": UnsteadySettings, "motion": MotionSettings}   # absent: None (a steady case)


def _check(cls, data, where):
    if not isinstance(data, dict):
        raise SettingsError(f"[{where}] must be a table, got {data!r}")
    flds = {f.name: f for f in dataclasses.fields(cls)}
    hints = typing.get_type_hints(cls)
    bad = set(data) - set(flds)
    if bad:
        raise SettingsError(f"[{where}] unknown key(s) {sorted(bad)}; allowed: {sorted(flds)}")
    out = {}
    for name, val in data.items():
        t = hints[name]
        key = f"{where}.{name}"
        if t is bool:
            if not isinstance(val, bool):
                raise SettingsError(f"{key} = {val!r}: must be true or false")
        elif t is int:
            if isinstance(val, bool) or not isinstance(val, int):
                raise SettingsError(f"{key} = {val!r}: must be an integer")
        elif t is float:
            if isinstance(val, bool) or not isinstance(val, (int, float)):
                raise SettingsError(f"{key} = {val!r}: must be a number")
            val = float(val)
        elif t is str:
            if not isinstance(val, str):
                raise SettingsError(f"{key} = {val!r}: must be a string")
        elif t is tuple:
            if not isinstance(val, (list, tuple)):
                raise SettingsError(f"{key} = {val!r}: must be an array")
            val = tuple(tuple(v) if isinstance(v, list) else v for v in val)
        elif t is dict:
            if not isinstance(val, dict):
                raise SettingsError(f"{key} = {val!r}: must be a table")
        out[name] = val
    obj = cls(**out)
    check_fields(obj, where)
    return obj


def from_dict(data: dict, base_dir=".") -> CaseSettings:
    """Validated :class:`CaseSettings` from a nested dict (the TOML layout)."""
    data = dict(data)
    data.pop("meta", None)
    allowed = set(SECTIONS) | set(OPTIONAL_SECTIONS) | {"boundary"}
    bad = set(data) - allowed
    if bad:
        raise SettingsError(f"unknown section(s) {sorted(bad)}; allowed: {sorted(allowed)}")
    kw = {name: _check(cls, data.get(name, {}), name) for name, cls in SECTIONS.items()}
    kw.update({name: _check(cls, data[name], name) for name, cls in OPTIONAL_SECTIONS.items() if name in data})
    bnds = data.get("boundary", [])
    if not isinstance(bnds, list):
        raise SettingsError("boundary must be an array of tables [[boundary]]")
    kw["boundary"] = tuple(_check(BoundarySettings, b, f"boundary[{i}]") for i, b in enumerate(bnds))
    s = CaseSettings(**kw, base_dir=str(base_dir))
    if s.flow.model == "navier_stokes" and s.flow.reynolds <= 0:
        raise SettingsError(f"flow.reynolds = {s.flow.reynolds!r}: must be > 0 for model 'navier_stokes'")
    _check_turbulence(s.turbulence, s.flow)
    if len(s.reference.point) != 3:
        raise SettingsError(f"reference.point = {s.reference.point!r}: must have 3 numbers")
    return s


def load(path) -> CaseSettings:
    """Read and validate a TOML case file."""
    path = Path(path)
    with open(path, "rb") as fh:
        data = tomllib.load(fh)
    return from_dict(data, base_dir=path.parent)


def to_dict(s: CaseSettings) -> dict:
    """Complete settings (defaults filled in) as a TOML-writable dict."""
    def conv(v):
        if dataclasses.is_dataclass(v):
            return {k: conv(x) for k, x in dataclasses.asdict(v).items() if x is not None}
        if isinstance(v, tuple):
            return [conv(x) for x in v]
        if isinstance(v, dict):
            return {k: conv(x) for k, x in v.items() if x is not None}
        return v
    d = {name: conv(getattr(s, name)) for name in SECTIONS}
    d.update({name: conv(getattr(s, name)) for name in OPTIONAL_SECTIONS if getattr(s, name) is not None})
    d["boundary"] = [{k: conv(x) for k, x in dataclasses.asdict(b).items() if x is not None and x != ()}
                     for b in s.boundary]
    return d
