"""Which machine ran a stage: runs are exact per CPU vector capability, not across (docs/determinism.md)."""

from __future__ import annotations

import platform
from pathlib import Path

import torch


def cpu_model(cpuinfo: str | Path = "/proc/cpuinfo") -> str:
    """The CPU's model name ("AMD EPYC", "Intel(R) Xeon(R) ..."), or what platform knows."""
    try:
        for line in Path(cpuinfo).read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def describe() -> dict[str, str | int]:
    """What decides a run's numbers beside its params and code: the CPU and its vector capability
    (the kernels torch dispatches to: "AVX512", "AVX2", ...) and torch's version."""
    return {
        "cpu": cpu_model(),
        "vector_capability": torch.backends.cpu.get_cpu_capability(),
        "torch": torch.__version__,
        "python": platform.python_version(),
    }
