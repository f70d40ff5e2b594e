"""A finished run's evaluation.json evaluated again from its checkpoint by today's
`rprae_train.evaluation.experiments`, for
evaluations written before a field was added (`acted_as`, `verb` and `arm` of each held-out word: 2026-12-18 u).
Written only if every number the old file holds comes back equal (to 1e-9): the evaluation is deterministic, so a
difference means the checkpoint or the code is not the one that wrote it, and is printed instead.

    python docs/reproduction/experiments/reevaluate.py --data ../shared/datasets/prae_nao RUN_DIR...
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

from rprae_rt import nao
from rprae_rt.files import write_text
from rprae_train.evaluation import experiments


def differences(old: Any, new: Any, where: str = "") -> list[str]:
    """Where `old` and `new` differ, `old`'s fields only (fields `new` adds are what the rerun is for)."""
    if isinstance(old, dict):
        if not isinstance(new, dict):
            return [f"{where}: {old!r} -> {new!r}"]
        return [d for k in old for d in differences(old[k], new.get(k), f"{where}.{k}")]
    if isinstance(old, list):
        if not isinstance(new, list) or len(old) != len(new):
            return [f"{where}: {len(old)} items -> {new!r}"]
        return [d for k, (a, b) in enumerate(zip(old, new)) for d in differences(a, b, f"{where}[{k}]")]
    if isinstance(old, float) and isinstance(new, float):
        same = math.isclose(old, new, rel_tol=0, abs_tol=1e-9) or (math.isnan(old) and math.isnan(new))
        return [] if same else [f"{where}: {old} -> {new}"]
    return [] if old == new else [f"{where}: {old!r} -> {new!r}"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", required=True)
    ap.add_argument("runs", nargs="+", type=Path, help="run folders holding checkpoint.pt and evaluation.json")
    args = ap.parse_args()
    sequences = nao.load(args.data)
    failed = 0
    for run in args.runs:
        path = run / "evaluation.json"
        old = json.loads(path.read_text())
        new = {**old, **json.loads(json.dumps(experiments.checkpoint_report(run / "checkpoint.pt", sequences)))}
        if found := differences(old, new):
            failed += 1
            print(f"{run}: not written, {len(found)} numbers differ:\n  " + "\n  ".join(found[:20]))
            continue
        write_text(path, json.dumps(new, indent=1))
        lost = {
            w: max(s["acted_as"], key=s["acted_as"].get)
            for w, s in new["test_by_unseen_word"].items()
            if s["verb"] < 0.5
        }
        print(f"{run}: written; held-out words whose verb is mostly wrong, acted as: {lost or 'none'}")
    raise SystemExit(1 if failed else 0)


if __name__ == "__main__":
    main()
