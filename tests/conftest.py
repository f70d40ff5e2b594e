"""Shared fixtures: the real NAO data and a NumPy reference DTW."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from rprae_rt import nao

REPO = Path(__file__).resolve().parents[1]
TRAINING_FIXTURES = {"tiny_bundle", "reproduction"}  # each trains a model: torch


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """A test of the training package, or one that trains a bundle, is marked `train`; the runtime-only check
    (.ci/runtime-only, where torch is absent) runs the others. A test that needs torch another way is marked
    by hand, or fails there."""
    for item in items:
        module = getattr(item, "module", None)
        name = module.__name__ if module is not None else ""
        if name.startswith(("test_train_", "test_export", "test_bench_")) or TRAINING_FIXTURES & set(
            getattr(item, "fixturenames", ())
        ):
            item.add_marker(pytest.mark.train)


def nao_root() -> Path:
    """$RPRAE_DATA, else ../shared/datasets/prae_nao beside the repository; missing data fails, never skips."""
    candidates = [os.environ.get(nao.DATA_ENV), REPO.parent / "shared" / "datasets" / "prae_nao"]
    for c in candidates:
        if c is not None:
            try:
                return nao.find_root(c)
            except FileNotFoundError:
                pass
    pytest.fail(f"NAO dataset not found (tried {candidates}); set {nao.DATA_ENV}")


@pytest.fixture(scope="session")
def nao_data() -> Path:
    return nao_root()


@pytest.fixture(scope="session")
def nao_behaviors(nao_data: Path) -> list[nao.Recording]:
    return nao.load(nao_data)


def reference_dtw(x: np.ndarray, y: np.ndarray, local: str = "euclidean", window: int | None = None) -> float:
    """The definition, cell by cell, in float64."""
    x, y = np.asarray(x, np.float64), np.asarray(y, np.float64)
    sq = ((x[:, None, :] - y[None, :, :]) ** 2).sum(-1)
    cost = sq if local == "sqeuclidean" else np.sqrt(sq)
    n, m = cost.shape
    acc = np.full((n + 1, m + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            if window is None or abs(i - j) <= window:
                acc[i, j] = cost[i - 1, j - 1] + min(acc[i - 1, j - 1], acc[i - 1, j], acc[i, j - 1])
    return float(np.sqrt(acc[n, m]) if local == "sqeuclidean" else acc[n, m])


def _tiny_export(nao_data: Path, root: Path, fold: int) -> tuple[Path, Path]:
    """(checkpoint, bundle folder) in `root`: a tiny rPRAE trained a few iterations on `fold` of the real data,
    exported."""
    from rprae_rt import nao
    from rprae_train import config
    from rprae_train.bundle import export
    from rprae_train.data import embeddings
    from rprae_train.training import checkpoint, train

    emb = embeddings.load()
    sequences = nao.load(nao_data)
    t = train.Trainer(train.Run("rprae", config.preset("tiny", embed_dim=emb.dim), fold, 0, emb), sequences)
    for _ in range(5):
        t.step()
    ckpt = root / "checkpoint.pt"
    checkpoint.save(ckpt, t.state())
    export.export_bundle(ckpt, emb, sequences, root / "bundle", n_frequent=300)
    return ckpt, root / "bundle"


@pytest.fixture(scope="session")
def tiny_bundle(nao_data, tmp_path_factory) -> tuple[Path, Path]:
    """(checkpoint, bundle folder): a tiny rPRAE trained a few iterations on fold 2 of the real data, exported."""
    return _tiny_export(nao_data, tmp_path_factory.mktemp("bundle"), 2)


@pytest.fixture(scope="session")
def tiny_whole_bundle(nao_data, tmp_path_factory) -> tuple[Path, Path]:
    """(checkpoint, bundle folder): the same on every word (fold 0), which holds no word out."""
    return _tiny_export(nao_data, tmp_path_factory.mktemp("whole"), 0)


@pytest.fixture(scope="session")
def reproduction(nao_data, tmp_path_factory) -> Path:
    """The out folder of a tiny reproduction (reproductions.tiny_reproduction) by the process pool, 2 jobs."""
    from reproductions import tiny_reproduction
    from rprae_rt import cli

    out = tmp_path_factory.mktemp("reproduction")
    assert cli.main(tiny_reproduction(nao_data, out, jobs=2)) == 0
    return out
