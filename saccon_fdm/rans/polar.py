"""Steady RANS polars of the SACCON: a sweep over the angle of attack, resumable.

::

    from saccon_fdm.rans.polar import PolarSettings, parse_alpha_list, run_polar
    s = PolarSettings(config="sle", level="coarse", model="bsl", mach=0.17)
    res = run_polar(s, parse_alpha_list("0:20:2.5"), "out/polar_sle.csv")
    res.rows                                   # one dict per angle (the CSV rows)

Each angle builds a solver with the factory (default
:func:`saccon_fdm.rans.case.saccon_solver`), runs it, and appends its row to the CSV at once
(flushed and synced), so an interrupted polar loses at most the angle in progress.  Rerunning
the same command skips every angle whose row is already in the CSV with the same settings (the
key :data:`KEY_COLUMNS`); rows of other settings in the same file are left alone, so one CSV can
hold several polars.  With ``retry_unconverged`` the angles whose stored row did not converge
are run again and the new row is appended (the last row of a key wins when reading).

A diverged angle (:class:`cfd.solver.steady.DivergenceError`) is recorded with
``converged = False``, ``reason = "diverged: ..."`` and NaN coefficients, and the polar goes on.

Warm start (``PolarSettings.warm_start``): each angle starts from the last converged state of
this run (the padded primitive arrays of :meth:`cfd.solver.steady.SteadySolver.initialise`; the
new solver's boundary conditions refill the ghosts).  A converged angle resumed from the CSV
counts as well when its restart file is in the fields directory: a rerun of the unconverged
angles then starts each from its converged neighbour.  The residual drop is then measured from
the warm start's first residual, which is smaller than a free-stream start's, so the same
``residual_drop`` is a stricter criterion; use it with force convergence or a fixed
iteration count.

Checkpoints (``run_polar(checkpoint_every=25)``): the running angle's state is written every 25
iterations next to the CSV, so an interrupted long angle (a medium-grid sample takes hours)
continues from its last checkpoint on rerun instead of from the start.

The CSV starts with a ``#`` provenance line (code version, creation time); read it with
:func:`read_polar` or ``pandas.read_csv(path, comment="#")``.
"""
from __future__ import annotations

import csv
import dataclasses
import logging
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from cfd.fields import SettingsError, check_fields, setting
from saccon_fdm.grids import SPANS
from saccon_fdm.rans.case import CONFIGS, RansSettings

log = logging.getLogger(__name__)

__all__ = ["ALPHA_LIMITS_DEG", "COLUMNS", "KEY_COLUMNS", "CONFIGS", "SPANS", "PolarSettings", "FieldsRequest",
           "PolarResult", "parse_alpha_list", "default_solver_factory", "read_polar", "run_polar", "polar_stem",
           "fields_from_restart", "redraw_fields", "restart_settings_toml"]

ALPHA_LIMITS_DEG = (-90.0, 90.0)
"""Open interval of angles of attack a polar accepts [deg]."""


KEY_COLUMNS = ("config", "level", "span", "model", "mach", "reynolds", "beta_deg", "delta_ail_deg", "alpha_deg")
"""The settings that identify a row: an angle is resumed when a row with the same values exists."""

COEFFICIENT_COLUMNS = ("CL", "CD", "Cm", "CY", "Cl", "Cn", "CD_p", "CD_v")

COLUMNS = ("config", "level", "span", "model", "mach", "reynolds", "alpha_deg", "beta_deg", "delta_ail_deg",
           *COEFFICIENT_COLUMNS, "converged", "reason", "iterations", "wall_time_s", "residual_drop",
           "residual_norms", "max_iterations", "created")
"""CSV columns.  ``residual_drop``: the largest over equations of the final over the initial
residual norm (see :mod:`cfd.solver.steady`); ``residual_norms``: the final ``rms(R/V)`` per
equation, space separated; ``max_iterations``: the iteration limit used (empty: the solver's)."""


