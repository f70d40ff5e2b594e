"""report.md of a reproduction: Tables III-VI in the paper's shape, the embeddings comparison,
the per-word table, the figures and the configuration; its Protocol and Targets sections are
report_protocol.py's and report_targets.py's.

Every number comes from the runs' evaluation.json files (mean and sample
standard deviation over folds) or from the data itself; nothing is typed in.
"""

from __future__ import annotations

import platform
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from rprae_rt import neighbour_prior
from rprae_rt.nao import VERBS
from rprae_rt.separation import COLLAPSE_MARGIN, COLLAPSE_RATIO, describe_collapse
from rprae_train import config
from rprae_train.evaluation.evaluation_json import N_UNSEEN, SPLIT_NAMES, Pick, RunResult, WordScores, at
from rprae_train.reproduction import paper_values, report_protocol, report_targets
from rprae_train.reproduction.plan import Backend, RunSpec, Settings, other_schedule
from rprae_train.training import environment

LABELS = {
    "rprae": "rPRAE",
    "prae": "PRAE",
    "rprae-joint": "rPRAE, joint schedule (ablation)",
    "rprae-alternate": "rPRAE, Algorithm 1 (ablation)",
}


@dataclass(frozen=True)
class Context:
    settings: Settings
    runs: list[RunSpec]
    results: dict[str, RunResult]
    figures: dict[str, Path]
    jobs: int
    seconds: float  # wall time of the invocation that wrote the report
    distances: dict[str, float]  # metrics.recording_distances of the data
    backend: Backend = Backend()  # where the runs trained
    drawn: dict[str, RunResult] = field(default_factory=dict)  # runs evaluated through settings.neighbour_prior
    grounded: dict[str, RunResult] = field(default_factory=dict)  # runs evaluated with the lexicons


