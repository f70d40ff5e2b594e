"""benches/bench_runtime.py runs end to end on the tiny bundle, beside the runtime it compares with."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benches" / "bench_runtime.py"


@pytest.mark.nao
def test_bench_prints_both_rows_and_the_targets(tiny_bundle):
    ckpt, bundle = tiny_bundle
    res = subprocess.run(
        [sys.executable, str(BENCH), "--checkpoint", str(ckpt), "--bundle", str(bundle), "--calls", "50"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 0, res.stderr
    for row in ("| rprae_rt |", "| rprae_rt at 8fc122b |", "| PyTorch eager, no_grad |", "| description encoder"):
        assert row in res.stdout, res.stdout
    assert "import rprae_rt:" in res.stdout and "target: p50 <= 0.5 ms" in res.stdout
