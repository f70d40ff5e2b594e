"""What the neighbour prior changes in each run: Table VI's columns and each held-out word, as trained -> drawn.

    python docs/reproduction/experiments/prior_effect.py RUN_FOLDER...

Each RUN_FOLDER holds evaluation.json (as trained) and evaluation-neighbour-prior.json, written by
`rprae evaluate --checkpoint RUN_FOLDER/checkpoint.pt --neighbour-prior python/rprae_rt/default_bundle
--json RUN_FOLDER/evaluation-neighbour-prior.json`. Test actions; percentages.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

COLUMNS = ("verb", "adj", "adv", "verb+adj", "adj+adv", "adv+verb", "verb+adj+adv")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", type=Path)
    args = ap.parse_args()
    print("| run | prior | " + " | ".join(COLUMNS) + " | held-out words (proxy) |")
    print("|---|---|" + "---|" * (len(COLUMNS) + 1))
    for run in args.runs:
        plain = json.loads((run / "evaluation.json").read_text())
        drawn = json.loads((run / "evaluation-neighbour-prior.json").read_text())
        prior = ", ".join(
            f"{p} {d['share']:g}/{d['temperature']:g}" for p, d in drawn["neighbour_prior"]["parts"].items()
        )
        a, b = plain["by_parts_of_speech"]["test"], drawn["by_parts_of_speech"]["test"]
        cols = " | ".join(f"{100 * a[c]:.1f} → {100 * b[c]:.1f}" for c in COLUMNS)
        words = ", ".join(
            f"{w} {100 * plain['test_by_unseen_word'][w]['proxy']:.0f} → {100 * r['proxy']:.0f}"
            for w, r in drawn["test_by_unseen_word"].items()
        )
        print(f"| {run.name} | {prior} | {cols} | {words} |")


if __name__ == "__main__":
    main()
