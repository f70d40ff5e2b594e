"""The paper's metrics on single cases (Experiments 1 and 2; Tables III-VI).

- Experiment 1 (Table III): a description succeeds when its words come out in
  the order verb, adjective, adverb, EOS, each in the correct synonym group.
- Metric 1 (Table IV): DTW (Euclidean local cost, symmetric1, no window)
  between the generated trajectory (all 10 joints, initial posture included)
  and the paired recording.
- Metric 2 (Table V): at most 30 steps for fast, more than 30 for slowly.
- Metric 3 (Table VI) needs a real NAO; our proxy, named as such: the
  generated trajectory is achieved when its DTW-nearest recording among all
  432 has the instructed verb, the arm on the side of the instructed color's
  cube, and the instructed speed.
"""

from __future__ import annotations

from collections.abc import Sequence as Seq

import numpy as np

from rprae_rt import dtw
from rprae_rt.nao import movement
from rprae_train.synonyms import BOS_EOS, SPEEDS, VERBS, group_of

SPEED_THRESHOLD = 30  # steps


def description_success(words: Seq[str], groups: tuple[str, str, str]) -> bool:
    """words (4 tokens: verb, adjective, adverb, EOS) name the groups of `groups` in order."""
    if len(words) != 4 or words[3] != BOS_EOS or BOS_EOS in words[:3]:
        return False
    return all(group_of(w) == g for w, g in zip(words[:3], groups))


def speed_success(steps: int, speed: str) -> bool:
    """Metric 2: `steps` is the generated length, the initial posture included."""
    if speed not in SPEEDS:
        raise ValueError(f"speed must be one of {SPEEDS}, got {speed!r}")
    return steps <= SPEED_THRESHOLD if speed == "fast" else steps > SPEED_THRESHOLD


def instructed_arm(color: str, left_color: str, right_color: str) -> str:
    """The arm on the side of the cube of `color` in a scene (left cube, right cube)."""
    if color not in (left_color, right_color):
        raise ValueError(f"{color!r} is not in the scene ({left_color}, {right_color})")
    return "left" if color == left_color else "right"


def proxy_achieved(nearest_pattern: int, verb: str, arm: str, speed: str) -> bool:
    """Metric 3's proxy, given the pattern of the generated trajectory's DTW-nearest recording."""
    if verb not in VERBS:
        raise ValueError(f"verb must be one of {VERBS}, got {verb!r}")
    return movement(nearest_pattern) == (verb, arm, speed)


def nearest_patterns(generated: list[np.ndarray], recordings: list[np.ndarray], patterns: Seq[int]) -> np.ndarray:
    """For each generated trajectory, the pattern of its DTW-nearest recording (default DTW)."""
    dist = dtw.matrix(generated, recordings)
    nearest: np.ndarray = np.asarray(patterns)[dist.argmin(axis=1)]
    return nearest

