"""rprae runtime: what a robot runs, with numpy and no torch.

- `rprae_rt.dtw`: dynamic time warping of joint trajectories (native, SIMD).
- `rprae_rt.trajectory`: normalization between robot joint ranges and the
  model's range, resampling, and motion length.
"""

from rprae_rt import dtw, trajectory

__all__ = ["dtw", "trajectory"]
