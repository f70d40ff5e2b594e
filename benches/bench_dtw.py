"""DTW matrix of all 432 NAO behavior trajectories: rprae_rt against its peers, in one run.

    python benches/bench_dtw.py [--data PATH]      # the real measurement
    python benches/bench_dtw.py --quick            # tiny random input, seconds (run by the tests)

Prints microseconds per pair (best of several rounds in which rprae_rt and
dtaidistance take turns; each symmetric matrix counts its n(n-1)/2 pairs) and, for each peer, how many times slower
it is than rprae_rt computing the same definition (against rprae_rt on one thread
for the single-threaded peers). Peers too slow for the whole matrix are timed on a
random subset of its pairs (the "pairs" column says how many). Every peer's
values are checked against rprae_rt's ("max rel err").
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

EUCLID = "euclidean, symmetric1"
SQEUCLID = "sqeuclidean, sqrt at end"


@dataclass
class Row:
    name: str
    definition: str
    threads: str
    pairs: int
    seconds: float
    max_rel_err: float | None = None
    ours_key: str | None = None  # the rprae_rt row this row's ratio is taken against

    @property
    def us_per_pair(self) -> float:
        return self.seconds / self.pairs * 1e6


def best_of(repeats: int, f: Callable[[], object]) -> tuple[float, object]:
    return round_robin(repeats, {"f": f})["f"]


def round_robin(repeats: int, tasks: dict[str, Callable[[], object]]) -> dict[str, tuple[float, object]]:
    """Best time of each task over `repeats` rounds, the tasks taking turns so
    that a busy spell on this shared machine slows all of them alike."""
    best: dict[str, tuple[float, object]] = {k: (float("inf"), None) for k in tasks}
    for _ in range(repeats):
        for name, f in tasks.items():
            t = time.perf_counter()
            out = f()
            seconds = time.perf_counter() - t
            if seconds < best[name][0]:
                best[name] = (seconds, out)
    return best


def load(args: argparse.Namespace) -> list[np.ndarray]:
    if args.quick:
        rng = np.random.default_rng(0)
        return [rng.normal(size=(rng.integers(5, 12), 10)).cumsum(0) * 0.05 for _ in range(16)]
    from rprae_rt import nao

    return [r.joints.astype(np.float64) for r in nao.load(args.data)]  # the peers compute in float64


def rprae_tasks(trajs: list[np.ndarray]) -> dict[str, Callable[[], object]]:
    """The four rprae_rt variants, warmed up."""
    from rprae_rt import dtw

    tasks = {}
    for local in ("euclidean", "sqeuclidean"):
        for dtype in ("float64", "float32"):
            data = [t.astype(dtype) for t in trajs]
            tasks[f"{local} {dtype}"] = lambda data=data, local=local: dtw.matrix(data, local=local)
            tasks[f"{local} {dtype}"]()
    return tasks


def rprae_in_subprocess(args: argparse.Namespace, threads: int) -> dict[str, float]:
    """rprae_rt's times with `threads` rayon threads (fixed per process)."""
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    cmd = (
        [sys.executable, __file__, "--only-rprae"]
        + (["--quick"] if args.quick else [])
        + (["--data", args.data] if args.data else [])
    )
    res = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    return json.loads(res.stdout)


def rel_err(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-12)))


def subset(n: int, count: int, seed: int = 0) -> list[tuple[int, int]]:
    rng = np.random.default_rng(seed)
    i, j = rng.integers(0, n, size=(2, count))
    return [(a, b) for a, b in zip(i, j) if a != b]


