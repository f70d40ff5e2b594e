"""The training commands of `rprae` (the parser lives in rprae_rt.cli, which imports this only when asked)."""

from __future__ import annotations

import argparse
from pathlib import Path


def train_command(args: argparse.Namespace) -> int:
    from rprae_train import config, data, embeddings, train

    emb = embeddings.load(args.embeddings, format=args.embeddings_format)
    overrides = {k: getattr(args, k) for k in ("iterations", "schedule", "threads", "checkpoint_every", "retrofit_noise", "grad_clip") if getattr(args, k) is not None}
    if args.retrofit_noise_on is not None:
        overrides["retrofit_noise_on"] = tuple(p for p in args.retrofit_noise_on.split(",") if p)
    if args.loss_weights is not None:
        overrides["loss_weights"] = config.LossWeights.parse(args.loss_weights)
    if args.stop_gradient is not None:
        overrides["detach_stop"] = args.stop_gradient == "detached"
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
    print("| actions | Exp. 1 | unseen words | DTW (Metric 1) | speed (Metric 2) | proxy (Metric 3) | still arm |")
    print("|---|---|---|---|---|---|---|")
    for split, row in result["summary"].items():
        for n in range(4):
            e = f"{row['experiment1']:.1%}" if n == 0 else ""
            print(f"| {split} | {e} | {n} | {row['dtw'][n]:.2f} | {row['speed'][n]:.1%} | {row['proxy'][n]:.1%} | {row['still'][n]:.3f} |")
    print("\naction autoencoder on each recording (verb and arm of the DTW-nearest recording, speed by length, DTW to it, still arm):")
    for split, r in (*((k, row["reenact"]) for k, row in result["summary"].items()), ("all", result["reenact"])):
        print(f"  {split}: verb and arm {r['movement']:.1%}, speed {r['speed']:.1%}, DTW {r['dtw']:.2f}, still arm {r['still']:.3f}")
    for split, parts in result["by_parts_of_speech"].items():
        print(f"\nproxy (Metric 3) on {split} actions by unseen parts of speech: " + ", ".join(f"{k} {v:.1%}" for k, v in parts.items()))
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
    try:
        folds = [int(k) for k in args.folds.split(",")]
    except ValueError:
        folds = []
    if not folds or any(not 1 <= k <= 5 for k in folds):
        raise ValueError(f"--folds takes comma-separated folds 1..5, got {args.folds!r}")
    embeddings = [e for e in args.embeddings.split(",") if e]
    ablation = embeddings[0] if args.ablation is None else None if args.ablation == "none" else args.ablation
    try:
        seeds = [int(s) for s in args.seeds.split(",")]
    except ValueError:
        raise ValueError(f"--seeds takes comma-separated integers, got {args.seeds!r}") from None
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"--seeds names a seed twice: {args.seeds!r}")
    if Path(args.report).name != args.report or not args.report.endswith(".md"):
        raise ValueError(f"--report is a file name (NAME.md) inside --out, got {args.report!r}")
    runs = reproduce.plan(embeddings, folds, ablation, seeds)
    jobs = args.jobs or min(os.cpu_count() or 1, len(runs))
    settings = reproduce.Settings(find_root(args.data), Path(args.out), args.preset, args.report)
    print(f"report: {reproduce.reproduce(settings, runs, jobs, progress=not args.quiet)}")
    return 0
