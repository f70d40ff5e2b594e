"""What a checkpoint does with each held-out word: on test actions, every description whose one unseen word it is,
acted and read as the proxy reads it (the DTW-nearest recording's verb and arm, speed by length), tallied as what
the word was acted as. Shows whether a lost verb is acted as another verb (its pre-trained neighbours' group) or
loses the arm.

    python docs/reproduction/experiments/acted_as.py --data ../shared/datasets/prae_nao CHECKPOINT...
"""

from __future__ import annotations

import argparse
from collections import Counter

import numpy as np

from rprae_rt import nao
from rprae_rt.nao import movement
from rprae_train import checkpoint, metrics
from rprae_train.agent import ModelAgent
from rprae_train.folds import GROUPS, Fold


def group_of(word: str) -> str:
    return next(g for g, ws in GROUPS.items() if word in ws)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", required=True)
    ap.add_argument("checkpoints", nargs="+")
    args = ap.parse_args()
    sequences = nao.load(args.data)
    recordings, patterns = [s.joints for s in sequences], [s.pattern for s in sequences]
    for path in args.checkpoints:
        model, meta = checkpoint.load_model(path)
        agent, fold = ModelAgent(model), Fold(meta.fold)
        print(f"{path} ({meta.run_record()['model']}, fold {fold.k})")
        for word in sorted(fold.unseen, key=lambda w: (list(GROUPS).index(group_of(w)), w)):
            jobs = [
                (s, d)
                for s in sequences
                if s.split == "test"
                for d in fold.descriptions(s)
                if word in d and fold.n_unseen(d) == 1
            ]
            generated = agent.act(
                [d for _, d in jobs], np.stack([s.image for s, _ in jobs]), np.stack([s.joints[0] for s, _ in jobs])
            )
            nearest = metrics.nearest_patterns(generated, recordings, patterns)
            verbs: Counter[str] = Counter()
            arm_right = speed_right = achieved = 0
            for (s, _), g, near in zip(jobs, generated, nearest):
                verb, arm, _ = movement(int(near))
                wanted = metrics.instructed_arm(s.color, s.left_color, s.right_color)
                verbs[verb] += 1
                arm_right += arm == wanted
                speed_right += metrics.speed_success(len(g), s.speed)
                achieved += metrics.proxy_achieved(int(near), len(g), s.verb, wanted, s.speed)
            n = len(jobs)
            acted = ", ".join(f"{v} {100 * k / n:.0f}%" for v, k in verbs.most_common())
            print(
                f"  {word:10s} ({group_of(word)}): acted as {acted}; arm right {100 * arm_right / n:.0f}%, "
                f"speed {100 * speed_right / n:.0f}%, achieved {100 * achieved / n:.0f}% of {n}"
            )


if __name__ == "__main__":
    main()
