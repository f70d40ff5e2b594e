"""rprae runtime: what a robot runs, with numpy and onnxruntime and no torch.

- `rprae_rt.act("push red fast")` and `rprae_rt.describe(joints)` on the
  default model shipped with the package (or any bundle: `bundle=PATH`).
- `rprae_rt.load(path)`: an exported model bundle, with `.act(text)` and
  `.describe(joints)`.
- `rprae_rt.dtw`: dynamic time warping of joint trajectories (native, SIMD).
- `rprae_rt.trajectory`: normalization between robot joint ranges and the
  model's range, resampling, and motion length.
"""

from rprae_rt import dtw, trajectory
from rprae_rt.default import DEFAULT_BUNDLE, act, describe
from rprae_rt.model import Action, Model, load
from rprae_rt.reading import Grounding

__all__ = ["DEFAULT_BUNDLE", "Action", "Grounding", "Model", "act", "describe", "dtw", "load", "trajectory"]
