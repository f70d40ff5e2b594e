"""What a bundle takes from its recipe rather than from its own weights: the refusal threshold, chosen on the
recipe's fold runs (rprae_train.bundle.refusal_threshold), and the neighbour prior, chosen on a bundle of the
recipe (rprae_train.bundle.neighbour_prior). `rprae export` carries both from the default bundle into a bundle of
its recipe that holds no word out, so that exporting the default bundle's checkpoint gives the default bundle in
one command.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from rprae_rt.bundle import read_manifest
from rprae_rt.manifest import Manifest
from rprae_train.bundle.export import write_manifest

RECIPE = ("preset", "model", "embeddings")  # what makes two runs one recipe, whatever their fold and seed


def differences(target: dict[str, Any], source: dict[str, Any]) -> list[str]:
    """How the run record `source` is not of the recipe of the run record `target`, in words (none: one recipe)."""
    return [
        f"{k} {_part(source, k)!r}, not {_part(target, k)!r}" for k in RECIPE if _part(target, k) != _part(source, k)
    ]


def same_recipe(target: dict[str, Any], source: dict[str, Any], where: str) -> None:
    """ValueError naming `where` when the run record `source` is not of the target bundle's recipe."""
    if differ := differences(target, source):
        raise ValueError(f"{where}: not of the bundle's recipe: " + ", ".join(differ))


def _part(record: dict[str, Any], key: str) -> Any:
    """A record's `key`; for the embeddings, their name (a record also stores their dimension and sha256)."""
    value = record.get(key)
    return value.get("name") if isinstance(value, dict) else value


def carry(bundle: Path, given: Manifest, name: str) -> str | None:
    """Give the bundle folder `bundle` the refusal threshold and neighbour prior of `given`, the manifest of the
    bundle `name` (read before `bundle` was written: they may be one folder), when both are of one recipe and
    `bundle` holds no word out; returns why not, None when carried. A fold's model is left without: the
    threshold was chosen on the folds' held-out words, its own among them. The prior was chosen on the bundle
    `given` describes: carried to another model, its `chosen_on` names that one (once, however often carried)."""
    path = bundle / "manifest.json"
    target = read_manifest(path)
    if differ := differences(given.training, target.training):
        return f"is not of the recipe of {name} ({', '.join(differ)})"
    if held_out := set(target.groups) - set(target.trained_words):
        return f"holds out {len(held_out)} words (fold {target.training.get('fold')}), as the models that chose them"
    prior = given.neighbour_prior
    if prior is not None and not same_model(target, given) and CHOSEN_ON not in prior.chosen_on:
        run = ", ".join(f"{k} {given.training.get(k)}" for k in ("seed", "fold", "iteration"))
        prior = dataclasses.replace(prior, chosen_on=f"{prior.chosen_on}{CHOSEN_ON}{name}: {run})")
    write_manifest(path, dataclasses.replace(target, refusal=given.refusal, neighbour_prior=prior))
    return None


def same_model(a: Manifest, b: Manifest) -> bool:
    """Whether two bundles hold one model: the same graphs, by their manifests' sha256. The word table, tokenizer,
    lexicon and run record do not decide it: a re-export's table may differ by a float16 step where the
    pre-trained vectors were computed under another torch, and its run record by the fields a later version
    retired."""
    graphs = {n for n in a.files if n.endswith(".onnx")}
    return graphs == {n for n in b.files if n.endswith(".onnx")} and all(a.files[n] == b.files[n] for n in graphs)


CHOSEN_ON = " (chosen on "
