"""The training commands of `rprae` (the parser lives in rprae_rt.cli, which imports this only when asked)."""

from __future__ import annotations

import argparse
from pathlib import Path


def train_command(args: argparse.Namespace) -> int:
    from rprae_train import config, data, embeddings, train

    emb = embeddings.load(args.embeddings, format=args.embeddings_format)
    overrides = {k: getattr(args, k) for k in ("iterations", "schedule", "threads", "checkpoint_every") if getattr(args, k) is not None}
    preset = config.preset(args.preset, model=args.model, embed_dim=emb.dim, **overrides)
    run = train.Run(args.model, preset, args.fold, args.seed, emb)
    ckpt = train.train(run, data.load(args.data), Path(args.out), resume=args.resume, progress=not args.quiet)
    print(f"checkpoint: {ckpt}")
    return 0