# ----------------------------------------------------------------------------- alpha lists
def parse_alpha_list(text: str) -> tuple[float, ...]:
    """Angles of attack [deg] from a range and/or comma list.

    Parameters
    ----------
    text : str
        Comma-separated items, each a number (``"12.5"``) or an inclusive range
        ``start:stop:step`` (``"0:20:2.5"`` is 0, 2.5, ..., 20; the end is included when the
        steps reach it to within 1e-9 of a step).

    Returns
    -------
    tuple of float
        In the order given; every angle in the open interval :data:`ALPHA_LIMITS_DEG`.

    Raises
    ------
    ValueError
        On an empty list, a malformed item, a non-positive step, start > stop, a repeated
        angle, or an angle outside the limits; the message names the item.
    """
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"alpha = {text!r}: give angles [deg] as 'start:stop:step' (e.g. '0:20:2.5') or a "
                         f"comma list (e.g. '0,5,10')")
    out: list[float] = []
    for item in (s.strip() for s in text.split(",")):
        if not item:
            raise ValueError(f"alpha = {text!r}: empty item in the comma list")
        out.extend(_alpha_item(item, text))
    seen = set()
    for a in out:
        if a in seen:
            raise ValueError(f"alpha = {text!r}: {a:g} deg appears twice")
        seen.add(a)
        lo, hi = ALPHA_LIMITS_DEG
        if not lo < a < hi:
            raise ValueError(f"alpha = {text!r}: {a:g} deg outside the allowed range ({lo:g}, {hi:g}) deg")
    return tuple(out)


def _number(s: str, what: str, text: str) -> float:
    try:
        x = float(s)
    except ValueError:
        raise ValueError(f"alpha = {text!r}: {what} {s!r} is not a number") from None
    if not math.isfinite(x):
        raise ValueError(f"alpha = {text!r}: {what} {s!r} is not finite")
    return x


def _alpha_item(item: str, text: str) -> list[float]:
    parts = item.split(":")
    if len(parts) == 1:
        return [_clean(_number(item, "angle", text))]
    if len(parts) != 3:
        raise ValueError(f"alpha = {text!r}: range {item!r} must be 'start:stop:step' (three numbers)")
    a, b, h = (_number(p.strip(), w, text) for p, w in zip(parts, ("start", "stop", "step")))
    if h <= 0:
        raise ValueError(f"alpha = {text!r}: range {item!r} has step {h:g}; the step must be > 0")
    if a > b:
        raise ValueError(f"alpha = {text!r}: range {item!r} has start {a:g} > stop {b:g}")
    n = int(math.floor((b - a) / h + 1e-9))
    if n > 10000:
        raise ValueError(f"alpha = {text!r}: range {item!r} has {n + 1} angles (more than 10001)")
    return [_clean(a + k * h) for k in range(n + 1)]


def _clean(x: float) -> float:
    """Round away the float noise of ``start + k * step`` (1e-10 deg)."""
    return float(round(x, 10)) + 0.0


# ----------------------------------------------------------------------------- settings
def _case_view(name, doc):
    return property(lambda self: getattr(self.case, name), doc=doc)


