"""The test suite's own speed: run it as `make test` does and print the slowest tests and the total.

Each test's time is its setup, call and teardown (JUnit XML's default), so a test that builds a
shared fixture carries that fixture's cost: the first end-to-end test pays for the pipeline it
builds. The total is the wall time of the whole pytest run.

    python benchmarks/suite_speed.py                 # the suite as `make test` runs it
    python benchmarks/suite_speed.py --top 20 -- tests/test_pipeline.py   # pytest's own arguments after --
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def slowest(junit_xml: Path, top: int) -> tuple[list[tuple[float, str]], int]:
    """The ``top`` slowest test cases (seconds, ``file::name``) and how many cases ran."""
    cases = [
        (float(case.get("time", 0.0)), f"{case.get('classname', '').replace('.', '/')}.py::{case.get('name')}")
        for case in ET.parse(junit_xml).getroot().iter("testcase")
    ]
    return sorted(cases, reverse=True)[:top], len(cases)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--top", type=int, default=10, help="how many of the slowest tests to print (default 10)")
    parser.add_argument("pytest_args", nargs="*", help="passed to pytest after its configured options")
    args = parser.parse_args()
    if args.top < 1:
        parser.error(f"--top must be at least 1, got {args.top}")

    with tempfile.TemporaryDirectory() as tmp:
        junit = Path(tmp) / "junit.xml"
        t0 = time.perf_counter()
        cmd = [sys.executable, "-m", "pytest", "-q", f"--junitxml={junit}", *args.pytest_args]
        proc = subprocess.run(cmd, cwd=ROOT)
        wall = time.perf_counter() - t0
        if not junit.is_file():
            print(f"error: pytest wrote no report (exit status {proc.returncode})", file=sys.stderr)
            return 2
        cases, n = slowest(junit, args.top)

    print(f"\n{len(cases)} slowest of {n} tests (setup + call + teardown, s):")
    for seconds, name in cases:
        print(f"{seconds:8.1f}  {name}")
    print(f"{wall:8.1f}  total wall time of the run (pytest exit status {proc.returncode})")
    return proc.returncode


if __name__ == "__main__":
    sys.exit(main())
