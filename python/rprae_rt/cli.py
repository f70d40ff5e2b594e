"""The `rprae` command."""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np


def _dtw(args: argparse.Namespace) -> int:
    from rprae_rt import dtw, nao

    recs = nao.behaviors(args.data)
    trajs = [r.joints.astype(args.dtype) for r in recs]
    lengths = [len(t) for t in trajs]
    print(f"NAO behaviors: {len(trajs)} trajectories (T {min(lengths)}-{max(lengths)}, d {trajs[0].shape[1]}) from {nao.find_root(args.data)}")
    start = time.perf_counter()
    dist = dtw.matrix(trajs, local=args.local)
    seconds = time.perf_counter() - start
    n_pairs = len(trajs) * (len(trajs) - 1) // 2
    print(f"DTW matrix ({args.local}, {args.dtype}, {dtw.simd_level()}): {n_pairs} pairs in {seconds:.3f} s ({seconds / n_pairs * 1e6:.2f} us/pair)")
    np.fill_diagonal(dist, np.inf)
    nearest = dist.argmin(axis=1)
    same = sum(nao.movement(recs[i].pattern) == nao.movement(recs[j].pattern) for i, j in enumerate(nearest))
    print(f"nearest other recording makes the same movement (verb, arm, speed): {same / len(recs):.1%} ({same}/{len(recs)})")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="rprae", description="rPRAE: language-grounded robot actions")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("dtw", help="DTW matrix of all NAO behavior recordings, and how often a recording's nearest neighbour makes the same movement")
    p.add_argument("--data", help="the NAO dataset (PRAE layout); default $RPRAE_DATA")
    p.add_argument("--local", choices=["euclidean", "sqeuclidean"], default="euclidean")
    p.add_argument("--dtype", choices=["float64", "float32"], default="float64")
    p.set_defaults(run=_dtw)
    args = parser.parse_args(argv)
    try:
        return int(args.run(args))
    except (FileNotFoundError, ValueError, TypeError) as e:
        print(f"rprae: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