@dataclass(frozen=True, init=False)
class PolarSettings:
    """What a polar runs: one SACCON RANS case (:class:`saccon_fdm.rans.case.RansSettings`) at
    the angles given to :func:`run_polar`.

    ``PolarSettings(config="sle", model="sst", mach=0.2, max_iterations=300)`` builds the case
    from the keywords of :class:`RansSettings` (validated there, the same rules as one case);
    ``PolarSettings(case, ...)`` takes a built one.  The case's ``alpha_deg`` is replaced by
    each angle of the polar, so it cannot be given.  ``config``, ``level``, ``span``, ``model``,
    ``mach``, ``reynolds``, ``beta_deg`` and ``delta_ail_deg`` read the case.

    Attributes
    ----------
    case : RansSettings
        The case (its grid level by name: the CSV rows and restart files store it).
    max_iterations : int or None
        Iteration limit of every angle (None: the solver factory's).
    warm_start : bool
        Start each angle from the last converged state of the run (see the module docstring).
    """

    case: RansSettings
    max_iterations: int | None = setting(None, lo=1, integer=True, doc="iteration limit of every angle")
    warm_start: bool = False

    def __init__(self, case: RansSettings | None = None, *, max_iterations: int | None = None,
                 warm_start: bool = False, **case_fields) -> None:
        if "alpha_deg" in case_fields:
            raise SettingsError(f"PolarSettings.alpha_deg = {case_fields['alpha_deg']!r}: a polar runs the angles "
                                "given to run_polar; do not set one")
        if case is None:
            case = RansSettings(**case_fields)
        elif case_fields:
            raise TypeError(f"give either case or its fields {sorted(case_fields)}, not both")
        elif not isinstance(case, RansSettings):
            raise TypeError(f"case: expected a RansSettings, got {type(case).__name__}")
        if not isinstance(case.level, str):
            raise SettingsError(f"PolarSettings.level = {case.level!r}: a polar needs a named level (one of its CSV "
                                "columns)")
        if not isinstance(warm_start, bool):
            raise SettingsError(f"PolarSettings.warm_start = {warm_start!r}: must be True or False")
        object.__setattr__(self, "case", case)
        object.__setattr__(self, "max_iterations", max_iterations)
        object.__setattr__(self, "warm_start", warm_start)
        check_fields(self, "PolarSettings")

    config = _case_view("config", "Configuration, a name of :data:`CONFIGS`.")
    span = _case_view("span", "\"half\" or \"full\".")
    model = _case_view("model", "Turbulence model name.")
    mach = _case_view("mach", "Free-stream Mach number [-].")
    reynolds = _case_view("reynolds", "Reynolds number on c_ref [-].")
    beta_deg = _case_view("beta_deg", "Sideslip [deg].")
    delta_ail_deg = _case_view("delta_ail_deg", "Antisymmetric aileron deflection [deg].")

    @property
    def level(self) -> str:
        """Grid level name (lower case)."""
        return str(self.case.level).lower()

    def key(self, alpha_deg: float) -> tuple:
        """The row key (:data:`KEY_COLUMNS`) of this polar at ``alpha_deg``."""
        return _key({"config": self.config, "level": self.level, "span": self.span, "model": self.model,
                     "mach": self.mach, "reynolds": self.reynolds, "beta_deg": self.beta_deg,
                     "delta_ail_deg": self.delta_ail_deg, "alpha_deg": alpha_deg})

    def solver_arguments(self, alpha_deg: float) -> dict:
        """Keyword arguments of the solver factory for one angle: the case's fields with
        ``alpha_deg`` (those of :func:`saccon_fdm.rans.case.saccon_solver`).
        """
        return dataclasses.replace(self.case, alpha_deg=float(alpha_deg)).as_dict()


@dataclass(frozen=True)
class FieldsRequest:
    """Flow-field pictures to write during a polar.

    Attributes
    ----------
    directory : str or Path
    draw : callable
        ``draw(solver, directory, stem, stations=...) -> {"cp": Path, "vorticity": Path}``, the
        drawing function (the command line passes :func:`saccon_fdm.plots.fields.write_fields`;
        computation never imports plotting).
    alphas_deg : tuple of float or None
        Angles to draw (None: every angle run).
    stations : tuple of float
        Chordwise slice positions as fractions of the root chord.
    restart : bool
        Also write each drawn angle's state (``STEM_restart.npz``), from which
        ``saccon-fdm cfd fields`` redraws it.
    """

    directory: str | Path
    draw: Callable
    alphas_deg: tuple | None = None
    stations: tuple = (0.3, 0.6, 0.9)
    restart: bool = True

    def __post_init__(self):
        if not callable(self.draw):
            raise TypeError(f"FieldsRequest.draw = {self.draw!r}: must be a drawing function "
                            "(e.g. saccon_fdm.plots.fields.write_fields)")

    def wants(self, alpha_deg: float) -> bool:
        """True when fields are requested at the angle ``alpha_deg`` [deg] (every angle when none is given)."""
        return self.alphas_deg is None or any(abs(alpha_deg - a) < 1e-9 for a in self.alphas_deg)


@dataclass
class PolarResult:
    """What :func:`run_polar` did.

    Attributes
    ----------
    rows : list of dict
        The CSV row of every requested angle, in the requested order.
    ran, resumed : list of float
        Angles computed now, and angles taken from the CSV [deg].
    csv_path : Path
    plot_path : Path or None
    fields : dict
        alpha_deg -> {"cp": Path, "vorticity": Path, "restart": Path or None}.
    """

    rows: list
    ran: list
    resumed: list
    csv_path: Path
    plot_path: Path | None = None
    fields: dict = field(default_factory=dict)

    @property
    def all_converged(self) -> bool:
        """True when every angle of the polar converged."""
        return all(_truthy(r["converged"]) for r in self.rows)


