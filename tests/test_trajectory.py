"""rprae_rt.trajectory: normalization, resampling, motion length."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from rprae_rt import trajectory

LO = np.array([-2.0, -1.0, 0.0])
HI = np.array([2.0, 1.0, 1.5])


class TestNormalize:
    def test_maps_each_joint_range_onto_the_model_range(self):
        traj = np.stack([LO, HI, (LO + HI) / 2])
        out = trajectory.normalize(traj, LO, HI)
        np.testing.assert_allclose(out, [[-0.8] * 3, [0.8] * 3, [0.0] * 3], atol=1e-15)

    def test_custom_range_and_no_clipping(self):
        out = trajectory.normalize(np.array([[3.0, 0.0, 0.0]]), LO, HI, out=(0.0, 1.0))
        assert out[0, 0] == pytest.approx(1.25)

    @settings(max_examples=300, deadline=None)
    @given(arrays(np.float64, st.tuples(st.integers(1, 20), st.just(3)), elements=st.floats(-5, 5)))
    def test_denormalize_inverts_normalize(self, traj):
        back = trajectory.denormalize(trajectory.normalize(traj, LO, HI), LO, HI)
        np.testing.assert_allclose(back, traj, rtol=1e-12, atol=1e-12)

    def test_float32_in_float32_out(self):
        out = trajectory.normalize(np.zeros((2, 3), np.float32), LO, HI)
        assert out.dtype == np.float32

    @pytest.mark.parametrize(
        "lo, hi, out, message",
        [
            (LO[:2], HI, (-0.8, 0.8), "lo: has 2 values but traj has 3 columns"),
            (LO, np.array([2.0, -1.0, 1.5]), (-0.8, 0.8), "hi: joint 1 has hi -1 <= lo -1"),
            (LO, HI, (0.8, -0.8), r"out: \(0.8, -0.8\) must be finite with out\[0\] < out\[1\]"),
            (np.array([np.nan, 0, 0]), HI, (-0.8, 0.8), "lo: value NaN at joint 0 is not finite"),
            (LO, HI, (0.0, 1.0, 2.0), "out must be"),
            (LO.reshape(3, 1), HI, (-0.8, 0.8), "lo must be 1-D"),
        ],
    )
    def test_bad_ranges_are_named(self, lo, hi, out, message):
        with pytest.raises(ValueError, match=message):
            trajectory.normalize(np.zeros((2, 3)), lo, hi, out)

    def test_bad_trajectory_is_named(self):
        with pytest.raises(ValueError, match="traj has NaN at row 1, column 0"):
            trajectory.normalize(np.array([[0.0, 0, 0], [np.nan, 0, 0]]), LO, HI)
        with pytest.raises(ValueError, match="traj is empty"):
            trajectory.denormalize(np.zeros((0, 3)), LO, HI)


class TestResample:
    def test_linear_and_keeps_the_ends(self):
        traj = np.array([[0.0, 10.0], [1.0, 20.0], [2.0, 30.0]])
        out = trajectory.resample(traj, 5)
        np.testing.assert_allclose(out, [[0, 10], [0.5, 15], [1, 20], [1.5, 25], [2, 30]])

    @settings(max_examples=200, deadline=None)
    @given(
        arrays(np.float64, st.tuples(st.integers(1, 30), st.integers(1, 4)), elements=st.floats(-5, 5)),
        st.integers(1, 60),
    )
    def test_matches_numpy_interp(self, traj, length):
        out = trajectory.resample(traj, length)
        grid = np.linspace(0, len(traj) - 1, length)
        want = np.stack([np.interp(grid, np.arange(len(traj)), traj[:, k]) for k in range(traj.shape[1])], axis=1)
        np.testing.assert_allclose(out, want, rtol=1e-12, atol=1e-12)

    def test_same_length_is_identity(self):
        traj = np.random.default_rng(0).normal(size=(7, 3))
        np.testing.assert_array_equal(trajectory.resample(traj, 7), traj)

    def test_bad_length(self):
        with pytest.raises(ValueError, match="length must be >= 1, got 0"):
            trajectory.resample(np.zeros((3, 2)), 0)
        with pytest.raises(TypeError, match="length must be an int"):
            trajectory.resample(np.zeros((3, 2)), 2.0)

    @pytest.mark.parametrize("length", [10**12, 2**62, 2**64, 10**30])
    def test_more_rows_than_memory_holds_is_a_memory_error_not_an_abort(self, length):
        with pytest.raises(
            MemoryError, match=f"traj resampled to {length} rows needs .* more memory than can be allocated"
        ):
            trajectory.resample(np.zeros((3, 10)), length)


class TestMotionSteps:
    def test_counts_rows_up_to_the_last_move(self):
        traj = np.zeros((10, 2))
        traj[:6, 0] = np.arange(6) * 0.1
        traj[6:, 0] = 0.5
        assert trajectory.motion_steps(traj, 0.01) == 6
        assert trajectory.motion_steps(traj, 0.2) == 1

    def test_still_trajectory_has_one_step(self):
        assert trajectory.motion_steps(np.ones((5, 3)), 0.0) == 1
        assert trajectory.motion_steps(np.ones((1, 3)), 0.0) == 1

    def test_bad_tol(self):
        with pytest.raises(ValueError, match="tol: must be finite and >= 0, got -1"):
            trajectory.motion_steps(np.zeros((3, 2)), -1)
        with pytest.raises(TypeError, match="tol must be a number"):
            trajectory.motion_steps(np.zeros((3, 2)), "0.1")

    @pytest.mark.nao
    def test_nao_recordings_separate_fast_from_slowly_at_30_rows(self, nao_behaviors):
        for r in nao_behaviors:
            fast = r.pattern >= 36
            assert (len(r.joints) <= 30) == fast, (r.session, r.pattern, len(r.joints))
            assert trajectory.motion_steps(r.joints, 0.0) <= len(r.joints)
