"""The NAO dataset in the PRAE layout, read and checked (the data card: shared/datasets/prae_nao/README.md).

``target/{behavior,vision,language}_{train,test}/<session>/target%06d.txt``:
per recording, joints (T x 10), image features (T x 10, the first row is the
initial image) and a 5 x 9 one-hot description
``<BOS/EOS> verb color adverb <BOS/EOS>``. The file number is the action
pattern 0..71, whose index structure gives verb, arm, speed and cube
arrangement; the language files must agree with it. The one reader of the
data, for the runtime's commands, training and the tests alike.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rprae_rt.manifest import N_JOINTS

DATA_ENV = "RPRAE_DATA"
SPLITS = ("train", "test")
N_IMAGE = 10
VERBS = ("push", "pull", "slide")
COLORS = ("red", "green", "yellow")
SPEEDS = ("slowly", "fast")
BOS_EOS = "<BOS/EOS>"
LANGUAGE_COLUMNS = VERBS + COLORS + SPEEDS + (BOS_EOS,)  # the one-hot columns of the language files
ARM_COLUMNS = {"left": slice(0, 5), "right": slice(5, 10)}  # the joints of each arm in a (T, 10) trajectory

# What a command may call the object acted on (the cubes); read as no part of speech.
OBJECT_NOUNS = ("cube", "cubes", "block", "blocks", "box", "object", "objects", "thing")

# Cube arrangement b = (pattern % 36) // 6: (left cube, right cube).
ARRANGEMENTS = (
    ("red", "yellow"),
    ("green", "red"),
    ("yellow", "green"),
    ("yellow", "red"),
    ("red", "green"),
    ("green", "yellow"),
)


class DataError(ValueError):
    """A dataset file is missing or malformed; the message names the file."""


@dataclass(frozen=True)
class Recording:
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


def arrangement_of(pattern: int) -> int:
    """The cube arrangement (an index into ARRANGEMENTS) of an action pattern index 0..71."""
    if not 0 <= pattern < 72:
        raise ValueError(f"pattern index must be in 0..71, got {pattern}")
    return (pattern % 36) // 6


def movement(pattern: int) -> tuple[str, str, str]:
    """(verb, arm, speed) of an action pattern index 0..71.

    Indices < 36 are slowly, >= 36 fast; inside each block of six (one cube
    arrangement) the first three move the left arm, the last three the right,
    verbs in the order push, pull, slide. The arrangement changes the cube
    colors, not the movement.
    """
    if not 0 <= pattern < 72:
        raise ValueError(f"pattern index must be in 0..71, got {pattern}")
    k = pattern % 6
    return VERBS[k % 3], "left" if k < 3 else "right", "slowly" if pattern < 36 else "fast"


def find_root(path: str | os.PathLike[str] | None = None) -> Path:
    """The dataset folder holding behavior_train/ etc., from `path` or $RPRAE_DATA.

    Either the folder itself or one with it as ``target/`` is accepted.
    """
    given = path if path is not None else os.environ.get(DATA_ENV)
    if given is None:
        raise FileNotFoundError(f"no NAO dataset given: pass its path or set {DATA_ENV}")
    root = Path(given)
    for candidate in (root, root / "target"):
        if (candidate / "behavior_train").is_dir():
            return candidate
    raise FileNotFoundError(
        f"{root} is not a NAO dataset in the PRAE layout: no behavior_train/ in it or in {root / 'target'}"
    )


def load(root: str | os.PathLike[str] | None = None) -> list[Recording]:
    """Every recording of both splits, ordered by split, session and pattern.

    `root` is the dataset folder (or its parent); default $RPRAE_DATA.
    Raises DataError naming the file for anything missing or malformed.
    """
    base = find_root(root)
    out = []
    for split in SPLITS:
        behavior = base / f"behavior_{split}"
        if not behavior.is_dir():
            raise DataError(
                f"{behavior}: missing (the PRAE layout has {' and '.join(f'behavior_{s}/' for s in SPLITS)})"
            )
        for session_dir in sorted(p for p in behavior.iterdir() if p.is_dir()):
            for f in sorted(session_dir.glob("target*.txt")):
                out.append(_recording(base, split, session_dir.name, f.name))
    if not out:
        raise DataError(f"{base}: no behavior files")
    return out


def _recording(base: Path, split: str, session: str, name: str) -> Recording:
    paths = {m: base / f"{m}_{split}" / session / name for m in ("behavior", "vision", "language")}
    digits = name.removeprefix("target").removesuffix(".txt")
    if not digits.isdigit() or not 0 <= int(digits) < 72:
        raise DataError(f"{paths['behavior']}: the file name is not target<pattern 0..71>.txt")
    pattern = int(digits)
    joints = _matrix(paths["behavior"], N_JOINTS)
    vision = _matrix(paths["vision"], N_IMAGE)
    if len(vision) != len(joints):
        raise DataError(f"{paths['vision']}: {len(vision)} rows but the behavior file has {len(joints)}")
    verb, arm, speed = movement(pattern)
    arrangement = arrangement_of(pattern)
    left, right = ARRANGEMENTS[arrangement]
    rec = Recording(split, session, pattern, joints, vision[0].copy(), verb, arm, speed, arrangement, left, right)
    said = _description(paths["language"])
    if said != rec.groups:
        raise DataError(f"{paths['language']}: describes {said} but pattern {pattern} is {rec.groups}")
    return rec


def _matrix(path: Path, columns: int) -> np.ndarray:
    if not path.is_file():
        raise DataError(f"{path}: missing")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # numpy's note on an empty file: reported below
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
    expected_kinds = ((BOS_EOS,), VERBS, COLORS, SPEEDS, (BOS_EOS,))
    for r, (w, kinds) in enumerate(zip(words, expected_kinds)):
        if w not in kinds:
            raise DataError(f"{path}: row {r} is {w!r}, expected one of {kinds}")
    return words[1:4]


def scenes(recordings: list[Recording]) -> dict[str, list[float]]:
    """ "left,right" -> the mean initial image features (10) of the recordings of each cube arrangement present."""
    out = {}
    for left, right in ARRANGEMENTS:
        images = [r.image for r in recordings if (r.left_color, r.right_color) == (left, right)]
        if images:
            out[f"{left},{right}"] = np.mean(images, axis=0).tolist()
    return out


def initial_posture(recordings: list[Recording]) -> list[float]:
    """The mean first row of the recordings' joints (10)."""
    posture: list[float] = np.mean([r.joints[0] for r in recordings], axis=0).astype(float).tolist()
    return posture
