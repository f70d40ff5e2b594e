"""Model and training settings as small dataclasses, with named presets.

`paper` is the rPRAE paper's setting; `cpu` (the default) is sized to train
one fold in 15 minutes or less on a 2-core CPU machine; `cpu-noise` is `cpu`
with noise on the adverbs' retrofit input (not the paper's).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace
from typing import Any, Literal

from rprae_train.synonyms import PARTS_OF_SPEECH

Model = Literal["rprae", "prae"]
# "alternate": the paper's Algorithm 1; "joint": retrofit and autoencoders on every
# iteration (the ablation); PRAE has no retrofit layer and always updates the autoencoders.
Schedule = Literal["alternate", "joint"]


@dataclass(frozen=True)
class ModelConfig:
    """The network: sizes of every part (units and latent as in the paper's Section IV)."""

    embed_dim: int = 50  # set from the embeddings
    retrofit: bool = True  # False: PRAE
    retrofit_hidden: tuple[int, int] = (400, 400)
    units: int = 500  # LSTM units of each encoder and decoder
    z_dim: int = 500
    n_tokens: int = 41  # 40 words + BOS/EOS
    n_joints: int = 10
    n_image: int = 10
    max_steps: int = 50  # generation stops here at the latest
    stop_threshold: float = 0.5
    margin: float = 1.0  # of the binding loss

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> ModelConfig:
        d = dict(d)
        d["retrofit_hidden"] = tuple(d["retrofit_hidden"])
        return cls(**d)


@dataclass(frozen=True)
class TrainConfig:
    """How to train: Algorithm 1's schedule, optimizer, batch and length."""

    iterations: int = 17_300
    batch: int = 120
    lr: float = 1e-3
    n_ini: int = 1  # Algorithm 1: autoencoders only for the first n_ini iterations
    n_ch: int = 100  # then switch between retrofit and autoencoders every n_ch iterations
    schedule: Schedule = "alternate"
    # Noise on the retrofit layer's input, a fraction of each word's distance to the nearest other
    # group (rprae_train.noise); 0 is the paper.
    retrofit_noise: float = 0.0
    retrofit_noise_on: tuple[str, ...] = ("verb", "adjective", "adverb")  # the parts of speech that get it
    checkpoint_every: int = 500
    threads: int = 1  # torch threads; folds run as parallel processes instead

    def __post_init__(self) -> None:
        if not 0.0 <= self.retrofit_noise < float("inf"):
            raise ValueError(f"retrofit_noise must be a finite number >= 0, got {self.retrofit_noise!r}")
        unknown = [p for p in self.retrofit_noise_on if p not in PARTS_OF_SPEECH]
        if unknown or not self.retrofit_noise_on:
            raise ValueError(f"retrofit_noise_on must name parts of speech among {', '.join(PARTS_OF_SPEECH)}, got {self.retrofit_noise_on!r}")

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> TrainConfig:
        d = dict(d)
        if "retrofit_noise_on" in d:
            d["retrofit_noise_on"] = tuple(d["retrofit_noise_on"])
        return cls(**d)


@dataclass(frozen=True)
class Preset:
    name: str
    model: ModelConfig = field(default_factory=ModelConfig)
    train: TrainConfig = field(default_factory=TrainConfig)


PRESETS: dict[str, Preset] = {
    # Section IV of the paper: 500 units, z = 500, 100 epochs of 173 batches of 120.
    "paper": Preset("paper"),
    "cpu": Preset("cpu", ModelConfig(units=100, z_dim=100), TrainConfig(iterations=6000)),
    # cpu with noise on the adverbs' input to the retrofit layer (rprae_train.noise): not the paper's;
    # measured in docs/reproduction/cpu-noise/.
    "cpu-noise": Preset("cpu-noise", ModelConfig(units=100, z_dim=100), TrainConfig(iterations=6000, retrofit_noise=0.5, retrofit_noise_on=("adverb",))),
    # For tests: seconds, not minutes.
    "tiny": Preset("tiny", ModelConfig(units=16, z_dim=16, retrofit_hidden=(32, 32)), TrainConfig(iterations=20, batch=16, n_ch=5, checkpoint_every=5)),
}
DEFAULT_PRESET = "cpu"


def preset(name: str, *, model: Model = "rprae", embed_dim: int | None = None, **train_overrides: Any) -> Preset:
    """A named preset for rPRAE or PRAE, with the embeddings' dimension and any TrainConfig field overridden."""
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}; choose from {', '.join(PRESETS)}")
    if model not in ("rprae", "prae"):
        raise ValueError(f"model must be 'rprae' or 'prae', got {model!r}")
    p = PRESETS[name]
    m = replace(p.model, retrofit=model == "rprae")
    if embed_dim is not None:
        m = replace(m, embed_dim=embed_dim)
    # PRAE has no retrofit layer to add noise to: it trains as under the preset without it.
    t = p.train if m.retrofit else replace(p.train, retrofit_noise=0.0, retrofit_noise_on=TrainConfig().retrofit_noise_on)
    return Preset(p.name, m, replace(t, **train_overrides))
