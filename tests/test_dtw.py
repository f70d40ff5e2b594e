"""rprae_rt.dtw: the definitions, the API, and bad input."""

from __future__ import annotations

import os
import signal
import threading
import time

import numpy as np
import pytest

from rprae_rt import dtw

from conftest import reference_dtw

rng = np.random.default_rng(0)
SIGINT_AT_START = signal.getsignal(signal.SIGINT)  # ignored where a shell started the tests as a background job


def walk(n: int, d: int = 3) -> np.ndarray:
    return rng.normal(size=(n, d)).cumsum(axis=0)


class TestDefinition:
    def test_hand_computed_symmetric1(self):
        x = np.array([[0.0], [1.0], [2.0]])
        y = np.array([[0.0], [2.0]])
        # costs |x_i - y_j|: [[0,2],[1,1],[2,0]]; best path (0,0),(1,0)or(1,1),(2,1): 0 + 1 + 0
        assert dtw.distance(x, y) == 1.0
        assert dtw.distance(x, y, local="sqeuclidean") == 1.0

    def test_euclidean_adds_distances_sqeuclidean_takes_one_root(self):
        x = np.array([[0.0, 0.0], [3.0, 4.0]])
        y = np.array([[0.0, 0.0], [0.0, 0.0]])
        # cells (0,0)=0, then the path must reach (1,1): cost 5 (or 25 squared)
        assert dtw.distance(x, y) == 5.0
        assert dtw.distance(x, y, local="sqeuclidean") == 5.0
        x3 = np.array([[3.0, 4.0], [3.0, 4.0]])
        assert dtw.distance(x3, y) == 10.0
        assert dtw.distance(x3, y, local="sqeuclidean") == pytest.approx(np.sqrt(50.0), rel=1e-15)

    @pytest.mark.parametrize("local", ["euclidean", "sqeuclidean"])
    @pytest.mark.parametrize("window", [None, 0, 1, 4])
    def test_matches_reference_on_random_walks(self, local, window):
        for _ in range(20):
            x, y = walk(rng.integers(1, 15)), walk(rng.integers(1, 15))
            want = reference_dtw(x, y, local, window)
            got = dtw.distance(x, y, local=local, window=window)
            assert got == pytest.approx(want, rel=1e-12) if np.isfinite(want) else got == np.inf

    def test_window_too_narrow_for_the_lengths_is_inf(self):
        x, y = walk(10), walk(4)
        assert dtw.distance(x, y, window=5) == np.inf
        assert np.isfinite(dtw.distance(x, y, window=6))
        dist, path = dtw.distance(x, y, window=5, return_path=True)
        assert dist == np.inf and path.shape == (0, 2)

    def test_window_zero_is_the_euclidean_sum_for_equal_lengths(self):
        x, y = walk(8), walk(8)
        assert dtw.distance(x, y, window=0) == pytest.approx(np.linalg.norm(x - y, axis=1).sum(), rel=1e-12)


class TestPath:
    def test_path_is_monotone_from_start_to_end_and_sums_to_the_distance(self):
        x, y = walk(12), walk(9)
        for local in ("euclidean", "sqeuclidean"):
            dist, path = dtw.distance(x, y, local=local, return_path=True)
            assert path.dtype == np.int64 and path.shape[1] == 2
            assert tuple(path[0]) == (0, 0) and tuple(path[-1]) == (11, 8)
            steps = np.diff(path, axis=0)
            assert {tuple(s) for s in steps} <= {(1, 0), (0, 1), (1, 1)}
            costs = np.linalg.norm(x[path[:, 0]] - y[path[:, 1]], axis=1)
            total = costs.sum() if local == "euclidean" else np.sqrt((costs**2).sum())
            assert total == pytest.approx(dist, rel=1e-12)
            assert dist == dtw.distance(x, y, local=local)


class TestDtypes:
    def test_float32_computes_in_float32_and_returns_float64(self):
        x, y = walk(20).astype(np.float32), walk(25).astype(np.float32)
        got = dtw.pairs([x], [y])
        assert got.dtype == np.float64
        assert got[0] == pytest.approx(reference_dtw(x, y), rel=1e-5)

    def test_integers_are_cast_to_float64(self):
        x = np.array([[0], [1], [2]], dtype=np.int32)
        y = np.array([[0], [2]], dtype=np.int64)
        assert dtw.distance(x, y) == 1.0
        assert dtw.matrix([x, y])[0, 1] == 1.0

    def test_mixed_float32_and_float64_compute_in_float64(self):
        x, y = walk(9), walk(7)
        exact = dtw.distance(x, y)
        assert dtw.distance(x.astype(np.float32).astype(np.float64), y) == dtw.distance(x.astype(np.float32), y)
        assert dtw.pairs([x], [y.astype(np.float32)])[0] == pytest.approx(exact, rel=1e-6)

    def test_non_contiguous_arrays_give_the_same_result(self):
        big = walk(40, 6)
        x, y = big[::2, ::2], big[1::3, 1::2]
        assert not x.flags.c_contiguous
        want = dtw.distance(np.ascontiguousarray(x), np.ascontiguousarray(y))
        assert dtw.distance(x, y) == want
        assert dtw.pairs([x], [y])[0] == pytest.approx(want, rel=1e-12)
        assert dtw.matrix([x, y])[0, 1] == pytest.approx(want, rel=1e-12)
        assert dtw.distance(np.asfortranarray(x), y) == want


