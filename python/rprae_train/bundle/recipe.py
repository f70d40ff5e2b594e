"""What a bundle takes from its recipe rather than from its own weights: the refusal threshold, chosen on the
recipe's fold runs (rprae_train.bundle.refusal_threshold), and the neighbour prior, chosen on a bundle of the
recipe (rprae_train.bundle.neighbour_prior). `rprae export` carries both from the default bundle into a bundle of
its recipe, so that exporting the default bundle's checkpoint gives the default bundle in one command.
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
    value = record.get(key)
    return value.get("name") if isinstance(value, dict) else value


def carry(bundle: Path, given: Manifest, name: str) -> Manifest | None:
    """Give the bundle folder `bundle` the refusal threshold and neighbour prior of `given`, the manifest of the
    bundle `name` (read before `bundle` was written: they may be one folder), when both are of one recipe
    (written atomically); returns the manifest written, None when the recipes differ. The prior was chosen on
    that bundle itself: a bundle of another model says so in its `chosen_on`."""
    path = bundle / "manifest.json"
    target = read_manifest(path)
    if differences(target.training, given.training):
        return None
    prior = given.neighbour_prior
    if prior is not None and target.training != given.training:
        prior = dataclasses.replace(prior, chosen_on=f"{prior.chosen_on} (on {name}, of this recipe)")
    manifest = dataclasses.replace(target, refusal=given.refusal, neighbour_prior=prior)
    write_manifest(path, manifest)
    return manifest
