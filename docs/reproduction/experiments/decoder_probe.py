"""Train a fresh action decoder alone on a trained model's description z and the initial image: which arm on test?

    python docs/reproduction/experiments/decoder_probe.py --data ../shared/datasets/prae_nao CHECKPOINT \
        [--units 100] [--iterations 3000] [--every N] [--z-every-step] [--from description|action]
        [--grad-clip G] [--init-image] [--weight-decay W] [--z-dropout P] [--arm-loss W] [--arm-gate]
        [--seed 0] [--own]

The checkpoint's description encoder stays frozen. The new decoder has the model's form (z -> initial state,
each step fed its previous joints and the image; `--z-every-step` also feeds z) and learns only the joints
of the 54 training patterns from the z of a random seen description of each (`--from action`: from the
action encoder's z of the recording, as the model's own decoder learns); then it acts the first seen
description of every recording, and the arm that moves more is compared with the recording's (`--every N`:
also every N iterations). `--init-image`: the initial state is tanh(Linear([z, image])), so that the first
step's gates see a hidden layer of (z, image) rather than a sum of the two; `--arm-loss W` adds W times a
cross-entropy of the moving arm read linearly from the initial h (the arm as a target, not only through the
joints); `--arm-gate` scales each arm's move from the initial posture by the head's probability of it.
Against the model's own decoder (`scene_probe.py`): does learning from descriptions alone compose the arm?
`--own` measures the checkpoint's own decoder the same way instead.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np
import torch
import torch.nn as nn
from scene_probe import moving_arm  # this folder's

from rprae_rt import arrays, nao
from rprae_train.data.folds import Fold
from rprae_train.evaluation.agents import ModelAgent
from rprae_train.training import checkpoint


class Decoder(nn.Module):
    def __init__(
        self, z_dim: int, units: int, z_every_step: bool, init_image: bool = False, arm_gate: bool = False
    ) -> None:
        super().__init__()
        self.z_every_step, self.init_image, self.arm_gate = z_every_step, init_image, arm_gate
        self.init = nn.Linear(z_dim + (10 if init_image else 0), 2 * units)
        self.arm = nn.Linear(units, 2)  # --arm-loss: which arm moves, read from the initial h
        self.h0 = torch.zeros(0)
        self.cell = nn.LSTMCell(20 + (z_dim if z_every_step else 0), units)
        self.out = nn.Linear(units, 10)

    def forward(self, z: torch.Tensor, start: torch.Tensor, image: torch.Tensor, steps: int) -> torch.Tensor:
        state = torch.tanh(self.init(torch.cat([z, image], dim=1))) if self.init_image else self.init(z)
        h, c = state.chunk(2, dim=1)
        self.h0 = h
        if self.arm_gate:  # each arm's joints move from the start by the head's probability of that arm
            p = torch.softmax(self.arm(h), dim=1)
            gate = torch.cat([p[:, :1].expand(-1, 5), p[:, 1:].expand(-1, 5)], dim=1)
        prev, rows = start, [start]
        for _ in range(1, steps):
            x = torch.cat([prev, image, z] if self.z_every_step else [prev, image], dim=1)
            h, c = self.cell(x, (h, c))
            prev = torch.tanh(self.out(h))
            if self.arm_gate:
                prev = start + gate * (prev - start)
            rows.append(prev)
        return torch.stack(rows, dim=1)


def arm_right(
    decoder: Callable[..., torch.Tensor], agent: ModelAgent, fold: Fold, recordings: list[nao.Recording]
) -> float:
    """The share of `recordings` whose first seen description the decoder acts with their arm."""
    z = agent.encode_descriptions([next(fold.descriptions(r, seen=True)) for r in recordings])
    with torch.no_grad():
        starts = torch.from_numpy(np.stack([r.joints[0] for r in recordings]))
        images = torch.from_numpy(np.stack([r.image for r in recordings]))
        acted = decoder(z, starts, images, 39).numpy()
    return float(np.mean([moving_arm(x) == r.arm for x, r in zip(acted, recordings)]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", help="the NAO dataset (PRAE layout); default $RPRAE_DATA")
    ap.add_argument("checkpoint")
    ap.add_argument("--units", type=int, default=100)
    ap.add_argument("--iterations", type=int, default=3000)
    ap.add_argument("--every", type=int, default=0, help="also report the arms every N iterations")
    ap.add_argument("--z-every-step", action="store_true")
    ap.add_argument("--from", dest="source", choices=("description", "action"), default="description")
    ap.add_argument("--grad-clip", type=float, default=0.0, help="the largest gradient norm (0: none), as in training")
    ap.add_argument("--init-image", action="store_true", help="the initial state from (z, image) through tanh")
    ap.add_argument("--weight-decay", type=float, default=0.0, help="AdamW's decoupled weight decay (0: Adam)")
    ap.add_argument("--z-dropout", type=float, default=0.0, help="dropout on z while training (0: none)")
    ap.add_argument(
        "--arm-loss",
        type=float,
        default=0.0,
        help="weight of a cross-entropy of the moving arm on the "
        "initial h (0: none; with --init-image it sees the image)",
    )
    ap.add_argument("--arm-gate", action="store_true", help="the arm head's probabilities scale each arm's move")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--own", action="store_true", help="measure the checkpoint's own decoder; train none")
    args = ap.parse_args()
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)  # a small model: one thread is as fast, and leaves the other core to a training
    rng = np.random.default_rng(args.seed)
    model, meta = checkpoint.load_model(args.checkpoint)
    agent, fold = ModelAgent(model), Fold(meta.fold)
    recordings = nao.load(args.data)
    train = [r for r in recordings if r.split == "train"]
    test = [r for r in recordings if r.split == "test"]
    seen = [list(fold.descriptions(r, seen=True)) for r in train]
    if args.own:
        own = lambda z, start, image, steps: model.action.decode(z, start, image, steps)[0]  # noqa: E731
        right = {split: 100 * arm_right(own, agent, fold, rs) for split, rs in (("train", train), ("test", test))}
        print(
            f"{args.checkpoint}: its own decoder: arm right on training patterns {right['train']:.1f}%, on test "
            f"patterns {right['test']:.1f}%"
        )
        return

    decoder = Decoder(model.cfg.z_dim, args.units, args.z_every_step, args.init_image, args.arm_gate)
    opt = torch.optim.AdamW(decoder.parameters(), 1e-3, weight_decay=args.weight_decay)
    padded, lengths = (torch.from_numpy(a) for a in arrays.pad([r.joints for r in train]))
    images = torch.from_numpy(np.stack([r.image for r in train]))
    right = torch.tensor([r.arm == "right" for r in train], dtype=torch.long)
    t = torch.arange(padded.shape[1])[None, :]
    if args.source == "action":
        with torch.no_grad():
            z_act = model.action.encode(padded, images, lengths)
    start = time.perf_counter()
    for it in range(1, args.iterations + 1):
        idx = rng.integers(0, len(train), 120)
        if args.source == "action":
            z = z_act[idx]
        else:
            z = agent.encode_descriptions([seen[i][rng.integers(len(seen[i]))] for i in idx])
        if args.z_dropout:
            z = torch.nn.functional.dropout(z, args.z_dropout)
        acted = decoder(z, padded[idx, 0], images[idx], padded.shape[1])
        rows = (t >= 1) & (t < lengths[idx][:, None])
        loss = ((acted - padded[idx]) ** 2)[rows].mean()
        if args.arm_loss:
            loss = loss + args.arm_loss * nn.functional.cross_entropy(decoder.arm(decoder.h0), right[idx])
        opt.zero_grad()
        loss.backward()
        if args.grad_clip:
            torch.nn.utils.clip_grad_norm_(decoder.parameters(), args.grad_clip)
        opt.step()
        if args.every and it % args.every == 0 and it < args.iterations:
            print(f"  {it}: arm right on test patterns {100 * arm_right(decoder, agent, fold, test):.1f}%", flush=True)
    right = {split: 100 * arm_right(decoder, agent, fold, rs) for split, rs in (("train", train), ("test", test))}
    if args.arm_loss:  # the head's own reading, from the h0 that the test recordings' arm_right just set
        said = decoder.arm(decoder.h0).argmax(dim=1).numpy() == 1
        print(f"  the arm head on test patterns: {100 * np.mean(said == [r.arm == 'right' for r in test]):.1f}% right")
    print(
        f"{args.checkpoint}: from the {args.source} z, units {args.units}, z every step {args.z_every_step}, "
        f"init from image {args.init_image}, weight decay {args.weight_decay}, z dropout {args.z_dropout}, "
        f"arm loss {args.arm_loss}, arm gate {args.arm_gate}, "
        f"{args.iterations} iterations "
        f"({time.perf_counter() - start:.0f} s), joint MSE {loss.item():.4f}: arm right on training patterns "
        f"{right['train']:.1f}%, on test patterns {right['test']:.1f}%"
    )


if __name__ == "__main__":
    main()
