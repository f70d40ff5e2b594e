"""Can the arm be read from (verb, color, initial image) on the test patterns, learning only from the training ones?

    python docs/reproduction/experiments/arm_probe.py --data ../shared/datasets/prae_nao

Fits classifiers on the 54 training patterns x 6 sessions (inputs: verb and color one-hot, the initial
image's 10 features) and prints, for the 18 test patterns, the share of recordings whose arm they predict
and the patterns predicted wrong in most sessions. If a small MLP gets the test arms right, the data
allows it and a model that does not has learned something else.
"""

from __future__ import annotations

import argparse

import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.neural_network import MLPClassifier

from rprae_rt import nao

VERBS, COLORS = ("push", "pull", "slide"), ("red", "green", "yellow")


def features(r: nao.Recording, crossed: bool) -> np.ndarray:
    verb = np.eye(3)[VERBS.index(r.verb)]
    color = np.eye(3)[COLORS.index(r.color)]
    parts = [verb, color, r.image.astype(np.float64)]
    if crossed:  # what a linear model needs: the image read per color
        parts.append(np.outer(color, r.image).ravel())
    return np.concatenate(parts)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", help="the NAO dataset (PRAE layout); default $RPRAE_DATA")
    recordings = nao.load(ap.parse_args().data)
    for crossed in (False, True):
        train = [r for r in recordings if r.split == "train"]
        test = [r for r in recordings if r.split == "test"]
        models = [("logistic regression", LogisticRegression(C=10, max_iter=5000))]
        models += [(f"MLP (100), seed {s}", MLPClassifier((100,), max_iter=3000, random_state=s)) for s in range(3)]
        for name, m in models:
            m.fit(np.stack([features(r, crossed) for r in train]), [r.arm for r in train])
            predicted = m.predict(np.stack([features(r, crossed) for r in test]))
            right = predicted == np.array([r.arm for r in test])
            by_pattern: dict[int, list[bool]] = {}
            for r, ok in zip(test, right):
                by_pattern.setdefault(r.pattern, []).append(bool(ok))
            wrong = sorted(p for p, oks in by_pattern.items() if np.mean(oks) < 0.5)
            inputs = "verb, color, image" + (", color x image" if crossed else "")
            print(f"{inputs} | {name}: test arm {right.mean():.1%}, patterns wrong {wrong or 'none'}")


if __name__ == "__main__":
    main()
