"""Add the `collapsed` field to run evaluations written before rprae recorded it, from their checkpoints.

    python docs/reproduction/experiments/record_collapsed.py [--again] docs/reproduction/*/runs/*/evaluation.json

`--again` measures those that have it too (after `rprae_rt.separation.collapsed` changed).

A PRAE run has no retrofit layer and gets {} (RPRAE.collapsed_groups); an rPRAE run gets its checkpoint's
measure where the checkpoint (gitignored) is still beside the evaluation, and is left as it was otherwise.
Nothing else in the file changes; each file is rewritten atomically.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from rprae_rt.files import write_text
from rprae_train.data.folds import Fold
from rprae_train.evaluation import experiments
from rprae_train.training import checkpoint


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("evaluations", nargs="+", type=Path)
    ap.add_argument("--again", action="store_true", help="measure evaluations that record it already too")
    args = ap.parse_args()
    for path in args.evaluations:
        result = json.loads(path.read_text())
        if "collapsed" in result and not args.again:
            continue
        ckpt = path.parent / "checkpoint.pt"
        if result["run"]["model"] == "prae":
            collapsed = {}
        elif ckpt.is_file():
            model, meta = checkpoint.load_model(ckpt)
            collapsed = experiments.collapsed(model, Fold(meta.fold))
        else:
            print(f"{path}: no checkpoint, left unmeasured")
            continue
        collapsed = json.loads(json.dumps(collapsed))  # as the file holds it: lists, not tuples
        was = result.get("collapsed")
        if was != collapsed:
            write_text(path, json.dumps(result | {"collapsed": collapsed}, indent=1))
        print(
            f"{path}: {collapsed or 'none'}"
            + (f" (was {was or 'none'})" if "collapsed" in result and was != collapsed else "")
        )


if __name__ == "__main__":
    main()
