"""Write the aerodynamic model as a DAVE-ML file (ANSI/AIAA S-119-2011, DAVE-ML 2.0).

The file holds, in the order S-119 requires: the header (author, date, provenance), the signals
(:mod:`~saccon_fdm.export.daveml.names`), the breakpoint sets, the gridded tables, the table
functions and the check cases.  The build-up is thesis Eq. 3.47 in MathML::

    C_j = C_j,basic(M, alpha, beta) + dC_j,ail(M, alpha, delta_ail)
          + C_jq(alpha) q^ + C_jp(alpha) p^ + C_jr(alpha) r^
    p^ = p b / 2V,  q^ = q c_ref / 2V,  r^ = r b / 2V
    F_j = qbar S C_j (lift, drag, side force),  M_j = qbar S l C_j (l = b, c_ref, b)

Tables are linear in each variable and held at their edge values outside the breakpoints
(``extrapolate="neither"``), as JSBSim evaluates the exported aircraft.  Values are written
with 17 significant digits, so a reader reproduces the table model to round-off.

References
----------
ANSI/AIAA S-119-2011, Flight Dynamic Model Exchange Standard (DAVE-ML 2.0).
SACCON CFD flight-dynamics thesis (University of Liverpool), Eq. 3.47 (baseline + control
increment + dynamic terms).
"""

from __future__ import annotations

import datetime as _dt
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from cfd.fields import SettingsError
from saccon_fdm import __version__
from saccon_fdm.conventions.reference import FULL_SCALE, ReferenceGeometry
from saccon_fdm.export.daveml.names import AXIS_VAR, INPUTS, LOADS, RATES, REFERENCE, TOTALS, Signal
from saccon_fdm.export.daveml.shots import ShotSettings, StaticShot, make_shots
from saccon_fdm.provenance import code_version
from saccon_fdm.sources.base import COEFFICIENTS
from saccon_fdm.tables.model import DYNAMIC_TERMS, AeroTableModel

__all__ = ["DAVEML_NS", "MATHML_NS", "DavemlSettings", "daveml_document", "export_daveml"]

DAVEML_NS = "http://daveml.org/2010/DAVEML"
MATHML_NS = "http://www.w3.org/1998/Math/MathML"
_DOCTYPE = '<!DOCTYPE DAVEfunc PUBLIC "-//AIAA//DTD for Flight Dynamic Models - Functions 2.0//EN" "http://daveml.org/DTDs/2p0/DAVEfunc.dtd">'
_RATE_VAR = {"p_hat": "phat", "q_hat": "qhat", "r_hat": "rhat"}


@dataclass(frozen=True)
class DavemlSettings:
    """Settings of the DAVE-ML export.

    Attributes
    ----------
    reference : ReferenceGeometry
        Reference values of the forces and moments (default: the full-scale aircraft).
    shots : ShotSettings
        The check cases.
    created : str or None
        ``YYYY-MM-DD`` of the file header; None: today (UTC).
    doctype : bool
        Write the S-119 DOCTYPE (a reader that validates fetches the DTD from its URL or a
        local XML catalog).
    """

    reference: ReferenceGeometry = FULL_SCALE
    shots: ShotSettings = field(default_factory=ShotSettings)
    created: str | None = None
    doctype: bool = True

    def __post_init__(self) -> None:
        if self.created is not None:
            try:
                _dt.date.fromisoformat(self.created)
            except ValueError:
                raise SettingsError(f"DavemlSettings.created = {self.created!r}: use YYYY-MM-DD") from None


def _num(v: float) -> str:
    text = repr(float(v))
    return "0" if text in ("-0.0", "0.0") else text


def _el(parent, tag: str, text: str | None = None, **attrib):
    el = etree.SubElement(parent, tag, {k.rstrip("_"): str(v) for k, v in attrib.items()})
    if text is not None:
        el.text = text
    return el


def _m(parent, tag: str, text: str | None = None):
    el = etree.SubElement(parent, f"{{{MATHML_NS}}}{tag}")
    if text is not None:
        el.text = text
    return el


def _apply(parent, op: str, *args):
    """``<apply><op/>args</apply>``; each arg is a varID (str) or a number (float)."""
    a = _m(parent, "apply")
    _m(a, op)
    for x in args:
        if isinstance(x, str):
            _m(a, "ci", x)
        elif isinstance(x, (int, float)):
            _m(a, "cn", _num(x))
        else:  # a callable writing a sub-expression
            x(a)
    return a


