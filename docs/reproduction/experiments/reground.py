"""A finished run's evaluation.json given the held-out words' `centred` reading (rprae_train.evaluate.grounding),
read again from the run's checkpoint, for evaluations written before the evaluation kept it; nothing else in
the file changes. `rprae set-threshold --from RUN_DIR/evaluation.json` then reads it.

    python docs/reproduction/experiments/reground.py RUN_DIR...
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from rprae_rt._files import write_text
from rprae_train import checkpoint, evaluate
from rprae_train.folds import Fold


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path, help="run folders holding checkpoint.pt and evaluation.json")
    for run in ap.parse_args().runs:
        model, meta = checkpoint.load_model(run / "checkpoint.pt")
        path = run / "evaluation.json"
        result = json.loads(path.read_text())
        if result["run"] != json.loads(json.dumps(meta.run_record())):
            raise SystemExit(f"{run}: the checkpoint is not the run its evaluation.json was written for")
        result["grounding"] = evaluate.grounding(model, Fold(meta.fold))
        write_text(path, json.dumps(result, indent=1))
        centred = ", ".join(
            f"{g['word']} -> {g['centred']['nearest']} {g['centred']['cosine']:.3f}" for g in result["grounding"]
        )
        print(f"{run}: {centred}")


if __name__ == "__main__":
    main()
