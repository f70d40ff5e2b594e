"""act() latency of a bundle in onnxruntime against the same model in PyTorch eager, import time and memory.

    python benches/bench_runtime.py --checkpoint CKPT --bundle BUNDLE [--calls 2000]

One thread for both (onnxruntime intra-op 1, torch.set_num_threads(1)); the
PyTorch model is built before the timing and run under torch.no_grad(), the
same command each call. Import time of rprae_rt is measured in a fresh
interpreter; resident memory after the first act() too. With a bundle that
has a word encoder, act() is also timed on commands whose adverb is outside
the table, each word's first use (the encoder runs; GloVe words of rank
60,000 on that the bundle reads as an adverb), against act() on table words;
the encoder's load on first use is timed apart.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time

import numpy as np

COMMAND = "push red fast"


def percentiles(seconds: list[float]) -> tuple[float, float]:
    ms = np.array(seconds) * 1000
    return float(np.percentile(ms, 50)), float(np.percentile(ms, 99))


def time_calls(f, calls: int) -> list[float]:
    for _ in range(20):
        f()
    out = []
    for _ in range(calls):
        t = time.perf_counter()
        f()
        out.append(time.perf_counter() - t)
    return out


def fresh(code: str) -> str:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--checkpoint", required=True)
    ap.add_argument("--bundle", required=True)
    ap.add_argument("--calls", type=int, default=2000)
    args = ap.parse_args()

    import_s = min(
        float(fresh("import time; t = time.perf_counter(); import rprae_rt; print(time.perf_counter() - t)"))
        for _ in range(5)
    )
    rss = fresh(
        f"import resource, rprae_rt; m = rprae_rt.load({args.bundle!r}); m.act({COMMAND!r}); "
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)"
    )

    import rprae_rt

    model = rprae_rt.load(args.bundle)
    ours = time_calls(lambda: model.act(COMMAND), args.calls)

    import torch

    from rprae_train import checkpoint
    from rprae_train.synonyms import TOKENS

    torch.set_num_threads(1)
    net, _ = checkpoint.load_model(args.checkpoint)
    ids = torch.tensor([[TOKENS.index(w) for w in COMMAND.split()]])
    start = torch.from_numpy(np.asarray(model.manifest.initial_posture, np.float32))[None]
    image = torch.from_numpy(np.asarray(model.manifest.scenes["red,yellow"], np.float32))[None]

    def torch_act() -> None:
        with torch.no_grad():
            net.act(net.encode_description(ids), start, image)

    eager = time_calls(torch_act, max(200, args.calls // 5))
    outside = time_outside_words(args.bundle, min(300, args.calls))
    o50, o99 = percentiles(ours)
    t50, t99 = percentiles(eager)
    print(f"act({COMMAND!r}) on one thread, {len(ours)} calls (torch {len(eager)})")
    print()
    print("| implementation | p50 ms | p99 ms | x rprae_rt (p50) |")
    print("|---|---|---|---|")
    print(f"| rprae_rt (onnxruntime) | {o50:.3f} | {o99:.3f} | 1.0 |")
    print(f"| PyTorch eager, no_grad | {t50:.3f} | {t99:.3f} | {t50 / o50:.1f} |")
    print()
    print(f"import rprae_rt: {import_s:.3f} s (best of 5 fresh interpreters; target <= 0.3 s)")
    print(f"resident memory after the first act(): {float(rss):.0f} MiB (max RSS)")
    print(
        f"targets: p50 <= 1 ms: {'met' if o50 <= 1 else 'NOT met'}; >= 10x torch eager: "
        f"{'met' if t50 / o50 >= 10 else 'NOT met'} ({t50 / o50:.1f}x)"
    )
    if outside:
        w50, w99 = percentiles(outside)
        print()
        print(f"act('push red <adverb outside the table>'), each word's first use, {len(outside)} words")
        print()
        print("| command | p50 ms | p99 ms | x table words (p50) |")
        print("|---|---|---|---|")
        print(f"| {COMMAND!r} (table words) | {o50:.3f} | {o99:.3f} | 1.0 |")
        print(f"| 'push red <w>', <w> outside the table | {w50:.3f} | {w99:.3f} | {w50 / o50:.1f} |")
        print(f"target: p50 <= 20 ms for a word outside the table: {'met' if w50 <= 20 else 'NOT met'}")


def time_outside_words(bundle: str, n: int) -> list[float]:
    """act() times of 'push red <w>' for n words outside the table that read as an adverb, first use each."""
    import rprae_rt
    from rprae_train import embeddings

    probe = rprae_rt.load(bundle)
    if probe.manifest.word_encoder is None:
        return []
    table = set(probe.manifest.words)
    words = []
    for w in embeddings.load().most_frequent(400_000)[60_000:]:
        if len(words) == n:
            break
        if w.isalpha() and w.islower() and w not in table and probe.ground(w)[0].part_of_speech == "adverb":
            words.append(w)
    timed = rprae_rt.load(bundle)  # its encoder has seen none of them
    timed.act(COMMAND)
    t = time.perf_counter()
    timed.word_encoder()
    print(f"the word encoder loads on the first word outside the table: {time.perf_counter() - t:.3f} s")
    out = []
    for w in words:
        t = time.perf_counter()
        timed.act(f"push red {w}", strict=False)  # timed, not judged: a weakly grounded word acts too
        out.append(time.perf_counter() - t)
    return out


if __name__ == "__main__":
    main()
