"""The .pyi stubs describe the compiled module, and the package type-checks against them."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "python" / "rprae_rt"


def test_stubs_match_the_compiled_module():
    res = subprocess.run([sys.executable, "-m", "mypy.stubtest", "rprae_rt._native"], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr


def test_package_type_checks():
    res = subprocess.run([sys.executable, "-m", "mypy", "--strict", str(PACKAGE)], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
