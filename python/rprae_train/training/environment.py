"""What a training ran on: a run is deterministic for its seed only under the same library versions and CPU kernels.

The same recipe and seed trained under another torch (or on a CPU whose vector
instructions select other kernels) follows another course (docs/reproduction/README.md),
so a checkpoint records the environment of each stretch of its training.
"""

from __future__ import annotations

import platform
from pathlib import Path
from typing import Any

Environment = dict[str, str]


def current() -> Environment:
    """This process's: python, torch, numpy versions, torch's CPU kernel level (e.g. "AVX2"), the CPU's model."""
    import numpy
    import torch

    env = {
        "python": platform.python_version(),
        "torch": torch.__version__,
        "numpy": numpy.__version__,
        "cpu_capability": torch.backends.cpu.get_cpu_capability(),
        "cpu": cpu_model(),
    }
    return {k: str(v) for k, v in env.items()}  # torch's version is a str subclass that weights_only loading refuses


def cpu_model(cpuinfo: Path = Path("/proc/cpuinfo")) -> str:
    """The CPU's model name (Linux), else platform's machine and processor."""
    try:
        for line in cpuinfo.read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name" and value.strip():
                return value.strip()
    except OSError:
        pass
    return " ".join(filter(None, (platform.machine(), platform.processor()))) or "unknown"


def extended(stretches: list[dict[str, Any]], iteration: int, env: Environment) -> list[dict[str, Any]]:
    """The stretches of a training (each `{"from_iteration": i, **environment}`) continued from `iteration`
    under `env`: unchanged when the last stretch had the same environment, else with a new one (which replaces
    a last stretch that had not yet trained an iteration)."""
    if stretches and stretches[-1]["from_iteration"] == iteration:
        stretches = stretches[:-1]  # a stretch that trained no iteration is not one
    if stretches and {k: v for k, v in stretches[-1].items() if k != "from_iteration"} == env:
        return list(stretches)
    return [*stretches, {"from_iteration": iteration, **env}]


def describe(stretches: list[dict[str, Any]]) -> str:
    """One line: "torch 2.16.0, AVX2, AMD EPYC" per stretch, from which iteration when there are several or the
    first is not from 0 (a checkpoint written before environments were recorded, then resumed)."""
    compiled = {True: ", the action decoder compiled", False: ""}
    parts = [
        f"torch {s['torch']}, {s['cpu_capability']}, {s['cpu']}{compiled[s.get('action_decoder') == 'compiled']}"
        for s in stretches
    ]
    if len(parts) > 1 or (stretches and stretches[0]["from_iteration"] > 0):
        parts = [f"{p} from iteration {s['from_iteration']}" for p, s in zip(parts, stretches)]
    return "; ".join(parts) if parts else "not recorded"
