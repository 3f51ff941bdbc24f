"""Layering of the two packages, read from the source with :mod:`ast` (nothing is imported).

Guards the house rules of STYLE.md:

(a) no module outside ``saccon_fdm.cli`` imports ``saccon_fdm.cli`` (library code never needs the CLI);
(b) no import cycle between packages: the subpackages of ``saccon_fdm`` (``saccon_fdm.flight``,
    ``saccon_fdm.dynamics``, ...) and of ``cfd`` (``cfd.solver``, ``cfd.numerics``, ... and the
    top-level modules such as ``cfd.settings``) form a directed acyclic graph;
(c) ``cfd`` never imports ``saccon_fdm`` (the solver stands alone);
(d) computation packages never import plotting (``matplotlib`` or ``saccon_fdm.plots``); the packages
    allowed to draw are listed in :data:`DRAWING_PACKAGES`;
(e) inside ``cfd`` no module imports a private name (``_name``) of another module;
(f) fitting a finished store does not pull in the adaptive-sampling loop.

Every import counts, also those inside functions: a deferred import is still a dependency.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TOP = ("saccon_fdm", "cfd")

DRAWING_PACKAGES = frozenset({
    "saccon_fdm.plots",      # the figures themselves
    "saccon_fdm.cli",        # the command line draws what the user asks for
    "saccon_fdm.pipeline",   # the demo writes its figures
    "saccon_fdm.bench",      # benchmarks print and may draw figures
    "saccon_fdm.report",     # the HTML report draws its figures
})
"""Packages that may import matplotlib or ``saccon_fdm.plots``; every other package computes only."""

DRAWING_MODULES = frozenset({
    "saccon_fdm.manoeuvres.plots",     # the manoeuvre figures, beside the outputs they draw
    "cfd.unsteady.plot",               # the force-history figure of a time-accurate run
    "cfd.unsteady.cli",                # the ``cfd unsteady --plot`` command draws it
    "cfd.cli",                         # the solver's command line (dispatches to the one above)
})
"""Single drawing modules inside a computation package (no computation module may import them)."""

KNOWN_VIOLATIONS: dict[str, frozenset] = {
    # Violations being removed on other branches, listed so that this test detects every other one.
    # The test reports these as xfail while they are present; delete each entry when its branch is merged
    # (test_known_violations_are_still_present fails once an entry is no longer found).
    "cli": frozenset({
    }),
    "cycles": frozenset({
    }),
    "drawing": frozenset({
    }),
    "cfd_private": frozenset({
    }),
}


MODULE_CYCLE_PACKAGES = ("saccon_fdm.manoeuvres", "saccon_fdm.rans", "saccon_fdm.plots", "saccon_fdm.flight",
                         "saccon_fdm.dynamics", "saccon_fdm.surrogate", "saccon_fdm.tables", "saccon_fdm.sources")
"""Packages whose modules must not import each other in a cycle."""


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


@lru_cache(maxsize=None)
def modules() -> dict[str, Path]:
    """Every module of both packages, by dotted name."""
    found = {}
    for top in TOP:
        for path in sorted((ROOT / top).rglob("*.py")):
            found[_module_name(path)] = path
    return found


def _is_package(name: str) -> bool:
    return modules()[name].name == "__init__.py"


def _resolve_relative(module: str, level: int, target: str | None) -> str:
    base = module.split(".")
    if not _is_package(module):
        base = base[:-1]
    if level > 1:
        base = base[: -(level - 1)]
    return ".".join(base + ([target] if target else []))


@lru_cache(maxsize=None)
def imports(module: str) -> tuple[tuple[str, str | None, int], ...]:
    """The imports of one module as (imported module, imported name or None, line).

    ``from a.b import c`` gives ``a.b.c`` when that is a module of ours, else ``a.b`` with name ``c``.
    """
    tree = ast.parse(modules()[module].read_text(), filename=str(modules()[module]))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.extend((alias.name, None, node.lineno) for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = _resolve_relative(module, node.level, node.module) if node.level else node.module
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                out.append((sub, None, node.lineno) if sub in modules() else (base, alias.name, node.lineno))
    return tuple(out)


def package_of(module: str) -> str:
    """The node of the package graph: ``saccon_fdm.X`` / ``cfd.X`` (X a subpackage or a top-level module)."""
    parts = module.split(".")
    return ".".join(parts[:2]) if len(parts) > 1 else parts[0]


def _within(module: str, package: str) -> bool:
    return module == package or module.startswith(package + ".")


def _ours(name: str) -> bool:
    return name.split(".")[0] in TOP


def cli_imports() -> set[tuple[str, str]]:
    """(importer, imported) pairs where a module outside saccon_fdm.cli imports saccon_fdm.cli."""
    return {(m, target) for m in modules() if not _within(m, "saccon_fdm.cli")
            for target, _, _ in imports(m) if _within(target, "saccon_fdm.cli")}


def package_graph() -> dict[str, set[str]]:
    """Edges between package nodes (the top-level package ``__init__`` modules, which only re-export, excluded)."""
    graph: dict[str, set[str]] = {}
    for m in modules():
        if m in TOP:
            continue
        src = package_of(m)
        for target, _, _ in imports(m):
            if not _ours(target) or target in TOP:
                continue
            dst = package_of(target)
            if dst != src:
                graph.setdefault(src, set()).add(dst)
    return graph


def package_cycles(graph: dict[str, set[str]]) -> set[frozenset]:
    """The strongly connected components of more than one package (Tarjan's algorithm)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), set()
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                out.add(frozenset(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def module_cycles_within(package: str) -> set[frozenset]:
    """Import cycles between the modules of one package (function-local imports included)."""
    graph = {
        m: {t for t, _, _ in imports(m) if _within(t, package) and t in modules() and t != m and not _is_package(t)}
        for m in modules()
        if _within(m, package) and not _is_package(m)
    }
    return package_cycles(graph)


def _draws(module: str) -> bool:
    return (any(_within(module, p) for p in DRAWING_PACKAGES)
            or module in DRAWING_MODULES)


def drawing_imports() -> set[tuple[str, str]]:
    """(importer, imported) pairs where a computation module imports matplotlib or the plots package."""
    bad = set()
    for m in modules():
        if _draws(m):
            continue
        for target, _, _ in imports(m):
            if (_within(target, "matplotlib") or _within(target, "saccon_fdm.plots")
                    or target in DRAWING_MODULES):
                bad.add((m, target))
    return bad


def cfd_private_imports() -> set[tuple[str, str]]:
    """(importer, 'module._name') pairs where a cfd module imports a private name of another module."""
    bad = set()
    for m in modules():
        if not _within(m, "cfd"):
            continue
        for target, name, _ in imports(m):
            if _within(target, "cfd") and target != m and name and name.startswith("_") and not name.startswith("__"):
                bad.add((m, f"{target}.{name}"))
    return bad


def _check(kind: str, found: set):
    known = KNOWN_VIOLATIONS[kind]
    new = sorted(found - known, key=str)
    assert not new, f"{kind} violations: {new}"
    if found & known:
        pytest.xfail(f"known {kind} violations still present (fixed on other branches): "
                     f"{sorted(found & known, key=str)}")


def test_walk_sees_every_module():
    """The walk covers both packages and resolves relative imports (so an empty result means something)."""
    assert {"saccon_fdm.cli.main", "cfd.solver.steady", "saccon_fdm.dynamics.steady"} <= set(modules())
    assert any(t == "cfd.grid.block" for t, _, _ in imports("cfd.settings"))
    assert {p for p in DRAWING_PACKAGES if p != "saccon_fdm.bench"} | DRAWING_MODULES <= set(modules())


def test_known_violations_are_still_present():
    """Every entry of KNOWN_VIOLATIONS is still found: a fixed one must leave the list (so it cannot come back)."""
    found = {"cli": cli_imports(), "cycles": package_cycles(package_graph()).union(
                 *(module_cycles_within(p) for p in MODULE_CYCLE_PACKAGES)),
             "drawing": drawing_imports(), "cfd_private": cfd_private_imports()}
    gone = {
        kind: sorted(known - found[kind], key=str) for kind, known in KNOWN_VIOLATIONS.items() if known - found[kind]
    }
    assert not gone, f"fixed: delete these entries of KNOWN_VIOLATIONS: {gone}"


def test_no_library_module_imports_the_cli():
    """(a) Library code never imports ``saccon_fdm.cli``."""
    _check("cli", cli_imports())


def test_no_cycle_between_packages():
    """(b) The package graph of saccon_fdm and cfd is acyclic."""
    _check("cycles", package_cycles(package_graph()))


@pytest.mark.parametrize("package", MODULE_CYCLE_PACKAGES)
def test_no_cycle_between_modules(package):
    """(b) Inside the packages listed, no two modules import each other."""
    _check("cycles", module_cycles_within(package))


def test_cfd_never_imports_saccon_fdm():
    """(c) ``cfd`` stands alone."""
    bad = {(m, t) for m in modules() if _within(m, "cfd") for t, _, _ in imports(m) if _within(t, "saccon_fdm")}
    assert not bad, sorted(bad)


def test_computation_never_imports_plotting():
    """(d) Only the packages in DRAWING_PACKAGES (and modules in DRAWING_MODULES) import matplotlib or plots."""
    _check("drawing", drawing_imports())


def test_cfd_imports_no_private_names():
    """(e) Inside ``cfd``, no module reaches into another's private names."""
    _check("cfd_private", cfd_private_imports())


def test_fitting_a_store_does_not_import_adaptive_sampling():
    """(f) ``surrogate.fit``, ``surrogate.tables``, ``surrogate.store_tables`` (fitting a store) need no sampling loop.

    None imports ``surrogate.adaptive``, statically or at run time.
    """
    def closure(start):
        seen, todo = set(), [start]
        while todo:
            m = todo.pop()
            if m in seen:
                continue
            seen.add(m)
            todo.extend(t for t, _, _ in imports(m) if t in modules() and not _is_package(t))
        return seen
    for start in ("saccon_fdm.surrogate.fit", "saccon_fdm.surrogate.tables", "saccon_fdm.surrogate.store_tables",
                  "saccon_fdm.surrogate.store_report"):
        assert "saccon_fdm.surrogate.adaptive" not in closure(start), start
    # and at run time, through the package's __init__ (which loads its names on first use)
    code = (
        "import sys, saccon_fdm.surrogate.tables, saccon_fdm.surrogate.store_report; "
        "print(sorted(m for m in sys.modules if m.endswith('surrogate.adaptive') or "
        "m.startswith('saccon_fdm.campaign')))"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def test_detectors_catch_planted_violations(tmp_path, monkeypatch):
    """The detectors fail on a planted CLI import, a planted cycle, a planted plotting import and a private import."""
    graph = {"saccon_fdm.a": {"saccon_fdm.b"}, "saccon_fdm.b": {"saccon_fdm.c"}, "saccon_fdm.c": {"saccon_fdm.a"},
             "saccon_fdm.d": {"saccon_fdm.a"}}
    assert package_cycles(graph) == {frozenset({"saccon_fdm.a", "saccon_fdm.b", "saccon_fdm.c"})}
    pkg = tmp_path / "saccon_fdm"
    (pkg / "flight").mkdir(parents=True)
    (tmp_path / "cfd").mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "flight" / "__init__.py").write_text("")
    (pkg / "flight" / "x.py").write_text(
        "def f():\n    from saccon_fdm.cli.common import load_tables\n    import matplotlib.pyplot as plt\n")
    (tmp_path / "cfd" / "__init__.py").write_text("")
    (tmp_path / "cfd" / "y.py").write_text("from .z import _private\n")
    (tmp_path / "cfd" / "z.py").write_text("_private = 1\n")
    monkeypatch.setattr(__import__(__name__, fromlist=["ROOT"]), "ROOT", tmp_path)
    modules.cache_clear()
    imports.cache_clear()
    try:
        assert cli_imports() == {("saccon_fdm.flight.x", "saccon_fdm.cli.common")}
        assert drawing_imports() == {("saccon_fdm.flight.x", "matplotlib.pyplot")}
        assert cfd_private_imports() == {("cfd.y", "cfd.z._private")}
    finally:
        modules.cache_clear()
        imports.cache_clear()
