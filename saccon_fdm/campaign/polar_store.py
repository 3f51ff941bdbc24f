"""A steady RANS polar kept in the sample store: the polar is a view of store rows.

:func:`run_store_polar` runs each angle of a :class:`~saccon_fdm.rans.polar.PolarSettings`
sweep as one direct sample of the RANS source (:func:`saccon_fdm.campaign.direct.direct_sample`):
a finished angle is read back, not recomputed; a killed angle continues from its checkpoint
next to the store.  :func:`polar_rows` reads the polar back from the store in the columns of
:data:`saccon_fdm.rans.polar.COLUMNS`, so the CSV that ``saccon-fdm cfd polar --out`` writes,
``cfd compare`` and the plot are views of the same rows.  :func:`import_polar_csv` puts the
rows of a polar CSV (the format of :func:`saccon_fdm.rans.polar.run_polar`) into a store.
"""
from __future__ import annotations

import json
import logging
import math
from pathlib import Path

from saccon_fdm.rans.polar import COLUMNS, PolarSettings, read_polar
from saccon_fdm.sources.base import COEFFICIENTS, AeroConditions
from saccon_fdm.store.records import SampleInput
from saccon_fdm.store.sqlite_store import SampleStore

__all__ = ["run_store_polar", "polar_rows", "import_polar_csv", "write_polar_csv", "source_for", "state_dir"]

log = logging.getLogger(__name__)


def source_for(settings: PolarSettings):
    """The RANS source of a polar's settings (max_iterations None: the source's default)."""
    from saccon_fdm.rans.source import RansSource, RansSourceSettings

    kw = dict(configuration=settings.config, level=settings.level, model=settings.model, reynolds=settings.reynolds)
    if settings.max_iterations is not None:
        kw["max_iterations"] = settings.max_iterations
    return RansSource(RansSourceSettings(**kw))


def _check(settings: PolarSettings) -> None:
    from saccon_fdm.rans.sample import span_for

    want = span_for(settings.beta_deg, settings.delta_ail_deg)
    if settings.span != want:
        raise ValueError(f"span = {settings.span!r}: a polar in the sample store uses the {want!r} span for beta "
                         f"{settings.beta_deg:g} and delta_ail {settings.delta_ail_deg:g} deg")


def state_dir(store) -> Path:
    """Folder of a store polar's final states (warm starts): ``<store>.states``."""
    return Path(str(store) + ".states")


def run_store_polar(settings: PolarSettings, alphas_deg, store, *, retry_unconverged: bool = False, on_row=None,
                    iteration_callback=None, fields=None, on_fields=None) -> list[dict]:
    """Run (or read back) every angle of a polar through the sample store.

    Parameters
    ----------
    settings : PolarSettings
        Its span must be the one the RANS source picks (half for beta = delta_ail = 0).
    alphas_deg : sequence of float
    store : path
    retry_unconverged : bool
        Compute again the stored angles that failed or did not converge.
    on_row : callable, optional
        ``on_row(row, resumed)`` after each angle (``row`` in :data:`COLUMNS`).
    iteration_callback : callable, optional
        Iteration callback of each RANS case (progress).
    fields : FieldsRequest, optional
        Flow-field pictures of the requested angles, drawn from the finished solver, and
        their restart files (``STEM_restart.npz`` in the fields directory); an angle read
        back from the store is redrawn from its restart file when its pictures are missing.
    on_fields : callable, optional
        ``on_fields(alpha_deg, paths)`` after the pictures of an angle are written.

    Returns
    -------
    list of dict
        The rows of the requested angles, in order.

    Notes
    -----
    With ``settings.warm_start`` each computed angle starts from the final state of the angle
    before it when that one converged (its restart file in the fields directory, or in
    :func:`state_dir`); the first angle of a rerun starts from the stored state of a resumed
    converged neighbour in the same way.
    """
    from saccon_fdm.campaign.direct import direct_sample
    from saccon_fdm.rans.polar import polar_stem, redraw_fields, restart_settings_toml

    _check(settings)
    source = source_for(settings)
    level = source.rans_settings.level_index
    keep = settings.warm_start or fields is not None
    rows, previous = [], None

    def state_path(a) -> Path:
        d = Path(fields.directory) if fields is not None else state_dir(store)
        return d / f"{polar_stem(settings, a)}_restart.npz"

    for a in alphas_deg:
        drawn = {}

        def finish(solver, a=a, drawn=drawn):
            from cfd.io.restart import write_restart

            if not keep:
                return
            p = state_path(a)
            p.parent.mkdir(parents=True, exist_ok=True)
            h = solver.history
            write_restart(p, solver.sys, solver.W, restart_settings_toml(settings, a, getattr(solver, "case_settings",
                                                                                                None)),
                          h.iteration[-1] if h.iteration else 0, getattr(solver, "cfl", 0.0), h)
            if fields is not None and fields.wants(a):
                drawn.update(fields.draw(solver, Path(fields.directory), polar_stem(settings, a),
                                         stations=fields.stations), restart=p)

        cond = AeroConditions.from_degrees(settings.mach, a, settings.beta_deg, settings.delta_ail_deg)
        warm = previous if settings.warm_start and previous is not None and previous.exists() else None
        out = direct_sample(source, cond, store=store, configuration=settings.config, level=level,
                            callback=iteration_callback, campaign="polar", retry_unconverged=retry_unconverged,
                            initial_state=warm, on_finish=finish)
        with SampleStore(store) as db:
            row = _as_polar_row(db.to_dataframe().set_index("id").loc[out["id"]], out["id"])
        if out["resumed"] and fields is not None and fields.wants(a):
            drawn.update(redraw_fields(settings, a, fields) or {})
        previous = state_path(a) if keep and row["converged"] == "True" else None
        rows.append(row)
        if on_row is not None:
            on_row(row, out["resumed"])
        if drawn and on_fields is not None:
            on_fields(a, drawn)
    return rows