def render(ctx: Context) -> str:
    parts = [
        _header(ctx),
        _paper_note(),
        report_protocol.section(config.PRESETS[ctx.settings.preset], str(ctx.settings.data), ctx.distances, _over(ctx)),
        _targets(ctx),
        _reenactment(ctx),
        _table3(ctx),
        _by_unseen(
            ctx,
            "Table IV: DTW between generated and recorded trajectories (Metric 1, lower is better)",
            "dtw",
            _number,
            _paper_dtw,
        ),
        _by_unseen(ctx, "Table V: speed success (Metric 2)", "speed", _percent, _paper_speed),
        _table6(ctx),
        _by_pattern(ctx),
        _by_unseen(
            ctx,
            "The still arm: how far the arm that should stay still moves (normalized units; recordings about 0.02)",
            "still",
            _number,
        ),
        _embeddings(ctx),
        _per_run(ctx),
        _per_word(ctx),
        _grounding(ctx),
        _through_prior(ctx),
        _with_lexicon(ctx),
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


def _values(ctx: Context, label: str, embeddings: str, pick: Pick) -> list[float]:
    return [
        pick(ctx.results[r.name])
        for r in ctx.runs
        if (r.label, r.embeddings) == (label, embeddings) and r.name in ctx.results
    ]


def _stats(values: Sequence[float]) -> tuple[float, float]:
    """(mean, sample sd) over the runs that have the value (NaN: a cell with no cases in a fold)."""
    sample = report_targets.Sample.of(values)
    return sample.mean, sample.sd


def _percent(values: Sequence[float], paper_value: float | None = None) -> str:
    m, s = _stats(values)
    if m != m:
        return "–"
    return f"{100 * m:.1f} ± {100 * s:.1f}" + ("" if paper_value is None else f" ({100 * (m - paper_value):+.1f})")


def _number(values: Sequence[float], paper_value: float | None = None) -> str:
    m, s = _stats(values)
    if m != m:
        return "–"
    return f"{m:.2f} ± {s:.2f}" + ("" if paper_value is None else f" ({m - paper_value:+.2f})")


def _paper_dtw(split: str, label: str, n: str) -> tuple[str, float] | None:
    """The paper's cell for our model `label` (its text, its mean) or None where the paper has no such model."""
    cells = paper_values.tables().dtw[split].get(label)
    if cells is None:
        return None
    m, sd = cells[n]
    return f"{m:.2f} ± {sd:.2f}", m


def _paper_speed(split: str, label: str, n: str) -> tuple[str, float] | None:
    value = paper_values.tables().speed[split].get(label, {}).get(n)
    return None if value is None else (f"{100 * value:.1f}", value)


def _paper_achievement(split: str, label: str, column: str) -> tuple[str, float] | None:
    value = paper_values.tables().achievement[split].get(label, {}).get(column)
    return None if value is None else (f"{100 * value:.1f}", value)


PaperCell = Callable[[str, str, str], "tuple[str, float] | None"]


def _name(label: str, embeddings: str) -> str:
    return f"{LABELS.get(label, label)}, {embeddings}"


def _table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return "\n".join([*lines, *("| " + " | ".join(r) + " |" for r in rows)])


# --- sections --------------------------------------------------------------


def _embeddings_lines(ctx: Context) -> str:
    """One line per embeddings, with the sha256 of the 41 tokens' table; a caution where runs differ in it."""
    tables: dict[str, dict[str, list[str]]] = {}
    names: dict[str, dict[str, Any]] = {}
    for r in ctx.runs:
        if r.name in ctx.results:
            record = ctx.results[r.name]["run"]["embeddings"]
            names.setdefault(r.embeddings, record)
            tables.setdefault(r.embeddings, {}).setdefault(record["sha256"], []).append(r.name)
    lines = []
    for k, v in names.items():
        shas = tables[k]
        line = f"- `{k}`: {v['name']}, {v['dim']} dimensions, sha256 of the 41 tokens' vectors "
        if len(shas) == 1:
            lines.append(line + f"`{next(iter(shas))[:16]}…`")
            continue
        lines.append(
            line
            + " / ".join(f"`{sha[:16]}…` ({len(runs)} run{'s' * (len(runs) > 1)})" for sha, runs in shas.items())
            + ": **the runs were trained on different tables** (computed on different machines before the table "
            "was pinned), so their spread includes the tables' difference, which training amplifies like a seed's"
        )
        lines += [f"  - `{sha[:16]}…`: {', '.join(sorted(runs))}" for sha, runs in shas.items()]
    return "\n".join(lines)


def _collapsed_line(ctx: Context) -> str:
    """The rPRAE runs whose retrofit layer put a part of speech's groups on one point (Experiment 1 then about a
    third): they stay in every mean, and the reader should know which."""
    rprae = [r.name for r in ctx.runs if r.model == "rprae" and r.name in ctx.results]
    have = [name for name in rprae if "collapsed" in ctx.results[name]]
    if not have:
        return "- Collapsed retrofit layers: not measured (no rPRAE evaluation here records it)."
    flagged = {name: ctx.results[name]["collapsed"] for name in have if ctx.results[name]["collapsed"]}
    line = (
        f"- Collapsed retrofit layers (a part of speech's groups less than {COLLAPSE_MARGIN} further apart within "
        f"than between by mean cosine and less than {COLLAPSE_RATIO:g} times as far apart between as within by "
        f"cosine distance), of the {len(have)} rPRAE runs measured"
        + (f" ({len(rprae) - len(have)} more evaluated before rprae recorded it)" if len(have) < len(rprae) else "")
        + ": "
    )
    if not flagged:
        return line + "none."
    return (
        line
        + "; ".join(f"**{name}** ({describe_collapse(c)})" for name, c in flagged.items())
        + ", in every mean below as trained."
    )


def _header(ctx: Context) -> str:
    s = ctx.settings
    preset = config.PRESETS[s.preset]
    folds = sorted({r.fold for r in ctx.runs})
    train_total = sum(ctx.results[r.name]["train_seconds"] for r in ctx.runs if r.name in ctx.results)
    return "\n".join(
        [
            "# rPRAE reproduction on the real NAO data",
            "",
            f"Written by `{_command(ctx)}`",
            f"on {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, Python {platform.python_version()}, "
            f"{platform.machine()}, {_cpus()} CPUs.",
            "",
            f"- Preset `{s.preset}`: model {_model_config(preset.model.to_dict())}; training {preset.train.to_dict()} "
            "(PRAE: the same without the retrofit layer; the ablation: schedule "
            f"`{other_schedule(preset.train.schedule)}`).",
            f"- Seeds {sorted({r.seed for r in ctx.runs})}; folds {folds}; {len(ctx.runs)} runs, {_where(ctx)}.",
            f"- Training time, summed over runs (each run's iterations): {train_total / 60:.1f} "
            f"min; wall time of the invocation that wrote this report: {ctx.seconds / 60:.1f} "
            "min (a resumed reproduction counts only its own part).",
            "- Embeddings:",
            _embeddings_lines(ctx),
            _environments_line(ctx),
            _collapsed_line(ctx),
            f"- Every cell is the mean ± sample standard deviation over the runs of its model: {_over(ctx)}.",
        ]
    )


def _environments_line(ctx: Context) -> str:
    """How many runs trained under each environment: a recipe and seed give the same run only under the same one."""
    counts = Counter(
        environment.describe(ctx.results[r.name].get("environments", [])) for r in ctx.runs if r.name in ctx.results
    )
    listed = "; ".join(f"{env} ({n} run{'s' if n > 1 else ''})" for env, n in sorted(counts.items()))
    return f"- Trained under (a recipe and seed give the same run only under the same torch and CPU kernels): {listed}."


def _where(ctx: Context) -> str:
    if ctx.backend.name == "processes":
        return f"{ctx.jobs} single-threaded process{'' if ctx.jobs == 1 else 'es'} at a time"
    if ctx.backend.address:
        return f"each a Ray task on the cluster (`{ctx.backend.arguments().strip()}`)"
    return f"each a Ray task on a Ray started with {ctx.jobs} CPUs"


def _over(ctx: Context) -> str:
    seeds = {r.seed for r in ctx.runs}
    return "one run per fold" if len(seeds) == 1 else f"one run per fold and seed ({len(seeds)} seeds)"


def _paper_note() -> str:
    return (
        "## The paper's numbers\n\n"
        f"From {paper_values.tables().source} (`rprae_train/reproduction/paper_tables.json`). In every table "
        "the rows marked *paper* are the paper's "
        "values, and each of our cells of a model the paper has (rPRAE, PRAE) gives in "
        "brackets our mean minus the paper's "
        "(percentage points for rates). The paper's Table VI is a real NAO's playback; "
        "ours is the proxy (see Protocol)."
    )


def _model_config(model: dict[str, Any]) -> dict[str, Any]:
    """The preset's model; its input size is each run's embeddings' (below), not the preset's placeholder."""
    return {**model, "embed_dim": "the embeddings' dimension"}


def _command(ctx: Context) -> str:
    """The `rprae reproduce` invocation that plans these runs."""
    s = ctx.settings
    folds = ",".join(str(k) for k in sorted({r.fold for r in ctx.runs}))
    embeddings = ",".join(dict.fromkeys(r.embeddings for r in ctx.runs if not r.ablation))
    ablation = next((r.embeddings for r in ctx.runs if r.ablation), "none")
    seeds = ",".join(str(k) for k in sorted({r.seed for r in ctx.runs}))
    report = "" if s.report == "report.md" else f" --report {s.report}"
    device = "" if s.device == "cpu" else f" --device {s.device}"
    prior = "none" if s.neighbour_prior is None else neighbour_prior.spec(s.neighbour_prior)
    return (
        f"rprae reproduce --data {s.data} --out {s.out} --preset {s.preset} --folds {folds} "
        f"--embeddings {embeddings} --ablation {ablation} --seeds {seeds} --neighbour-prior {prior} "
        f"{'--lexicon' if s.lexicon else '--no-lexicon'}{report} --jobs {ctx.jobs}{device}{ctx.backend.arguments()}"
    )


def _cpus() -> int:
    import os

    return os.cpu_count() or 1


def _table3(ctx: Context) -> str:
    e1 = paper_values.tables().experiment1
    rows = [
        [
            _name(label, e),
            *(
                _percent(_values(ctx, label, e, at("summary", split, "experiment1")), e1[split])
                for split, _ in SPLIT_NAMES
            ),
        ]
        for label, e in _groups(ctx)
    ]
    rows.append(["rPRAE, *paper*", *(f"{100 * e1[split]:.1f}" for split, _ in SPLIT_NAMES)])
    return "## Table III: Experiment 1, action -> description success\n\n" + _table(
        ["model", "training actions", "test actions"], rows
    )


def _by_unseen(ctx: Context, title: str, key: str, fmt: Callable[..., str], paper_cell: PaperCell | None = None) -> str:
    return f"## {title}\n\n" + _by_unseen_tables(ctx, key, fmt, paper_cell)


def _by_unseen_tables(ctx: Context, key: str, fmt: Callable[..., str], paper_cell: PaperCell | None = None) -> str:
    """One table per action split of `key` (a summary entry by number of unseen words), with the paper's rows."""
    return "\n\n".join(
        f"{words}, by number of unseen words:\n\n"
        + _with_paper(ctx, N_UNSEEN, ("summary", split, key), fmt, paper_cell, split)
        for split, words in SPLIT_NAMES
    )


def _with_paper(
    ctx: Context,
    columns: Sequence[str],
    path: tuple[str, ...],
    fmt: Callable[..., str],
    paper_cell: PaperCell | None,
    split: str,
) -> str:
    """Our rows (the value at `path` + column, Δ to the paper's same model where it has one), then the paper's rows."""

    def ref(label: str, c: str) -> float | None:
        cell = paper_cell(split, label, c) if paper_cell else None
        return None if cell is None else cell[1]

    rows = [
        [_name(label, e), *(fmt(_values(ctx, label, e, at(*path, c)), ref(label, c)) for c in columns)]
        for label, e in _groups(ctx)
    ]
    if paper_cell is not None:
        for label in dict.fromkeys(label for label, _ in _groups(ctx)):
            cells = [paper_cell(split, label, c) for c in columns]
            if all(cells):
                rows.append([f"{LABELS[label]}, *paper*", *(c[0] for c in cells if c)])
    return _table(["model", *columns], rows)


def _table6(ctx: Context) -> str:
    columns = paper_values.tables().columns
    tables = "\n\n".join(
        f"{words}, by which parts of speech were unseen:\n\n"
        + _with_paper(ctx, columns, ("by_parts_of_speech", split), _percent, _paper_achievement, split)
        for split, words in SPLIT_NAMES
    )
    return (
        "## Table VI: task achievement, the proxy (Metric 3)\n\n"
        + tables
        + "\n\n"
        + _gain_over_prae(ctx)
        + _by_unseen_tables(ctx, "proxy", _percent)
    )


def _gain_over_prae(ctx: Context) -> str:
    """rPRAE's mean minus PRAE's in each column of Table VI (points), for each embeddings both ran with, beside
    the paper's: what the retrofit layer adds, apart from the level that both models' embeddings set."""
    t = paper_values.tables()
    groups = _groups(ctx)
    both = [e for label, e in groups if label == "rprae" and ("prae", e) in groups]
    if not both:
        return ""

    def gain(split: str, e: str, c: str) -> str:
        rprae, prae = (
            _stats(_values(ctx, label, e, at("by_parts_of_speech", split, c)))[0] for label in ("rprae", "prae")
        )
        d = rprae - prae
        return "–" if d != d else f"{100 * d:+.1f}"

    tables = []
    for split, words in SPLIT_NAMES:
        paper_row = [
            f"{100 * (t.achievement[split]['rprae'][c] - t.achievement[split]['prae'][c]):+.1f}" for c in t.columns
        ]
        rows = [[f"rPRAE − PRAE, {e}", *(gain(split, e, c) for c in t.columns)] for e in both]
        tables.append(f"{words}:\n\n" + _table(["", *t.columns], [*rows, ["rPRAE − PRAE, *paper*", *paper_row]]))
    return (
        "rPRAE's gain over PRAE (percentage points: the difference of the two models' means), ours beside the "
        "paper's:\n\n" + "\n\n".join(tables) + "\n\n"
    )


def _by_pattern(ctx: Context) -> str:
    """Each test pattern's seen-word descriptions: how often verb, arm and speed were right, per model."""
    from rprae_rt.nao import ARRANGEMENTS, arrangement_of, movement

    have = [r for r in ctx.runs if "test_by_pattern" in ctx.results.get(r.name, {})]
    patterns = sorted({int(p) for r in have for p in ctx.results[r.name]["test_by_pattern"]})
    groups = [g for g in _groups(ctx) if any((r.label, r.embeddings) == g for r in have)]
    rows = []
    for p in patterns:
        verb, arm, speed = movement(p)
        cells = []
        for label, e in groups:
            found = [
                ctx.results[r.name]["test_by_pattern"][str(p)]
                for r in have
                if (r.label, r.embeddings) == (label, e) and str(p) in ctx.results[r.name]["test_by_pattern"]
            ]
            means = (100 * float(np.mean([f[k] for f in found])) for k in ("verb", "arm", "speed"))
            cells.append(" / ".join(f"{m:.0f}" for m in means) if found else "–")
        left, right = ARRANGEMENTS[arrangement_of(p)]
        rows.append([str(p), f"{verb}, {arm} arm, {speed}", f"{left}, {right}", *cells])
    if not rows:
        return "## Test actions with seen words, by pattern\n\nNone of these runs' evaluations has it."
    return (
        "## Test actions with seen words, by pattern\n\n"
        "For each test pattern, its descriptions made of seen words only, acted in each recording's scene: how "
        "often the DTW-nearest recording has the instructed verb / the arm on the side of the instructed color's "
        "cube / the generated length the instructed speed (%, mean over the runs of a model that have it: "
        f"{len(have)} of {len(ctx.runs)}). A test pattern's movement is always a trained one (the arrangement "
        "changes the colors, not the movement): what it tests is choosing it in a new combination.\n\n"
        + _table(["pattern", "instructed", "cubes (left, right)", *(_name(label, e) for label, e in groups)], rows)
    )


def _reenactment(ctx: Context) -> str:
    rows = []
    for label, e in _groups(ctx):

        def cell(key: str, fmt: Callable[..., str], label: str = label, e: str = e) -> str:
            return fmt(_values(ctx, label, e, at("reenact", key)))

        rows.append(
            [
                _name(label, e),
                cell("movement", _percent),
                cell("speed", _percent),
                cell("dtw", _number),
                cell("still", _number),
            ]
        )
    return (
        "## Reenactment: the action autoencoder on all 432 recordings\n\n"
        "Each recording encoded and generated back from its own initial posture and image "
        "(the paper reports no such table; "
        "two recordings of the same movement are about 1.2 apart in DTW):\n\n"
        + _table(["model", "verb and arm right", "speed right", "DTW to the recording", "still arm"], rows)
    )


def _embeddings(ctx: Context) -> str:
    rows = []
    for label, e in _groups(ctx):
        speed = [_percent(_values(ctx, label, e, at("summary", "test", "speed", n))) for n in N_UNSEEN]
        proxy = [_percent(_values(ctx, label, e, at("summary", "test", "proxy", n))) for n in N_UNSEEN]
        rows.append([_name(label, e), *speed, *proxy])
    header = ["model", *(f"speed {n}" for n in N_UNSEEN), *(f"proxy {n}" for n in N_UNSEEN)]
    best = winner(ctx.runs, ctx.results)
    verdict = (
        f"Winner (rPRAE's mean speed success over 1-3 unseen words on test actions, ties by the proxy): `{best}`."
        if best
        else ""
    )
    return (
        "## Which pre-trained embeddings\n\nMetrics 2 and 3 on test actions by number of unseen words, every fold:\n\n"
        + _table(header, rows)
        + "\n\n"
        + verdict
    )


# The per-run and per-seed tables' columns: (header, pick, format of one value).
_KEY_COLUMNS: tuple[tuple[str, Pick, Callable[[float], str]], ...] = (
    ("train DTW 0", at("summary", "train", "dtw", "0"), lambda v: f"{v:.2f}"),
    ("test DTW 0", at("summary", "test", "dtw", "0"), lambda v: f"{v:.2f}"),
    ("test proxy 0", at("summary", "test", "proxy", "0"), lambda v: f"{100 * v:.1f}"),
    *((f"test speed {n}", at("summary", "test", "speed", n), lambda v: f"{100 * v:.1f}") for n in N_UNSEEN[1:]),
    *((f"test proxy {n}", at("summary", "test", "proxy", n), lambda v: f"{100 * v:.1f}") for n in N_UNSEEN[1:]),
    ("reenact verb+arm", at("reenact", "movement"), lambda v: f"{100 * v:.1f}"),
    ("Exp. 1 test", at("summary", "test", "experiment1"), lambda v: f"{100 * v:.1f}"),
)


def _per_run(ctx: Context) -> str:
    """Every run's key numbers, and with several seeds each seed's means over folds (rates in %)."""
    header = [c[0] for c in _KEY_COLUMNS]
    rows = [
        [
            _name(r.label, r.embeddings),
            str(r.fold),
            str(r.seed),
            *(f(pick(ctx.results[r.name])) for _, pick, f in _KEY_COLUMNS),
        ]
        for r in ctx.runs
        if r.name in ctx.results
    ]
    text = "## Per run\n\nRates in %; 0-3: unseen words.\n\n" + _table(["model", "fold", "seed", *header], rows)
    seeds = sorted({r.seed for r in ctx.runs})
    if len(seeds) < 2:
        return text
    rows = []
    for label, e in _groups(ctx):
        for seed in seeds:
            done = [
                ctx.results[r.name]
                for r in ctx.runs
                if (r.label, r.embeddings, r.seed) == (label, e, seed) and r.name in ctx.results
            ]
            if done:
                rows.append(
                    [
                        _name(label, e),
                        str(seed),
                        str(len(done)),
                        *(f(_stats([pick(d) for d in done])[0]) for _, pick, f in _KEY_COLUMNS),
                    ]
                )
    return text + "\n\nPer seed, means over its folds:\n\n" + _table(["model", "seed", "folds", *header], rows)


def winner(runs: Sequence[RunSpec], results: dict[str, RunResult]) -> str | None:
    """The embeddings whose rPRAE reads unseen words best: mean Metric 2 over 1-3
    unseen words on test actions, then Metric 3."""
    scores: dict[str, tuple[float, float]] = {}
    for e in dict.fromkeys(r.embeddings for r in runs if r.label == "rprae"):
        done = [
            results[r.name]["summary"]["test"]
            for r in runs
            if (r.label, r.embeddings) == ("rprae", e) and r.name in results
        ]
        if done:
            speed, proxy = (
                float(np.nanmean([t[k][n] for t in done for n in N_UNSEEN[1:]])) for k in ("speed", "proxy")
            )
            scores[e] = (speed, proxy)
    return max(scores, key=lambda e: scores[e]) if scores else None


def _per_word(ctx: Context) -> str:
    words: dict[str, int] = {}
    for r in ctx.runs:
        if r.name in ctx.results:
            for w in ctx.results[r.name]["test_by_unseen_word"]:
                words[w] = r.fold
    rows = []
    for w, fold in sorted(words.items(), key=lambda x: (x[1], x[0])):
        cells = []
        for label, e in _groups(ctx):
            found = [
                ctx.results[r.name]["test_by_unseen_word"][w]
                for r in ctx.runs
                if (r.label, r.embeddings, r.fold) == (label, e, fold) and r.name in ctx.results
            ]
            speed, proxy = (
                (float(np.mean([c[k] for c in found])) for k in ("speed", "proxy")) if found else (float("nan"),) * 2
            )
            cells.append(f"{100 * speed:.0f} / {100 * proxy:.0f}{_acted_as(w, found)}" if found else "–")
        rows.append([w, str(fold), *cells])
    header = ["held-out word", "fold", *(_name(label, e) for label, e in _groups(ctx))]
    return (
        "## Per held-out word\n\nSpeed success / proxy (%) on test actions over the descriptions "
        "that contain the word, "
        "from the fold that held it out (mean over seeds where there are several); "
        "a held-out verb acted mostly as another verb names it (the DTW-nearest recordings' verb, "
        "share of the descriptions):\n\n" + _table(header, rows)
    )


def _acted_as(word: str, found: list[WordScores]) -> str:
    """', as slide 100%' where a held-out verb's actions were mostly another verb; '' otherwise, and where an
    evaluation predates `acted_as`."""
    from rprae_train.data.synonym_table import group_of

    own = group_of(word)
    if own not in VERBS or not all("acted_as" in f for f in found):
        return ""
    shares = {v: float(np.mean([f["acted_as"][v] for f in found])) for v in VERBS}
    most = max(shares, key=lambda v: shares[v])
    return "" if most == own else f", as {most} {100 * shares[most]:.0f}%"


def _grounding(ctx: Context) -> str:
    """Each held-out word's nearest trained word (cosine) before and after rPRAE's
    retrofitting, from its run's evaluation."""
    from rprae_train.data.synonym_table import group_of

    rows = []
    for r in ctx.runs:
        if r.label != "rprae" or r.name not in ctx.results:
            continue
        for g in ctx.results[r.name]["grounding"]:
            cells = [
                f"{g[k]['nearest']} ({g[k]['cosine']:.2f}){'' if group_of(g[k]['nearest']) == g['group'] else ' ✗'}"
                for k in ("pretrained", "retrofitted")
            ]
            rows.append([g["word"], g["group"], r.embeddings, str(r.fold), str(r.seed), *cells])
    right = [sum("✗" not in row[5 + k] for row in rows) for k in (0, 1)]
    return (
        "## How the held-out words were read\n\n"
        "The nearest trained word (cosine) of each held-out word in the pre-trained space "
        "and after rPRAE's retrofit layer "
        "(✗: another synonym group). An unseen word can only be acted right when its "
        "vector lands among its synonyms' vectors. "
        f"Right group: {right[0]} of {len(rows)} pre-trained, {right[1]} of {len(rows)} retrofitted.\n\n"
        + _table(["word", "group", "embeddings", "fold", "seed", "nearest pre-trained", "nearest retrofitted"], rows)
    )


_PRIOR_COLUMNS: tuple[tuple[str, Pick], ...] = (
    *((f"Table VI {c}", at("by_parts_of_speech", "test", c)) for c in ("verb", "adj", "adv", "verb+adj+adv")),
    *((f"proxy {n} unseen", at("summary", "test", "proxy", n)) for n in ("1", "2", "3")),
    ("Exp. 1", at("summary", "test", "experiment1")),  # it reads no held-out word: the same both ways
)


def _through_prior(ctx: Context) -> str:
    """Test actions as trained and with the held-out words drawn by the neighbour prior, per model, over the runs
    evaluated both ways."""
    title = "## Through the neighbour prior\n\n"
    prior = ctx.settings.neighbour_prior
    if prior is None:
        return title + (
            "Not measured: `rprae reproduce --neighbour-prior BUNDLE` evaluates every run again with its held-out "
            "words drawn toward the trained words near them, as rprae_rt acts with a bundle that has a prior "
            "(rprae_rt.neighbour_prior)."
        )
    return title + (
        f"The prior {neighbour_prior.spec(prior)} (part=share/temperature; {prior.chosen_on}). "
        + _both_ways(ctx, ctx.drawn, "through the prior")
    )


def _with_lexicon(ctx: Context) -> str:
    """Test actions as trained and with the held-out words grounded by the lexicons, per model, over the runs
    evaluated both ways (a method beyond the paper's)."""
    title = "## With the lexicon (beyond the paper)\n\n"
    if not ctx.settings.lexicon:
        return title + (
            "Not measured: `rprae reproduce --lexicon` evaluates every run again with each held-out word that the "
            "Moby thesaurus and WordNet ground from the fold's trained words acted as the trained word they name, "
            "as rprae_rt acts with a bundle that has a lexicon (rprae_train.data.lexicon)."
        )
    return title + (
        "Table I overlaps the thesaurus (120 of its 160 same-group pairs are direct Moby links): this measures the "
        "lexicon generously. A held-out word the lexicons refuse or leave unanswered is acted from its own vector, as "
        "trained (a bundle's `act` refuses a word its lexicon refuses, unless not strict, and reads an unanswered one "
        "from its embedding). " + _both_ways(ctx, ctx.grounded, "with the lexicon")
    )


def _both_ways(ctx: Context, again: dict[str, RunResult], how: str) -> str:
    """Test actions as trained and as evaluated again (`again`, read `how`), per model, over the runs evaluated
    both ways; then Table VI's target over those runs, both ways."""
    rows, judged = [], []
    for label, e in _groups(ctx):
        both = [r.name for r in ctx.runs if (r.label, r.embeddings) == (label, e) and r.name in again]
        if both:
            cells = [
                f"{100 * _stats([pick(ctx.results[n]) for n in both])[0]:.1f} → "
                f"{100 * _stats([pick(again[n]) for n in both])[0]:.1f}"
                for _, pick in _PRIOR_COLUMNS
            ]
            rows.append([_name(label, e), str(len(both)), *cells])
            if label == "rprae":
                ways = (("as trained", ctx.results), (how, again))
                judged += [_table6_over(e, way, both, results) for way, results in ways]
    measured = sum(r.name in again for r in ctx.runs)
    targets_line = "\n\nTable VI's target over the same rPRAE runs:\n\n" + "\n".join(judged) if judged else ""
    return (
        f"Test actions (%), as trained → {how}, means over the runs evaluated both ways ({measured} of "
        f"{len(ctx.runs)}; a run is evaluated from its checkpoint, which a folder of evaluations alone lacks):\n\n"
        + _table(["model", "runs", *(c for c, _ in _PRIOR_COLUMNS)], rows)
        + targets_line
    )


def _table6_over(e: str, how: str, names: list[str], results: dict[str, RunResult]) -> str:
    """report_targets.table6 over the runs `names` only, read from `results`."""
    return report_targets.table6(
        f"{e}, {how}", lambda pick: report_targets.Sample.of([pick(results[n]) for n in names])
    )


def _targets(ctx: Context) -> str:
    def values(label: str, embeddings: str, pick: Pick) -> list[float]:
        return _values(ctx, label, embeddings, pick)

    rprae = list(dict.fromkeys(r.embeddings for r in ctx.runs if r.label == "rprae"))
    prae = {r.embeddings for r in ctx.runs if r.label == "prae"}
    return report_targets.section(values, rprae, prae, ctx.distances.get("other"))


def _figures(ctx: Context) -> str:
    first = next((r for r in ctx.runs if r.label == "rprae"), None)
    if first is None:
        return "## Figures\n\nNone: the plan has no rPRAE run."
    if not ctx.figures:
        return (
            f"## Figures\n\nNone: they are drawn from the checkpoint of `runs/{first.name}`, which is not in this "
            f"folder, and {ctx.settings.figures.name}/ holds none drawn before."
        )
    names = {
        "cosine": "Cosine similarity of the 41 tokens' embeddings, pre-trained and retrofitted, "
        "ordered by synonym group (the paper's Figs. 5 and 6)",
        "pca": "PCA of the retrofitted embeddings, PC1-PC2 and PC2-PC3 (Fig. 4); crosses are the fold's unseen words",
        "trajectories": "Generated (solid) against recorded (dashed) joints, rPRAE and PRAE, for a training action "
        "described with seen words and a test action described with unseen words only (Fig. 7)",
    }
    items = [f"{names[k]}:\n\n![{k}]({p.relative_to(ctx.settings.out)})" for k, p in ctx.figures.items()]
    return f"## Figures (fold {first.fold}, {first.embeddings})\n\n" + "\n\n".join(items)


def _runs(ctx: Context) -> str:
    rows = []
    for r in ctx.runs:
        res = ctx.results.get(r.name)
        rows.append(
            [r.name, str(res["run"]["iteration"]) if res else "–", f"{res['train_seconds'] / 60:.1f}" if res else "–"]
        )
    return (
        "## Runs\n\nEach run's folder under `runs/` holds its checkpoint, its log.jsonl and its evaluation.json; "
        "the evaluation alone is enough to report a run, so a folder that keeps only those continues the "
        "reproduction with the runs it lacks.\n\n" + _table(["run", "iterations", "training min"], rows)
    )
