"""report.md of a reproduction: Tables III-VI in the paper's shape, the embeddings comparison,
the per-word table, the targets, the figures, the configuration and the protocol.

Every number comes from the runs' evaluation.json files (mean and sample
standard deviation over folds) or from the data itself; nothing is typed in.
"""

from __future__ import annotations

import platform
import time
from collections.abc import Callable, Sequence as Seq
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from rprae_train.reproduce import RunSpec, Settings

Result = dict[str, Any]
LABELS = {"rprae": "rPRAE", "prae": "PRAE", "rprae-joint": "rPRAE, joint schedule (ablation)"}
N_UNSEEN = ("0", "1", "2", "3")
PARTS = ("verb", "adj", "adv", "verb+adj", "adj+adv", "adv+verb", "all")
PAPER_NOTE = (
    "The paper's own values of Tables III-VI are not available in this workplace (only the paper's abstract and "
    "introduction could be reached, and no copy of the paper is in the repository or shared/), so the columns "
    "for them are left out rather than typed in from memory; the target that compares with them is marked "
    "as not judged."
)


@dataclass(frozen=True)
class Context:
    settings: Settings
    runs: list[RunSpec]
    results: dict[str, Result]
    figures: dict[str, Path]
    jobs: int
    seconds: float  # wall time of the invocation that wrote the report


def render(ctx: Context) -> str:
    parts = [
        _header(ctx),
        "## The paper's numbers\n\n" + PAPER_NOTE,
        _protocol(ctx),
        _targets(ctx),
        _table3(ctx),
        _by_unseen(ctx, "Table IV: DTW between generated and recorded trajectories (Metric 1, lower is better)", "dtw", _number),
        _by_unseen(ctx, "Table V: speed success (Metric 2)", "speed", _percent),
        _table6(ctx),
        _embeddings(ctx),
        _per_word(ctx),
        _grounding(ctx),
        _figures(ctx),
        _runs(ctx),
    ]
    return "\n\n".join(parts) + "\n"


# --- cells -----------------------------------------------------------------


def _groups(ctx: Context) -> list[tuple[str, str]]:
    """(label, embeddings) in plan order."""
    seen: dict[tuple[str, str], None] = {}
    for r in ctx.runs:
        seen[(r.label, r.embeddings)] = None
    return list(seen)


def _values(ctx: Context, label: str, embeddings: str, pick: Callable[[Result], float]) -> list[float]:
    return [pick(ctx.results[r.name]) for r in ctx.runs if (r.label, r.embeddings) == (label, embeddings) and r.name in ctx.results]


def _stats(values: Seq[float]) -> tuple[float, float]:
    v = np.asarray([x for x in values if x == x], dtype=float)  # NaN: a cell with no cases in a fold
    if len(v) == 0:
        return float("nan"), float("nan")
    return float(v.mean()), float(v.std(ddof=1)) if len(v) > 1 else 0.0


def _percent(values: Seq[float]) -> str:
    m, s = _stats(values)
    return "–" if m != m else f"{100 * m:.1f} ± {100 * s:.1f}"


def _number(values: Seq[float]) -> str:
    m, s = _stats(values)
    return "–" if m != m else f"{m:.2f} ± {s:.2f}"


def _name(label: str, embeddings: str) -> str:
    return f"{LABELS.get(label, label)}, {embeddings}"


def _table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return "\n".join([*lines, *("| " + " | ".join(r) + " |" for r in rows)])


# --- sections --------------------------------------------------------------