# ----------------------------------------------------------------------------- CSV store
def _key(row: dict) -> tuple:
    """Normalised key of a row (strings as they are, numbers to 9 significant digits)."""
    out = []
    for c in KEY_COLUMNS:
        v = row[c]
        out.append(str(v) if c in ("config", "level", "span", "model") else float(f"{float(v):.9g}") + 0.0)
    return tuple(out)


def _truthy(v) -> bool:
    return v is True or str(v).strip().lower() in ("true", "1", "yes")


def _check_header(path: Path) -> bool:
    """True if ``path`` holds rows already (header checked), False if it is new or empty."""
    if not path.exists() or path.stat().st_size == 0:
        return False
    with path.open(newline="") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            header = next(csv.reader([line]))
            if tuple(header) != COLUMNS:
                raise ValueError(f"polar CSV {path}: columns {header} are not those of a polar {list(COLUMNS)}; "
                                 f"write to another file")
            return True
    return False


def read_polar(path) -> list[dict]:
    """Rows of a polar CSV, as dicts of strings (``#`` lines skipped); [] if the file is absent."""
    path = Path(path)
    if not _check_header(path):
        return []
    with path.open(newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def _append_row(path: Path, row: dict, new: bool) -> None:
    """Append one row (and the provenance line and header when the file is new); flush and sync."""
    from saccon_fdm.provenance import code_version

    with path.open("a", newline="") as f:
        w = csv.writer(f)
        if new:
            f.write(f"# saccon_fdm steady RANS polar; code_version {code_version()}; "
                    f"created {datetime.now(timezone.utc).isoformat(timespec='seconds')}\n")
            w.writerow(COLUMNS)
        w.writerow([_format(row[c]) for c in COLUMNS])
        f.flush()
        os.fsync(f.fileno())


def _format(v) -> str:
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "True" if v else "False"
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)


# ----------------------------------------------------------------------------- running
def default_solver_factory(**kwargs):
    """:func:`saccon_fdm.rans.case.saccon_solver` (imported when first needed)."""
    try:
        from saccon_fdm.rans.case import saccon_solver
    except ImportError as e:
        raise RuntimeError(f"the SACCON RANS case builder saccon_fdm.rans.case.saccon_solver is not available "
                           f"({e}); pass solver_factory") from e

    return saccon_solver(**kwargs)


def polar_stem(settings: PolarSettings, alpha_deg: float) -> str:
    """File stem of one angle's outputs, e.g. ``sle_coarse_bsl_M0.17_a12.5``."""
    s = f"{settings.config}_{settings.level}_{settings.model}_M{settings.mach:g}_a{alpha_deg:g}"
    if settings.beta_deg:
        s += f"_b{settings.beta_deg:g}"
    if settings.delta_ail_deg:
        s += f"_d{settings.delta_ail_deg:g}"
    if settings.span != "half":
        s += f"_{settings.span}"
    return s


def _set_max_iterations(solver, n):
    """Replace the iteration limit of a SteadySolver's controller (``solver.ctl``)."""
    ctl = getattr(solver, "ctl", None)
    if n is None or ctl is None:
        return
    if dataclasses.is_dataclass(ctl):
        solver.ctl = dataclasses.replace(ctl, max_iterations=int(n))
    else:
        log.warning("max_iterations = %d not applied: the solver's controller is a %s", n, type(ctl).__name__)


def _checkpointing(inner, every, path, settings, alpha_deg):
    """The iteration callback: ``inner`` (may be None), after writing the solver's state to
    ``path`` every ``every`` iterations (None when there is nothing to do).
    """
    if not every:
        return inner

    def callback(solver):
        system = getattr(solver, "system", None) or getattr(solver, "sys", None)
        hist = getattr(solver, "history", None)
        n = len(hist.iteration) if hist is not None else 0
        if system is not None and getattr(solver, "W", None) is not None and n and n % every == 0:
            from cfd.io.restart import write_restart
            path.parent.mkdir(parents=True, exist_ok=True)
            write_restart(path, system, solver.W,
                          restart_settings_toml(settings, alpha_deg, getattr(solver, "case_settings", None)), n - 1,
                          getattr(solver, "cfl", 0.0), hist)
        return inner(solver) if inner is not None else None
    return callback