def slow_peers(trajs: list[np.ndarray], ours: dict[str, np.ndarray], args: argparse.Namespace) -> list[Row]:
    """The peers too slow to take turns with the others: timed once."""
    import dtw as dtw_python
    from tslearn.metrics import cdist_dtw
    from tslearn.utils import to_time_series_dataset

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from conftest import reference_dtw

    n = len(trajs)
    upper = np.triu_indices(n, k=1)
    rows = []
    dataset = to_time_series_dataset(trajs)
    cdist_dtw(dataset[:3])  # numba compiles on first use
    seconds, m = best_of(1, lambda: cdist_dtw(dataset))
    err = rel_err(np.asarray(m)[upper], ours["sqeuclidean float64"][upper])
    rows.append(Row("tslearn cdist_dtw", SQEUCLID, "1", len(upper[0]), seconds, err, "sqeuclidean float64"))

    some = subset(n, args.subset)
    seconds, vals = best_of(
        1,
        lambda: [
            dtw_python.dtw(
                trajs[i], trajs[j], dist_method="euclidean", step_pattern="symmetric1", distance_only=True
            ).distance
            for i, j in some
        ],
    )
    err = rel_err(np.array(vals), np.array([ours["euclidean float64"][i, j] for i, j in some]))
    rows.append(Row("dtw-python dtw(symmetric1)", EUCLID, "1", len(some), seconds, err, "euclidean float64"))

    few = some[: max(2, args.subset // 20)]
    seconds, vals = best_of(1, lambda: [reference_dtw(trajs[i], trajs[j]) for i, j in few])
    err = rel_err(np.array(vals), np.array([ours["euclidean float64"][i, j] for i, j in few]))
    rows.append(Row("NumPy reference (tests/conftest.py)", EUCLID, "1", len(few), seconds, err, "euclidean float64"))
    return rows


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", help="NAO dataset; default $RPRAE_DATA or ../shared/datasets/prae_nao")
    p.add_argument("--quick", action="store_true", help="tiny random input, to check the bench runs")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--subset", type=int, default=2000, help="pairs timed for the slow peers")
    p.add_argument("--only-rprae", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.quick:
        args.repeats, args.subset = 1, 40
    elif args.data is None and "RPRAE_DATA" not in os.environ:
        args.data = str(Path(__file__).resolve().parents[2] / "shared" / "datasets" / "prae_nao")
    trajs = load(args)
    if args.only_rprae:
        print(json.dumps({k: t for k, (t, _) in round_robin(args.repeats, rprae_tasks(trajs)).items()}))
        return

    from dtaidistance import dtw_ndim

    from rprae_rt import dtw

    n = len(trajs)
    full = n * (n - 1) // 2
    upper = np.triu_indices(n, k=1)
    threads = os.cpu_count() or 1
    tasks = rprae_tasks(trajs)
    for parallel in (True, False):
        tasks[f"dtaidistance {parallel}"] = lambda parallel=parallel: dtw_ndim.distance_matrix_fast(
            trajs, parallel=parallel
        )
    timed = round_robin(args.repeats, tasks)
    ours = {k: np.asarray(m) for k, (_, m) in timed.items() if not k.startswith("dtaidistance")}
    reference = {k: t for k, (t, _) in timed.items()}
    single = rprae_in_subprocess(args, 1)

    rows = []
    for label, times in ((str(threads), reference), ("1", single)):
        for key in ours:
            local, dtype = key.split()
            rows.append(
                Row(
                    f"rprae_rt dtw.matrix {dtype}",
                    EUCLID if local == "euclidean" else SQEUCLID,
                    label,
                    full,
                    times[key],
                )
            )
    for parallel in (True, False):
        seconds, m = timed[f"dtaidistance {parallel}"]
        err = rel_err(np.asarray(m)[upper], ours["sqeuclidean float64"][upper])
        rows.append(
            Row(
                f"dtaidistance distance_matrix_fast(parallel={parallel})",
                SQEUCLID,
                "all (OpenMP)" if parallel else "1",
                full,
                seconds,
                err,
                "sqeuclidean float64",
            )
        )
    rows += slow_peers(trajs, ours, args)

    lengths = [len(t) for t in trajs]
    print(
        f"DTW matrix of {n} trajectories (T {min(lengths)}-{max(lengths)}, d {trajs[0].shape[1]}), {full} pairs; "
        f"rprae_rt SIMD: {dtw.simd_level()}; {os.cpu_count()} CPUs{'; QUICK (random data)' if args.quick else ''}"
    )
    print()
    print(
        f"| {'implementation':<55} | {'definition':<24} | {'threads':<12} | {'pairs':>6} "
        f"| {'us/pair':>8} | {'x rprae_rt':>10} | {'max rel err':>11} |"
    )
    print(f"|{'-' * 57}|{'-' * 26}|{'-' * 14}|{'-' * 8}|{'-' * 10}|{'-' * 12}|{'-' * 13}|")
    for r in rows:
        ours_time = (single if r.threads == "1" else reference)[r.ours_key] if r.ours_key else None
        ratio = f"{r.seconds / r.pairs / (ours_time / full):.1f}" if ours_time else ""
        err = f"{r.max_rel_err:.1e}" if r.max_rel_err is not None else ""
        print(
            f"| {r.name:<55} | {r.definition:<24} | {r.threads:<12} | {r.pairs:>6} | {r.us_per_pair:>8.3f} "
            f"| {ratio:>10} | {err:>11} |"
        )
    dtai = timed["dtaidistance True"][0] / full * 1e6
    print()
    dtai_serial = timed["dtaidistance False"][0] / full * 1e6
    print(
        f"Targets: rprae_rt with {threads} threads against dtaidistance parallel=True "
        "(and with 1 thread against parallel=False):"
    )
    for key, target in (
        ("euclidean float64", 3),
        ("sqeuclidean float64", 5),
        ("sqeuclidean float32", 10),
        ("euclidean float32", 10),
    ):
        speedup = dtai / (reference[key] / full * 1e6)
        serial = dtai_serial / (single[key] / full * 1e6)
        print(
            f"  {key:<20} {speedup:5.1f}x (target {target}x: {'met' if speedup >= target else 'NOT met'}); "
            f"1 thread {serial:.1f}x"
        )
    print(
        f"rprae_rt with {threads} threads against 1: " + ", ".join(f"{k} {single[k] / reference[k]:.2f}x" for k in ours)
    )


if __name__ == "__main__":
    main()
