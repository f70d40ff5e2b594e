"""Milliseconds per training iteration of each kind, today's trainer against the one before, and the minutes a
run of the recipe costs, on the real NAO data, one thread.

    python benches/bench_train.py [--data PATH] [--preset cpu-refit-arm] [--embeddings minilm-l6-v2]
                                  [--iterations 30] [--no-compile]
    python benches/bench_train.py --quick        # tiny preset, GloVe, a few iterations (run by the tests)

Two trainers of the same run (rPRAE, fold 1, seed 0) in one process: "before" recomputes the frozen action
encoder's z every iteration, runs the action decoder eager and Adam one tensor at a time, as the trainer did
before; "after" keeps the frozen z (Trainer.keep_frozen), compiles the decoder (Trainer.compile_decoder, unless
--no-compile) and runs Adam's multi-tensor path. Iterations of each kind (an autoencoder and a retrofit
iteration of Algorithm 1, a decoder refit iteration) alternate between the two, so that both see the same
machine; the medians give each kind's cost, and the kinds' counts in the recipe a run's minutes (the
compile's first call, timed apart, added once). Then one profiled autoencoder iteration of "after", split
into the parts labelled in rprae_train.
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
from rprae_train import config  # noqa: E402
from rprae_train.data import embeddings
from rprae_train.training import train

PARTS = ("batch", "description forward", "action forward", "binding forward", "backward", "optimizer")


def trainers(preset: config.Preset, emb, sequences, compile_: bool) -> tuple[train.Trainer, train.Trainer, float]:
    """(before, after, seconds of after's first compiled calls)."""
    run = train.Run("rprae", preset, 1, 0, emb)
    before = train.Trainer(run, sequences)
    before.keep_frozen = False
    for opt in (before.opt_ae, before.opt_rf):
        for group in opt.param_groups if opt is not None else ():
            group["foreach"] = False
    after = train.Trainer(train.Run("rprae", preset, 1, 0, emb, compile=compile_), sequences)
    start = time.perf_counter()
    for at in kinds(preset.train).values():
        step(after, at)
    return before, after, time.perf_counter() - start


def kinds(cfg: config.TrainConfig) -> dict[str, int]:
    """An iteration of each kind the recipe has: its position in the schedule."""
    out = {"autoencoder": cfg.n_ini + cfg.n_ch, "retrofit": cfg.n_ini}
    if cfg.decoder_refit:
        out["decoder refit"] = cfg.iterations + 1  # past the first, which re-initializes the decoder
    return out


def counts(cfg: config.TrainConfig) -> dict[str, int]:
    ae = sum(train.updates(i, cfg, True)[0] for i in range(cfg.iterations))
    return {"autoencoder": ae, "retrofit": cfg.iterations - ae, "decoder refit": cfg.decoder_refit}


def step(t: train.Trainer, at: int) -> float:
    t.iteration = at  # the schedule position decides which part this iteration updates
    if at >= t.cfg.iterations and t.opt_dec is None:
        t.step()  # the refit's first iteration makes its optimizer
        t.iteration = at
    start = time.perf_counter()
    t.step()
    return time.perf_counter() - start


def interleaved(before: train.Trainer, after: train.Trainer, at: int, n: int) -> tuple[float, float]:
    """Median ms of an iteration at `at`, the two trainers alternating, n each."""
    step(before, at)
    times: tuple[list[float], list[float]] = ([], [])
    for _ in range(n):
        for t, out in zip((before, after), times):
            out.append(step(t, at))
    return statistics.median(times[0]) * 1000, statistics.median(times[1]) * 1000


def parts(t: train.Trainer, at: int) -> dict[str, float]:
    with profile(activities=[ProfilerActivity.CPU]) as prof:
        step(t, at)
    found = {e.key: e.cpu_time_total / 1000 for e in prof.key_averages() if e.key in PARTS}
    return {k: found.get(k, 0.0) for k in PARTS}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(
        "--data",
        default=os.environ.get(
            "RPRAE_DATA", str(Path(__file__).resolve().parents[2] / "shared" / "datasets" / "prae_nao")
        ),
    )
    ap.add_argument("--preset", default="cpu-refit-arm")
    ap.add_argument("--embeddings", default="minilm-l6-v2")
    ap.add_argument("--iterations", type=int, default=30, help="of each kind, per trainer")
    ap.add_argument("--no-compile", action="store_true", help="'after' runs the decoder eager")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    name, emb_name, n = ("tiny", "glove-6b-50d", 3) if args.quick else (args.preset, args.embeddings, args.iterations)
    sequences, emb = nao.load(args.data), embeddings.load(emb_name)
    torch.set_num_threads(1)
    preset = config.preset(name, embed_dim=emb.dim, threads=1)
    before, after, compile_s = trainers(preset, emb, sequences, not args.no_compile and not args.quick)
    cfg = preset.train
    print(
        f"rPRAE training iterations, preset {name} with {emb_name} on the NAO data (fold 1, batch {cfg.batch}), "
        f"one thread; torch {torch.__version__}; the decoder {'compiled' if after.compiled else 'eager'} after"
    )
    print()
    print("| iteration | per run | before ms | after ms | before / after |")
    print("|---|---|---|---|---|")
    minutes = [0.0, compile_s / 60]
    for kind, at in kinds(cfg).items():
        b, a = interleaved(before, after, at, n)
        count = counts(cfg)[kind]
        minutes[0] += b * count / 60_000
        minutes[1] += a * count / 60_000
        print(f"| {kind} | {count} | {b:.1f} | {a:.1f} | {b / a:.2f} |")
    print(
        f"| a run | {cfg.total_iterations} | {minutes[0]:.1f} min | {minutes[1]:.1f} min | "
        f"{minutes[0] / minutes[1]:.2f} |"
    )
    print()
    print(f"the compiled decoder's first calls: {compile_s:.1f} s (counted in the run's minutes above)")
    ae = parts(after, kinds(cfg)["autoencoder"])
    print("one profiled autoencoder iteration of 'after', ms: " + ", ".join(f"{k} {v:.1f}" for k, v in ae.items()))


if __name__ == "__main__":
    main()