def _warm_start(solver, state, restore_cfl=False):
    """Initialise ``solver`` from a copy of ``state`` (padded arrays, or the Path of a restart
    file) when the shapes agree; True if done.  ``restore_cfl``: also the restart file's CFL
    number (a checkpoint of the same angle).
    """
    init = getattr(solver, "initialise", None)
    system = getattr(solver, "system", None) or getattr(solver, "sys", None)
    if state is None or init is None or system is None:
        return False
    if isinstance(state, Path):
        from cfd.io.restart import load_into, read_restart
        init()
        try:
            rst = read_restart(state)
            load_into(system, solver.W, rst)
        except (ValueError, KeyError, OSError) as e:
            log.warning("warm start from %s skipped: %s", state, e)
            init()
            return False
        if restore_cfl and rst["cfl"] > 0 and hasattr(solver, "cfl"):
            solver.cfl = rst["cfl"]
        return True
    shapes = [(system.nvar,) + tuple(s) for s in system.pad_shapes]
    if [w.shape for w in state] != shapes:
        log.warning("warm start skipped: the previous state has other shapes")
        return False
    init([w.copy() for w in state])
    return True


def _row(settings: PolarSettings, alpha_deg, solver, result=None, error=None, wall_time=math.nan) -> dict:
    row = {"config": settings.config, "level": settings.level, "span": settings.span, "model": settings.model,
           "mach": float(settings.mach), "reynolds": float(settings.reynolds), "alpha_deg": float(alpha_deg),
           "beta_deg": float(settings.beta_deg), "delta_ail_deg": float(settings.delta_ail_deg),
           "max_iterations": settings.max_iterations,
           "created": datetime.now(timezone.utc).isoformat(timespec="seconds")}
    if result is not None:
        forces = dict(result.forces or {})
        row.update({c: float(forces.get(c, math.nan)) for c in COEFFICIENT_COLUMNS})
        row.update(converged=bool(result.converged), reason=str(result.reason), iterations=int(result.iterations),
                   wall_time_s=float(result.wall_time))
    else:
        row.update({c: math.nan for c in COEFFICIENT_COLUMNS})
        row.update(converged=False, reason=f"diverged: {getattr(error, 'reason', None) or error}",
                   iterations=int(getattr(error, "iteration", None) or 0), wall_time_s=float(wall_time))
    try:
        row["residual_drop"] = float(solver.residual_drop)
    except (AttributeError, TypeError, IndexError, ValueError):
        row["residual_drop"] = math.nan
    hist = getattr(result, "history", None) if result is not None else getattr(solver, "history", None)
    res = getattr(hist, "residuals", None)
    row["residual_norms"] = " ".join(f"{x:.6e}" for x in np.asarray(res[-1], float).ravel()) if res else ""
    return row


