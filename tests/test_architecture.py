"""The package's layers: every module imports alone, and imports run one way."""

from __future__ import annotations

import ast
import importlib.util
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

import nwnbook

MODULES = sorted(m.name for m in pkgutil.walk_packages(nwnbook.__path__, prefix="nwnbook."))
LAYERS = ("nwnbook.model", "nwnbook.task", "nwnbook.pipeline", "nwnbook.report")


def _fresh(code: str) -> str:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_every_layer_is_a_package_of_its_own():
    assert set(LAYERS) <= set(MODULES)


@pytest.mark.parametrize("module", MODULES)
def test_every_module_imports_alone_in_a_fresh_interpreter(module):
    _fresh(f"import {module}")


@pytest.mark.parametrize("layer", ["nwnbook", "nwnbook.model", "nwnbook.task"])
def test_the_model_and_the_task_load_neither_optuna_nor_matplotlib(layer):
    loaded = _fresh(
        f"import sys, {layer}; "
        "print(sorted({m.split('.')[0] for m in sys.modules} & {'optuna', 'matplotlib'}))"
    )
    assert loaded.strip() == "[]"


def _imported(module: str) -> set[str]:
    """The nwnbook modules that ``module``'s source imports (its import statements)."""
    spec = importlib.util.find_spec(module)
    tree = ast.parse(Path(spec.origin).read_text())
    package = module if spec.submodule_search_locations else module.rpartition(".")[0]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                name = f"{base}.{node.module}" if node.module else base
            else:
                name = node.module
            out.add(name)
            out |= {f"{name}.{a.name}" for a in node.names}
    return {m for m in out if m.startswith("nwnbook")}


RANK = {
    "nwnbook.errors": 0,
    "nwnbook.files": 0,
    **{layer: i + 1 for i, layer in enumerate(LAYERS)},
}
RANK["nwnbook.cli"] = len(LAYERS) + 1


def _rank(module: str) -> int | None:
    for prefix, rank in RANK.items():
        if module == prefix or module.startswith(prefix + "."):
            return rank
    return None


@pytest.mark.parametrize("module", [m for m in MODULES if _rank(m) is not None])
def test_imports_run_one_way(module):
    """model -> task -> pipeline -> report -> cli: no module imports a later layer."""
    later = sorted(m for m in _imported(module) if (_rank(m) or 0) > _rank(module))
    assert not later, f"{module} imports {later}"