def _header(ctx: Context) -> str:
    from rprae_train import config

    s = ctx.settings
    preset = config.PRESETS[s.preset]
    folds = sorted({r.fold for r in ctx.runs})
    records: dict[str, dict[str, Any]] = {}
    for r in ctx.runs:
        if r.name in ctx.results:
            records.setdefault(r.embeddings, ctx.results[r.name]["run"]["embeddings"])
    train_total = sum(ctx.results[r.name]["train_seconds"] for r in ctx.runs if r.name in ctx.results)
    emb_lines = "\n".join(f"- `{k}`: {v['name']}, {v['dim']} dimensions, sha256 of the 41 tokens' vectors `{v['sha256'][:16]}…`" for k, v in records.items())
    return f"""# rPRAE reproduction on the real NAO data

Written by `{_command(ctx)}`
on {time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}, Python {platform.python_version()}, {platform.machine()}, {_cpus()} CPUs.

- Preset `{s.preset}`: model {preset.model.to_dict()}; training {preset.train.to_dict()} (PRAE: the same without the retrofit layer; the ablation: schedule `joint`).
- Seed {s.seed} for every run; folds {folds}; {len(ctx.runs)} runs, {ctx.jobs} single-threaded processes at a time.
- Training time, summed over runs (each run's iterations): {train_total / 60:.1f} min; wall time of the invocation that wrote this report: {ctx.seconds / 60:.1f} min (a resumed reproduction counts only its own part).
- Embeddings:
{emb_lines}
- Every cell is the mean ± sample standard deviation over the folds (one run per fold)."""


def _command(ctx: Context) -> str:
    """The `rprae reproduce` invocation that plans these runs."""
    s = ctx.settings
    folds = ",".join(str(k) for k in sorted({r.fold for r in ctx.runs}))
    embeddings = ",".join(dict.fromkeys(r.embeddings for r in ctx.runs if r.schedule == "alternate"))
    ablation = next((r.embeddings for r in ctx.runs if r.schedule == "joint"), "none")
    return (
        f"rprae reproduce --data {s.data} --out {s.out} --preset {s.preset} --folds {folds} "
        f"--embeddings {embeddings} --ablation {ablation} --seed {s.seed} --jobs {ctx.jobs}"
    )


def _cpus() -> int:
    import os

    return os.cpu_count() or 1


def _protocol(ctx: Context) -> str:
    speeds = _recording_distances(ctx.settings.data)
    return f"""## Protocol

- Data: the NAO dataset in the PRAE layout (`{ctx.settings.data}`), 432 recordings = 72 action patterns x 6 sessions; the paper's 54 training and 18 test patterns.
- Five-fold cross-validation over word sets (Table I): fold k holds word set k out; its 8 words are in no training description and no training target. Training pairs: the 54 training patterns x 6 sessions x 64 seen descriptions = 20,736 per fold.
- Experiment 1 (Table III): every recording is encoded by the action encoder and described; success = verb, adjective, adverb and EOS in that order, each word in the right synonym group.
- Experiment 2 (Tables IV-VI): every description (5 x 5 x 5 synonym combinations) of every recording is encoded by the description encoder and generated by the action decoder from the recording's initial posture and image, split by how many of its words the fold held out.
  - Metric 1: DTW between the generated trajectory (all 10 joints, initial posture included) and the paired recording (same pattern, same session): Euclidean local cost, symmetric1 steps, no window, D(n, m); no resampling, no cropping to the moving arm (`rprae_rt.dtw.distance`).
  - Metric 2: speed success: at most 30 generated steps for a fast action, more than 30 for a slow one (the length includes the initial posture; generation stops at the first step whose stop probability is at least 0.5, or at 50 steps).
  - Metric 3 is a proxy, not the paper's measure: the paper played the generated actions back on a real NAO (one trial per pattern) and counted the achieved tasks; we have no robot. Here a generated trajectory is achieved when its DTW-nearest recording among all 432 has the instructed motion, the arm on the side of the instructed color's cube, and the instructed speed. Caveat measured on the data: DTW warps time and hardly separates speeds: the mean DTW between recordings is {speeds["same pattern"]:.2f} for the same pattern in other sessions, {speeds["other speed"]:.2f} for the same verb and arm at the other speed, and {speeds["other"]:.2f} for another verb or arm. The proxy's speed part is therefore weak for trajectories far from every recording; Metric 2 is the reliable speed measure.
- Departures from the paper: the decoders are unidirectional LSTMs (a biLSTM cannot generate step by step); the action decoder has an end-of-action output trained on the sequence mask; the binding loss is averaged over the batch, and pairs that share the action pattern and the description's groups are not treated as unpaired; the embeddings are GloVe 6B 50d or word vectors of a sentence encoder, not the paper's word2vec 300d (GoogleNews), which cannot be obtained here; the `{ctx.settings.preset}` preset{" is smaller than the paper's (see above)" if ctx.settings.preset != "paper" else " is the paper's"};{_noise(ctx)} one seed per fold."""


