"""A model bundle on disk: a folder of ONNX graphs, an embeddings table and `manifest.json`.

The manifest (rprae_rt.manifest) says everything needed to run the model: its
format version, every file with its sha256, the opset, the vocabulary (words
with vectors in ``embeddings.npy``, and the 41 output tokens), the parts of
speech of a command, the scenes, the initial posture, how it was trained and
how it scored. `read` checks all of it, and the embeddings table, before
anything runs.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rprae_rt import _arrays
from rprae_rt.manifest import FORMAT_VERSION, Manifest, ManifestError

__all__ = ["FORMAT_VERSION", "GRAPHS", "Bundle", "read", "read_manifest", "sha256"]

GRAPHS = (
    "retrofit.onnx",
    "description_encoder.onnx",
    "action_decoder.onnx",
    "action_encoder.onnx",
    "description_decoder.onnx",
)
EMBEDDINGS = "embeddings.npy"


@dataclass(frozen=True)
class Bundle:
    path: Path
    manifest: Manifest
    embeddings: np.ndarray  # (len(words), E) float16 or float32, finite

    def file(self, name: str) -> Path:
        return self.path / name


def sha256(path: Path) -> str:
    """The hex sha256 of a file, read in 1 MiB blocks."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def read(path: str | os.PathLike[str]) -> Bundle:
    """The bundle at `path` (a folder, or its manifest.json), every file checked against its sha256."""
    root = Path(path)
    if root.name == "manifest.json":
        root = root.parent
    manifest_path = root / "manifest.json"
    if not manifest_path.is_file():
        raise FileNotFoundError(f"no bundle at {root}: {manifest_path} is missing")
    manifest = read_manifest(manifest_path)
    for name in (*GRAPHS, EMBEDDINGS):
        if name not in manifest.files:
            raise ValueError(f"{manifest_path}: lists no {name}")
    for name, digest in manifest.files.items():
        f = _inside(root, name)
        if sha256(f) != digest:
            raise ValueError(f"{f}: sha256 does not match the manifest (the file is corrupt or was changed)")
    return Bundle(root, manifest, _embeddings(root / EMBEDDINGS, manifest))


def read_manifest(path: Path) -> Manifest:
    """The manifest.json at `path`, checked field by field (not the files it lists: see `read`)."""
    try:
        parsed = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ValueError(f"{path}: not valid JSON ({e})") from None
    except RecursionError:
        raise ValueError(f"{path}: not a bundle manifest (JSON nested too deeply)") from None
    try:
        return Manifest.from_dict(parsed)
    except ManifestError as e:
        raise ValueError(f"{path}: {e}") from None


def _inside(root: Path, name: str) -> Path:
    """The bundle file `name`, a regular file inside `root` once links are resolved."""
    f = root / name
    if f.is_symlink() or not f.resolve().is_relative_to(root.resolve()):
        raise ValueError(f"{f}: a bundle file must be a regular file inside the bundle folder, not a link")
    if not f.is_file():
        raise FileNotFoundError(f"bundle file missing: {f}")
    return f


def _embeddings(path: Path, m: Manifest) -> np.ndarray:
    try:
        table = np.load(path, allow_pickle=False)
    except (ValueError, OSError) as e:
        raise ValueError(f"{path}: not a numpy array file ({e})") from None
    want = (len(m.words), m.embedding_dim)
    if table.dtype.kind != "f" or table.shape != want:
        raise ValueError(
            f"{path}: must be a float table of shape {want} (words x bos_eos), got {table.dtype} {table.shape}"
        )
    vectors = table if table.dtype in (np.float16, np.float32) else _arrays.float32(table)  # kept compact
    bad = np.flatnonzero(~np.isfinite(vectors).all(axis=1))
    if len(bad):
        raise ValueError(f"{path}: the vector of {m.words[bad[0]]!r} (row {bad[0]}) is not finite")
    return vectors
