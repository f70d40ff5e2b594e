"""Model and training settings as small dataclasses, with named presets.

`paper` is the rPRAE paper's setting; `cpu-refit-arm` (the default) is the shipped recipe: the paper's model at
a size that trains in about half an hour on one CPU core, with a decoder refit and an arm gate; `cpu` is that
size with Algorithm 1 alone; `tiny` is for tests. Each departure from the paper is said at its field.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any, Literal

Model = Literal["rprae", "prae"]
# "alternate": the paper's Algorithm 1; "joint": retrofit and autoencoders on every
# iteration (the ablation); PRAE has no retrofit layer and always updates the autoencoders.
Schedule = Literal["alternate", "joint"]
# Options of experiments that were not adopted, with the value every kept recipe trained with: a stored config
# that has them loads when they hold that value, and is refused otherwise (docs/reproduction/notebook.md,
# "Retired experiments").
RETIRED_AT = "c67250d"
RETIRED_MODEL = {"retrofit_residual": False}
RETIRED_TRAIN = {
    "retrofit_lr": None,
    "joint_from": None,
    "retrofit_noise": 0.0,
    "retrofit_noise_on": ["verb", "adjective", "adverb"],
    "unpaired": "pattern",
    "refit_noise": 0.0,
    "refit_weight_decay": 0.0,
}
RETIRED_LOSS = {"crossed": 0.0}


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
    # Not the paper's: the action decoder's initial state is a tanh layer of (z, image), a head on it gives each
    # arm's probability and each arm's joints move from the initial posture by it (rprae_train.model.rprae), trained
    # with the `arm` loss. Without it the decoder acts the wrong arm for some test patterns (docs/reproduction/
    # notebook.md, "The arm gate: `cpu-refit-arm`").
    arm_gate: bool = False

    def __post_init__(self) -> None:
        if self.arm_gate and (self.n_joints, self.n_image) != (10, 10):
            raise ValueError(f"arm_gate needs the NAO's 10 joints (5 an arm) and 10 image features, got {self}")

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> ModelConfig:
        d = without_retired(d, RETIRED_MODEL, "model")
        d["retrofit_hidden"] = tuple(d["retrofit_hidden"])
        return cls(**d)


def without_retired(d: dict[str, Any], retired: dict[str, Any], what: str) -> dict[str, Any]:
    """`d` without the retired options, which must hold the value every kept recipe trained with."""
    out = dict(d)
    for name, kept in retired.items():
        if name in out and _plain(out.pop(name)) != _plain(kept):
            raise ValueError(
                f"this {what} config was trained with {name}={d[name]!r}, an experiment this version retired: "
                f"use rprae at commit {RETIRED_AT} to load it"
            )
    return out


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


@dataclass(frozen=True)
class LossWeights:
    """The weight of each term of the training objective (rprae_train.model.losses); the paper weighs its four 1."""

    description: float = 1.0  # cross-entropy of the description decoder
    action: float = 1.0  # mean squared error of the generated joints
    stop: float = 1.0  # end-of-action binary cross-entropy
    binding: float = 1.0  # Eq. 3
    arm: float = 0.0  # cross-entropy of the arm head, ModelConfig.arm_gate (not in the paper)

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if not (isinstance(value, (int, float)) and 0.0 <= value < float("inf")):
                raise ValueError(f"loss weight {name!r} must be a finite number >= 0, got {value!r}")

    @classmethod
    def parse(cls, text: str, base: LossWeights | None = None) -> LossWeights:
        """'stop=0.1,action=2' -> those weights, the others `base`'s (a preset's; default: 1, and arm 0)."""
        names = [f.name for f in fields(cls)]
        values: dict[str, float] = {}
        for item in (p.strip() for p in text.split(",")):
            name, eq, value = item.partition("=")
            if not eq or name.strip() not in names:
                raise ValueError(f"loss weights are TERM=W with TERM among {', '.join(names)}, got {item!r}")
            try:
                values[name.strip()] = float(value)
            except ValueError:
                raise ValueError(f"loss weight {name.strip()!r} must be a number, got {value!r}") from None
        return replace(base or cls(), **values)


@dataclass(frozen=True)
class TrainConfig:
    """How to train: Algorithm 1's schedule, optimizer, batch and length."""

    iterations: int = 17_300
    batch: int = 120
    lr: float = 1e-3
    n_ini: int = 1  # Algorithm 1: autoencoders only for the first n_ini iterations
    n_ch: int = 100  # then switch between retrofit and autoencoders every n_ch iterations
    schedule: Schedule = "alternate"
    loss_weights: LossWeights = field(default_factory=LossWeights)
    # Not the paper's: the end-of-action head reads the decoder's state detached, so that its loss trains only
    # that head: shared, its gradient (~80x the joints') drove the decoder to the mean of all recordings.
    detach_stop: bool = True
    # Not the paper's: the largest global gradient norm of the part an iteration updates (0: no clipping).
    # Unclipped, the LSTMs' occasional gradient spikes undid training after a few thousand iterations.
    grad_clip: float = 1.0
    # Not the paper's: then this many iterations that train a re-initialized action decoder (its initial state,
    # recurrence and heads) alone, on the frozen action encoder's z. Trained jointly, the decoder learns each
    # movement's arm from z while z is still forming and never reads it from the image; a fresh one on the
    # finished z does (docs/reproduction/notebook.md, "A decoder refitted on the finished z"). 0: the paper's.
    decoder_refit: int = 0
    checkpoint_every: int = 500
    threads: int = 1  # torch threads; folds run as parallel processes instead

    def __post_init__(self) -> None:
        for name in ("iterations", "batch", "n_ch", "checkpoint_every", "threads"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be at least 1, got {getattr(self, name)}")
        if self.decoder_refit < 0:
            raise ValueError(f"decoder_refit must be 0 (none) or more iterations, got {self.decoder_refit}")
        if not 0.0 <= self.grad_clip < float("inf"):
            raise ValueError(f"grad_clip must be a finite number >= 0 (0: off), got {self.grad_clip!r}")

    @property
    def total_iterations(self) -> int:
        """Algorithm 1's iterations and the decoder refit's."""
        return self.iterations + self.decoder_refit

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> TrainConfig:
        d = without_retired(d, RETIRED_TRAIN, "training")
        if "loss_weights" in d:
            d["loss_weights"] = LossWeights(**without_retired(d["loss_weights"], RETIRED_LOSS, "loss weights"))
        # A config written before these fields existed was trained with the stop loss shared and without clipping.
        d.setdefault("detach_stop", False)
        d.setdefault("grad_clip", 0.0)
        return cls(**d)


@dataclass(frozen=True)
class Preset:
    name: str
    model: ModelConfig = field(default_factory=ModelConfig)
    train: TrainConfig = field(default_factory=TrainConfig)

    def __post_init__(self) -> None:
        if self.train.loss_weights.arm and not self.model.arm_gate:
            raise ValueError(
                f"preset {self.name!r}: loss weight 'arm' is {self.train.loss_weights.arm} but the model has no "
                "arm head (ModelConfig.arm_gate is off)"
            )


PRESETS: dict[str, Preset] = {
    # Section IV of the paper: 500 units, z = 500, 100 epochs of 173 batches of 120.
    "paper": Preset("paper"),
    # The paper's model and Algorithm 1 at a CPU's size: 12,000 iterations are 6,000 autoencoder updates, about
    # what the action decoder needs to reproduce the recordings (docs/reproduction/notebook.md).
    "cpu": Preset("cpu", ModelConfig(units=100, z_dim=100), TrainConfig(iterations=12_000)),
    # The shipped recipe: cpu, then a decoder refit of 6,000 iterations, with the arm gate and its loss.
    "cpu-refit-arm": Preset(
        "cpu-refit-arm",
        ModelConfig(units=100, z_dim=100, arm_gate=True),
        TrainConfig(iterations=12_000, decoder_refit=6_000, loss_weights=LossWeights(arm=1.0)),
    ),
    # For tests: seconds, not minutes.
    "tiny": Preset(
        "tiny",
        ModelConfig(units=16, z_dim=16, retrofit_hidden=(32, 32)),
        TrainConfig(iterations=20, batch=16, n_ch=5, checkpoint_every=5),
    ),
}
# The shipped recipe: what the default bundle and its report were trained with.
DEFAULT_PRESET = "cpu-refit-arm"


def preset(name: str, *, model: Model = "rprae", embed_dim: int | None = None, **train_overrides: Any) -> Preset:
    """A named preset for rPRAE or PRAE, with the embeddings' dimension and any TrainConfig field overridden."""
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}; choose from {', '.join(PRESETS)}")
    if model not in ("rprae", "prae"):
        raise ValueError(f"model must be 'rprae' or 'prae', got {model!r}")
    p = PRESETS[name]
    # PRAE has no retrofit layer to schedule: it trains as under the alternate schedule, so that its runs of
    # presets that differ only there are one recipe (rprae_train.reproduction.runs.same_recipe).
    m = replace(p.model, retrofit=model == "rprae")
    if embed_dim is not None:
        m = replace(m, embed_dim=embed_dim)
    t = p.train if m.retrofit else replace(p.train, schedule="alternate", n_ini=TrainConfig().n_ini)
    return Preset(p.name, m, replace(t, **train_overrides))
