"""The layering the README promises, read from the import statements of every module."""
import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "cobotplan"
CORE = ("path", "profile", "geometry", "optimize", "verification")
ABOVE_CORE = ("model", "config", "arm", "planning", "baselines", "batch", "jobs", "output", "cli")


def _imports(module: Path) -> set[str]:
    tree = ast.parse(module.read_text(encoding="utf-8"))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
        elif isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
    return {n for n in names if n.startswith("cobotplan")}


def _modules(package: str):
    return sorted((PACKAGE / package).rglob("*.py"))


@pytest.mark.parametrize("package", CORE)
def test_the_core_imports_nothing_above_it(package):
    for module in _modules(package):
        for name in _imports(module):
            layer = name.split(".")[1] if "." in name else ""
            assert layer not in ABOVE_CORE, f"{module.relative_to(PACKAGE)} imports {name}"


@pytest.mark.parametrize("package", ("jobs", "planning"))
def test_jobs_and_planning_never_print(package):
    for module in _modules(package):
        text = module.read_text(encoding="utf-8")
        assert not re.search(r"(?<![\w.])print\(", text) and "cobotplan.output.console" not in text, module.relative_to(PACKAGE)
        assert "import typer" not in text and "import joblib" not in text, module.relative_to(PACKAGE)


def test_optimize_never_imports_joblib():
    for module in _modules("optimize"):
        assert "joblib" not in module.read_text(encoding="utf-8"), module.relative_to(PACKAGE)