class TestBatched:
    def test_pairs_and_matrix_agree_with_distance(self):
        xs = [walk(n) for n in rng.integers(1, 30, size=37)]
        ys = [walk(n) for n in rng.integers(1, 30, size=37)]
        for local in ("euclidean", "sqeuclidean"):
            for window in (None, 3):
                want = [dtw.distance(x, y, local=local, window=window) for x, y in zip(xs, ys)]
                np.testing.assert_allclose(dtw.pairs(xs, ys, local=local, window=window), want, rtol=1e-12)
                full = dtw.matrix(xs, ys, local=local, window=window)
                assert full.shape == (37, 37)
                assert full[5, 9] == pytest.approx(dtw.distance(xs[5], ys[9], local=local, window=window), rel=1e-12)
                np.testing.assert_allclose(np.diag(full), want, rtol=1e-12)

    def test_symmetric_matrix_is_symmetric_with_zero_diagonal(self):
        xs = [walk(n) for n in rng.integers(2, 20, size=29)]
        m = dtw.matrix(xs)
        assert m.shape == (29, 29)
        np.testing.assert_array_equal(m, m.T)
        np.testing.assert_array_equal(np.diag(m), 0.0)
        np.testing.assert_allclose(m, dtw.matrix(xs, xs), rtol=1e-12)

    def test_three_d_array_is_a_list_of_trajectories(self):
        stack = rng.normal(size=(5, 7, 2))
        np.testing.assert_array_equal(dtw.matrix(stack), dtw.matrix(list(stack)))

    def test_empty_lists(self):
        assert dtw.pairs([], []).shape == (0,)
        assert dtw.matrix([]).shape == (0, 0)
        assert dtw.matrix([], [walk(3)]).shape == (0, 1)

    def test_batched_forms_release_the_gil(self):
        xs = [walk(60, 10) for _ in range(300)]
        result = {}

        def work():
            start = time.perf_counter()
            result["m"] = dtw.matrix(xs)
            result["seconds"] = time.perf_counter() - start

        beats = []
        t = threading.Thread(target=work)
        t.start()
        while t.is_alive():
            beats.append(time.perf_counter())
            time.sleep(0.001)
        t.join()
        gaps = np.diff(beats) if len(beats) > 1 else np.array([result["seconds"]])
        assert result["seconds"] > 0.05, "too small to tell"
        assert gaps.max() < 0.5 * result["seconds"], "the main thread stalled: the GIL was held"


