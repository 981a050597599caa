"""Rewrite each dvc.yaml stage's src/ deps to exactly the maddpgx modules its script imports.

python scripts/sync_stage_deps.py        (tests/test_pipeline_deps.py checks the result)
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

from ruamel.yaml import YAML

ROOT = Path(__file__).resolve().parents[1]
PROBE = (
    "import importlib.util, sys\n"
    "spec = importlib.util.spec_from_file_location('stage', sys.argv[1])\n"
    "spec.loader.exec_module(importlib.util.module_from_spec(spec))\n"
    "print('\\n'.join(sorted(m for m in sys.modules if m == 'maddpgx' or m.startswith('maddpgx.'))))\n"
)


def _file(module: str) -> str:
    """A module's source file; a package's is its ``__init__.py`` (maddpgx, maddpgx.envs)."""
    path = f"src/{module.replace('.', '/')}"
    return f"{path}/__init__.py" if (ROOT / path).is_dir() else f"{path}.py"


def _maddpgx_imports(path: Path) -> set[str]:
    """The maddpgx modules that the file's import statements name (``from maddpgx import x`` names
    ``maddpgx.x`` where that is a module)."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names if a.name.split(".")[0] == "maddpgx"}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "maddpgx":
            names.add(node.module)
            names |= {
                f"{node.module}.{a.name}" for a in node.names if (ROOT / _file(f"{node.module}.{a.name}")).is_file()
            }
    return names


def imported_module_files(script: Path) -> list[str]:
    """The src/ files of the maddpgx modules that importing ``script`` loads, read from the import
    statements of the script and of each module they reach (no import of the script: a Python start-up
    a stage, with torch, costs seconds). A module's parent packages load with it."""
    seen: set[str] = set()
    todo = _maddpgx_imports(script)
    while todo:
        module = todo.pop()
        if module in seen:
            continue
        parts = module.split(".")
        loaded = {".".join(parts[: k + 1]) for k in range(len(parts))} - seen  # it and its unread parents
        seen |= loaded
        for m in loaded:  # a package's own imports too, whichever of its modules is reached first
            todo |= _maddpgx_imports(ROOT / _file(m)) - seen
    return sorted(_file(m) for m in seen)


def imported_module_files_at_run_time(script: Path) -> list[str]:
    """The same, read off ``sys.modules`` after importing ``script`` in a new Python process."""
    out = subprocess.run([sys.executable, "-c", PROBE, str(script)], capture_output=True, text=True, check=True)
    return sorted(_file(m) for m in out.stdout.split())


def stage_scripts(body: dict) -> list[str]:
    """The scripts a stage runs: ``python SCRIPT ...``, of its one command or of each in its list."""
    commands = [body["cmd"]] if isinstance(body["cmd"], str) else list(body["cmd"])
    return [command.split()[1] for command in commands]


def stage_imports(body: dict) -> list[str]:
    """Library files the stage's scripts import, each once."""
    return sorted({f for script in stage_scripts(body) for f in imported_module_files(ROOT / script)})


def main() -> None:
    yaml = YAML()
    yaml.width = 1000  # a long cmd stays one line
    yaml.indent(mapping=2, sequence=4, offset=2)
    path = ROOT / "dvc.yaml"
    dvc = yaml.load(path.read_text())
    for stage in dvc["stages"].values():
        body = stage.get("do", stage)
        scripts = stage_scripts(body)
        others = [d for d in body["deps"] if d not in scripts and not (isinstance(d, str) and d.startswith("src/"))]
        deps = [*scripts, *stage_imports(body), *others]
        body["deps"].clear()
        body["deps"].extend(deps)
    with path.open("w") as f:
        yaml.dump(dvc, f)


if __name__ == "__main__":
    main()
