"""Milliseconds per training iteration for each preset, and where the time goes, on the real NAO data.

    python benches/bench_train.py [--data PATH] [--presets tiny,cpu,paper] [--threads 1,2]
    python benches/bench_train.py --quick        # tiny preset, a few iterations (run by the tests)

Each preset trains rPRAE on fold 1 with GloVe 6B 50d: the median time of an
autoencoder iteration and of a retrofit iteration of Algorithm 1, their mean
weighted by the schedule, and one profiled autoencoder iteration split into
the parts labelled in rprae_train (batch, the three forward parts, backward,
optimizer). A fold's time is extrapolated from the mean.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

os.environ.setdefault("KINETO_LOG_LEVEL", "5")  # the profiler's own start/stop chatter

import torch  # noqa: E402
from torch.profiler import ProfilerActivity, profile  # noqa: E402

from rprae_rt import nao  # noqa: E402
from rprae_train import config, embeddings, train  # noqa: E402

PARTS = ("batch", "description forward", "action forward", "binding forward", "backward", "optimizer")


def _timed(t: train.Trainer, at: int, n: int) -> list[float]:
    times = []
    for _ in range(n):
        t.iteration = at  # the schedule position decides which part this iteration updates
        start = time.perf_counter()
        t.step()
        times.append(time.perf_counter() - start)
    return times


def measure(preset: str, threads: int, sequences, emb, iterations: int) -> dict[str, float]:
    p = config.preset(preset, embed_dim=emb.dim, threads=threads)
    t = train.Trainer(train.Run("rprae", p, 1, 0, emb), sequences)
    torch.set_num_threads(threads)
    cfg = p.train
    ae_at, rf_at = cfg.n_ini + cfg.n_ch, cfg.n_ini  # an autoencoder and a retrofit iteration of Algorithm 1
    _timed(t, ae_at, 2)
    ae = statistics.median(_timed(t, ae_at, iterations)) * 1000
    rf = statistics.median(_timed(t, rf_at, iterations)) * 1000
    share = sum(train.updates(i, cfg, True)[0] for i in range(cfg.iterations)) / cfg.iterations
    with profile(activities=[ProfilerActivity.CPU]) as prof:
        _timed(t, ae_at, 1)
    parts = {e.key: e.cpu_time_total / 1000 for e in prof.key_averages() if e.key in PARTS}
    return {
        "ae": ae,
        "rf": rf,
        "ms": share * ae + (1 - share) * rf,
        **{k: parts.get(k, 0.0) for k in PARTS},
        "iterations": cfg.iterations,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(
        "--data",
        default=os.environ.get(
            "RPRAE_DATA", str(Path(__file__).resolve().parents[2] / "shared" / "datasets" / "prae_nao")
        ),
    )
    ap.add_argument("--presets", default="tiny,cpu,paper")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    presets = ["tiny"] if args.quick else args.presets.split(",")
    threads = [1] if args.quick else [int(t) for t in args.threads.split(",")]
    sequences, emb = nao.load(args.data), embeddings.load()
    print(
        "rPRAE training iteration on the NAO data (fold 1, batch per preset, GloVe 6B "
        f"50d); torch {torch.__version__}, {os.cpu_count()} CPUs"
    )
    print()
    print(
        "| preset | threads | ms autoencoder it. | ms retrofit it. | ms mean (Algorithm 1) | "
        + " | ".join(PARTS)
        + " | one rPRAE fold |"
    )
    print("|---|---|---|---|---|" + "---|" * len(PARTS) + "---|")
    for name in presets:
        for th in threads:
            n = 3 if args.quick else (5 if name == "paper" else 20)
            r = measure(name, th, sequences, emb, n)
            fold_min = r["ms"] * r["iterations"] / 60_000
            parts = " | ".join(f"{r[k]:.1f}" for k in PARTS)
            print(f"| {name} | {th} | {r['ae']:.1f} | {r['rf']:.1f} | {r['ms']:.1f} | {parts} | {fold_min:.1f} min |")
    print()
    print(
        "Parts are milliseconds of one profiled autoencoder iteration (profiling adds a little). A retrofit iteration"
    )
    print(
        "skips the action decoder (its losses do not reach the retrofit layer). PRAE runs autoencoder iterations only."
    )


if __name__ == "__main__":
    main()
