"""benches/bench_train.py runs end to end on the tiny preset, so it cannot rot."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benches" / "bench_train.py"


@pytest.mark.nao
def test_quick_bench_prints_each_kind_of_iteration_before_and_after_and_a_run(nao_data):
    res = subprocess.run(
        [sys.executable, str(BENCH), "--quick", "--data", str(nao_data)], capture_output=True, text=True, timeout=300
    )
    assert res.returncode == 0, res.stderr
    rows = {
        cells[0]: cells[1:]
        for line in res.stdout.splitlines()
        if line.startswith("| ") and not line.startswith("| iteration")
        for cells in [[c.strip() for c in line.strip("|").split("|")]]
    }
    assert set(rows) == {"autoencoder", "retrofit", "a run"}  # the tiny preset has no decoder refit
    assert all(float(ms) > 0 for kind in ("autoencoder", "retrofit") for ms in rows[kind][1:3])
    assert rows["a run"][0] == "20" and rows["a run"][1].endswith(" min")
    assert "one profiled autoencoder iteration" in res.stdout
