"""A table set queried at one point, with the provenance of each of its tables.

``saccon-fdm tables query`` maps onto :func:`query_point`.  The provenance names, for the
baseline, aileron and dynamic tables, the source and fidelity they were built from: a table
set built from a source directly has one source for all three; one built from the Kriging
model of a sample store (:class:`saccon_fdm.surrogate.tables.KrigingSource`) names the sampled
source of each space (and the low-fidelity source it was fused with, with sample counts) and
the source of the rate derivatives.
"""
from __future__ import annotations

import math

from saccon_fdm.sources.base import COEFFICIENTS, AeroConditions
from saccon_fdm.tables.model import AeroTableModel
from saccon_fdm.tables.table import EnvelopeError

__all__ = ["table_provenance", "query_point"]

_SPACE_OF = {"baseline": "baseline", "aileron": "control"}


def table_provenance(model: AeroTableModel) -> dict:
    """Source and fidelity of the set and of each table group (JSON-serialisable)."""
    p = model.provenance
    src = dict(p.settings.get("source") or {})
    out = {"set": {"source": p.source, "fidelity": p.fidelity, "created": p.created, "code_version": p.code_version,
                   "configuration": model.configuration}, "tables": {}}
    kriging = p.source == "kriging" and all(k in src for k in ("baseline", "control"))
    for group in ("baseline", "aileron"):
        if not kriging:
            out["tables"][group] = {"source": p.source, "fidelity": p.fidelity}
            continue
        fit = src[_SPACE_OF[group]]
        entry = {
            "source": fit.get("high_source") or fit.get("source") or p.source,
            "fidelity": fit.get("fidelity", p.fidelity),
            "model": fit.get("model"),
            "n_samples": fit.get("n_samples"),
        }
        if fit.get("method"):
            entry["method"] = fit["method"]
        if fit.get("low_fidelity_sample_ids") or entry["fidelity"] == "fused":
            entry.update(fidelity="fused", low_fidelity_source=fit.get("low_source"),
                         n_low_fidelity_samples=len(fit.get("low_fidelity_sample_ids") or []))
        out["tables"][group] = entry
    rate = src.get("rate_source") if kriging else None
    if model.dynamic:
        if rate:
            fid = (rate.get("settings") or {}).get("fidelity") or ("low" if rate.get("name") == "vlm" else None)
            out["tables"]["dynamic"] = {"source": rate.get("name"), "fidelity": fid, "terms": sorted(model.dynamic)}
        else:
            out["tables"]["dynamic"] = {"source": p.source, "fidelity": p.fidelity, "terms": sorted(model.dynamic)}
    return out


def query_point(model: AeroTableModel, mach: float, alpha_deg: float, beta_deg: float = 0.0,
                delta_ail_deg: float = 0.0) -> dict:
    """The six coefficients of the table set at one point (zero rates), and its provenance.

    Returns
    -------
    dict
        ``{"inside": True, "CL": ..., ..., "point": {...}, "provenance": {...}}``, or for a point
        outside the tables ``{"inside": False, "error": "<the envelope error>", "envelope":
        {...}, ...}`` (tables never extrapolate).
    """
    point = {"mach": float(mach), "alpha_deg": float(alpha_deg), "beta_deg": float(beta_deg),
             "delta_ail_deg": float(delta_ail_deg)}
    for k, v in point.items():
        if not math.isfinite(v):
            raise ValueError(f"{k} = {v!r}: must be finite")
    out = {"point": point, "provenance": table_provenance(model),
           "envelope": {k: list(v) for k, v in model.envelope.items()}}
    try:
        c = model.coefficients(AeroConditions.from_degrees(mach, alpha_deg, beta_deg, delta_ail_deg))
    except EnvelopeError as e:
        return {**out, "inside": False, "error": str(e)}
    return {**out, "inside": True, **{k: float(v[0]) for k, v in c.as_dict().items() if k in COEFFICIENTS}}
