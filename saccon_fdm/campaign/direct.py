"""One direct sample of a source, recorded in the sample store like a campaign's.

``saccon-fdm cfd sample`` maps onto :func:`direct_sample`: the sample is inserted (or found) in
the store by its key, claimed, computed in this process (so an iteration callback can show
progress) and recorded in one transaction.  A sample already done is not recomputed: its row
is returned.  A RANS sample checkpoints next to the store (:func:`checkpoint_dir`), so a killed
``cfd sample`` continues from its checkpoint when rerun.
"""
from __future__ import annotations

import json
import logging
import math
import time
from pathlib import Path

from saccon_fdm.sources.base import COEFFICIENTS, AeroConditions, AeroSource
from saccon_fdm.store.records import SampleStatus, inputs_from_conditions
from saccon_fdm.store.sqlite_store import SampleStore

__all__ = ["checkpoint_dir", "direct_sample", "row_summary"]

log = logging.getLogger(__name__)


def checkpoint_dir(store: str | Path) -> Path:
    """Folder of the running RANS samples' checkpoints of a store: ``<store>.checkpoints``."""
    return Path(str(store) + ".checkpoints")


def row_summary(row: dict) -> dict:
    """The JSON summary of a store row: inputs, coefficients, split, convergence, status."""
    def num(v):
        return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else v

    out = {k: num(row.get(k)) for k in ("id", "source", "fidelity", "configuration", "level", "mach", "alpha_deg",
                                         "beta_deg", "delta_ail_deg", "status", "reason", "iterations",
                                         "residual_drop", "wall_time_s", "code_version")}
    out.update({c: num(row.get(c)) for c in (*COEFFICIENTS, "CL_p", "CL_v", "CD_p", "CD_v")})
    conv = row.get("converged")
    out["converged"] = None if conv is None or (isinstance(conv, float) and math.isnan(conv)) else bool(conv)
    if row.get("status") == SampleStatus.DONE.value and out["converged"] is None:
        out["converged"] = True          # a direct source (no iterations) is exact when done
    if row.get("status") == SampleStatus.FAILED.value:
        out["converged"] = False
        out["error"] = row.get("error")
    return out


def direct_sample(source: AeroSource, conditions: AeroConditions, *, store: str | Path | None = None,
                  configuration: str = "sle", level: int = 0, callback=None, campaign: str = "direct",
                  retry_unconverged: bool = False, initial_state=None, on_finish=None) -> dict:
    """Compute one sample (or return the stored one) and record it.

    Parameters
    ----------
    source : AeroSource
        A RANS source (:class:`saccon_fdm.rans.source.RansSource`) runs with ``callback``
        and its checkpoints next to the store; any other source is evaluated directly.
    conditions : AeroConditions
        Exactly one condition.
    store : path, optional
        The sample store; without it nothing is recorded.
    configuration, level
        Labels of the store row.
    callback : callable, optional
        Iteration callback of a RANS case (progress).
    retry_unconverged : bool
        Compute again a stored sample that failed or did not converge (else it is returned).
    initial_state, on_finish
        Of a RANS case: its warm-start state file and the call with the finished solver
        (:func:`saccon_fdm.rans.sample.run_sample`); not used when the sample is read back.

    Returns
    -------
    dict
        :func:`row_summary` of the row (``id`` None without a store), plus ``"resumed"``: True
        when the sample was already done in the store.
    """
    if len(conditions) != 1:
        raise ValueError(f"direct_sample: conditions holds {len(conditions)} points; give exactly one")
    from saccon_fdm.rans.source import RansSource

    is_rans = isinstance(source, RansSource)
    if store is None:
        return {**row_summary(_compute(source, conditions, is_rans, callback, initial_state, on_finish)),
                "resumed": False}
    with SampleStore(store) as db:
        if is_rans and source.rans_settings.checkpoint_dir is None:
            source = source.with_checkpoints(checkpoint_dir(db.path))
        sample = inputs_from_conditions(conditions, source=source.name, fidelity=source.fidelity,
                                        configuration=configuration, level=level)[0]
        (sid,) = db.add_pending([sample], settings=source.settings(), campaign=campaign)
        run_id = db.new_run_id()
        db.requeue_running(exclude_run_id=run_id)
        if retry_unconverged:
            db.requeue_unconverged([sid])
        if not db.claim([sid], run_id):
            return {**row_summary(_row(db, sid)), "resumed": True}
        try:
            row = _compute(source, conditions, is_rans, callback, initial_state, on_finish)
        except BaseException:
            db.release(run_id)
            raise
        coefficients = {c: row[c] for c in COEFFICIENTS}
        conv = row["_convergence"]
        finite = all(math.isfinite(v) for v in coefficients.values())
        db.record_batch([(sid, coefficients if finite else None, conv,
                          None if finite else f"non-finite coefficients ({conv.get('reason')})", row["wall_time_s"])],
                        settings=source.settings())
        return {**row_summary(_row(db, sid)), "resumed": False}


def _row(db: SampleStore, sid: int) -> dict:
    df = db.to_dataframe()
    rec = df[df.id == sid].iloc[0].to_dict()
    return {
        k: (None if isinstance(v, float) and math.isnan(v) and k not in COEFFICIENTS else v) for k, v in rec.items()
    }


def _compute(source, conditions, is_rans, callback, initial_state=None, on_finish=None) -> dict:
    t0 = time.perf_counter()
    if is_rans:
        o = source.run_one(float(conditions.mach[0]), math.degrees(conditions.alpha[0]),
                           math.degrees(conditions.beta[0]), math.degrees(conditions.delta_ail[0]), callback=callback,
                           initial_state=initial_state, on_finish=on_finish)
        conv = {**o.convergence(), "wall_time_s": o.wall_time_s}
        values = dict(o.coefficients)
    else:
        values = {c: float(v[0]) for c, v in source.evaluate(conditions).as_dict().items()}
        conv = {}
    wall = time.perf_counter() - t0
    row = {"id": None, "source": source.name, "fidelity": source.fidelity, "mach": float(conditions.mach[0]),
           "alpha_deg": math.degrees(conditions.alpha[0]), "beta_deg": math.degrees(conditions.beta[0]),
           "delta_ail_deg": math.degrees(conditions.delta_ail[0]), **values,
           "CL_p": conv.get("CL_p"), "CL_v": conv.get("CL_v"), "CD_p": conv.get("CD_p"), "CD_v": conv.get("CD_v"),
           "converged": conv.get("converged", True), "reason": conv.get("reason"), "iterations": conv.get("iterations"),
           "residual_drop": conv.get("residual_drop"), "wall_time_s": wall,
           "status": "done" if all(math.isfinite(values[c]) for c in COEFFICIENTS) else "failed",
           "_convergence": json.loads(json.dumps(conv, default=float))}
    return row
