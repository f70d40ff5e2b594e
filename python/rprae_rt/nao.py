"""The NAO recordings in the PRAE layout (the data card: shared/datasets/prae_nao/README.md).

Only what the runtime side needs: finding the data and reading the behavior
(joint) trajectories. ``target/behavior_{train,test}/<session>/target%06d.txt``
holds one (T, 10) matrix per recording; the file number is the action
pattern index 0..71, each recorded once per session.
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


@dataclass(frozen=True)
class Recording:
    split: str
    session: str
    pattern: int
    joints: np.ndarray  # (T, 10), normalized units


VERBS = ("push", "pull", "slide")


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
    raise FileNotFoundError(f"{root} is not a NAO dataset in the PRAE layout: no behavior_train/ in it or in {root / 'target'}")


def behaviors(root: str | os.PathLike[str] | None = None) -> list[Recording]:
    """Every behavior recording, ordered by split, session and pattern."""
    base = find_root(root)
    out = []
    for split in SPLITS:
        folder = base / f"behavior_{split}"
        if not folder.is_dir():
            raise FileNotFoundError(f"{folder} is missing: the PRAE layout has {' and '.join(f'behavior_{s}/' for s in SPLITS)}")
        for session_dir in sorted(p for p in folder.iterdir() if p.is_dir()):
            for f in sorted(session_dir.glob("target*.txt")):
                out.append(Recording(split, session_dir.name, _pattern(f), _read(f)))
    if not out:
        raise FileNotFoundError(f"no behavior files under {base}")
    return out


def _pattern(path: Path) -> int:
    """The action pattern of ``target%06d.txt``."""
    digits = path.stem[len("target"):]
    if not digits.isdigit() or not 0 <= int(digits) < 72:
        raise ValueError(f"{path}: not a recording's name: target<pattern>.txt with pattern 0..71 (e.g. target000005.txt)")
    return int(digits)


def _read(path: Path) -> np.ndarray:
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # numpy's note on an empty file: reported below
            joints = np.loadtxt(path, ndmin=2)
    except ValueError as e:
        raise ValueError(f"{path}: not a numeric matrix ({e})") from None
    if joints.shape[0] == 0 or joints.shape[1] != N_JOINTS:
        raise ValueError(f"{path}: must be a T x {N_JOINTS} matrix of joint angles with T >= 1, got {joints.shape[0]} x {joints.shape[1]}")
    if not np.isfinite(joints).all():
        raise ValueError(f"{path}: contains NaN or inf")
    return joints
