"""The ``<aerodynamics>`` section: the 3-D tables, aileron increments and dynamic terms.

Each coefficient becomes JSBSim functions named ``aero/coefficient/<C>_<part>`` whose values are
qbar S C (forces, lbf) or qbar S b C / qbar S c C (moments, lbf ft), summed per axis:
DRAG, SIDE, LIFT (wind axes; SIDE positive to starboard) and ROLL, PITCH, YAW (body axes about
AERORP, which is the MRP; JSBSim transfers the moments to the CG).  Lookups: baseline rows
alpha [deg], columns beta [deg], sub-tables Mach; aileron rows alpha, columns aileron
deflection [deg], sub-tables Mach; dynamic terms 1-D in alpha, multiplied by c/2V q or b/2V p, r.
"""

from __future__ import annotations

from lxml import etree

from saccon_fdm.export.jsbsim.xml import comment, fmt, sub
from saccon_fdm.tables.model import DYNAMIC_TERMS, AeroTableModel
from saccon_fdm.tables.table import Table

__all__ = ["aerodynamics_section", "AXIS_OF", "LOOKUP", "VALIDITY", "rate_limits", "validity_ranges"]

AXIS_OF = {"CD": "DRAG", "CY": "SIDE", "CL": "LIFT", "Cl": "ROLL", "Cm": "PITCH", "Cn": "YAW"}
_LENGTH = {"CD": None, "CY": None, "CL": None, "Cl": "metrics/bw-ft", "Cm": "metrics/cbarw-ft", "Cn": "metrics/bw-ft"}
_RATE = {
    "p_hat": ("aero/bi2vel", "velocities/p-aero-rad_sec"),
    "q_hat": ("aero/ci2vel", "velocities/q-aero-rad_sec"),
    "r_hat": ("aero/bi2vel", "velocities/r-aero-rad_sec"),
}

LOOKUP = {
    "mach": "velocities/mach",
    "alpha_deg": "aero/alpha-deg",
    "beta_deg": "aero/beta-deg",
    "delta_ail_deg": "fcs/aileron-pos-deg",
}
"""Table axis name -> JSBSim property it is looked up with."""


def _table_xml(parent, table: Table) -> None:
    """Write a 1-D, or a 3-D (row, column, table) ``<table>`` of ``table``'s values."""
    el = etree.SubElement(parent, "table")
    axes = table.axes
    if len(axes) == 1:
        sub(el, "independentVar", LOOKUP[axes[0].name], lookup="row")
        rows = "\n".join(f"{fmt(a):>10} {fmt(v)}" for a, v in zip(axes[0].breakpoints, table.values))
        data = etree.SubElement(el, "tableData")
        data.text = "\n" + rows + "\n"
        return
    # (mach, alpha, third) -> row alpha, column third, table mach
    sub(el, "independentVar", LOOKUP[axes[1].name], lookup="row")
    sub(el, "independentVar", LOOKUP[axes[2].name], lookup="column")
    sub(el, "independentVar", LOOKUP[axes[0].name], lookup="table")
    header = " " * 11 + " ".join(f"{fmt(c):>14}" for c in axes[2].breakpoints)
    for k, m in enumerate(axes[0].breakpoints):
        lines = [header]
        for i, a in enumerate(axes[1].breakpoints):
            lines.append(f"{fmt(a):>10} " + " ".join(f"{fmt(v):>14}" for v in table.values[k, i, :]))
        data = etree.SubElement(el, "tableData", breakPoint=fmt(m))
        data.text = "\n" + "\n".join(lines) + "\n"


def _function(axis_el, name: str, coef: str, description: str, table: Table, rate: str | None = None) -> None:
    fn = etree.SubElement(axis_el, "function", name=f"aero/coefficient/{name}")
    sub(fn, "description", description)
    prod = etree.SubElement(fn, "product")
    sub(prod, "property", "aero/qbar-psf")
    sub(prod, "property", "metrics/Sw-sqft")
    if _LENGTH[coef]:
        sub(prod, "property", _LENGTH[coef])
    if rate:
        scale, prop = _RATE[rate]
        sub(prod, "property", scale)
        sub(prod, "property", prop)
    _table_xml(prod, table)


def _envelope_monitor(parent, model: AeroTableModel) -> None:
    """``aero/envelope/outside`` = 1 where any lookup leaves its breakpoints (JSBSim clamps)."""
    fn = etree.SubElement(parent, "function", name="aero/envelope/outside")
    sub(fn, "description", "1 when a table lookup lies outside the breakpoints (values are clamped there)")
    either = etree.SubElement(fn, "or")
    for axis, (lo, hi) in model.envelope.items():
        for op, bound in (("lt", lo), ("gt", hi)):
            cmp_ = etree.SubElement(either, op)
            sub(cmp_, "property", LOOKUP[axis])
            sub(cmp_, "value", float(bound))


