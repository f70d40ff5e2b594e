"""benches/bench_dtw.py runs end to end on tiny input, so it cannot rot."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parents[1] / "benches" / "bench_dtw.py"


def test_quick_bench_prints_every_peer_agreeing_with_rprae_rt():
    res = subprocess.run([sys.executable, str(BENCH), "--quick"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    for peer in (
        "rprae_rt dtw.matrix float64",
        "rprae_rt dtw.matrix float32",
        "dtaidistance",
        "tslearn",
        "dtw-python",
        "NumPy reference",
    ):
        assert peer in res.stdout, peer
    rows = [
        line.split("|") for line in res.stdout.splitlines() if line.startswith("| ") and "implementation" not in line
    ]
    errors = [float(r[-2]) for r in rows if r[-2].strip()]
    assert len(errors) == 5 and max(errors) < 1e-9, res.stdout