def _variable(root, sig: Signal, *, initial: float | None = None, role: str | None = None, math=None):
    attrib = {"name": sig.name, "varID": sig.var_id, "units": sig.units}
    if initial is not None:
        attrib["initialValue"] = _num(initial)
    v = _el(root, "variableDef", **attrib)
    _el(v, "description", sig.description)
    if math is not None:
        calc = _el(v, "calculation")
        m = etree.SubElement(calc, f"{{{MATHML_NS}}}math", nsmap={None: MATHML_NS})
        math(m)
    if role == "input":
        _el(v, "isInput")
    elif role == "output":
        _el(v, "isOutput")
    return v


def _header(root, model: AeroTableModel, settings: DavemlSettings) -> None:
    prov = model.provenance
    h = _el(root, "fileHeader")
    _el(h, "author", name="saccon-fdm exporter", org="SACCON CFD flight-dynamics toolchain")
    _el(h, "creationDate", date=settings.created or _dt.datetime.now(_dt.timezone.utc).date().isoformat())
    _el(h, "fileVersion", f"saccon_fdm {__version__} ({code_version()})")
    _el(
        h,
        "description",
        (
            f"SACCON UCAV aerodynamic model ({model.configuration.upper()} leading edge), reference geometry "
            f"'{settings.reference.name}': S = {settings.reference.area:.6g} m2, b = {settings.reference.span:.6g} m, "
            f"c_ref = {settings.reference.chord:.6g} m, MRP {settings.reference.mrp_x:.6g} m aft of the apex. "
            f"Tables: source = {prov.source}, fidelity = {prov.fidelity}, created = {prov.created}, "
            f"code = {prov.code_version}"
            + (
                ". LOW FIDELITY tables (vortex lattice + Polhamus vortex lift + skin friction estimate)"
                if prov.fidelity == "low"
                else ""
            )
            + ". Build-up: thesis Eq. 3.47 (baseline + aileron increment + dynamic derivatives); "
            "tables hold their edge values outside the breakpoints. "
            "Forces in wind axes (lift up, drag aft, side force to starboard), moments in body axes about the MRP. "
            + (
                "Dynamic derivatives for rotations about the MRP."
                if model.rate_centre_x is None
                else f"Dynamic derivatives for rotations about x = {model.rate_centre_x:.6g} m aft of the apex (model "
                     "scale, "
                "the aircraft's CG: the JSBSim aircraft's rate terms)."
            )
        ),
    )


def _breakpoint_sets(model: AeroTableModel) -> dict:
    """(axis name, breakpoints) -> bpID, one per distinct set."""
    sets: dict = {}
    for _, _, t in model.tables():
        for axis in t.axes:
            key = (axis.name, axis.breakpoints)
            if key not in sets:
                same = sum(1 for k in sets if k[0] == axis.name)
                sets[key] = f"{AXIS_VAR[axis.name]}_bp" + (f"{same + 1}" if same else "")
    return sets


def _tables(root, model: AeroTableModel) -> list[tuple[str, str, object]]:
    """Write breakpoints and gridded tables; returns (varID, gtID, table) per table function."""
    sets = _breakpoint_sets(model)
    for (name, values), bp_id in sets.items():
        unit = "nd" if name == "mach" else "deg"
        b = _el(root, "breakpointDef", bpID=bp_id, units=unit)
        _el(b, "description", f"{name} breakpoints")
        _el(b, "bpVals", ", ".join(_num(v) for v in values))
    entries = []
    for group, name, t in model.tables():
        var_id = {"baseline": f"{name}_basic", "aileron": f"{name}_ail", "dynamic": name}[group]
        gt_id = f"{var_id}_table"
        g = _el(root, "griddedTableDef", gtID=gt_id, name=gt_id, units="nd")
        _el(g, "description", f"{group} {name}({', '.join(t.axis_names)})")
        refs = _el(g, "breakpointRefs")
        for axis in t.axes:
            _el(refs, "bpRef", bpID=sets[(axis.name, axis.breakpoints)])
        # last breakpoint changes fastest = C order
        flat = t.values.reshape(-1, t.values.shape[-1])
        rows = "\n".join(" ".join(_num(v) for v in row) for row in flat)
        _el(g, "dataTable", "\n" + rows + "\n")
        entries.append((var_id, gt_id, t))
    return entries


