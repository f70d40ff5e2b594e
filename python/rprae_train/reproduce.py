"""`rprae reproduce`: every model on every fold, trained in parallel processes, evaluated, reported.

The plan is a list of runs (model, schedule, embeddings, fold, seed). Each run is a
folder ``OUT/runs/<name>/`` holding what `rprae train` writes (checkpoint.pt,
log.jsonl) and ``evaluation.json`` (`evaluate.checkpoint_report`). A run whose
evaluation exists is done; any other is resumed from its checkpoint, so an
interrupted reproduction continues where it stopped. Runs are single-threaded
processes, `jobs` at a time: two such processes on two cores ran at full speed
each (docs/benchmarks.md), which beats one process on two threads.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import time
from collections.abc import Sequence as Seq
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rprae_train.config import Model, Schedule

EMBEDDINGS = ("glove-6b-50d", "minilm-l6-v2-pca50")
FOLDS = (1, 2, 3, 4, 5)


@dataclass(frozen=True)
class RunSpec:
    model: Model
    schedule: Schedule
    embeddings: str
    fold: int
    seed: int = 0

    @property
    def label(self) -> str:
        """rprae, prae or rprae-joint (the ablation)."""
        return self.model if self.schedule == "alternate" else f"{self.model}-{self.schedule}"

    @property
    def name(self) -> str:
        return f"{self.label}-{self.embeddings}-fold{self.fold}-seed{self.seed}"


@dataclass(frozen=True)
class Settings:
    data: Path
    out: Path
    preset: str = "cpu"
    report: str = "report.md"  # the report's file name in `out`

    def folder(self, spec: RunSpec) -> Path:
        return self.out / "runs" / spec.name


def plan(embeddings: Seq[str] = EMBEDDINGS, folds: Seq[int] = FOLDS, ablation: str | None = EMBEDDINGS[0], seeds: Seq[int] = (0,)) -> list[RunSpec]:
    """For every seed: rPRAE and PRAE for every embeddings and fold, and the joint-schedule ablation with `ablation`'s embeddings."""
    runs = []
    for seed in seeds:
        runs += [RunSpec(m, "alternate", e, k, seed) for k in folds for e in embeddings for m in ("rprae", "prae")]
        if ablation is not None:
            runs += [RunSpec("rprae", "joint", ablation, k, seed) for k in folds]
    return runs


def execute(spec: RunSpec, settings: Settings) -> dict[str, Any]:
    """Train (or resume) one run and evaluate it; returns its evaluation, also written to evaluation.json."""
    from rprae_train import config, data, embeddings, evaluate, train

    folder = settings.folder(spec)
    done = folder / "evaluation.json"
    if done.is_file():
        result: dict[str, Any] = json.loads(done.read_text())
        return result
    sequences = data.load(settings.data)
    emb = embeddings.load(spec.embeddings)
    preset = config.preset(settings.preset, model=spec.model, embed_dim=emb.dim, schedule=spec.schedule)
    ckpt = train.train(train.Run(spec.model, preset, spec.fold, spec.seed, emb), sequences, folder, resume=True, progress=False)
    result = evaluate.checkpoint_report(ckpt, sequences)
    result["name"] = spec.name
    result["label"] = spec.label
    result["train_seconds"] = _train_seconds(folder / "log.jsonl")
    _write_json(done, result)
    plain: dict[str, Any] = json.loads(json.dumps(result))  # the same keys (strings) as a finished run's file
    return plain


def run_all(runs: list[RunSpec], settings: Settings, jobs: int, *, progress: bool = True) -> dict[str, dict[str, Any]]:
    """Every run, `jobs` processes at a time, with one progress bar over all their iterations."""
    from tqdm import tqdm

    from rprae_train import config

    per_run = config.PRESETS[settings.preset].train.iterations
    results: dict[str, dict[str, Any]] = {}
    def reached() -> int:
        return sum(min(_iterations(settings.folder(s) / "log.jsonl"), per_run) for s in runs)

    bar = tqdm(total=per_run * len(runs), initial=reached(), desc="reproduce", unit="it", disable=not progress, dynamic_ncols=True)
    # spawn, not fork: torch's thread pools do not survive a fork.
    with ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures: dict[Future[dict[str, Any]], RunSpec] = {pool.submit(execute, spec, settings): spec for spec in runs}
        pending = set(futures)
        try:
            while pending:
                finished, pending = wait(pending, timeout=2.0, return_when=FIRST_COMPLETED)
                for f in finished:
                    spec = futures[f]
                    try:
                        results[spec.name] = f.result()
                    except Exception as e:
                        raise RuntimeError(f"run {spec.name} failed ({settings.folder(spec)}): {e}") from e
                running = [futures[f].fold for f in pending]
                bar.update(reached() - bar.n)
                bar.set_postfix_str(f"{len(results)}/{len(runs)} runs done" + (f", folds {sorted(set(running))} left" if running else ""))
                bar.refresh()
        except BaseException:
            for f in pending:
                f.cancel()
            raise
    bar.close()
    return results


def reproduce(settings: Settings, runs: list[RunSpec], jobs: int, *, progress: bool = True) -> Path:
    """Train and evaluate every run, draw the figures, write OUT/report.md; returns its path."""
    from rprae_train import figures, report

    start = time.perf_counter()
    results = run_all(runs, settings, jobs, progress=progress)
    figure_paths = figures.draw(settings, runs)
    context = report.Context(settings, runs, results, figure_paths, jobs, time.perf_counter() - start)
    path = settings.out / settings.report
    _write_text(path, report.render(context))
    return path


def _iterations(log: Path) -> int:
    """The last iteration a log.jsonl records (0 when there is none yet)."""
    try:
        with open(log, "rb") as f:
            f.seek(max(0, os.path.getsize(log) - 512))
            lines = f.read().splitlines()
    except FileNotFoundError:
        return 0
    for line in reversed(lines):
        try:
            return int(json.loads(line)["iteration"])
        except (ValueError, KeyError):
            continue  # a line cut by the seek or by a kill
    return 0


def _train_seconds(log: Path) -> float:
    with open(log) as f:
        return float(sum(json.loads(line)["seconds"] for line in f if line.strip()))


def _write_text(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _write_json(path: Path, value: Any) -> None:
    _write_text(path, json.dumps(value, indent=1))
