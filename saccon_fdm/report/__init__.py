"""The pipeline report: one static HTML page (matplotlib figures, tables; no server).

    from saccon_fdm.report import ReportSettings, write_report
    page = write_report(ReportSettings(out=Path("out/report"), demo=Path("out/demo")))

Sections: geometry, aerodynamic tables, dynamic derivatives, trim, optimal manoeuvres with
their JSBSim checks, the RANS polar, JSBSim replays, the aircraft package.  Each names the
command that makes its data and the files it came from; what is absent says how to make it.
Layout: ``OUT/index.html`` and ``OUT/img/*.png``.
"""

from __future__ import annotations

import json
import logging
from dataclasses import dataclass, field
from pathlib import Path

from cfd.fields import check_fields, setting

__all__ = ["ReportSettings", "write_report"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ReportSettings:
    """What goes into the report.

    Attributes
    ----------
    out : Path
        Output folder (``index.html`` and ``img/``).
    tables : Path or None
        Table directory; None: the demo's tables if ``demo`` has them, else the embedded set.
    demo : Path or None
        A ``saccon-fdm demo`` output folder (``summary.json``, ``manoeuvre/``, ``trim_sweep.png``).
    plans : tuple of Path
        Folders with ``*_plan.json`` (``saccon-fdm plan NAME --out DIR``); the demo's
        ``manoeuvre/`` is added.
    polar : Path or None
        A RANS polar CSV (``saccon-fdm cfd polar``).
    samples : Path or None
        CSV of sample points drawn on the table plots (columns mach, alpha_deg, beta_deg,
        delta_ail_deg and coefficient names).
    root : Path or None
        JSBSim root with the exported aircraft (default: the demo's ``jsbsim/``, else none).
    config : str
        Geometry configuration (``"sle"``, ``"rle"``).
    trim_reference : dict
        Published trims shown beside ours, name -> row with ``speed_mps``, ``alpha_deg``,
        ``theta_deg``, ``throttle``, ``tv_pitch_deg`` (the CLI and the demo pass thesis Table 6.1;
        default: the demo summary's copy, if any).
    """

    out: Path = Path("out/report")
    tables: Path | None = None
    demo: Path | None = None
    plans: tuple = field(default_factory=tuple)
    polar: Path | None = None
    samples: Path | None = None
    root: Path | None = None
    config: str = setting("sle", choices=("sle", "rle"), doc="configuration")
    trim_reference: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        check_fields(self, "ReportSettings")
        for name in ("demo", "tables", "polar", "samples", "root"):
            p = getattr(self, name)
            if p is not None and not Path(p).exists():
                raise FileNotFoundError(f"ReportSettings.{name} = {str(p)!r} does not exist")
        for p in self.plans:
            if not Path(p).is_dir():
                raise FileNotFoundError(f"ReportSettings.plans: {str(p)!r} is not a folder")


def write_report(settings: ReportSettings) -> Path:
    """Write the report; returns the path of ``index.html``."""
    import pandas as pd

    from saccon_fdm import __version__
    from saccon_fdm.report import sections as sec
    from saccon_fdm.report.page import render_page
    from saccon_fdm.tables.io import read_tables

    out = Path(settings.out)
    (out / "img").mkdir(parents=True, exist_ok=True)
    demo_dir = Path(settings.demo) if settings.demo else None
    demo = (
        json.loads((demo_dir / "summary.json").read_text())
        if demo_dir and (demo_dir / "summary.json").is_file()
        else None
    )
    if settings.tables:
        tables_dir = Path(settings.tables)
    elif demo_dir and (demo_dir / "tables" / "manifest.json").is_file():
        tables_dir = demo_dir / "tables"
    else:
        from importlib import resources

        tables_dir = Path(str(resources.files("saccon_fdm") / "data" / "tables" / "sle_vlm"))
    model = read_tables(tables_dir)
    plans = list(settings.plans) + ([demo_dir / "manoeuvre"] if demo_dir and (demo_dir / "manoeuvre").is_dir() else [])
    samples = pd.read_csv(settings.samples, comment="#") if settings.samples else None
    root = (
        Path(settings.root)
        if settings.root
        else (demo_dir / "jsbsim" if demo_dir and (demo_dir / "jsbsim").is_dir() else None)
    )
    config = demo.get("config", settings.config) if demo else settings.config
    builders = [
        lambda: sec.geometry_section(config, out),
        lambda: sec.tables_section(model, str(tables_dir), out, samples),
        lambda: sec.dynamic_section(model, str(tables_dir), out),
        lambda: sec.trim_section(model, out, demo, demo_dir, settings.trim_reference),
        lambda: sec.manoeuvre_section(plans, out, demo),
        lambda: sec.polar_section(Path(settings.polar) if settings.polar else None, out),
        lambda: sec.replay_section(demo, demo_dir),
    ]
    if root is not None:
        builders.append(lambda: sec.exchange_section(root))
    sections = []
    for build in builders:
        s = build()
        log.info("report section %s: %d items", s.key, len(s.body))
        sections.append(s)
    intro = (f"SACCON UCAV from CFD to aerodynamic tables, a JSBSim aircraft with thrust vectoring, trim and "
             f"optimal manoeuvres; tables: {model.provenance.label}.")
    page = out / "index.html"
    page.write_text(
        render_page("SACCON flight-dynamics pipeline report", intro, sections, __version__), encoding="utf-8"
    )
    return page
