"""Add the `collapsed` field to run evaluations written before rprae recorded it, from their checkpoints.

    python docs/reproduction/experiments/record_collapsed.py docs/reproduction/*/runs/*/evaluation.json

A PRAE run has no retrofit layer and gets {} (RPRAE.collapsed_groups); an rPRAE run gets its checkpoint's
measure where the checkpoint (gitignored) is still beside the evaluation, and is left as it was otherwise.
Nothing else in the file changes; each file is rewritten atomically.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from rprae_rt._files import write_text
from rprae_train import checkpoint, evaluate
from rprae_train.folds import Fold


def main() -> None:
    for path in map(Path, sys.argv[1:]):
        result = json.loads(path.read_text())
        if "collapsed" in result:
            continue
        ckpt = path.parent / "checkpoint.pt"
        if result["run"]["model"] == "prae":
            collapsed = {}
        elif ckpt.is_file():
            model, meta = checkpoint.load_model(ckpt)
            collapsed = evaluate.collapsed(model, Fold(meta.fold))
        else:
            print(f"{path}: no checkpoint, left unmeasured")
            continue
        write_text(path, json.dumps(result | {"collapsed": collapsed}, indent=1))
        print(f"{path}: {collapsed or 'none'}")


if __name__ == "__main__":
    main()
