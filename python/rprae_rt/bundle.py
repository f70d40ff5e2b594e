"""A model bundle on disk: a folder of ONNX graphs, an embeddings table and `manifest.json`.

The manifest says everything needed to run the model: its format version,
every file with its sha256, the opset, the vocabulary (words with vectors in
``embeddings.npy``, and the 41 output tokens), the command length, the
scenes, the initial posture, how it was trained and how it scored. `read`
checks all of it before anything runs.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

FORMAT_VERSION = 1
GRAPHS = ("retrofit.onnx", "description_encoder.onnx", "action_decoder.onnx", "action_encoder.onnx", "description_decoder.onnx")
REQUIRED = ("format_version", "files", "words", "bos_eos", "tokens", "bos_eos_token", "trained_words", "groups", "colors", "words_per_command", "max_steps", "stop_threshold", "scenes", "initial_posture")


@dataclass(frozen=True)
class Bundle:
    path: Path
    manifest: dict[str, Any]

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
    try:
        manifest = json.loads(manifest_path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ValueError(f"{manifest_path}: not valid JSON ({e})") from None
    if not isinstance(manifest, dict) or manifest.get("format_version") != FORMAT_VERSION:
        version = manifest.get("format_version") if isinstance(manifest, dict) else None
        raise ValueError(f"{manifest_path}: unknown bundle format version {version!r}; this rprae_rt reads version {FORMAT_VERSION}")
    missing = [k for k in REQUIRED if k not in manifest]
    if missing:
        raise ValueError(f"{manifest_path}: missing {', '.join(missing)}")
    for name in (*GRAPHS, "embeddings.npy"):
        if name not in manifest["files"]:
            raise ValueError(f"{manifest_path}: lists no {name}")
    for name, digest in manifest["files"].items():
        f = root / name
        if not f.is_file():
            raise FileNotFoundError(f"bundle file missing: {f}")
        if sha256(f) != digest:
            raise ValueError(f"{f}: sha256 does not match the manifest (the file is corrupt or was changed)")
    return Bundle(root, manifest)
