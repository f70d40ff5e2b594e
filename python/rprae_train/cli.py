"""The training commands of `rprae` (the parser lives in rprae_rt.cli, which imports this only when asked)."""

from __future__ import annotations

import argparse
from pathlib import Path


def train_command(args: argparse.Namespace) -> int:
    from rprae_train import config, data, embeddings, train

    emb = embeddings.load(args.embeddings, format=args.embeddings_format)
    overrides = {k: getattr(args, k) for k in ("iterations", "schedule", "threads", "checkpoint_every") if getattr(args, k) is not None}
    preset = config.preset(args.preset, model=args.model, embed_dim=emb.dim, **overrides)
    run = train.Run(args.model, preset, args.fold, args.seed, emb, "all" if args.all_actions else "train")
    ckpt = train.train(run, data.load(args.data), Path(args.out), resume=args.resume, progress=not args.quiet)
    print(f"checkpoint: {ckpt}")
    return 0


def evaluate_command(args: argparse.Namespace) -> int:
    import json

    from rprae_train import checkpoint, data, evaluate
    from rprae_train.agent import ModelAgent
    from rprae_train.folds import Fold

    agent = ModelAgent.from_checkpoint(args.checkpoint)
    meta = checkpoint.read(args.checkpoint)
    sequences = data.load(args.data)
    e1 = evaluate.experiment1(agent, sequences)
    e2 = evaluate.experiment2(agent, sequences, Fold(int(meta["fold"])))
    table = evaluate.summary(sequences, e1, e2)
    print(f"{meta['model']} fold {meta['fold']} ({meta['preset']}, {meta['embeddings']['name']}, iteration {meta['iteration']}, seed {meta['seed']})")
    print("| actions | Exp. 1 | unseen words | DTW (Metric 1) | speed (Metric 2) | proxy (Metric 3) |")
    print("|---|---|---|---|---|---|")
    for split, row in table.items():
        for n in range(4):
            e = f"{row['experiment1']:.1%}" if n == 0 else ""
            print(f"| {split} | {e} | {n} | {row['dtw'][n]:.2f} | {row['speed'][n]:.1%} | {row['proxy'][n]:.1%} |")  # type: ignore[index]
    test = [c for c in e2 if sequences[c.index].split == "test"]
    parts = evaluate.by_parts_of_speech(test)
    print("\nproxy (Metric 3) on test actions by unseen parts of speech: " + ", ".join(f"{k} {v:.1%}" for k, v in parts.items()))
    words = evaluate.by_unseen_word(test, Fold(int(meta["fold"])))
    print("per held-out word on test actions (speed / proxy): " + ", ".join(f"{w} {r['speed']:.0%}/{r['proxy']:.0%}" for w, r in words.items()))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"summary": table, "test_by_parts_of_speech": parts, "test_by_unseen_word": words}, f, indent=2)
    return 0