def _noise(ctx: Context) -> str:
    from rprae_train import config

    t = config.PRESETS[ctx.settings.preset].train
    if t.retrofit_noise == 0:
        return ""
    return (
        f" while training, rPRAE adds Gaussian noise to the pre-trained vectors of the trained words (parts of speech: {', '.join(t.retrofit_noise_on)})"
        f" before the retrofit layer, each noise vector about {t.retrofit_noise:g} x as long as the word's distance d to the nearest trained word"
        f" of another group of its part of speech (per dimension std {t.retrofit_noise:g} d / sqrt(dimensions)),"
        " kept off the directions between the trained groups (`rprae_train.noise`); the paper has no such noise;"
    )


def _recording_distances(data: Path) -> dict[str, float]:
    from rprae_rt import dtw
    from rprae_train.data import load

    seqs = load(data)
    d = dtw.matrix([s.joints for s in seqs])
    pattern = np.array([s.pattern for s in seqs])
    move = np.array([f"{s.verb}-{s.arm}" for s in seqs])
    speed = np.array([s.speed for s in seqs])
    off = ~np.eye(len(seqs), dtype=bool)
    same_pattern = (pattern[:, None] == pattern[None, :]) & off
    other_speed = (move[:, None] == move[None, :]) & (speed[:, None] != speed[None, :])
    other = move[:, None] != move[None, :]
    return {"same pattern": float(d[same_pattern].mean()), "other speed": float(d[other_speed].mean()), "other": float(d[other].mean())}


def _table3(ctx: Context) -> str:
    rows = [
        [_name(label, e), *(_percent(_values(ctx, label, e, lambda r, sp=split: r["summary"][sp]["experiment1"])) for split in ("train", "test"))]  # type: ignore[misc]
        for label, e in _groups(ctx)
    ]
    return "## Table III: Experiment 1, action -> description success\n\n" + _table(["model", "training actions", "test actions"], rows)


def _by_unseen(ctx: Context, title: str, key: str, fmt: Callable[[Seq[float]], str]) -> str:
    return f"## {title}\n\n" + _by_unseen_tables(ctx, key, fmt)


def _by_unseen_tables(ctx: Context, key: str, fmt: Callable[[Seq[float]], str]) -> str:
    """One table per action split of `key` (dtw, speed or proxy) by number of unseen words."""
    out = []
    for split, words in (("train", "training actions"), ("test", "test actions")):
        rows = [
            [_name(label, e), *(fmt(_values(ctx, label, e, lambda r, n=n: r["summary"][split][key][n])) for n in N_UNSEEN)]  # type: ignore[misc]
            for label, e in _groups(ctx)
        ]
        out.append(f"{words}, by number of unseen words:\n\n" + _table(["model", "0", "1", "2", "3"], rows))
    return "\n\n".join(out)


def _table6(ctx: Context) -> str:
    rows = [[_name(label, e), *(_percent(_values(ctx, label, e, lambda r, p=p: r["test_by_parts_of_speech"][p])) for p in PARTS)] for label, e in _groups(ctx)]  # type: ignore[misc]
    return (
        "## Table VI: task achievement, the proxy (Metric 3)\n\nTest actions, by which parts of speech were unseen:\n\n"
        + _table(["model", *PARTS], rows)
        + "\n\n"
        + _by_unseen_tables(ctx, "proxy", _percent)
    )


