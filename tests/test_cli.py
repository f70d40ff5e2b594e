"""The `rprae` command."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest


def rprae(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rprae_rt.cli", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.nao
def test_dtw_on_nao_finds_the_same_movement_as_nearest_neighbour(nao_data):
    res = rprae("dtw", "--data", str(nao_data))
    assert res.returncode == 0, res.stderr
    assert "432 trajectories" in res.stdout
    share = float(re.search(r"same movement \(verb, arm, speed\): ([\d.]+)%", res.stdout).group(1))
    assert share >= 95.0


def test_missing_data_is_a_clear_error(tmp_path):
    res = rprae("dtw", "--data", str(tmp_path))
    assert res.returncode == 2
    assert "is not a NAO dataset" in res.stderr and "Traceback" not in res.stderr