def run_polar(settings: PolarSettings, alphas_deg, csv_path, solver_factory=None, fields: FieldsRequest | None = None,
              plot=None, retry_unconverged: bool = False, on_row=None, iteration_callback=None,
              checkpoint_every: int = 25) -> PolarResult:
    """Run (or resume) a polar and write its CSV, plot and flow-field pictures.

    Parameters
    ----------
    settings : PolarSettings
    alphas_deg : sequence of float
        Angles of attack [deg] in the order to run them (see :func:`parse_alpha_list`).
    csv_path : str or Path
        The polar CSV (created, or appended to); the plot goes next to it (``.png``).
    solver_factory : callable, optional
        ``factory(config=, level=, span=, alpha_deg=, beta_deg=, mach=, reynolds=, model=,
        delta_ail_deg=)`` -> an object with ``run()`` returning a SteadyResult-like object
        (``converged, reason, iterations, wall_time, forces, history``); default
        :func:`default_solver_factory`.
    fields : FieldsRequest, optional
        Write surface-Cp and x-vorticity pictures for these angles (only for angles run now;
        a resumed angle whose restart file is in the fields directory is redrawn from it).
    plot : callable, optional
        ``plot(rows, png_path) -> Path`` draws the polar next to the CSV (the command line
        passes :func:`saccon_fdm.plots.polar.plot_polar`; computation never imports plotting).
    retry_unconverged : bool
        Run again the angles whose stored row did not converge.
    on_row : callable, optional
        ``on_row(row, resumed)`` after each angle (progress display).
    iteration_callback : callable, optional
        Passed to ``solver.run(callback)``: ``callback(solver)`` after every iteration (a
        progress bar); returning True stops that angle.
    checkpoint_every : int
        Every that many iterations the running angle's state is written to
        ``<csv stem>_checkpoints/<angle stem>.npz`` next to the CSV (a restart file with the
        CFL number); a rerun after an interruption continues that angle from it (its
        iteration count and residual drop then start again there), and the file is removed
        once the angle's row is written.  0 turns it off.

    Returns
    -------
    PolarResult
    """
    from cfd.solver.steady import DivergenceError

    if not isinstance(settings, PolarSettings):
        raise TypeError(f"settings: expected PolarSettings, got {type(settings).__name__}")
    alphas = [float(a) for a in alphas_deg]
    if not alphas:
        raise ValueError("alphas_deg: no angles given")
    if isinstance(checkpoint_every, bool) or not isinstance(checkpoint_every, int) or checkpoint_every < 0:
        raise ValueError(f"checkpoint_every = {checkpoint_every!r}: must be an integer >= 0 (0 = off)")
    factory = solver_factory or default_solver_factory
    path = Path(csv_path)
    if path.suffix.lower() != ".csv":
        raise ValueError(f"csv_path = {str(path)!r}: must end in .csv")
    path.parent.mkdir(parents=True, exist_ok=True)
    stored = {_key(r): r for r in read_polar(path)}           # last row of a key wins
    new = not _check_header(path)
    out = PolarResult([], [], [], path)
    state = None
    for a in alphas:
        key = settings.key(a)
        old = stored.get(key)
        if old is not None and not (retry_unconverged and not _truthy(old["converged"])):
            log.info("alpha %g deg: in %s already (%s)", a, path, old["reason"])
            out.rows.append(old)
            out.resumed.append(a)
            if settings.warm_start and fields is not None and _truthy(old["converged"]):
                rst = Path(fields.directory) / f"{polar_stem(settings, a)}_restart.npz"
                if rst.exists():
                    state = rst
            if fields is not None and fields.wants(a):
                drawn = _redraw(settings, a, fields, factory)
                if drawn:
                    out.fields[a] = drawn
            if on_row:
                on_row(old, True)
            continue
        solver = factory(**settings.solver_arguments(a))
        _set_max_iterations(solver, settings.max_iterations)
        ck = path.parent / f"{path.stem}_checkpoints" / f"{polar_stem(settings, a)}.npz"
        if checkpoint_every and ck.exists() and _warm_start(solver, ck, restore_cfl=True):
            log.info("alpha %g deg: continued from the checkpoint %s", a, ck)
        elif settings.warm_start and _warm_start(solver, state):
            log.info("alpha %g deg: warm start from the previous converged state", a)
        log.info("alpha %g deg: running", a)
        t0 = time.perf_counter()
        callback = _checkpointing(iteration_callback, checkpoint_every, ck, settings, a)
        try:
            result = solver.run(callback) if callback is not None else solver.run()
            row = _row(settings, a, solver, result)
        except DivergenceError as e:
            log.warning("alpha %g deg diverged: %s", a, e)
            result, row = None, _row(settings, a, solver, error=e, wall_time=time.perf_counter() - t0)
        _append_row(path, row, new)
        new = False
        ck.unlink(missing_ok=True)
        row = {c: _format(row[c]) for c in COLUMNS}
        stored[key] = row
        out.rows.append(row)
        out.ran.append(a)
        if fields is not None and fields.wants(a) and result is not None:
            out.fields[a] = _draw(solver, settings, a, fields)
        if result is not None and result.converged:
            state = getattr(solver, "W", None)
        if on_row:
            on_row(row, False)
    if plot is not None and plot is not False:
        if not callable(plot):
            raise TypeError(f"plot: expected a callable plot(rows, path) or None, got {type(plot).__name__}")
        group = [r for r in stored.values() if _key(r)[:-1] == settings.key(0.0)[:-1]]
        out.plot_path = plot(group, path.with_suffix(".png"))
    return out


