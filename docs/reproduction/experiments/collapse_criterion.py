"""Each rPRAE checkpoint's retrofitted groups per part of speech, beside its Experiment 1: where to draw "collapsed".

    python docs/reproduction/experiments/collapse_criterion.py CHECKPOINT...

For each part of speech of the fold's trained words (`RPRAE.separation`): the mean cosine within a group and
between groups, their difference (the gap) and the ratio of their cosine distances ((1 - between) / (1 -
within)); Experiment 1 (training / test actions) from the evaluation.json beside the checkpoint, where there is
one; and what `rprae_rt.separation.collapsed` says.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import torch

from rprae_rt import separation
from rprae_train.data.folds import Fold
from rprae_train.training import checkpoint


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("checkpoints", nargs="+", type=Path)
    args = ap.parse_args()
    torch.set_num_threads(1)
    print("| checkpoint | Exp. 1 train / test | part: within / between, gap, ratio | collapsed |\n|---|---|---|---|")
    for path in args.checkpoints:
        model, meta = checkpoint.load_model(path)
        if model.retrofit is None:
            continue
        evaluation = path.with_name("evaluation.json")
        exp1 = "-"
        if evaluation.is_file():
            s = json.loads(evaluation.read_text())["summary"]
            exp1 = f"{100 * s['train']['experiment1']:.1f} / {100 * s['test']['experiment1']:.1f}"
        measured = model.separation(Fold(meta.fold).trained_words)
        found = separation.collapsed(measured)
        cells = []
        for key in (k for k in measured if k.endswith("s: within a group")):
            part = key.split("s: within")[0]
            within, between = measured[key], measured[f"{part}s: between groups"]
            ratio = (1 - between) / max(1 - within, 1e-6)
            cells.append(f"{part[:4]} {within:.3f} / {between:.3f}, {within - between:.2f}, {ratio:.1f}")
        print(f"| {path} | {exp1} | {'; '.join(cells)} | {', '.join(found) or 'no'} |", flush=True)


if __name__ == "__main__":
    main()