VALIDITY = {"mach": "aero/validity/mach-outside", "alpha_deg": "aero/validity/alpha-outside",
            "beta_deg": "aero/validity/beta-outside", "delta_ail_deg": "aero/validity/delta-ail-outside",
            "p_hat": "aero/validity/p-hat-outside", "q_hat": "aero/validity/q-hat-outside",
            "r_hat": "aero/validity/r-hat-outside"}
"""Input -> JSBSim property that is 1 while the input lies outside the validated range; the
property ``aero/validity/outside`` is 1 while any of them is."""


def rate_limits(model: AeroTableModel) -> dict:
    """|p^|, |q^|, |r^| up to which the dynamic derivatives were computed [-]: the central
    differences of the table builder sample the source at +-``rate_step`` (provenance).
    """
    bp = (model.provenance.settings or {}).get("breakpoints") or {}
    from saccon_fdm.tables.build import TableBreakpoints

    step = float(bp.get("rate_step", TableBreakpoints().rate_step))
    return {"p_hat": step, "q_hat": step, "r_hat": step}


def validity_ranges(model: AeroTableModel) -> dict:
    """Sampled range of each table input [table units]: the box of the high-fidelity samples
    when the provenance records one (``settings["validity"]``, tables built from a store),
    else the tables' breakpoint range (the campaigns sample the corners of the envelope).
    """
    recorded = (model.provenance.settings or {}).get("validity") or {}
    return {axis: tuple(float(v) for v in recorded.get(axis, bounds)) for axis, bounds in model.envelope.items()}


def _validity_flags(parent, model: AeroTableModel) -> None:
    """One flag per input outside the sampled range (:func:`validity_ranges`) or rate outside
    the range of the derivatives.
    """
    for axis, (lo, hi) in validity_ranges(model).items():
        fn = etree.SubElement(parent, "function", name=VALIDITY[axis])
        sub(fn, "description", f"1 when {LOOKUP[axis]} lies outside the sampled range [{lo:g}, {hi:g}]")
        either = etree.SubElement(fn, "or")
        for op, bound in (("lt", lo), ("gt", hi)):
            cmp_ = etree.SubElement(either, op)
            sub(cmp_, "property", LOOKUP[axis])
            sub(cmp_, "value", float(bound))
    for rate, limit in rate_limits(model).items():
        scale, prop = _RATE[rate]
        fn = etree.SubElement(parent, "function", name=VALIDITY[rate])
        sub(fn, "description", f"1 when |{rate}| exceeds {limit:g}, the rate step of the dynamic derivatives")
        gt = etree.SubElement(fn, "gt")
        ab = etree.SubElement(gt, "abs")
        prod = etree.SubElement(ab, "product")
        sub(prod, "property", scale)
        sub(prod, "property", prop)
        sub(gt, "value", float(limit))
    fn = etree.SubElement(parent, "function", name="aero/validity/outside")
    sub(fn, "description", "1 while any aero/validity flag is 1 (the aircraft is outside its validated range)")
    either = etree.SubElement(fn, "or")
    for name in [VALIDITY[a] for a in model.envelope] + [VALIDITY[r] for r in rate_limits(model)]:
        sub(either, "property", name)


def aerodynamics_section(parent, model: AeroTableModel) -> None:
    """Append ``<aerodynamics>`` for ``model`` to ``parent``."""
    aero = etree.SubElement(parent, "aerodynamics")
    lo, hi = model.envelope["alpha_deg"]
    limits = etree.SubElement(aero, "alphalimits", unit="DEG")
    sub(limits, "min", float(lo))
    sub(limits, "max", float(hi))
    _envelope_monitor(aero, model)
    _validity_flags(aero, model)
    label = model.provenance.label
    for coef, axis_name in AXIS_OF.items():
        axis = etree.SubElement(aero, "axis", name=axis_name)
        comment(axis, f"{coef}: tables from {label}")
        _function(axis, f"{coef}_basic", coef, f"{coef}(M, alpha, beta) baseline, {label}", model.baseline[coef])
        _function(
            axis,
            f"{coef}_aileron",
            coef,
            f"d{coef}(M, alpha, delta_ail) aileron increment, {label}",
            model.aileron[coef],
        )
        for name, (c, rate) in DYNAMIC_TERMS.items():
            if c == coef and name in model.dynamic:
                _function(axis, name, coef, f"{name}(alpha) * {rate}, {label}", model.dynamic[name], rate=rate)