def _fmt(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, bool):
        return "True" if v else "False"
    if isinstance(v, float):
        return repr(float(v))
    return str(v)


def _angle(deg) -> float:
    """A stored angle [deg] rounded to 1e-9 deg: the store keeps degrees(radians(x)), so 15 deg
    reads 14.999999999999998; the polar shows the angle asked for.
    """
    return round(float(deg), 9) + 0.0


def _as_polar_row(r, sid=None) -> dict:
    settings = json.loads(r["settings"]) if isinstance(r["settings"], str) else {}
    conv = json.loads(r["convergence"]) if isinstance(r["convergence"], str) and r["convergence"] else {}
    converged = r["status"] == "done" and not (r["converged"] == 0)
    values = {"config": r["configuration"], "level": settings.get("level", str(r["level"])),
              "span": conv.get("span") or ("half" if r["beta_deg"] == 0 and r["delta_ail_deg"] == 0 else "full"),
              "model": settings.get("model", ""), "mach": float(r["mach"]),
              "reynolds": float(settings.get("reynolds", math.nan)), "alpha_deg": _angle(r["alpha_deg"]),
              "beta_deg": _angle(r["beta_deg"]), "delta_ail_deg": _angle(r["delta_ail_deg"]),
              **{c: (float(r[c]) if r[c] == r[c] and r[c] is not None else math.nan) for c in COEFFICIENTS},
              "CD_p": r.get("CD_p"), "CD_v": r.get("CD_v"), "converged": bool(converged),
              "reason": r["reason"] if isinstance(r["reason"], str) else (r["error"] or ""),
              "iterations": None if r["iterations"] != r["iterations"] else int(r["iterations"]),
              "wall_time_s": r["wall_time_s"], "residual_drop": r["residual_drop"],
              "residual_norms": conv.get("residual_norms", ""), "max_iterations": settings.get("max_iterations"),
              "created": r["finished_at"] or r["created_at"]}
    return {c: _fmt(values.get(c)) for c in COLUMNS}


def polar_rows(store, *, config: str | None = None, level: str | None = None) -> list[dict]:
    """The store's RANS rows (done or failed) as polar rows (:data:`COLUMNS`, strings), sorted by
    settings group and angle.
    """
    with SampleStore(store) as db:
        df = db.to_dataframe(source="rans", status=["done", "failed"])
    rows = [_as_polar_row(r) for _, r in df.iterrows()]
    if config is not None:
        rows = [r for r in rows if r["config"] == config]
    if level is not None:
        rows = [r for r in rows if r["level"] == level]
    return sorted(rows, key=lambda r: (r["config"], r["level"], r["model"], float(r["mach"]), float(r["beta_deg"]),
                                       float(r["delta_ail_deg"]), float(r["alpha_deg"])))


def write_polar_csv(rows, path) -> Path:
    """Write polar rows as a polar CSV (a view; the store is the ledger)."""
    import csv

    from saccon_fdm.provenance import code_version

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".csv.tmp")
    with tmp.open("w", newline="") as f:
        f.write(f"# saccon_fdm steady RANS polar, a view of sample-store rows; code_version {code_version()}\n")
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow([r[c] for c in COLUMNS])
    tmp.replace(path)
    return path


def import_polar_csv(csv_path, store) -> list[int]:
    """Put the rows of a polar CSV into a store as RANS samples (the last row of an angle wins;
    a sample already in the store is left alone); return the row ids.
    """
    from saccon_fdm.rans.source import LEVEL_INDEX

    rows = read_polar(csv_path)
    if not rows:
        raise ValueError(f"polar CSV {csv_path}: no rows")
    last = {}
    for r in rows:
        last[(r["config"], r["level"], r["model"], r["mach"], r["reynolds"], r["beta_deg"], r["delta_ail_deg"],
              r["alpha_deg"])] = r
    ids = []
    with SampleStore(store) as db:
        for r in last.values():
            if r["level"] not in LEVEL_INDEX:
                raise ValueError(f"polar CSV {csv_path}: level {r['level']!r}; allowed {sorted(LEVEL_INDEX)}")
            s = SampleInput("rans", "high", r["config"], LEVEL_INDEX[r["level"]], float(r["mach"]),
                            math.radians(float(r["alpha_deg"])), math.radians(float(r["beta_deg"])),
                            math.radians(float(r["delta_ail_deg"])))
            settings = {
                "configuration": r["config"],
                "level": r["level"],
                "model": r["model"],
                "reynolds": float(r["reynolds"]),
                "max_iterations": int(r["max_iterations"]) if r["max_iterations"] else None,
                "imported_from": Path(csv_path).name,
            }
            (sid,) = db.add_pending([s], settings=settings, campaign="polar-import")
            if not db.claim([sid], "import"):
                ids.append(sid)
                continue
            coeffs = {c: float(r[c]) for c in COEFFICIENTS}
            num = lambda k: float(r[k]) if r.get(k) not in (None, "") else None  # noqa: E731
            conv = {
                "converged": r["converged"] == "True",
                "reason": r["reason"],
                "iterations": int(r["iterations"]) if r["iterations"] else None,
                "residual_drop": num("residual_drop"),
                "CD_p": num("CD_p"),
                "CD_v": num("CD_v"),
                "span": r["span"],
                "residual_norms": r["residual_norms"],
            }
            finite = all(math.isfinite(v) for v in coeffs.values())
            db.record_batch(
                [(sid, coeffs if finite else None, conv, None if finite else r["reason"], num("wall_time_s"))],
                settings=settings,
            )
            ids.append(sid)
    return ids
