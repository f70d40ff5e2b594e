"""rprae_rt.dtw against the libraries whose definitions it matches, on random data and the real NAO trajectories.

- default (Euclidean, symmetric1) = dtw-python with step_pattern="symmetric1", dist_method="euclidean"
- local="sqeuclidean" = dtaidistance (dtw_ndim) and tslearn (metrics.dtw)
Both also against the NumPy reference in conftest. Relative error <= 1e-9.
"""

from __future__ import annotations

import numpy as np
import pytest

from rprae_rt import dtw

from conftest import reference_dtw

dtw_python = pytest.importorskip("dtw", reason="dtw-python is a test dependency")
from dtaidistance import dtw_ndim  # noqa: E402
from tslearn import metrics as tslearn_metrics  # noqa: E402

REL = 1e-9


def dtw_python_symmetric1(x: np.ndarray, y: np.ndarray) -> float:
    return dtw_python.dtw(x, y, dist_method="euclidean", step_pattern="symmetric1", distance_only=True).distance


def random_pairs(count: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(seed)
    d = 4
    return [
        (rng.normal(size=(rng.integers(2, 40), d)), rng.normal(size=(rng.integers(2, 40), d))) for _ in range(count)
    ]


@pytest.fixture(scope="module")
def nao_sample(nao_behaviors) -> list[tuple[np.ndarray, np.ndarray]]:
    """60 pairs of real trajectories: same pattern other session, other patterns, slow against fast."""
    rng = np.random.default_rng(1)
    joints = [r.joints.astype(np.float64) for r in nao_behaviors]  # the peers compute in float64
    idx = rng.choice(len(joints), size=(60, 2))
    return [(joints[i], joints[j]) for i, j in idx]


def check(pairs, local, *peers):
    xs, ys = [p[0] for p in pairs], [p[1] for p in pairs]
    single = np.array([dtw.distance(x, y, local=local) for x, y in pairs])
    batched = dtw.pairs(xs, ys, local=local)
    for peer in peers:
        want = np.array([peer(x, y) for x, y in pairs])
        np.testing.assert_allclose(single, want, rtol=REL, err_msg=peer.__name__)
        np.testing.assert_allclose(batched, want, rtol=REL, err_msg=peer.__name__)


def test_euclidean_matches_dtw_python_and_reference_on_random_data():
    check(random_pairs(40, 2), "euclidean", dtw_python_symmetric1, reference_dtw)


def test_sqeuclidean_matches_dtaidistance_tslearn_and_reference_on_random_data():
    check(
        random_pairs(40, 3),
        "sqeuclidean",
        dtw_ndim.distance_fast,
        tslearn_metrics.dtw,
        lambda x, y: reference_dtw(x, y, "sqeuclidean"),
    )


@pytest.mark.nao
def test_euclidean_matches_dtw_python_on_nao(nao_sample):
    check(nao_sample, "euclidean", dtw_python_symmetric1, reference_dtw)


@pytest.mark.nao
def test_sqeuclidean_matches_dtaidistance_and_tslearn_on_nao(nao_sample):
    check(nao_sample, "sqeuclidean", dtw_ndim.distance_fast, tslearn_metrics.dtw)


@pytest.mark.nao
def test_nao_matrix_matches_dtaidistance_matrix(nao_behaviors):
    series = [r.joints.astype(np.float64) for r in nao_behaviors[::4]]
    ours = dtw.matrix(series, local="sqeuclidean")
    theirs = dtw_ndim.distance_matrix_fast(series)
    upper = np.triu_indices(len(series), k=1)
    np.testing.assert_allclose(ours[upper], theirs[upper], rtol=REL)


@pytest.mark.nao
def test_nao_float32_is_close_to_float64(nao_behaviors):
    series = [r.joints for r in nao_behaviors[::6]]
    exact = dtw.matrix(series)
    single = dtw.matrix([s.astype(np.float32) for s in series])
    np.testing.assert_allclose(single, exact, rtol=1e-5)


def test_window_w_is_dtaidistance_window_w_plus_1():
    # dtaidistance keeps cells with |i - j| < window; ours keeps |i - j| <= window.
    for x, y in random_pairs(20, 4):
        n = min(len(x), len(y))
        x, y = x[:n], y[:n]
        for w in (0, 1, 3):
            ours = dtw.distance(x, y, local="sqeuclidean", window=w)
            assert ours == pytest.approx(dtw_ndim.distance_fast(x, y, window=w + 1), rel=REL)
            assert ours == pytest.approx(reference_dtw(x, y, "sqeuclidean", w), rel=REL)