def _functions(root, entries) -> None:
    for var_id, gt_id, t in entries:
        f = _el(root, "function", name=f"{var_id}_fn")
        _el(f, "description", f"{var_id} = {gt_id}({', '.join(t.axis_names)}), linear, held at the edges")
        for axis in t.axes:
            lo, hi = axis.bounds
            _el(f, "independentVarRef", varID=AXIS_VAR[axis.name], min=_num(lo), max=_num(hi), extrapolate="neither")
        _el(f, "dependentVarRef", varID=var_id)
        d = _el(f, "functionDefn", name=f"{var_id}_defn")
        _el(d, "griddedTableRef", gtID=gt_id)


def _signal(parent, sig: Signal, value: float, tol: float | None = None) -> None:
    s = _el(parent, "signal")
    _el(s, "signalName", sig.name)
    _el(s, "signalUnits", sig.units)
    _el(s, "signalValue", _num(value))
    if tol is not None:
        _el(s, "tol", _num(tol))


def _check_data(root, shots: list[StaticShot], rel_tol: float) -> None:
    cd = _el(root, "checkData")
    for shot in shots:
        s = _el(cd, "staticShot", name=shot.name)
        ins = _el(s, "checkInputs")
        for sig in INPUTS:
            _signal(ins, sig, shot.inputs[sig.var_id])
        outs = _el(s, "checkOutputs")
        for c in COEFFICIENTS:
            _signal(outs, TOTALS[c], shot.coefficients[c], rel_tol)
        for c in COEFFICIENTS:
            _signal(outs, LOADS[c][0], shot.loads[c], rel_tol * shot.load_scale[c])


def daveml_document(model: AeroTableModel, settings: DavemlSettings = DavemlSettings()):
    """The ``DAVEfunc`` element of ``model`` (lxml), check cases included."""
    root = etree.Element(f"{{{DAVEML_NS}}}DAVEfunc", nsmap={None: DAVEML_NS})
    _header(root, model, settings)
    # signals: inputs, reference constants, normalised rates, table outputs, totals, loads
    for sig in INPUTS:
        _variable(root, sig, role="input")
    ref = settings.reference
    for key, sig in REFERENCE.items():
        _variable(root, sig, initial=getattr(ref, key))
    for rate, (sig, rate_var, length) in RATES.items():
        _variable(
            root,
            sig,
            math=lambda m, r=rate_var, ln=length: _apply(
                m, "divide", lambda a: _apply(a, "times", r, ln), lambda a: _apply(a, "times", 2.0, "vt")
            ),
        )
    for group, name, t in model.tables():
        var_id = {"baseline": f"{name}_basic", "aileron": f"{name}_ail", "dynamic": name}[group]
        what = {
            "baseline": "baseline (zero rates, zero aileron)",
            "aileron": "aileron increment over the baseline at beta = 0",
            "dynamic": f"derivative with respect to {DYNAMIC_TERMS.get(name, ('', ''))[1]}",
        }[group]
        _variable(root, Signal(var_id, var_id, "nd", f"{name} {what}"))
    for c in COEFFICIENTS:
        terms = [f"{c}_basic", f"{c}_ail"]
        dyn = [(n, _RATE_VAR[r]) for n, (cc, r) in DYNAMIC_TERMS.items() if cc == c and n in model.dynamic]
        args = terms + [lambda a, n=n, r=r: _apply(a, "times", n, r) for n, r in dyn]
        _variable(root, TOTALS[c], role="output", math=lambda m, args=args: _apply(m, "plus", *args))
    for c in COEFFICIENTS:
        sig, length = LOADS[c]
        factors = ["qbar", "sref"] + ([length] if length else []) + [TOTALS[c].var_id]
        _variable(root, sig, role="output", math=lambda m, f=factors: _apply(m, "times", *f))
    _functions_and_tables(root, model)
    _check_data(root, make_shots(model, ref, settings.shots), settings.shots.rel_tol)
    return root


def _functions_and_tables(root, model: AeroTableModel) -> None:
    entries = _tables(root, model)
    _functions(root, entries)


def export_daveml(model: AeroTableModel, path, settings: DavemlSettings = DavemlSettings()) -> Path:
    """Write ``model`` as a DAVE-ML file at ``path``; returns the path."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    root = daveml_document(model, settings)
    body = etree.tostring(root, pretty_print=True, encoding="unicode")
    head = '<?xml version="1.0" encoding="UTF-8"?>\n' + (_DOCTYPE + "\n" if settings.doctype else "")
    out.write_text(head + body, encoding="utf-8")
    return out
