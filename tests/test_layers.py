"""The wings import one way (issue #52): pyproject.toml's import-linter contracts hold on this tree, fail
on a planted upward import, and cover every module at the package's top."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "maddpgx"
WINGS = {"envs", "rl", "analysis", "pages"}
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


def _contracts() -> list[dict]:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]["contracts"]


def _lint_imports(tree: Path) -> subprocess.CompletedProcess:
    """``lint-imports`` on the package under ``tree``/src, with ``tree``'s pyproject.toml."""
    env = {**os.environ, "PYTHONPATH": str(tree / "src")}
    return subprocess.run([str(LINT_IMPORTS), "--no-cache", str(tree / "pyproject.toml")],
                          cwd=tree, env=env, capture_output=True, text=True)  # fmt: skip


def test_the_contracts_hold_on_this_tree():
    result = _lint_imports(ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "2 kept, 0 broken" in result.stdout


@pytest.mark.parametrize(
    ("module", "planted"),
    [
        ("rl/learner.py", "import maddpgx.pages.plots"),  # rl reads a page
        ("envs/tag.py", "from maddpgx.analysis import metrics"),  # envs reads analysis
        ("analysis/metrics.py", "from maddpgx.pages import common"),  # analysis reads a page
        ("config.py", "from maddpgx.rl import networks"),  # the top's plumbing reads a wing
    ],
)
def test_a_planted_upward_import_breaks_a_contract(tmp_path, module, planted):
    shutil.copytree(PACKAGE, tmp_path / "src" / "maddpgx", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    target = tmp_path / "src" / "maddpgx" / module
    target.write_text(target.read_text() + f"\n{planted}  # planted\n")
    result = _lint_imports(tmp_path)
    assert result.returncode == 1, result.stdout + result.stderr
    assert " 0 broken" not in result.stdout and "BROKEN" in result.stdout
    assert f"maddpgx.{module.removesuffix('.py').replace('/', '.')}" in result.stdout  # names the importer


def test_every_top_module_is_a_wing_or_the_plumbings():
    """A new module at the top must be placed: in a wing, or among the plumbing the contract checks."""
    top = {p.stem for p in PACKAGE.glob("*.py") if p.stem != "__init__"}
    packages = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").is_file()}
    assert packages == WINGS
    forbidden = next(c for c in _contracts() if c["type"] == "forbidden")
    assert {m.removeprefix("maddpgx.") for m in forbidden["source_modules"]} == top
    assert {m.removeprefix("maddpgx.") for m in forbidden["forbidden_modules"]} == WINGS
    layers = next(c for c in _contracts() if c["type"] == "layers")
    assert layers["layers"] == ["pages", "analysis", "rl", "envs"]
