"""A reproduction's plan and its folder layout: which runs, and where each run's files are.

A run is one training of one model (rPRAE with the preset's schedule, PRAE, or
rPRAE with the other schedule: the ablation) with one embeddings on one fold for one seed. Its
folder ``OUT/runs/<name>/`` holds what `rprae train` writes (checkpoint.pt,
log.jsonl), evaluation.json once evaluated and, with a neighbour prior,
evaluation-neighbour-prior.json. Imported by reproduce, report and figures;
imports none of them.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from rprae_rt.manifest import NeighbourPrior
from rprae_train.config import Model, Schedule

EMBEDDINGS = ("minilm-l6-v2",)
FOLDS = (1, 2, 3, 4, 5)
CHECKPOINT, LOG, EVALUATION = "checkpoint.pt", "log.jsonl", "evaluation.json"
EVALUATION_PRIOR = "evaluation-neighbour-prior.json"  # the run evaluated through Settings.neighbour_prior
EVALUATION_LEXICON = "evaluation-lexicon.json"  # the run evaluated with Settings.lexicon (beyond the paper)


@dataclass(frozen=True)
class RunSpec:
    model: Model
    schedule: Schedule
    embeddings: str
    fold: int
    seed: int = 0
    ablation: bool = False  # rPRAE with the schedule its preset does not have

    @property
    def label(self) -> str:
        """rprae, prae, or rprae-joint / rprae-alternate (the ablation)."""
        return f"{self.model}-{self.schedule}" if self.ablation else self.model

    @property
    def name(self) -> str:
        return f"{self.label}-{self.embeddings}-fold{self.fold}-seed{self.seed}"


@dataclass(frozen=True)
class Settings:
    data: Path
    out: Path
    preset: str = "cpu"
    report: str = "report.md"  # the report's file name in `out`
    device: str = "cpu"  # where the runs train (rprae_train.training.train.device)
    compile: str = "auto"  # whether each run compiles its action decoder (rprae_train.training.train.compiles)
    neighbour_prior: NeighbourPrior | None = None  # each run also evaluated through it (rprae_rt.neighbour_prior)
    lexicon: bool = False  # each run also evaluated with its held-out words grounded by the lexicons

    def folder(self, spec: RunSpec) -> Path:
        return self.out / "runs" / spec.name

    @property
    def figures(self) -> Path:
        """The report's figures: figures/ for report.md, figures-NAME/ for NAME.md (reports of one folder differ)."""
        stem = Path(self.report).stem
        return self.out / ("figures" if stem == "report" else f"figures-{stem}")


@dataclass(frozen=True)
class Backend:
    """Where the runs train: "processes" (this machine, `jobs` at a time) or "ray" (tasks on the cluster at
    `address`, or on a Ray started here with `jobs` CPUs when it is None; rprae_train.reproduction.ray_cluster)."""

    name: str = "processes"
    address: str | None = None

    def __post_init__(self) -> None:
        if self.name not in ("processes", "ray"):
            raise ValueError(f"--backend is processes or ray, got {self.name!r}")
        if self.address is not None and self.name != "ray":
            raise ValueError("--address is the Ray cluster to run on: it needs --backend ray")

    def arguments(self) -> str:
        """What `rprae reproduce` is given to choose this backend."""
        if self.name == "processes":
            return ""
        return " --backend ray" + (f" --address {self.address}" if self.address else "")


def plan(
    embeddings: Sequence[str] = EMBEDDINGS,
    folds: Sequence[int] = FOLDS,
    ablation: str | None = None,
    seeds: Sequence[int] = (0,),
    schedule: Schedule = "alternate",
) -> list[RunSpec]:
    """For every seed: rPRAE (trained with `schedule`, its preset's) and PRAE for every embeddings and fold,
    and the ablation, rPRAE with the other schedule, with `ablation`'s embeddings. PRAE has no retrofit layer
    to schedule: its runs are "alternate" under every preset."""
    other = other_schedule(schedule)
    runs = []
    for seed in seeds:
        runs += [
            RunSpec(m, schedule if m == "rprae" else "alternate", e, k, seed)
            for k in folds
            for e in embeddings
            for m in ("rprae", "prae")
        ]
        if ablation is not None:
            runs += [RunSpec("rprae", other, ablation, k, seed, ablation=True) for k in folds]
    return runs


def other_schedule(schedule: Schedule) -> Schedule:
    """The ablation's schedule for a preset of `schedule`."""
    return "joint" if schedule == "alternate" else "alternate"


def iterations(log: Path) -> int:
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


def reached(settings: Settings, runs: Sequence[RunSpec], per_run: int) -> int:
    """The iterations `runs` have reached, for a progress bar: an evaluated run counts whole (its log may be in
    another plan's folder, as for a PRAE run reused), the others as far as their logs go, at most `per_run`."""
    return sum(
        per_run if (settings.folder(s) / EVALUATION).is_file() else min(iterations(settings.folder(s) / LOG), per_run)
        for s in runs
    )


def train_seconds(log: Path) -> float:
    """The training time a log.jsonl records, summed over its iterations."""
    with open(log) as f:
        return float(sum(json.loads(line)["seconds"] for line in f if line.strip()))
