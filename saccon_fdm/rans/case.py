"""Steady RANS case of the SACCON on its own multiblock grid: settings -> SteadySolver.

Example::

    from saccon_fdm.rans import saccon_solver
    sol = saccon_solver(alpha_deg=10.0)          # coarse half-span grid, BSL, M 0.17, Re 1.6e6
    res = sol.run()
    res.forces["CL"], res.forces["Cm"]           # full-aircraft coefficients

Units and reference values (docs/conventions.md): the grid generator writes lengths in metres, so the
solver's length unit is L = 1 m and its Reynolds number is ``Re_cref / c_ref`` per metre
(``Re_cref`` on c_ref = 0.479 m).  Reference area S = 0.77 m2, c_ref = 0.479 m, b = 1.5375 m,
moment reference point 0.6 m aft of the apex on the centre line (CFD frame: x aft, y starboard,
z up; the moments of :func:`cfd.forces.coefficients` are in body axes).

Half span and full-aircraft coefficients: a half-span grid (symmetry plane y = 0) carries the
starboard half.  Its forces and moments are integrated over the starboard wall only and
normalised with **half** the reference area, S/2: the mirror image doubles lift, drag and the
pitching moment and doubles the area, so CL, CD, Cm (and CX, CZ, the pressure/friction split)
of the half are those of the full aircraft, with no factor applied anywhere else.  The side
force, rolling and yawing moments of the two halves cancel, so the full-aircraft CY, Cl, Cn
(and CY_body) are 0; :class:`SacconSteadySolver` reports them as 0 and keeps the half-model
values (normalised by q S/2 and q S/2 b: e.g. the root bending moment) under ``CY_half``,
``Cl_half``, ``Cn_half``.  A half-span case therefore needs a symmetric flow: beta = 0 and no
(antisymmetric) aileron deflection; use ``span="full"`` otherwise, where the full reference
area is used and every coefficient is reported as integrated.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, fields

from cfd import settings as cs
from cfd.assembly import build_solver, build_system
from cfd.fields import SettingsError, check_fields, setting
from cfd.forces import Reference
from cfd.numerics.reconstruction import LIMITERS
from cfd.solver.steady import SteadyControl, SteadySolver
from cfd.solver.system import BoundarySpec
from cfd.turbulence import MODELS
from saccon_fdm.conventions.reference import MODEL_SCALE
from saccon_fdm.geometry.parameters import LEADING_EDGES
from saccon_fdm.grids import SPANS, SacconGrid, saccon_grid
from saccon_fdm.grids.settings import LEVELS, GridLevel

log = logging.getLogger(__name__)

__all__ = ["S_REF", "C_REF", "B_REF", "MRP", "CONFIGS", "LATERAL", "RansSettings", "SacconSteadySolver",
           "case_settings", "full_aircraft_lateral", "saccon_control", "saccon_reference", "saccon_solver",
           "boundary_specs", "tip_corner_cells"]

S_REF = MODEL_SCALE.area
"""Reference area [m2] (full aircraft; :data:`saccon_fdm.conventions.reference.MODEL_SCALE`)."""
C_REF = MODEL_SCALE.chord
"""Reference length [m] (pitching moment, Reynolds number)."""
B_REF = MODEL_SCALE.span
"""Reference span [m] (rolling and yawing moments)."""
MRP = (MODEL_SCALE.mrp_x, 0.0, 0.0)
"""Moment reference point [m], CFD frame (0.6 m aft of the apex on the centre line)."""
CONFIGS = LEADING_EDGES
"""Configurations (the geometry's leading edges: sharp, round)."""
LATERAL = ("CY", "Cl", "Cn", "CY_body")
"""Coefficients that cancel between the two halves of a symmetric flow."""

_RANGES = {"alpha_deg": (-15.0, 30.0), "beta_deg": (-15.0, 15.0), "delta_ail_deg": (-15.0, 15.0),
           "mach": (0.05, 0.6), "reynolds": (1e4, 1e9)}
"""Allowed ranges: the table envelope of docs/conventions.md for the angles; the Mach number of the
low-speed solver (low-Mach-fixed Roe flux, subsonic far field) and a Reynolds number on c_ref."""


@dataclass(frozen=True)
class RansSettings:
    """Flow and grid settings of one SACCON RANS case (validated on construction).

    Parameters
    ----------
    config : str
        "sle" or "rle".
    level : str
        Grid level, a name of :data:`saccon_fdm.grids.LEVELS` (or a GridLevel).
    span : str
        "half" (symmetry plane, symmetric flows only) or "full".
    alpha_deg, beta_deg : float
        Angles of attack and sideslip [deg].
    mach : float
        Free-stream Mach number [-].
    reynolds : float
        Reynolds number on c_ref = 0.479 m [-].
    model : str
        Turbulence model, a name of :data:`cfd.turbulence.MODELS` (thesis: "bsl").
    delta_ail_deg : float
        Antisymmetric aileron deflection [deg] (full span only).
    limiter : str
        MUSCL limiter of the mean flow (:data:`cfd.numerics.reconstruction.LIMITERS`).
    corner_radius : float
        Radius [m] of the first-order region round each tip leading-edge corner (see
        :func:`tip_corner_cells`); 0 turns it off.
    """

    config: str = setting("sle", choices=CONFIGS, doc="configuration")
    level: object = "coarse"
    span: str = setting("half", choices=SPANS, doc="half or full span")
    alpha_deg: float = setting(10.0, lo=_RANGES["alpha_deg"][0], hi=_RANGES["alpha_deg"][1], doc="[deg]")
    beta_deg: float = setting(0.0, lo=_RANGES["beta_deg"][0], hi=_RANGES["beta_deg"][1], doc="[deg]")
    mach: float = setting(0.17, lo=_RANGES["mach"][0], hi=_RANGES["mach"][1], doc="free-stream Mach number")
    reynolds: float = setting(1.6e6, lo=_RANGES["reynolds"][0], hi=_RANGES["reynolds"][1], doc="on c_ref")
    model: str = setting("bsl", choices=tuple(sorted(MODELS)), doc="turbulence model")
    delta_ail_deg: float = setting(0.0, lo=_RANGES["delta_ail_deg"][0], hi=_RANGES["delta_ail_deg"][1], doc="[deg]")
    limiter: str = setting("van_albada", choices=tuple(sorted(LIMITERS)), doc="MUSCL limiter of the mean flow")
    corner_radius: float = setting(0.02, lo=0.0, hi=0.2, doc="first-order radius round the tip corners [m], 0 off")

    def __post_init__(self):
        if not isinstance(self.level, GridLevel) and str(self.level).lower() not in LEVELS:
            raise SettingsError(f"RansSettings.level = {self.level!r}: must be one of {sorted(LEVELS)} or a GridLevel")
        check_fields(self, "RansSettings")
        if self.span == "half":
            for name in ("beta_deg", "delta_ail_deg"):
                if getattr(self, name) != 0.0:
                    raise SettingsError(f"RansSettings.{name} = {getattr(self, name)!r}: must be 0 with span = "
                                        "'half' (a half-span grid, symmetry plane, needs a symmetric flow; use "
                                        "span = 'full')")

    @property
    def alpha(self) -> float:
        """Angle of attack [rad]."""
        return math.radians(self.alpha_deg)

    @property
    def beta(self) -> float:
        """Angle of sideslip [rad]."""
        return math.radians(self.beta_deg)

    @property
    def reynolds_per_metre(self) -> float:
        """Reynolds number per unit grid length (1 m) [-]: ``reynolds / c_ref``."""
        return self.reynolds / C_REF

    def as_dict(self) -> dict:
        """The settings as a JSON-ready dict (the grid level by name)."""
        return {f.name: (getattr(self, f.name).name if isinstance(getattr(self, f.name), GridLevel)
                         else getattr(self, f.name)) for f in fields(self)}


def saccon_reference(span: str = "half") -> Reference:
    """Reference quantities in grid units (m): S/2 on a half span (see the module docstring)."""
    if span not in SPANS:
        raise ValueError(f"span = {span!r}: must be one of {list(SPANS)}")
    return Reference(area=S_REF / 2.0 if span == "half" else S_REF, length=C_REF, span=B_REF, point=MRP)


def saccon_control(max_iterations: int = 400, residual_drop: float = 1e-5, force_tolerance: float = 1e-4,
                   **kw) -> SteadyControl:
    """The controller for the SACCON grids: defect correction with GMRES preconditioned by the
    LU of the in-plane couplings followed by the LU of the spanwise lines
    (``preconditioner="planes_lines"``, :mod:`cfd.solver.planes`), the factors renewed every
    second iteration (and at once when GMRES misses its tolerance with older ones), CFL 1
    growing by 1.2 per iteration to 1000, with the per-cell CFL reduction where an update is
    clipped (``local_cfl``, see :class:`cfd.solver.steady.SteadyControl`); the limiter
    frozen, from iteration 40, once CL, CD and Cm have settled to 1e-3 over 10 iterations
    (``freeze_limiter_after``, ``freeze_limiter_tolerance``,
    :class:`cfd.numerics.reconstruction.FrozenLimiter`); stop on a residual drop of
    ``residual_drop`` or CL, CD, Cm steady to ``force_tolerance`` over 30 iterations.  The
    spanwise lines are factorised by the block Thomas algorithm (``line_solver="thomas"``) and
    the planes in single precision (``plane_precision="single"``; GMRES in double precision):
    on the coarse 10 deg case 93 iterations and 367 s of CPU against 94 and 453 s with SuperLU
    lines and double-precision planes, run side by side, the forces within 1.4e-6 of each other
    and the peak memory 1538 MiB against 2039 MiB (docs/performance.md).

    Why these values (measured on the coarse half span at alpha 10 deg): with CFL 20 the friction
    drag was still falling after 150 iterations; with CFL 100 it reaches its level in about
    40.  With the factors reused for 10 iterations, an odd-even pattern grew from
    about iteration 45 in the thin cells next to the tip plane (u from -1.8 to 4 times the
    free stream between neighbours), whatever the limiter, the local CFL reduction, the
    first-order regions or a tighter GMRES tolerance (1e-3 with 60 iterations); at CFL 5 it
    did not grow, and with factors at most 2 iterations old it did not appear at CFL 100 or
    1000.  The plane-only preconditioner reached a relative linear residual of 1.3e-2 in 20
    GMRES iterations on that state, planes and lines 8e-4 in 6.

    With those factors the residual stalled at 8e-3 in a limit cycle of the limiter at the
    sharp leading edge (CL alternating by 1.6e-4 between iterations at CFL 1000), and with
    CFL 100 the forces took 291 iterations to settle.  With CFL 1000 and the limiter frozen
    once the forces had settled to 1e-3 over 10 iterations (at iteration 63) the coarse 10 deg
    case converged on the forces after 94 iterations, residual drop 3.9e-5; CL, CD and Cm
    differ from the CFL-100 limited solution by 6e-6, 2.2e-5 and 1.1e-5.  Frozen at a fixed
    iteration 40 instead, CL was 9e-4 off (docs/cfd.md).

    Every option the SACCON case depends on is set here, not taken from the
    :class:`SteadyControl` defaults, so a change of a default leaves the SACCON results as
    they are.  Keywords override any :class:`SteadyControl` field.
    """
    base = dict(cfl_start=1.0, cfl_growth=1.2, cfl_max=1000.0, max_iterations=max_iterations,
                residual_drop=residual_drop, force_tolerance=force_tolerance, force_window=30,
                stop_on="either" if force_tolerance > 0 else "residual", linear_solver="gmres",
                preconditioner="planes_lines", gmres_tol=0.05, gmres_iterations=20, refactor_every=2,
                line_solver="thomas", plane_precision="single",
                max_update=0.2, max_retries=4, matrix_free=False, local_cfl=True, local_cfl_floor=1e-2,
                local_first_order=0.0, freeze_limiter_after=40, freeze_limiter_tolerance=1e-3)
    base.update(kw)
    return SteadyControl(**base)


def tip_corner_cells(system, grid: SacconGrid, radius: float):
    """Cells (global mask, ``to_vector`` order) whose centres lie within ``radius`` [m] of a
    tip leading-edge corner: the point where the leading edge meets the blunt tip cap,
    (x_le(b/2), +-b/2, z_le) in the grid frame.

    Why a first-order region there: on the coarse half span at alpha 10 deg the
    cells just above and outboard of this corner (first cells 1e-13 to 1e-12 m3, where the
    sharp leading edge, the tip cap and the tip vortex meet) went wrong after about 30
    iterations with the second-order scheme whatever the limiter (van Albada, minmod), the
    model (BSL, SA), the CFL (100 to 500) and the local CFL reduction: density 0.75 to 2,
    velocities 3 times the free stream.  With the mean flow first order in 20 mm round the
    corner (3609 of 55 296 coarse cells) no update was clipped; 5 mm (1161 cells) was not
    enough.  The region has a fixed physical size: it holds more cells on finer grids and
    covers the outer 1.3 % of the semi-span near the leading edge on every level.
    """
    import numpy as np

    from saccon_fdm.geometry import SacconGeometry, SacconParameters

    geo = SacconGeometry(SacconParameters.from_name(grid.config))
    pf = geo.planform
    b2 = geo.semi_span
    x_le = float(pf.x_le(b2))
    zu, zl = geo.surface_z(np.array(x_le + 1e-9), np.array(b2 - 1e-9))
    z_le = 0.5 * float(zu + zl) if np.isfinite(zu + zl) else 0.0
    pts = np.concatenate([np.moveaxis(m.centre, 0, -1).reshape(-1, 3) for m in system.metrics])
    mask = np.zeros(len(pts), bool)
    sides = (1.0,) if grid.span == "half" else (1.0, -1.0)
    for sgn in sides:
        mask |= np.linalg.norm(pts - np.array([x_le, sgn * b2, z_le]), axis=1) < radius
    return mask


def boundary_specs(grid: SacconGrid) -> list:
    """Boundary specs of every labelled face of the grid (interfaces are found by the solver;
    collapsed tip-cap faces get ``symmetry``, see :data:`saccon_fdm.grids.BC_TYPES`).
    """
    return [BoundarySpec(b, face, bc) for b, face, bc in grid.bc_patches()]


def full_aircraft_lateral(forces: dict) -> None:
    """Forces hook of a half-span model: the lateral coefficients (:data:`LATERAL`) of the
    full aircraft are 0; the half-model values are kept with the suffix ``_half``.
    """
    for k in LATERAL:
        forces[f"{k}_half"] = forces[k]
        forces[k] = 0.0


class SacconSteadySolver(SteadySolver):
    """:class:`cfd.solver.steady.SteadySolver` of a SACCON case, reporting full-aircraft coefficients.

    On a half-span grid the forces hook :func:`full_aircraft_lateral` reports the lateral
    coefficients as 0 and keeps the half-model values (see the module docstring).  The
    settings are kept in ``settings`` (a :class:`RansSettings`), ``case_settings`` (the
    :class:`cfd.settings.CaseSettings` the solver was built from) and ``grid`` (the
    SacconGrid); ``corner_cells`` is the mask of the first-order cells round the tip corners
    (or None).
    """

    def __init__(self, system, control, reference, alpha=0.0, beta=0.0, forces_hooks=(), *,
                 settings: RansSettings, grid: SacconGrid, corner_cells=None, case_settings=None):
        super().__init__(system, control, reference, alpha, beta, forces_hooks)
        self.settings = settings
        self.case_settings = case_settings
        self.grid = grid
        self.corner_cells = corner_cells
        self.half_span = settings.span == "half"
        if self.half_span:
            self.add_forces_hook(full_aircraft_lateral)


def case_settings(st: RansSettings, grid: SacconGrid, control: SteadyControl | None = None,
                  threads: int = 1) -> cs.CaseSettings:
    """The :class:`cfd.settings.CaseSettings` of one SACCON case (grid passed as an object).

    Flow: the Navier-Stokes equations at ``st.mach``, the angles of ``st`` and the Reynolds
    number per metre (the grid's length unit); numerics: the defaults with ``st.limiter``;
    turbulence ``st.model`` with its defaults; the boundaries of every labelled grid face
    (:func:`boundary_specs`); the reference of :func:`saccon_reference`; the controller
    ``control`` (default :func:`saccon_control`).
    """
    ref = saccon_reference(st.span)
    level = st.level.name if isinstance(st.level, GridLevel) else str(st.level).lower()
    return cs.CaseSettings(
        flow=cs.FlowSettings(mach=st.mach, alpha_deg=st.alpha_deg, beta_deg=st.beta_deg,
                             reynolds=st.reynolds_per_metre, model="navier_stokes"),
        numerics=cs.NumericsSettings(limiter=st.limiter, threads=threads),
        solver=control or saccon_control(),
        reference=cs.ReferenceSettings(area=ref.area, length=ref.length, span=ref.span, point=tuple(ref.point)),
        output=cs.OutputSettings(name=f"saccon_{st.config}_{level}_{st.span}_{st.model}_a{st.alpha_deg:g}"),
        turbulence=cs.TurbulenceSettings(model=st.model),
        boundary=tuple(cs.BoundarySettings(b, face, bc) for b, face, bc in grid.bc_patches()))


def _check_grid(grid, st: RansSettings):
    if not isinstance(grid, SacconGrid):
        raise TypeError(f"grid: expected a SacconGrid (saccon_fdm.grids.saccon_grid), got {type(grid).__name__}")
    level = st.level.name if isinstance(st.level, GridLevel) else str(st.level).lower()
    want = {"config": st.config, "level": level, "span": st.span}
    for name, v in want.items():
        if getattr(grid, name) != v:
            raise ValueError(f"grid.{name} = {getattr(grid, name)!r} does not match {name} = {v!r}")
    if not math.isclose(grid.delta_ail, math.radians(st.delta_ail_deg), abs_tol=1e-12):
        raise ValueError(f"grid.delta_ail = {math.degrees(grid.delta_ail):g} deg does not match "
                         f"delta_ail_deg = {st.delta_ail_deg:g}")


def saccon_solver(config: str = "sle", level="coarse", span: str = "half", alpha_deg: float = 10.0,
                  beta_deg: float = 0.0, mach: float = 0.17, reynolds: float = 1.6e6, model: str = "bsl",
                  delta_ail_deg: float = 0.0, control: SteadyControl | None = None,
                  grid: SacconGrid | None = None, limiter: str = "van_albada",
                  corner_radius: float = 0.02, threads: int = 1) -> SacconSteadySolver:
    """Build (not run) the steady RANS solver of one SACCON case.

    Parameters
    ----------
    config, level, span, alpha_deg, beta_deg, mach, reynolds, model, delta_ail_deg, limiter, corner_radius
        See :class:`RansSettings` (angles in degrees, Reynolds number on c_ref).
    control : SteadyControl, optional
        Default :func:`saccon_control`.
    grid : SacconGrid, optional
        A grid built earlier (reused across a polar); it must match config, level, span and
        delta_ail_deg.
    threads : int
        Worker threads of the residual and of the plane factorisations (``Numerics.threads``;
        0 = one per core).  The results do not depend on it beyond round-off.

    Returns
    -------
    SacconSteadySolver
        ``.run()`` gives a SteadyResult whose ``forces`` are full-aircraft coefficients.

    Notes
    -----
    Building the system computes the exact wall distance (:func:`cfd.turbulence.wall_distance`),
    about a minute on the coarse half-span grid on a 2-core machine.
    """
    st = RansSettings(config, level, span, alpha_deg, beta_deg, mach, reynolds, model, delta_ail_deg, limiter,
                      corner_radius)
    if control is not None and not isinstance(control, SteadyControl):
        raise TypeError(f"control: expected a SteadyControl, got {type(control).__name__}")
    if grid is None:
        grid = saccon_grid(config, level, span, math.radians(delta_ail_deg))
    else:
        _check_grid(grid, st)
    case = case_settings(st, grid, control, threads)
    system = build_system(case, grid.grid)
    corner = tip_corner_cells(system, grid, corner_radius) if corner_radius > 0 else None
    if corner is not None:
        system.set_first_order(corner)
    log.info("SACCON RANS case %s: %d cells, %d first order at the tip corners", st.as_dict(), grid.ncells,
             0 if corner is None else int(corner.sum()))
    return build_solver(case, system, SacconSteadySolver, settings=st, grid=grid, corner_cells=corner,
                        case_settings=case)
