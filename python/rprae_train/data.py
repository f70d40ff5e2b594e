"""The NAO dataset in the PRAE layout, read and checked (the data card: shared/datasets/prae_nao/README.md).

``target/{behavior,vision,language}_{train,test}/<session>/target%06d.txt``:
per recording, joints (T x 10), image features (T x 10, the paper feeds the
first row at every step) and a 5 x 9 one-hot description
``<BOS/EOS> verb color adverb <BOS/EOS>``. The file number is the action
pattern 0..71, whose index structure gives verb, arm, speed and cube
arrangement; the language files must agree with it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rprae_rt.nao import SPLITS, find_root, movement
from rprae_train.synonyms import COLORS, SPEEDS, VERBS

N_JOINTS = 10
N_IMAGE = 10
# The one-hot columns of the language files.
LANGUAGE_COLUMNS = VERBS + COLORS + SPEEDS + ("<BOS/EOS>",)
# Cube arrangement b = (pattern % 36) // 6: (left cube, right cube).
ARRANGEMENTS = (("red", "yellow"), ("green", "red"), ("yellow", "green"), ("yellow", "red"), ("red", "green"), ("green", "yellow"))


class DataError(ValueError):
    """A dataset file is missing or malformed; the message names the file."""


@dataclass(frozen=True)
class Sequence:
    """One recording: an action and its description's synonym groups."""

    split: str  # "train" or "test": the paper's 54 / 18 split of action patterns
    session: str
    pattern: int  # 0..71
    joints: np.ndarray  # (T, 10) float32, normalized units
    image: np.ndarray  # (10,) float32, the initial image's features
    verb: str
    arm: str  # "left" or "right": the moving arm
    speed: str
    arrangement: int  # 0..5
    left_color: str
    right_color: str

    @property
    def color(self) -> str:
        """The color of the cube on the side of the moving arm: the description's adjective."""
        return self.left_color if self.arm == "left" else self.right_color

    @property
    def groups(self) -> tuple[str, str, str]:
        """The description's synonym groups: (verb, color, speed)."""
        return self.verb, self.color, self.speed


def load(root: str | os.PathLike[str] | None = None) -> list[Sequence]:
    """Every recording of both splits, ordered by split, session and pattern.

    `root` is the dataset folder (or its parent); default $RPRAE_DATA.
    Raises DataError naming the file for anything missing or malformed.
    """
    base = find_root(root)
    out = []
    for split in SPLITS:
        behavior = base / f"behavior_{split}"
        for session_dir in sorted(p for p in behavior.iterdir() if p.is_dir()):
            for f in sorted(session_dir.glob("target*.txt")):
                out.append(_sequence(base, split, session_dir.name, f.name))
    if not out:
        raise DataError(f"{base}: no behavior files")
    return out


def _sequence(base: Path, split: str, session: str, name: str) -> Sequence:
    paths = {m: base / f"{m}_{split}" / session / name for m in ("behavior", "vision", "language")}
    joints = _matrix(paths["behavior"], N_JOINTS)
    vision = _matrix(paths["vision"], N_IMAGE)
    if len(vision) != len(joints):
        raise DataError(f"{paths['vision']}: {len(vision)} rows but the behavior file has {len(joints)}")
    try:
        pattern = int(name.removeprefix("target").removesuffix(".txt"))
        verb, arm, speed = movement(pattern)
    except ValueError:
        raise DataError(f"{paths['behavior']}: the file name is not target<pattern 0..71>.txt") from None
    arrangement = (pattern % 36) // 6
    left, right = ARRANGEMENTS[arrangement]
    seq = Sequence(split, session, pattern, joints, vision[0].copy(), verb, arm, speed, arrangement, left, right)
    said = _description(paths["language"])
    if said != seq.groups:
        raise DataError(f"{paths['language']}: describes {said} but pattern {pattern} is {seq.groups}")
    return seq


def _matrix(path: Path, columns: int) -> np.ndarray:
    if not path.is_file():
        raise DataError(f"{path}: missing")
    try:
        m = np.loadtxt(path, ndmin=2, dtype=np.float64)
    except ValueError as e:
        raise DataError(f"{path}: not a numeric matrix with rows of equal length ({e})") from None
    if m.size == 0:
        raise DataError(f"{path}: empty")
    if m.shape[1] != columns:
        raise DataError(f"{path}: {m.shape[1]} columns, expected {columns}")
    bad = np.argwhere(~np.isfinite(m))
    if len(bad):
        raise DataError(f"{path}: {m[tuple(bad[0])]} at row {bad[0][0]}, column {bad[0][1]}")
    return m.astype(np.float32)


def _description(path: Path) -> tuple[str, ...]:
    onehot = _matrix(path, len(LANGUAGE_COLUMNS))
    if len(onehot) != 5:
        raise DataError(f"{path}: {len(onehot)} rows, expected 5 (<BOS/EOS> verb color adverb <BOS/EOS>)")
    for r, row in enumerate(onehot):
        if not (np.isin(row, (0.0, 1.0)).all() and row.sum() == 1.0):
            raise DataError(f"{path}: row {r} is not one-hot: {row.tolist()}")
    words = tuple(LANGUAGE_COLUMNS[int(i)] for i in onehot.argmax(axis=1))
    expected_kinds = (("<BOS/EOS>",), VERBS, COLORS, SPEEDS, ("<BOS/EOS>",))
    for r, (w, kinds) in enumerate(zip(words, expected_kinds)):
        if w not in kinds:
            raise DataError(f"{path}: row {r} is {w!r}, expected one of {kinds}")
    return words[1:4]
