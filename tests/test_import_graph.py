"""The project's import graph: no cycle among its own modules, and no import against the layers
of docs/ARCHITECTURE.md. Every import counts, at module level or inside a function (a lazy
import breaks a cycle at load time, not in the design)."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: the project's packages and top-level modules (tests, benchmarks and scripts stand outside)
PACKAGES = ("vocabulary", "sizing", "simulation", "power", "studies", "jobs", "figures", "web",
            "pages", "awe_ltol")
TOP_MODULES = ("app",)

#: package -> the project's packages it may import (docs/ARCHITECTURE.md's layers)
LAYERS: dict[str, set[str]] = {
    "vocabulary": set(),
    "sizing": {"vocabulary"},
    "simulation": {"vocabulary"},
    "power": {"vocabulary", "sizing", "simulation"},
    "studies": {"vocabulary", "sizing", "simulation", "power", "jobs"},
    "jobs": {"vocabulary", "sizing", "simulation", "power", "studies"},
    "figures": {"vocabulary", "sizing", "simulation", "power", "studies"},
    # web.app, the app factory, mounts the pages and the job backend; web.auth stands alone
    "web": {"vocabulary", "sizing", "simulation", "power", "studies", "jobs", "figures", "pages"},
    "pages": {"vocabulary", "sizing", "simulation", "power", "studies", "jobs", "figures", "web"},
    "app": {"vocabulary", "jobs", "pages", "figures", "web"},
    # the one command and the public API: every command line's entry, the app for serve
    "awe_ltol": {"vocabulary", "sizing", "simulation", "power", "studies", "jobs", "web"},
}
#: inside a package: module prefix -> module prefixes it must not import
INNER: dict[str, tuple[str, ...]] = {
    "simulation.run": ("simulation.cycle", "simulation.campaign", "simulation.plant.scaling"),
    "simulation.settings": ("simulation.run", "simulation.cycle", "simulation.plant"),
    "simulation.plant": ("simulation.run", "simulation.cycle", "simulation.campaign"),
    "simulation.control": ("simulation.run", "simulation.cycle", "simulation.plant.scaling"),
    "simulation.cycle": ("simulation.campaign",),
    "studies.design_study": ("jobs",),
    "studies.design_flight": ("jobs",),
    "studies.study_flights": ("jobs",),
    "web.auth": ("pages", "jobs", "figures", "web.app"),
}


def _modules() -> dict[str, Path]:
    out = {}
    for pkg in PACKAGES:
        for path in (ROOT / pkg).rglob("*.py"):
            parts = path.relative_to(ROOT).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            out[name] = path
    for mod in TOP_MODULES:
        if (ROOT / f"{mod}.py").exists():
            out[mod] = ROOT / f"{mod}.py"
    return out


def _resolve(name: str, modules: dict[str, Path]) -> str | None:
    """The project module an imported name lives in (None: not the project's)."""
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def _imports(module: str, path: Path, modules: dict[str, Path]) -> set[str]:
    is_pkg = path.name == "__init__.py"
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = module.split(".")
                anchor = anchor if is_pkg else anchor[:-1]
                anchor = anchor[:len(anchor) - (node.level - 1)]
                base = ".".join([*anchor, base] if base else anchor)
            # ``from pkg import name`` runs pkg's __init__ first: an edge to pkg as well
            targets = [base, *(f"{base}.{a.name}" for a in node.names)]
        else:
            continue
        for target in targets:
            found = _resolve(target, modules)
            if found and found != module:
                out.add(found)
    return out


def _graph() -> dict[str, set[str]]:
    modules = _modules()
    return {m: _imports(m, p, modules) for m, p in modules.items()}


def _top(module: str) -> str:
    return module.split(".")[0]


def test_no_import_cycle_among_the_projects_modules():
    graph = _graph()
    state: dict[str, int] = {}
    cycles: list[list[str]] = []

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                cycles.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt, stack)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node, [])
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


def test_every_import_follows_the_layers():
    wrong = []
    for module, targets in sorted(_graph().items()):
        for target in sorted(targets):
            src, dst = _top(module), _top(target)
            if src != dst and dst not in LAYERS[src]:
                wrong.append(f"{module} -> {target}")
            for prefix, banned in INNER.items():
                if (module == prefix or module.startswith(prefix + ".")) and any(
                        target == b or target.startswith(b + ".") for b in banned):
                    wrong.append(f"{module} -> {target}")
    assert not wrong, "imports against docs/ARCHITECTURE.md's layers: " + ", ".join(wrong)


def test_the_graph_sees_the_projects_imports():
    # the check itself: lazy and relative imports are edges
    graph = _graph()
    assert "simulation.cycle.laws" in graph["simulation.cycle.guidance"]
    assert "simulation.settings" in graph["simulation.plant.scaling"]
    assert any(t.startswith("simulation") for t in graph["studies.study_flights"])
