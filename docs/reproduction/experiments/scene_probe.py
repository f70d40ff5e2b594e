"""Does a trained model read the arm from the scene? Every command acted in every scene that holds its color.

    python docs/reproduction/experiments/scene_probe.py --data ../shared/datasets/prae_nao CHECKPOINT [...]

For each (verb, color, speed) command, with the fold's first seen synonyms, and each of the six cube
arrangements holding the color, the model acts the command from the initial image and posture of every
session's recording of that arrangement; the arm that moves more is compared with the side of the color.
A (verb, color, arrangement) belongs to one training or test pattern: the arm a test pattern gets shows
whether the decoder composes "where is this color" across verbs. It then fits an MLP on the decoder's own
inputs (the description's z and the image) from the training patterns: if that gets the test arms right,
the information is there and the decoder has learned something else.
"""

from __future__ import annotations

import argparse
import itertools
from collections import defaultdict

import numpy as np
from sklearn.neural_network import MLPClassifier

from rprae_rt import nao
from rprae_train.data.folds import Fold
from rprae_train.evaluation.agents import ModelAgent
from rprae_train.evaluation.metrics import ARM_COLUMNS, instructed_arm
from rprae_train.training import checkpoint

VERBS, COLORS, SPEEDS = ("push", "pull", "slide"), ("red", "green", "yellow"), ("slowly", "fast")


def moving_arm(joints: np.ndarray) -> str:
    reach = {arm: np.abs(joints[:, c] - joints[0, c]).max() for arm, c in ARM_COLUMNS.items()}
    return max(reach, key=reach.__getitem__)


def pattern_of(verb: str, color: str, speed: str, scene: nao.Recording) -> tuple[int, str]:
    arm = instructed_arm(color, scene.left_color, scene.right_color)
    index = (0 if speed == "slowly" else 36) + 6 * scene.arrangement + 3 * (arm == "right") + VERBS.index(verb)
    return index, arm


def probe(path: str, recordings: list[nao.Recording]) -> None:
    model, meta = checkpoint.load_model(path)
    agent, fold = ModelAgent(model), Fold(meta.fold)
    split = {r.pattern: r.split for r in recordings}
    scenes = {}  # (session, arrangement) -> one recording of it
    for r in recordings:
        scenes.setdefault((r.session, r.arrangement), r)
    jobs = []
    for verb, color, speed in itertools.product(VERBS, COLORS, SPEEDS):
        words = tuple(fold.words(g, seen=True)[0] for g in (verb, color, speed))
        for scene in scenes.values():
            if color in (scene.left_color, scene.right_color):
                jobs.append((verb, color, words, scene, *pattern_of(verb, color, speed, scene)))
    acted = agent.act(
        [j[2] for j in jobs], np.stack([j[3].image for j in jobs]), np.stack([j[3].joints[0] for j in jobs])
    )
    right: dict[str, list[bool]] = defaultdict(list)
    wrong: dict[tuple[str, int], list[bool]] = defaultdict(list)
    for (verb, color, words, scene, pattern, arm), joints in zip(jobs, acted):
        ok = moving_arm(joints) == arm
        right[split[pattern]].append(ok)
        wrong[(split[pattern], pattern)].append(not ok)
    print(f"{path} (fold {meta.fold})")
    for s in ("train", "test"):
        print(f"  {s} patterns: the arm on the color's side {100 * np.mean(right[s]):.1f}% of {len(right[s])}")
    bad = [f"{p} ({s}, {nao.movement(p)})" for (s, p), w in sorted(wrong.items()) if np.mean(w) > 0.5]
    print("  wrong in most sessions:", ", ".join(bad) or "none")
    print(f"  MLP on (z of the description, image): test arm {100 * mlp_on_inputs(agent, fold, recordings):.1f}%")


def mlp_on_inputs(agent: ModelAgent, fold: Fold, recordings: list[nao.Recording]) -> float:
    z = agent.encode_descriptions([next(fold.descriptions(r, seen=True)) for r in recordings]).numpy()
    x = np.concatenate([z, np.stack([r.image for r in recordings])], axis=1)
    arm = np.array([r.arm for r in recordings])
    train = np.array([r.split == "train" for r in recordings])
    mlp = MLPClassifier((100,), max_iter=3000, random_state=0).fit(x[train], arm[train])
    return float((mlp.predict(x[~train]) == arm[~train]).mean())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", help="the NAO dataset (PRAE layout); default $RPRAE_DATA")
    ap.add_argument("checkpoints", nargs="+")
    args = ap.parse_args()
    recordings = nao.load(args.data)
    for path in args.checkpoints:
        probe(path, recordings)


if __name__ == "__main__":
    main()
