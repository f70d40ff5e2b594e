"""The model card's commands outside Table I, acted by a bundle in the scene red / green.

    python docs/reproduction/experiments/outside_table.py [BUNDLE] [--data ../shared/datasets/prae_nao]

For each command: refused (and why), or the verb and arm of the DTW-nearest recording
(`rprae_train.evaluation.metrics.nearest_patterns`), the steps generated and how each word was read.
"""

from __future__ import annotations

import argparse

import rprae_rt
from rprae_rt import nao
from rprae_train.evaluation import metrics

COMMANDS = (
    "drag crimson quickly",
    "shove crimson hastily",
    "push red hurriedly",
    "push red unhurriedly",
    "Quickly, pull the red block!",
    "slide red slow",
    "drag scarlet quickly",
    "nudge red gently",
    "push red briskly",
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("bundle", nargs="?", help="a bundle folder (default: the shipped one)")
    ap.add_argument("--data", help="the NAO dataset (PRAE layout); default $RPRAE_DATA")
    args = ap.parse_args()
    model = rprae_rt.load(args.bundle) if args.bundle else rprae_rt.default.model()
    recordings = nao.load(args.data)
    by_pattern = {r.pattern: r for r in recordings}
    for command in COMMANDS:
        try:
            action = model.act(command, scene=("red", "green"))
        except ValueError as e:
            print(f"{command!r}: refused: {e}")
            continue
        pattern = metrics.nearest_patterns(
            [action.joints], [r.joints for r in recordings], [r.pattern for r in recordings]
        )
        r = by_pattern[int(pattern[0])]
        read = ", ".join(f"{g.word}->{g.group} {g.similarity:.2f}" for g in action.grounding)
        print(f"{command!r}: {r.verb} {r.arm}, {action.steps} steps; read {read}")


if __name__ == "__main__":
    main()
