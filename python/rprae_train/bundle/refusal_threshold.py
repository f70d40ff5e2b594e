"""A bundle's refusal threshold, chosen on the Table I words that models of the same recipe never saw.

Each fold's bundle grounds its held-out words by their nearest trained word (the synonym table would give
their group, so it is not asked); a grounding is right when that word is of the held-out word's group. A fold
run's evaluation.json holds the same grounding (its `centred` reading), so a reproduction folder that keeps only
its evaluations still sets a threshold. The
threshold is the similarity that keeps the most right groundings and refuses the most wrong ones (the
largest sum of both shares, Youden's J; of equal ones the lowest, which acts more), halfway between two
observed similarities.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import rprae_rt
from rprae_rt import vocabulary
from rprae_rt.bundle import read_manifest
from rprae_rt.manifest import Refusal
from rprae_rt.model import Model
from rprae_train.bundle.export import write_manifest
from rprae_train.bundle.recipe import same_recipe
from rprae_train.evaluation import evaluation_json
from rprae_train.evaluation.evaluation_json import RunResult


@dataclass(frozen=True)
class Sample:
    word: str
    similarity: float
    right: bool


def held_out(model: Model) -> list[Sample]:
    """The synonym-table words `model` was not trained on, each grounded by its nearest trained word."""
    groups = model.manifest.groups
    return [Sample(g.word, g.similarity, groups[g.nearest] == groups[g.word]) for g in vocabulary.held_out(model)]


def samples(source: Path, target: dict[str, Any]) -> list[Sample]:
    """The held-out words of `source`, a fold's bundle folder or its run's evaluation.json, refused unless of
    the recipe of the run record `target` (the bundle whose threshold is chosen)."""
    if source.is_file():
        result = evaluation_json.read(source)
        same_recipe(target, result["run"], str(source))
        return evaluated(result, str(source))
    model = rprae_rt.load(source)
    same_recipe(target, model.manifest.training, str(source))
    return held_out(model)  # refuses a bundle that held no word out


def evaluated(result: RunResult, source: str) -> list[Sample]:
    """The held-out words of a run's evaluation, grounded as `held_out` grounds them in the run's bundle."""
    from rprae_train.data.synonym_table import group_of

    if not result["grounding"]:
        raise ValueError(f"{source}: its run held no word out")
    older = [g["word"] for g in result["grounding"] if "centred" not in g]
    if older:
        raise ValueError(
            f"{source}: an older evaluation, whose grounding of {', '.join(older)} lacks the 'centred' reading: "
            "delete it to evaluate the run's checkpoint again, or pass the run's exported bundle"
        )
    return [
        Sample(g["word"], g["centred"]["cosine"], group_of(g["centred"]["nearest"]) == g["group"])
        for g in result["grounding"]
    ]


def choose(samples: list[Sample]) -> tuple[float, str]:
    """(threshold, how it was chosen, in words) for samples with right and wrong groundings."""
    right = sorted(s.similarity for s in samples if s.right)
    wrong = sorted(s.similarity for s in samples if not s.right)
    if not right or not wrong:
        raise ValueError(
            f"choosing a threshold needs right and wrong groundings: {len(right)} right, {len(wrong)} wrong"
        )
    values = sorted({s.similarity for s in samples})
    candidates = [values[0] - 1e-3] + [(a + b) / 2 for a, b in zip(values, values[1:])]

    def score(t: float) -> float:
        return sum(s >= t for s in right) / len(right) + sum(s < t for s in wrong) / len(wrong)

    best = max(candidates, key=score)
    kept, refused = sum(s >= best for s in right), sum(s < best for s in wrong)
    return round(best, 4), (
        f"{len(samples)} held-out Table I words grounded by models of this recipe that never saw them: "
        f"keeps {kept} of {len(right)} right groundings, refuses {refused} of {len(wrong)} wrong ones"
    )


def set_threshold(bundle: Path, refusal: Refusal) -> None:
    """Write `refusal` into the manifest of the bundle folder `bundle` (atomically; nothing else changes)."""
    path = bundle / "manifest.json"
    write_manifest(path, dataclasses.replace(read_manifest(path), refusal=refusal))
