"""Properties of DTW for generated inputs (hypothesis); the Rust suite checks the same with proptest."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from rprae_rt import dtw

from conftest import reference_dtw

CASES = 500
DIM = st.integers(1, 4)
values = st.floats(-100, 100, allow_nan=False, allow_infinity=False, width=64)
locals_ = st.sampled_from(["euclidean", "sqeuclidean"])


@st.composite
def pair(draw):
    d = draw(DIM)
    x = draw(arrays(np.float64, (draw(st.integers(1, 12)), d), elements=values))
    y = draw(arrays(np.float64, (draw(st.integers(1, 12)), d), elements=values))
    return x, y


def close(a: float, b: float, rel: float = 1e-9) -> bool:
    return (np.isinf(a) and np.isinf(b)) or abs(a - b) <= rel * max(abs(b), 1e-9)


@settings(max_examples=CASES, deadline=None)
@given(pair(), locals_)
def test_self_distance_is_zero(p, local):
    assert dtw.distance(p[0], p[0], local=local) == 0.0


@settings(max_examples=CASES, deadline=None)
@given(pair(), locals_, st.one_of(st.none(), st.integers(0, 12)))
def test_symmetric_non_negative_and_equal_to_the_reference(p, local, window):
    x, y = p
    a = dtw.distance(x, y, local=local, window=window)
    assert a >= 0.0
    assert close(a, dtw.distance(y, x, local=local, window=window), 1e-12)
    assert close(a, reference_dtw(x, y, local, window))


@settings(max_examples=CASES, deadline=None)
@given(pair(), locals_)
def test_unbounded_window_equals_no_window(p, local):
    x, y = p
    assert dtw.distance(x, y, local=local, window=max(len(x), len(y))) == dtw.distance(x, y, local=local)


@settings(max_examples=CASES, deadline=None)
@given(pair(), locals_)
def test_path_cost_sums_to_the_distance(p, local):
    x, y = p
    dist, path = dtw.distance(x, y, local=local, return_path=True)
    costs = np.linalg.norm(x[path[:, 0]] - y[path[:, 1]], axis=1)
    total = costs.sum() if local == "euclidean" else np.sqrt((costs**2).sum())
    assert close(total, dist)


@settings(max_examples=CASES // 5, deadline=None)
@given(st.lists(pair(), min_size=1, max_size=20), locals_, st.one_of(st.none(), st.integers(0, 5)))
def test_batched_forms_equal_single_pairs(ps, local, window):
    d = ps[0][0].shape[1]
    ps = [(x, y) for x, y in ps if x.shape[1] == d]
    xs, ys = [p[0] for p in ps], [p[1] for p in ps]
    want = [dtw.distance(x, y, local=local, window=window) for x, y in ps]
    got = dtw.pairs(xs, ys, local=local, window=window)
    assert all(close(g, w, 1e-12) for g, w in zip(got, want))
    full = dtw.matrix(xs, ys, local=local, window=window)
    assert all(close(full[k, k], w, 1e-12) for k, w in enumerate(want))
