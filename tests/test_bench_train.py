"""benches/bench_train.py runs end to end on the tiny preset, so it cannot rot."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benches" / "bench_train.py"


@pytest.mark.nao
def test_quick_bench_prints_a_row_with_every_part(nao_data):
    res = subprocess.run(
        [sys.executable, str(BENCH), "--quick", "--data", str(nao_data)], capture_output=True, text=True, timeout=300
    )
    assert res.returncode == 0, res.stderr
    rows = [line for line in res.stdout.splitlines() if line.startswith("| tiny |")]
    assert len(rows) == 1
    cells = [c.strip() for c in rows[0].strip("|").split("|")]
    assert float(cells[2]) > float(cells[3]) > 0 and len(cells) == 12  # a retrofit iteration skips the action decoder
