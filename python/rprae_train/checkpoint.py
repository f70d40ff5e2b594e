"""Checkpoints: everything evaluation and export need, written atomically, loaded without pickle.

A checkpoint is a dict of tensors and plain values (``torch.load(weights_only=True)``):
format, model kind, preset, fold, seed, model and training configs, the
vocabulary, the embeddings record, the weights (the 41 token vectors among
them), and, for resuming, the optimizers, the batch sampler's state and the
iteration reached.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import torch

from rprae_train.config import ModelConfig
from rprae_train.model import RPRAE
from rprae_train.synonyms import TOKENS

FORMAT = 2  # 2: the end-of-action head reads (h, z)


def save(path: Path, state: dict[str, Any]) -> None:
    """Write `state` to `path` atomically: a crash leaves the old file or the new one, never half of one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    torch.save({"format": FORMAT, **state}, tmp)
    with open(tmp, "rb") as f:
        os.fsync(f.fileno())
    os.replace(tmp, path)


def read(path: str | os.PathLike[str]) -> dict[str, Any]:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"checkpoint not found: {path}")
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as e:  # torch raises several types for a corrupt file
        raise ValueError(f"{path}: not a readable checkpoint ({e})") from None
    if not isinstance(state, dict) or state.get("format") != FORMAT:
        raise ValueError(f"{path}: unknown checkpoint format {state.get('format') if isinstance(state, dict) else type(state).__name__}; this version reads format {FORMAT}")
    if tuple(state["vocabulary"]) != TOKENS:
        raise ValueError(f"{path}: its vocabulary differs from this version's 41 tokens")
    return state


def load_model(path: str | os.PathLike[str]) -> tuple[RPRAE, dict[str, Any]]:
    """The exact model of a checkpoint, in eval mode, and the checkpoint's metadata."""
    state = read(path)
    cfg = ModelConfig.from_dict(state["model_config"])
    weights = state["model_state"]
    model = RPRAE(cfg, weights["token_vectors"])
    model.load_state_dict(weights)
    model.eval()
    return model, {k: v for k, v in state.items() if k not in ("model_state", "optimizers")}