def _embeddings(ctx: Context) -> str:
    rows = []
    for label, e in _groups(ctx):
        speed = [_percent(_values(ctx, label, e, lambda r, n=n: r["summary"]["test"]["speed"][n])) for n in N_UNSEEN]  # type: ignore[misc]
        proxy = [_percent(_values(ctx, label, e, lambda r, n=n: r["summary"]["test"]["proxy"][n])) for n in N_UNSEEN]  # type: ignore[misc]
        rows.append([_name(label, e), *speed, *proxy])
    header = ["model", *(f"speed {n}" for n in N_UNSEEN), *(f"proxy {n}" for n in N_UNSEEN)]
    best = winner(ctx.runs, ctx.results)
    verdict = f"Winner (rPRAE's mean speed success over 1-3 unseen words on test actions, ties by the proxy): `{best}`." if best else ""
    return "## Which pre-trained embeddings\n\nMetrics 2 and 3 on test actions by number of unseen words, every fold:\n\n" + _table(header, rows) + "\n\n" + verdict


def winner(runs: Seq[RunSpec], results: dict[str, Result]) -> str | None:
    """The embeddings whose rPRAE reads unseen words best: mean Metric 2 over 1-3 unseen words on test actions, then Metric 3."""
    scores: dict[str, tuple[float, float]] = {}
    for e in dict.fromkeys(r.embeddings for r in runs if r.label == "rprae"):
        done = [results[r.name]["summary"]["test"] for r in runs if (r.label, r.embeddings) == ("rprae", e) and r.name in results]
        if done:
            scores[e] = tuple(float(np.nanmean([t[k][n] for t in done for n in N_UNSEEN[1:]])) for k in ("speed", "proxy"))  # type: ignore[assignment]
    return max(scores, key=lambda e: scores[e]) if scores else None


def _per_word(ctx: Context) -> str:
    groups = _groups(ctx)
    words: dict[str, int] = {}
    for r in ctx.runs:
        if r.name in ctx.results:
            for w in ctx.results[r.name]["test_by_unseen_word"]:
                words[w] = r.fold
    rows = []
    for w, fold in sorted(words.items(), key=lambda x: (x[1], x[0])):
        cells = []
        for label, e in groups:
            run = next((r for r in ctx.runs if (r.label, r.embeddings, r.fold) == (label, e, fold) and r.name in ctx.results), None)
            cell = ctx.results[run.name]["test_by_unseen_word"][w] if run else None
            cells.append(f"{100 * cell['speed']:.0f} / {100 * cell['proxy']:.0f}" if cell else "–")
        rows.append([w, str(fold), *cells])
    header = ["held-out word", "fold", *(_name(label, e) for label, e in groups)]
    return "## Per held-out word\n\nSpeed success / proxy (%) on test actions over the descriptions that contain the word, from the fold that held it out:\n\n" + _table(header, rows)


def _grounding(ctx: Context) -> str:
    """Each held-out word's nearest trained word (cosine) before and after rPRAE's retrofitting, from its fold's checkpoint."""
    from rprae_train import checkpoint
    from rprae_train.figures import unit_rows
    from rprae_train.synonyms import TOKENS, WORDS, group_of, word_set

    rows = []
    for r in ctx.runs:
        if r.label != "rprae" or r.name not in ctx.results:
            continue
        model, _ = checkpoint.load_model(ctx.settings.folder(r) / "checkpoint.pt")
        held = word_set(r.fold)
        trained = [TOKENS.index(w) for w in WORDS if w not in held]
        tables = [unit_rows(model.token_vectors.numpy()), unit_rows(model.token_table().detach().numpy())]
        for w in sorted(held):
            cells = []
            for t in tables:
                sims = t[trained] @ t[TOKENS.index(w)]
                near = TOKENS[trained[int(sims.argmax())]]
                cells.append(f"{near} ({sims.max():.2f}){'' if group_of(near) == group_of(w) else ' ✗'}")
            rows.append([w, group_of(w), r.embeddings, str(r.fold), *cells])
    right = [sum("✗" not in row[4 + k] for row in rows) for k in (0, 1)]
    return (
        "## How the held-out words were read\n\n"
        "The nearest trained word (cosine) of each held-out word in the pre-trained space and after rPRAE's retrofit layer "
        "(✗: another synonym group). An unseen word can only be acted right when its vector lands among its synonyms' vectors. "
        f"Right group: {right[0]} of {len(rows)} pre-trained, {right[1]} of {len(rows)} retrofitted.\n\n"
        + _table(["word", "group", "embeddings", "fold", "nearest pre-trained", "nearest retrofitted"], rows)
    )