class TestBadInput:
    @pytest.mark.parametrize(
        "x, message",
        [
            (np.zeros((0, 3)), "x is empty"),
            (np.zeros((3, 0)), "x has no columns"),
            (np.zeros(3), r"x must be a 2-D \(T, d\) array, got shape \(3,\)"),
            (np.zeros((2, 2, 2)), "x must be a 2-D"),
            (np.array([[0.0, np.nan, 0.0]]), "x has NaN at row 0, column 1"),
            (np.array([[0.0, 0.0, 0.0], [0.0, 0.0, np.inf]]), "x has inf at row 1, column 2"),
        ],
    )
    def test_bad_trajectory_names_the_argument(self, x, message):
        with pytest.raises(ValueError, match=message):
            dtw.distance(x, np.zeros((2, 3)))

    def test_dimension_mismatch(self):
        with pytest.raises(ValueError, match="y has 4 columns but x has 3"):
            dtw.distance(np.zeros((2, 3)), np.zeros((2, 4)))
        with pytest.raises(ValueError, match=r"ys\[1\] has 4 columns but xs\[0\] has 3"):
            dtw.pairs([np.zeros((2, 3))] * 2, [np.zeros((2, 3)), np.zeros((2, 4))])

    def test_bad_element_of_a_list_is_named(self):
        xs = [walk(3), walk(3), np.array([[1.0, 2.0, np.nan]])]
        with pytest.raises(ValueError, match=r"xs\[2\] has NaN at row 0, column 2"):
            dtw.matrix(xs)
        with pytest.raises(ValueError, match=r"ys\[0\] is empty"):
            dtw.matrix(xs[:1], [np.zeros((0, 3))])
        with pytest.raises(TypeError, match=r"xs\[1\] must be a numeric"):
            dtw.pairs([walk(3), "abc"], [walk(3), walk(3)])

    def test_pairs_needs_lists_of_the_same_length(self):
        with pytest.raises(ValueError, match="xs has 2 trajectories but ys has 3"):
            dtw.pairs([walk(3)] * 2, [walk(3)] * 3)

    def test_not_numbers(self):
        with pytest.raises(TypeError, match="x must be a numeric"):
            dtw.distance(np.array([["a", "b"]]), np.zeros((1, 2)))
        with pytest.raises(TypeError, match="x must be a numeric"):
            dtw.distance(np.zeros((2, 2), dtype=complex), np.zeros((1, 2)))
        with pytest.raises(TypeError, match="xs must be a sequence"):
            dtw.matrix(5)

    def test_bad_options(self):
        x = walk(3)
        with pytest.raises(ValueError, match="local must be 'euclidean' or 'sqeuclidean', got \"cosine\""):
            dtw.distance(x, x, local="cosine")
        with pytest.raises(TypeError, match="local must be"):
            dtw.pairs([x], [x], local=None)
        with pytest.raises(ValueError, match="window must be >= 0, got -1"):
            dtw.matrix([x], window=-1)
        with pytest.raises(TypeError, match="window must be an int, got float"):
            dtw.distance(x, x, window=2.5)


def test_a_path_too_large_to_allocate_is_a_memory_error_not_a_crash():
    long = np.zeros((200_000, 1))
    with pytest.raises(MemoryError, match="warping path of a 200000 x 200000 pair needs 40000000001 values"):
        dtw.distance(long, long, return_path=True)


def test_a_windowed_path_needs_memory_for_the_band_only():
    long = np.zeros((200_000, 1))  # without the window: 4e10 cells, a MemoryError (above)
    dist, path = dtw.distance(long, long + 1.0, window=3, return_path=True)
    assert dist == 200_000.0
    assert path.shape == (200_000, 2) and (path[:, 0] == path[:, 1]).all()


def test_a_window_longer_than_any_trajectory_is_no_window():
    x, y = walk(20), walk(30)
    for w in (2**62, 2**64, 10**30):
        assert dtw.distance(x, y, window=w) == dtw.distance(x, y)
        assert dtw.matrix([x], [y], window=w)[0, 0] == dtw.distance(x, y)


@pytest.mark.parametrize("dtype, big", [(np.float64, 1e200), (np.float32, 1e30)])
def test_costs_that_overflow_name_the_pair(dtype, big):
    x = np.array([[big, -big]], dtype)
    y = -x
    message = "overflows " + ("f64" if dtype == np.float64 else "f32")
    with pytest.raises(ValueError, match=f"x and y: their DTW cost {message}"):
        dtw.distance(x, y)
    with pytest.raises(ValueError, match=f"x and y: their DTW cost {message}"):
        dtw.distance(x, y, return_path=True)
    with pytest.raises(ValueError, match=rf"xs\[1\] and ys\[1\]: their DTW cost {message}"):
        dtw.pairs([y, x], [y, y])
    with pytest.raises(ValueError, match=rf"xs\[0\] and xs\[1\]: their DTW cost {message}"):
        dtw.matrix([y, x])


def test_ctrl_c_interrupts_a_long_batched_call():
    # As a terminal sends it: to the process, not to one thread (signal.raise_signal targets the calling thread).
    assert signal.getsignal(signal.SIGINT) is SIGINT_AT_START, "an earlier test left a SIGINT handler"
    assert signal.SIGINT not in signal.pthread_sigmask(signal.SIG_BLOCK, []), "an earlier test left SIGINT blocked"
    xs = [walk(2000, 10) for _ in range(64)]  # 8e9 cells: over ten seconds on two cores
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    signal.signal(signal.SIGINT, signal.default_int_handler)  # as Python sets it when SIGINT is not ignored
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            dtw.matrix(xs)
            pytest.fail(f"no KeyboardInterrupt: the matrix finished after {time.perf_counter() - start:.1f} s")
    finally:
        timer.join()
        signal.signal(signal.SIGINT, SIGINT_AT_START)
    assert time.perf_counter() - start < 1.3, "the interrupt waited for the whole matrix"  # 0.35-0.45 s measured
    assert dtw.matrix(xs[:2]).shape == (2, 2), "a call after the interrupt works"
