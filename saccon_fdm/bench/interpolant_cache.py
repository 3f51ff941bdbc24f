"""Benchmark: CPU of a plan with the CasADi interpolant cache off, cold and warm.

Run ``python -m saccon_fdm.bench.interpolant_cache [NAME[:TABLES[:CG]] ...]`` (default: turn-90 on
the fused RANS tables at CG 0.535 m, pull-up and immelmann on the embedded tables); prints one
JSON line per case.  Each case plans in one process, in the order off, cold, off, cold, warm:
*off* builds every interpolant (:func:`~saccon_fdm.dynamics.aero.clear_interpolant_cache` with
capacity 0), *cold* starts from an empty cache (what a fresh ``saccon-fdm plan`` does), *warm*
keeps the interpolants of the runs before it (a second plan on the same tables in one process:
the library, the benchmarks).  CPU is ``time.process_time``; the plans' objectives are reported
so that identical plans can be checked.
"""

from __future__ import annotations

import json
import sys
import time

__all__ = ["DEFAULT_CASES", "run"]

DEFAULT_CASES = ("turn-90:saccon_fdm/data/tables/sle_fused:0.535", "pull-up", "immelmann")
"""NAME[:TABLES[:CG]] of the default cases."""

_MODES = ("off", "cold", "off", "cold", "warm")


def _parse(case: str):
    name, tables, cg = (case.split(":") + [None, None])[:3]
    return name, tables or None, None if cg is None else float(cg)


def run(cases=DEFAULT_CASES) -> list[dict]:
    """One record per case: per mode the plan CPU [s], the interpolant builds and their CPU [s]."""
    from saccon_fdm.dynamics.aero import clear_interpolant_cache, interpolant_cache_info
    from saccon_fdm.manoeuvres import plan
    from saccon_fdm.manoeuvres.library import get_spec
    from saccon_fdm.tables.io import load_tables

    rows = []
    for case in cases:
        name, tables_dir, cg = _parse(case)
        tables = load_tables(tables_dir)
        spec = get_spec(name) if cg is None else get_spec(name).with_changes(cg=cg)
        row: dict = {"case": case}
        for mode in _MODES:
            if mode != "warm":
                clear_interpolant_cache(max_entries=0 if mode == "off" else 64)
            before = interpolant_cache_info()
            start = time.process_time()
            result = plan(spec, tables)
            cpu = time.process_time() - start
            after = interpolant_cache_info()
            rec = row.setdefault(mode, {"plan_cpu_s": [], "builds": [], "build_cpu_s": [], "objective": []})
            rec["plan_cpu_s"].append(round(cpu, 2))
            rec["builds"].append(after["misses"] - before["misses"])
            rec["build_cpu_s"].append(round(after["build_cpu_s"] - before["build_cpu_s"], 2))
            rec["objective"].append(float(result.solution.objective))
        rows.append(row)
    clear_interpolant_cache(max_entries=64)
    return rows


def main(argv=None) -> int:
    args = list(argv if argv is not None else sys.argv[1:])
    for row in run(args or DEFAULT_CASES):
        print(json.dumps(row))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
