"""One line per reproduction folder and model: the means over every evaluation in its runs/, test actions.

    python docs/reproduction/experiments/folders.py [docs/reproduction]

Prints the markdown table of docs/reproduction/README.md. A folder's report may average fewer runs (its
command names the seeds and embeddings); this reads every evaluation.json there, PRAE copies included.
"""

import json
import statistics
import sys
from collections import defaultdict
from pathlib import Path


def rows(root: Path) -> dict[tuple[str, str], list[dict]]:
    found = defaultdict(list)
    for f in sorted(root.glob("*/runs/*/evaluation.json")):
        run = f.parent.name
        found[(f.parents[2].name, run.rsplit("-fold", 1)[0])].append(json.loads(f.read_text())["summary"]["test"])
    return found


def line(folder: str, model: str, tests: list[dict]) -> str:
    def mean(get) -> float:
        return statistics.mean(get(t) for t in tests)

    unseen = " / ".join(f"{100 * mean(lambda t, k=k: t['proxy'][k]):.1f}" for k in "123")
    return (
        f"| {folder} | {model} | {len(tests)} | {100 * mean(lambda t: t['experiment1']):.1f} "
        f"| {mean(lambda t: t['dtw']['0']):.2f} / {100 * mean(lambda t: t['proxy']['0']):.1f} | {unseen} |"
    )


def main(root: Path) -> None:
    print("| folder | model | runs | Exp. 1 | seen words: DTW / proxy | proxy, 1 / 2 / 3 unseen |")
    print("|---|---|---|---|---|---|")
    for (folder, model), tests in sorted(rows(root).items()):
        print(line(folder, model, tests))


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "docs/reproduction"))
