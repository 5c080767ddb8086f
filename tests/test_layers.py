"""scenarios/ is layered: each module imports only from its own layer or those below it, the
imports form no circle, none is hidden inside a function (a module-level ``try`` that catches
ImportError, an optional dependency's idiom, counts as module level), the analysis modules load no
simulator, and only command-line code knows `UsageError` (docs/architecture.md, "Layers of scenarios/")."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "scenarios"

#: The layers, bottom to top, are the sub-packages of scenarios/ (the folders say where each part
#: lives); the modules directly in scenarios/ are the command lines, the top layer. A module may
#: import from its own layer and from the layers before it.
FOLDERS = ("core", "store", "analysis", "cycle", "procedures")
TOP = "command line"


def _layer_of(name: str) -> str:
    """The layer of module ``name`` (dotted, under scenarios): its folder; the package's own
    ``__init__`` counts as core, every other module directly in scenarios/ as the command line."""
    head = name.split(".")[0]
    if "." in name and head in FOLDERS:
        return head
    return "core" if name == "__init__" else TOP


def _module_name(path: Path) -> str:
    return ".".join(path.relative_to(PACKAGE).with_suffix("").parts)


MODULES = {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}
LAYERS = {layer: [m for m in MODULES if _layer_of(m) == layer] for layer in (*FOLDERS, TOP)}
RANK = {module: rank for rank, modules in enumerate(LAYERS.values()) for module in modules}


def _imports(name: str) -> list[tuple[str, int, bool]]:
    """(imported scenarios module, line, at module level) of every import of ``name``."""
    path = MODULES[name]
    tree = ast.parse(path.read_text())
    top = {id(node) for node in tree.body}
    # an optional dependency's idiom is module level too: "try: from .x import y" at the top,
    # its handler catching ImportError (the command line that needs the .[rl] extra)
    for node in tree.body:
        if isinstance(node, ast.Try) and all(_catches_import_error(h) for h in node.handlers):
            top |= {id(child) for child in node.body}
    package = name.split(".")[:-1]
    out = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.ImportFrom):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name.startswith("scenarios."):
                        out.append((alias.name.removeprefix("scenarios."), node.lineno, id(node) in top))
            continue
        if node.level:
            base = package[: len(package) - (node.level - 1)] if node.level > 1 else package
            target = ".".join([*base, *(node.module.split(".") if node.module else [])])
        elif node.module and node.module.startswith("scenarios"):
            target = node.module.removeprefix("scenarios").lstrip(".")
        else:
            continue
        candidates = [f"{target}.{a.name}" if target else a.name for a in node.names]
        found = [c for c in candidates if c in MODULES]  # "from . import calibration" imports a module
        if found:
            out += [(c, node.lineno, id(node) in top) for c in found]
        else:
            out.append((target or "__init__", node.lineno, id(node) in top))
    return [(m if m in MODULES else f"{m}.__init__", line, at_top) for m, line, at_top in out]


def _catches_import_error(handler: ast.ExceptHandler) -> bool:
    names = handler.type.elts if isinstance(handler.type, ast.Tuple) else [handler.type]
    return any(isinstance(n, ast.Name) and n.id in ("ImportError", "ModuleNotFoundError") for n in names)


def test_the_layers_are_the_folders():
    folders = sorted(p.name for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").is_file())
    assert folders == sorted(FOLDERS), "a new sub-package of scenarios/ needs its place in FOLDERS"
    assert sorted(MODULES) == sorted(RANK)
    assert all(len(LAYERS[f]) > 1 for f in FOLDERS)


@pytest.mark.parametrize("name", sorted(MODULES))
def test_a_module_imports_only_from_its_layer_or_below(name):
    for target, line, _ in _imports(name):
        assert RANK[target] <= RANK[name], (
            f"scenarios/{name}.py:{line} imports {target} "
            f"(layer {list(LAYERS)[RANK[target]]!r} is above {list(LAYERS)[RANK[name]]!r})"
        )


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_module_imports_another_inside_a_function(name):
    hidden = [(t, line) for t, line, at_top in _imports(name) if not at_top]
    assert not hidden, f"scenarios/{name}.py imports {hidden} inside a function"


def test_the_imports_form_no_circle():
    graph = {name: {t for t, _, _ in _imports(name) if t != name} for name in MODULES}
    done, path = set(), []

    def visit(node):
        if node in path:
            raise AssertionError("import circle: " + " -> ".join(path[path.index(node) :] + [node]))
        if node in done:
            return
        path.append(node)
        for nxt in sorted(graph[node]):
            visit(nxt)
        path.pop()
        done.add(node)

    for name in sorted(graph):
        visit(name)


def test_the_analysis_modules_load_no_simulator():
    code = (
        "import sys\n"
        "import scenarios.analysis.report, scenarios.analysis.figures, scenarios.analysis.claims, scenarios.store.results, scenarios.store.result_files, scenarios.store.recorder\n"
        "import scenarios.analysis.video, scenarios.analysis.video_frames\n"
        "import scenarios.analysis.scorecard, scenarios.analysis.scorecard_render\n"
        "import scenarios.analysis.records, scenarios.analysis.table1, scenarios.analysis.choice_maps\n"
        "heavy = [m for m in ('pybullet', 'cv2', 'numba', 'robot.world', 'robot.body', 'scenarios.cycle.trial')"
        " if m in sys.modules]\n"
        "print(','.join(heavy))\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "", f"importing the analysis loads {run.stdout.strip()}"


@pytest.mark.parametrize("name", [m for m in sorted(MODULES) if RANK[m] < RANK["survival"]])
def test_only_command_line_code_knows_usage_error(name):
    tree = ast.parse(MODULES[name].read_text())
    uses = [n.lineno for n in ast.walk(tree) if isinstance(n, ast.Name) and n.id == "UsageError"]
    assert not uses, f"scenarios/{name}.py uses UsageError outside a command line (lines {uses})"


@pytest.mark.parametrize("package, above", [("robot", ("behaviours", "selection", "scenarios"))])
def test_the_body_imports_nothing_above_it(package, above):
    """robot/ is the bottom of the project: it reads no mind's parameters and no procedure."""
    found = []
    for path in sorted((ROOT / package).rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
            if isinstance(node, ast.ImportFrom) and not node.level and node.module:
                names = [node.module]
            found += [f"{path.relative_to(ROOT)}:{node.lineno} {n}" for n in names if n.split(".")[0] in above]
    assert found == []