# ----------------------------------------------------------------------------- fields
def restart_settings_toml(settings: PolarSettings, alpha_deg: float, case=None) -> str:
    """The TOML stored in a polar restart file: ``[saccon_fdm.polar]`` (what rebuilds its
    solver) and, given the solver's ``case`` (:class:`cfd.settings.CaseSettings`), the complete
    case settings with defaults filled in (:func:`cfd.settings.to_dict`).
    """
    import tomli_w

    args = settings.solver_arguments(alpha_deg)
    out = {"saccon_fdm": {"polar": args}}
    if case is not None:
        from cfd.settings import to_dict

        out.update(to_dict(case))
    return tomli_w.dumps(out)


def _draw(solver, settings, alpha_deg, fields: FieldsRequest) -> dict:
    from cfd.io.restart import write_restart

    d = Path(fields.directory)
    d.mkdir(parents=True, exist_ok=True)
    stem = polar_stem(settings, alpha_deg)
    paths = fields.draw(solver, d, stem, stations=fields.stations)
    paths["restart"] = None
    if fields.restart:
        system = getattr(solver, "system", None) or solver.sys
        h = solver.history
        p = d / f"{stem}_restart.npz"
        toml = restart_settings_toml(settings, alpha_deg, getattr(solver, "case_settings", None))
        write_restart(p, system, solver.W, toml, h.iteration[-1] if h.iteration else 0, getattr(solver, "cfl", 0.0), h)
        paths["restart"] = p
    return paths


def redraw_fields(settings: PolarSettings, alpha_deg: float, fields: FieldsRequest, factory=None) -> dict | None:
    """The pictures of an angle read back from a ledger: found in the fields directory, or
    drawn from its restart file there (``{"cp", "vorticity", "restart"}`` paths), or None
    (logged) when neither exists.
    """
    return _redraw(settings, alpha_deg, fields, factory)


def _redraw(settings, alpha_deg, fields: FieldsRequest, factory) -> dict | None:
    """Draw a resumed angle from its restart file in the fields directory, if there is one
    and its pictures are missing.
    """
    d = Path(fields.directory)
    stem = polar_stem(settings, alpha_deg)
    rst = d / f"{stem}_restart.npz"
    have = [d / f"{stem}_cp.png", d / f"{stem}_vorticity_x.png"]
    if all(p.exists() for p in have):
        return {"cp": have[0], "vorticity": have[1], "restart": rst if rst.exists() else None}
    if not rst.exists():
        log.warning("alpha %g deg was read back and %s is absent: no flow-field pictures", alpha_deg, rst)
        return None
    paths = fields_from_restart(rst, d, fields.draw, stations=fields.stations, solver_factory=factory)
    paths["restart"] = rst
    return paths


def fields_from_restart(restart_path, directory, draw, stations=(0.3, 0.6, 0.9), solver_factory=None) -> dict:
    """Redraw the flow-field pictures of a polar restart file (written with ``FieldsRequest``).

    The solver is rebuilt from the file's ``[saccon_fdm.polar]`` settings with the factory
    (default :func:`default_solver_factory`) and loaded with the stored state; nothing is run.

    Returns
    -------
    dict
        ``{"cp": Path, "vorticity": Path}`` from ``draw`` (the drawing function of
        :class:`FieldsRequest`, e.g. :func:`saccon_fdm.plots.fields.write_fields`).
    """
    import tomllib

    from cfd.io.restart import load_into, read_restart

    path = Path(restart_path)
    if not path.exists():
        raise FileNotFoundError(f"restart file {path} does not exist")
    r = read_restart(path)
    try:
        args = tomllib.loads(r["settings_toml"])["saccon_fdm"]["polar"]
    except (tomllib.TOMLDecodeError, KeyError):
        raise ValueError(f"restart file {path}: no [saccon_fdm.polar] settings (not written by a polar)") from None
    solver = (solver_factory or default_solver_factory)(**args)
    system = getattr(solver, "system", None) or solver.sys
    W = system.new_state()
    load_into(system, W, r)
    solver.initialise(W)
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    fields = {f.name for f in dataclasses.fields(RansSettings)} - {"alpha_deg"}
    settings = PolarSettings(**{k: v for k, v in args.items() if k in fields})
    return draw(solver, d, polar_stem(settings, args["alpha_deg"]), stations=stations)
