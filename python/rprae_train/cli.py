"""The training commands of `rprae` (the parser lives in rprae_rt.cli, which imports this only when asked)."""

from __future__ import annotations

import argparse
from pathlib import Path


def train_command(args: argparse.Namespace) -> int:
    from rprae_train import config, data, embeddings, train

    emb = embeddings.load(args.embeddings, format=args.embeddings_format)
    overrides = {k: getattr(args, k) for k in ("iterations", "schedule", "threads", "checkpoint_every", "retrofit_noise") if getattr(args, k) is not None}
    if args.retrofit_noise_on is not None:
        overrides["retrofit_noise_on"] = tuple(p for p in args.retrofit_noise_on.split(",") if p)
    preset = config.preset(args.preset, model=args.model, embed_dim=emb.dim, **overrides)
    run = train.Run(args.model, preset, args.fold, args.seed, emb, "all" if args.all_actions else "train")
    ckpt = train.train(run, data.load(args.data), Path(args.out), resume=args.resume, progress=not args.quiet)
    print(f"checkpoint: {ckpt}")
    return 0


def evaluate_command(args: argparse.Namespace) -> int:
    import json

    from rprae_train import data, evaluate

    result = evaluate.checkpoint_report(args.checkpoint, data.load(args.data))
    meta = result["run"]
    print(f"{meta['model']} fold {meta['fold']} ({meta['preset']}, {meta['embeddings']['name']}, iteration {meta['iteration']}, seed {meta['seed']})")
    print("| actions | Exp. 1 | unseen words | DTW (Metric 1) | speed (Metric 2) | proxy (Metric 3) |")
    print("|---|---|---|---|---|---|")
    for split, row in result["summary"].items():
        for n in range(4):
            e = f"{row['experiment1']:.1%}" if n == 0 else ""
            print(f"| {split} | {e} | {n} | {row['dtw'][n]:.2f} | {row['speed'][n]:.1%} | {row['proxy'][n]:.1%} |")
    parts = result["test_by_parts_of_speech"]
    print("\nproxy (Metric 3) on test actions by unseen parts of speech: " + ", ".join(f"{k} {v:.1%}" for k, v in parts.items()))
    words = result["test_by_unseen_word"]
    print("per held-out word on test actions (speed / proxy): " + ", ".join(f"{w} {r['speed']:.0%}/{r['proxy']:.0%}" for w, r in words.items()))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
    return 0


def reproduce_command(args: argparse.Namespace) -> int:
    import os

    from rprae_rt.nao import find_root
    from rprae_train import config, reproduce

    if args.preset not in config.PRESETS:
        raise ValueError(f"unknown preset {args.preset!r}; choose from {', '.join(config.PRESETS)}")
    folds = [int(k) for k in args.folds.split(",")]
    if not folds or any(not 1 <= k <= 5 for k in folds):
        raise ValueError(f"--folds takes folds 1..5, got {args.folds!r}")
    embeddings = [e for e in args.embeddings.split(",") if e]
    ablation = embeddings[0] if args.ablation is None else None if args.ablation == "none" else args.ablation
    runs = reproduce.plan(embeddings, folds, ablation)
    jobs = args.jobs or min(os.cpu_count() or 1, len(runs))
    if jobs < 1:
        raise ValueError(f"--jobs must be at least 1, got {jobs}")
    settings = reproduce.Settings(find_root(args.data), Path(args.out), args.preset, args.seed)
    print(f"report: {reproduce.reproduce(settings, runs, jobs, progress=not args.quiet)}")
    return 0
