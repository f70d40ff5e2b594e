"""Print how far apart each part of speech's synonym groups lie at every checkpoint of runs being trained.

    python docs/reproduction/experiments/watch_separation.py RUN_DIR [RUN_DIR...]

Polls each RUN_DIR/checkpoint.pt every 30 s; for each new iteration prints, per part of speech, the mean
cosine within / between its groups of the fold's trained words as the description RAE sees them
(RPRAE.separation, the measure of RPRAE.collapsed_groups). Stop it with Ctrl-C.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import torch

from rprae_train.data.folds import Fold
from rprae_train.training import checkpoint


def line(path: Path) -> tuple[int, str]:
    model, meta = checkpoint.load_model(path)
    iteration = int(torch.load(path, weights_only=True)["iteration"])
    m = model.separation(Fold(meta.fold).trained_words)
    parts = [k.split("s: within")[0] for k in m if k.endswith("s: within a group")]
    text = " ".join(f"{q}={m[f'{q}s: within a group']:.2f}/{m[f'{q}s: between groups']:.2f}" for q in parts)
    return iteration, text


def main() -> None:
    seen: dict[str, int] = {}
    while True:
        for d in sys.argv[1:]:
            try:
                iteration, text = line(Path(d) / "checkpoint.pt")
            except (OSError, RuntimeError, KeyError):  # not written yet, or being replaced
                continue
            if seen.get(d) != iteration:
                seen[d] = iteration
                print(f"{time.strftime('%H:%M')} {d} it={iteration} {text}", flush=True)
        time.sleep(30)


if __name__ == "__main__":
    main()
