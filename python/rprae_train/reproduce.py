"""`rprae reproduce`: every run of a plan (rprae_train.plan) trained in parallel processes, evaluated, reported.

A run whose evaluation exists is done; any other is resumed from its
checkpoint, so an interrupted reproduction continues where it stopped. An
evaluation is the whole of a finished run that a report needs: a folder that
keeps only the evaluation files (docs/reproduction/runs/ in the repository)
continues a reproduction on another machine, and an evaluation written under
another recipe (model or training config) is refused, not mixed in. Runs
are single-threaded processes, `jobs` at a time: one process per core runs
each at full speed (docs/benchmarks.md), which beats one process on several
threads.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import threading
import time
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

from rprae_rt._files import write_text
from rprae_train import figures, report, results
from rprae_train.plan import EVALUATION, LOG, RunSpec, Settings, iterations, train_seconds
from rprae_train.results import RunResult


def execute(spec: RunSpec, settings: Settings) -> RunResult:
    """Train (or resume) one run and evaluate it; returns its evaluation, also written to evaluation.json."""
    from rprae_rt import nao
    from rprae_train import config, embeddings, evaluate, train

    folder = settings.folder(spec)
    done = folder / EVALUATION
    if done.is_file():
        return same_recipe(results.check(json.loads(done.read_text()), str(done)), spec, settings, str(done))
    sequences = nao.load(settings.data)
    emb = embeddings.load(spec.embeddings)
    preset = config.preset(settings.preset, model=spec.model, embed_dim=emb.dim, schedule=spec.schedule)
    ckpt = train.train(
        train.Run(spec.model, preset, spec.fold, spec.seed, emb, device=settings.device),
        sequences,
        folder,
        resume=True,
        progress=False,
    )
    result: RunResult = {
        **evaluate.checkpoint_report(ckpt, sequences),
        "name": spec.name,
        "label": spec.label,
        "train_seconds": train_seconds(folder / LOG),
    }
    write_text(done, json.dumps(result, indent=1))
    return result


def same_recipe(result: RunResult, spec: RunSpec, settings: Settings, source: str) -> RunResult:
    """`result` when it was trained as `spec` under `settings.preset` would be; else ValueError naming what differs."""
    from rprae_train import config

    run = result["run"]
    want = config.preset(
        settings.preset, model=spec.model, embed_dim=run["model_config"]["embed_dim"], schedule=spec.schedule
    )
    pairs = [
        ("preset", run["preset"], want.name),
        *_differences(
            "model_config", config.ModelConfig.from_dict(run["model_config"]).to_dict(), want.model.to_dict()
        ),
        *_differences(
            "train_config", config.TrainConfig.from_dict(run["train_config"]).to_dict(), want.train.to_dict()
        ),
    ]
    differ = [f"{name} {got!r}, this plan's {wanted!r}" for name, got, wanted in pairs if got != wanted]
    if differ:
        raise ValueError(
            f"{source} was trained under another recipe ({'; '.join(differ)}): delete its run folder to train it "
            "again, or reproduce into another --out"
        )
    return result


def _differences(part: str, got: dict[str, Any], wanted: dict[str, Any]) -> list[tuple[str, Any, Any]]:
    return [(f"{part}.{k}", got.get(k), v) for k, v in wanted.items()]


def exit_with_parent() -> None:
    """A worker's initializer: the worker ends when the reproduction that started it dies (even by SIGKILL),
    rather than train on beside the reproduction that resumes its run."""
    parent = multiprocessing.parent_process()
    if parent is None:
        return

    def watch() -> None:
        parent.join()
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def run_all(runs: list[RunSpec], settings: Settings, jobs: int, *, progress: bool = True) -> dict[str, RunResult]:
    """Every run, `jobs` processes at a time, with one progress bar over all their iterations."""
    from tqdm import tqdm

    from rprae_train import config

    per_run = config.PRESETS[settings.preset].train.iterations
    done: dict[str, RunResult] = {}

    def reached() -> int:
        return sum(min(iterations(settings.folder(s) / LOG), per_run) for s in runs)

    bar = tqdm(
        total=per_run * len(runs),
        initial=reached(),
        desc="reproduce",
        unit="it",
        disable=not progress,
        dynamic_ncols=True,
    )
    # spawn, not fork: torch's thread pools do not survive a fork.
    with ProcessPoolExecutor(
        max_workers=jobs, mp_context=multiprocessing.get_context("spawn"), initializer=exit_with_parent
    ) as pool:
        futures: dict[Future[RunResult], RunSpec] = {pool.submit(execute, spec, settings): spec for spec in runs}
        pending = set(futures)
        try:
            while pending:
                finished, pending = wait(pending, timeout=2.0, return_when=FIRST_COMPLETED)
                for f in finished:
                    spec = futures[f]
                    try:
                        done[spec.name] = f.result()
                    except Exception as e:
                        raise RuntimeError(f"run {spec.name} failed ({settings.folder(spec)}): {e}") from e
                running = [futures[f].fold for f in pending]
                bar.update(reached() - bar.n)
                bar.set_postfix_str(
                    f"{len(done)}/{len(runs)} runs done" + (f", folds {sorted(set(running))} left" if running else "")
                )
                bar.refresh()
        except BaseException:
            for f in pending:
                f.cancel()
            raise
    bar.close()
    return done


def reproduce(settings: Settings, runs: list[RunSpec], jobs: int, *, progress: bool = True) -> Path:
    """Train and evaluate every run, draw the figures, write OUT/report.md; returns its path."""
    from rprae_rt import nao
    from rprae_train import metrics

    start = time.perf_counter()
    done = run_all(runs, settings, jobs, progress=progress)
    recordings = nao.load(settings.data)
    figure_paths = figures.draw(settings, runs, recordings)
    distances = metrics.recording_distances(recordings)
    context = report.Context(settings, runs, done, figure_paths, jobs, time.perf_counter() - start, distances)
    path = settings.out / settings.report
    write_text(path, report.render(context))
    return path
