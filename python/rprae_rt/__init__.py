"""rprae runtime: what a robot runs, with numpy and onnxruntime and no torch.

- `rprae_rt.load(path)`: an exported model bundle, with `.act("push red fast")`
  and `.describe(joints)`.
- `rprae_rt.dtw`: dynamic time warping of joint trajectories (native, SIMD).
- `rprae_rt.trajectory`: normalization between robot joint ranges and the
  model's range, resampling, and motion length.
"""

from rprae_rt import dtw, trajectory
from rprae_rt.model import Action, Grounding, Model, load

__all__ = ["Action", "Grounding", "Model", "dtw", "load", "trajectory"]
