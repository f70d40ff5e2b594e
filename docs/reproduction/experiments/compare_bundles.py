"""Two bundles compared: every manifest field that differs, and each ONNX graph's weights (initializers by name,
largest absolute difference, and whether the files are byte for byte the same), and the word tables.

    python docs/reproduction/experiments/compare_bundles.py python/rprae_rt/default_bundle /tmp/default-reexport

(default-bundle-reexport.txt: the default bundle against its recipe trained and exported again, the commands in
its header).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np
import onnx
from onnx import numpy_helper


def manifest_differences(a: Any, b: Any, path: str = "") -> list[str]:
    """Each field of manifest `a` that `b` lacks, holds alone, or holds with another value, as a line."""
    if isinstance(a, dict) and isinstance(b, dict):
        lines = []
        for key in sorted(set(a) | set(b)):
            if key not in a or key not in b:
                lines.append(f"{path}/{key}: only in {'the first' if key in a else 'the second'}")
            else:
                lines += manifest_differences(a[key], b[key], f"{path}/{key}")
        return lines
    return [] if a == b else [f"{path}: {json.dumps(a)[:120]} | {json.dumps(b)[:120]}"]


def graph_difference(a: Path, b: Path) -> str:
    if not b.exists():
        return f"{a.name}: not in the second bundle"
    weights = [{t.name: numpy_helper.to_array(t) for t in onnx.load(p).graph.initializer} for p in (a, b)]
    if set(weights[0]) != set(weights[1]):
        return f"{a.name}: other initializers"
    worst = max(
        (float(np.abs(w.astype(np.float64) - weights[1][n]).max(initial=0.0)) for n, w in weights[0].items()),
        default=0.0,
    )
    same = a.read_bytes() == b.read_bytes()
    return f"{a.name}: {len(weights[0])} initializers, largest difference {worst:.3g}, files identical: {same}"


def table_difference(a: Path, b: Path) -> str:
    if not b.exists():
        return f"{a.name}: not in the second bundle"
    x, y = np.load(a), np.load(b)
    if x.shape != y.shape:
        return f"{a.name}: shapes {x.shape} and {y.shape}"
    rows = np.abs(x.astype(np.float64) - y).max(axis=1)
    return f"{a.name}: {int((rows > 0).sum())} of {len(rows)} rows differ, by at most {rows.max():.3g}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("first", type=Path)
    parser.add_argument("second", type=Path)
    args = parser.parse_args()
    manifests = [json.loads((p / "manifest.json").read_text()) for p in (args.first, args.second)]
    lines = manifest_differences(*manifests)
    print(f"manifest.json: {len(lines)} fields differ (the first | the second)")
    print("\n".join(f"  {line}" for line in lines))
    for graph in sorted(args.first.glob("*.onnx")):
        print(graph_difference(graph, args.second / graph.name))
    for table in sorted(args.first.glob("*.npy")):
        print(table_difference(table, args.second / table.name))


if __name__ == "__main__":
    main()
