"""The .pyi stubs describe the compiled module, and the packages type-check (strict) against them."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PYTHON = REPO / "python"


def test_stubs_match_the_compiled_module():
    res = subprocess.run([sys.executable, "-m", "mypy.stubtest", "rprae_rt._native"], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr


def test_packages_type_check():
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "mypy",
            "--config-file",
            str(REPO / "pyproject.toml"),
            str(PYTHON / "rprae_rt"),
            str(PYTHON / "rprae_train"),
        ],
        capture_output=True,
        text=True,
    )
    assert res.returncode == 0, res.stdout + res.stderr
