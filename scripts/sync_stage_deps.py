"""Rewrite each dvc.yaml stage's src/ deps to exactly the maddpgx modules its script imports.

python scripts/sync_stage_deps.py        (tests/test_pipeline_deps.py checks the result)
"""

from __future__ import annotations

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


def imported_module_files(script: Path) -> list[str]:
    """The src/ files of the maddpgx modules that importing ``script`` loads."""
    out = subprocess.run([sys.executable, "-c", PROBE, str(script)], capture_output=True, text=True, check=True)
    names = out.stdout.split()
    return sorted("src/maddpgx/__init__.py" if m == "maddpgx" else f"src/{m.replace('.', '/')}.py" for m in names)


def main() -> None:
    yaml = YAML()
    yaml.width = 200
    yaml.indent(mapping=2, sequence=4, offset=2)
    path = ROOT / "dvc.yaml"
    dvc = yaml.load(path.read_text())
    for stage in dvc["stages"].values():
        body = stage.get("do", stage)
        script = body["cmd"].split()[1]
        others = [d for d in body["deps"] if d != script and not (isinstance(d, str) and d.startswith("src/"))]
        deps = [script, *imported_module_files(ROOT / script), *others]
        body["deps"].clear()
        body["deps"].extend(deps)
    with path.open("w") as f:
        yaml.dump(dvc, f)


if __name__ == "__main__":
    main()