def _targets(ctx: Context) -> str:
    lines = []
    for e in dict.fromkeys(r.embeddings for r in ctx.runs):
        def mean(label: str, pick: Callable[[Result], float], e: str = e) -> float:
            return _stats(_values(ctx, label, e, pick))[0]

        e1 = mean("rprae", lambda r: r["summary"]["test"]["experiment1"])
        sp3 = mean("rprae", lambda r: r["summary"]["test"]["speed"]["3"])
        rp = [mean("rprae", lambda r, n=n: r["summary"]["test"]["proxy"][n]) for n in N_UNSEEN[1:]]  # type: ignore[misc]
        pp = [mean("prae", lambda r, n=n: r["summary"]["test"]["proxy"][n]) for n in N_UNSEEN[1:]]  # type: ignore[misc]
        proxy_ok = all(a >= b for a, b in zip(rp, pp)) and rp[-1] > pp[-1]
        lines += [
            f"- `{e}`: Experiment 1 on test actions at least 98%: {_met(e1 >= 0.98)} ({100 * e1:.1f}%).",
            f"- `{e}`: Metric 2 at least 93% with 3 unseen words: {_met(sp3 >= 0.93)} ({100 * sp3:.1f}%).",
            f"- `{e}`: rPRAE's proxy at or above PRAE's with 1, 2, 3 unseen words and above it with 3: {_met(proxy_ok)} "
            f"(rPRAE {' / '.join(f'{100 * v:.1f}' for v in rp)} vs PRAE {' / '.join(f'{100 * v:.1f}' for v in pp)}%).",
        ]
    lines.append("- rPRAE's DTW no worse than the paper's rPRAE in every cell with unseen words: not judged (the paper's values are not available, see above).")
    return "## Targets (test actions, means over folds)\n\n" + "\n".join(lines)


def _met(ok: bool) -> str:
    return "**met**" if ok else "**not met**"


def _figures(ctx: Context) -> str:
    if not ctx.figures:
        return "## Figures\n\nNone: the plan has no rPRAE run."
    first = next(r for r in ctx.runs if r.label == "rprae")
    names = {
        "cosine": "Cosine similarity of the 41 tokens' embeddings, pre-trained and retrofitted, ordered by synonym group (the paper's Figs. 5 and 6)",
        "pca": "PCA of the retrofitted embeddings, PC1-PC2 and PC2-PC3 (Fig. 4); crosses are the fold's unseen words",
        "trajectories": "Generated (solid) against recorded (dashed) joints for a test action described with unseen words only (Fig. 7)",
    }
    items = [f"{names[k]}:\n\n![{k}]({p.relative_to(ctx.settings.out)})" for k, p in ctx.figures.items()]
    return f"## Figures (fold {first.fold}, {first.embeddings})\n\n" + "\n\n".join(items)


def _runs(ctx: Context) -> str:
    rows = []
    for r in ctx.runs:
        res = ctx.results.get(r.name)
        rows.append([r.name, str(res["run"]["iteration"]) if res else "–", f"{res['train_seconds'] / 60:.1f}" if res else "–"])
    return "## Runs\n\nEach run's folder under `runs/` holds its checkpoint, its log.jsonl and its evaluation.json.\n\n" + _table(["run", "iterations", "training min"], rows)
