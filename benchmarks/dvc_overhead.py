"""What one DVC command costs here before it runs anything: reading dvc.yaml and dvc.lock.

Every train stage's lock entry hashes every module it imports, so this repository's dvc.lock is over a
megabyte of YAML, and every `dvc status`, `dvc repro` and `dvc exp run` parses it (`dvc repro` again after
each stage it runs). ruamel.yaml parses it in pure Python unless its C parser (ruamel.yaml.clib) is
installed; this prints the CPU seconds of that parse both ways, of DVC's own read of the pipeline, and of a
whole `dvc stage list` (a subprocess, its CPU time from the kernel).

    python benchmarks/dvc_overhead.py                # this checkout
    python benchmarks/dvc_overhead.py --repeats 3 --repo /tmp/some/pipeline_copy
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

from ruamel.yaml import YAML

ROOT = Path(__file__).resolve().parents[1]


def cpu_seconds(fn) -> float:
    start = time.process_time()
    fn()
    return time.process_time() - start


def child_cpu_seconds(cmd: list[str], cwd: Path) -> float:
    """User + system CPU seconds of ``cmd`` and its children (os.wait4's rusage)."""
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            env={**os.environ, "DVC_NO_ANALYTICS": "1"})  # fmt: skip
    _, status, usage = os.wait4(proc.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"error: {' '.join(cmd)} failed in {cwd}")
    return usage.ru_utime + usage.ru_stime


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repo", type=Path, default=ROOT, help="a DVC repository (default: this checkout)")
    parser.add_argument("--repeats", type=int, default=2, help="best of this many of each (default 2)")
    args = parser.parse_args()
    if args.repeats < 1:
        parser.error(f"--repeats must be at least 1, got {args.repeats}")
    lock = args.repo / "dvc.lock"
    if not lock.is_file():
        parser.error(f"{lock}: no such file (is --repo a DVC repository with a lock file?)")
    text = lock.read_text()
    import ruamel.yaml.main

    c_parser = ruamel.yaml.main.CParser is not None
    print(f"{lock}: {len(text) / 2**20:.2f} MB, {text.count(chr(10)):,} lines; "
          f"ruamel.yaml's C parser {'installed' if c_parser else 'not installed (pip install ruamel.yaml.clib)'}")
    ways = [("pure Python", True)] + [("C parser", False)] * c_parser
    for name, pure in ways:
        best = min(cpu_seconds(lambda p=pure: YAML(typ="safe", pure=p).load(text)) for _ in range(args.repeats))
        print(f"  parse dvc.lock, {name}: {best:.2f} s CPU")
    dvc = str(Path(sys.executable).parent / "dvc")
    best = min(child_cpu_seconds([dvc, "stage", "list"], args.repo) for _ in range(args.repeats))
    print(f"  `dvc stage list` (DVC reads dvc.yaml and dvc.lock, and lists them): {best:.2f} s CPU")
    return 0


if __name__ == "__main__":
    sys.exit(main())
