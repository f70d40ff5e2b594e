"""The training objective: description cross-entropy, joint MSE, end-of-action BCE, and the binding loss (Eq. 3);
with the arm gate, the arm head's cross-entropy (`arm`)."""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F
from torch.profiler import record_function

from rprae_rt import nao
from rprae_train.config import LossWeights
from rprae_train.model.rprae import ARMS, BOS_EOS_ID, RPRAE

# action pattern 0..71 -> its moving arm's index into ARMS
_ARM_ID = torch.tensor([ARMS.index(nao.movement(p)[1]) for p in range(72)])


@dataclass
class Batch:
    """B pairs: joints (B, T, 10) zero-padded, lengths (B,), image (B, 10), words (B, 3) token ids, pattern (B,)."""

    joints: torch.Tensor
    lengths: torch.Tensor
    image: torch.Tensor
    words: torch.Tensor
    pattern: torch.Tensor


def binding(z_act: torch.Tensor, z_dsc: torch.Tensor, same: torch.Tensor, margin: float) -> torch.Tensor:
    """Eq. 3, averaged: each pair closer than every unpaired combination by `margin`, plus the pairs' distance.

    z_act, z_dsc (B, Z); `same` (B, B) marks combinations that are not unpaired
    (`same_combinations`; the diagonal among them).
    """
    dist = torch.cdist(z_act, z_dsc)  # (B, B): action i against description j
    paired = dist.diagonal()
    unpaired = ~same
    n = unpaired.sum().clamp(min=1)
    by_description = F.relu(paired[None, :] - dist + margin)[unpaired].sum() / n
    by_action = F.relu(paired[:, None] - dist + margin)[unpaired].sum() / n
    return by_description + by_action + paired.mean()


def same_combinations(batch: Batch) -> torch.Tensor:
    """(B, B) bool: the combinations of action i and description j that Eq. 3 does not treat as unpaired, those
    of one action pattern (not the paper's: its code has one description per pattern, so they never occur)."""
    return batch.pattern[:, None] == batch.pattern[None, :]


def joint_mse(joints: torch.Tensor, batch: Batch) -> torch.Tensor:
    """The MSE of decoded joints (B, T, 10) over the rows after the first that the recordings have."""
    t = torch.arange(joints.shape[1], device=joints.device)[None, :]
    rows = (t >= 1) & (t < batch.lengths[:, None])
    return ((joints - batch.joints) ** 2)[rows].mean()


def decoding(
    model: RPRAE, z: torch.Tensor, batch: Batch, detach_stop: bool = True, z_dsc: torch.Tensor | None = None
) -> dict[str, torch.Tensor]:
    """'action', the joint MSE, and 'stop', the end-of-action BCE, of the batch's actions decoded from z (B, Z);
    with the arm gate also 'arm', the arm head's cross-entropy against each pattern's moving arm, from z and
    (averaged with it) from the descriptions' `z_dsc` (B, Z), read detached."""
    steps = batch.joints.shape[1]
    joints, stop_logits = model.action.decode(z, batch.joints[:, 0], batch.image, steps, detach_stop)
    t = torch.arange(1, steps, device=joints.device)[None, :]
    out = {
        "action": joint_mse(joints, batch),
        "stop": F.binary_cross_entropy_with_logits(stop_logits[:, 1:], (t >= batch.lengths[:, None] - 1).float()),
    }
    if model.cfg.arm_gate:
        out["arm"] = arm_loss(model, [z] if z_dsc is None else [z, z_dsc.detach()], batch)
    return out


def arm_loss(model: RPRAE, zs: list[torch.Tensor], batch: Batch) -> torch.Tensor:
    """The arm head's cross-entropy against each pattern's moving arm, averaged over the latents `zs` (each (B, Z)).

    From the action's z alone the head may learn the arm from z, which the action encoder gets from the joints;
    a description's z does not hold it ("push red" is one description on either side), so from that z the head
    must read the colour's side from the image, which is what acting a description needs."""
    arm = _ARM_ID.to(batch.pattern.device)[batch.pattern]
    return torch.stack([F.cross_entropy(model.action.arm_logits(z, batch.image), arm) for z in zs]).mean()


def compute(
    model: RPRAE,
    batch: Batch,
    *,
    action: bool = True,
    weights: LossWeights = LossWeights(),
    detach_stop: bool = True,
    z_act: torch.Tensor | None = None,
) -> dict[str, torch.Tensor]:
    """The losses of one batch, unweighted; 'total' is their sum by `weights`. Profiler labels name the parts.

        With ``action=False`` (an iteration that updates only the retrofit layer)
        the action branch is not decoded and z_act is a constant: neither the
        joint nor the stop loss reaches the retrofit layer, so its gradient is the
        same, and an iteration costs about half. `detach_stop` goes to `ActionRAE.decode`. With ``action=False``
    the batch's z_act (B, Z) may be given, as the action encoder gives it (the trainer keeps it while the encoder
    is frozen).
    """
    if action and z_act is not None:
        raise ValueError("z_act is given only where the action branch is not trained (action=False)")
    with record_function("description forward"):
        table = model.token_table()
        z_dsc = model.encode_description(batch.words, table)
        targets = torch.cat([batch.words, torch.full_like(batch.words[:, :1], BOS_EOS_ID)], dim=1)
        logits = model.description.decode(z_dsc, table, targets=targets)
        out = {"description": F.cross_entropy(logits.reshape(-1, logits.shape[-1]), targets.reshape(-1))}

    with record_function("action forward"), torch.set_grad_enabled(action and torch.is_grad_enabled()):
        if z_act is None:
            z_act = model.action.encode(batch.joints, batch.image, batch.lengths)
        if action:
            out.update(decoding(model, z_act, batch, detach_stop, z_dsc))

    with record_function("binding forward"):
        out["binding"] = binding(z_act, z_dsc, same_combinations(batch), model.cfg.margin)
    out["total"] = total(out, weights)
    return out


def total(terms: dict[str, torch.Tensor], weights: LossWeights) -> torch.Tensor:
    """The terms' sum by `weights` (each key a LossWeights field)."""
    return sum((getattr(weights, k) * v for k, v in terms.items()), torch.zeros(()))
