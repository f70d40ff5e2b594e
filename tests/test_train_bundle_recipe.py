"""rprae_train.bundle.recipe: a bundle of the default bundle's recipe gets its refusal threshold and neighbour
prior, at export and from `rprae export` with no flags."""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import pytest

from rprae_rt.bundle import read, read_manifest
from rprae_rt.manifest import Draw, NeighbourPrior, Refusal
from rprae_train.bundle import recipe
from rprae_train.bundle.export import write_manifest

pytestmark = pytest.mark.nao
REFUSAL = Refusal(0.8, "40 held-out Table I words of this recipe")
PRIOR = NeighbourPrior({"verb": Draw(0.75, 0.05)}, "commands from t.json")


def source_bundle(tiny: Path, folder: Path, **training: object) -> Path:
    """A copy of the bundle folder `tiny` with a threshold and a prior, its run record updated by `training`."""
    shutil.copytree(tiny, folder)
    m = read_manifest(folder / "manifest.json")
    record = {**m.training, **training}
    write_manifest(
        folder / "manifest.json", dataclasses.replace(m, refusal=REFUSAL, neighbour_prior=PRIOR, training=record)
    )
    return folder


def test_a_re_export_of_the_same_model_gets_the_threshold_and_prior_as_they_are(tiny_bundle, tmp_path):
    source = source_bundle(tiny_bundle[1], tmp_path / "default")
    target = tmp_path / "b"
    shutil.copytree(tiny_bundle[1], target)
    recipe.carry(target, read_manifest(source / "manifest.json"), "default")
    manifest = read(target).manifest  # every checksum still holds
    assert manifest.refusal == REFUSAL and manifest.neighbour_prior == PRIOR


def test_another_model_of_the_recipe_says_its_prior_was_chosen_on_another_bundle(tiny_bundle, tmp_path):
    source = source_bundle(tiny_bundle[1], tmp_path / "default", seed=7, fold=0)
    target = tmp_path / "b"
    shutil.copytree(tiny_bundle[1], target)
    manifest = recipe.carry(target, read_manifest(source / "manifest.json"), "default")
    assert manifest is not None and manifest.refusal == REFUSAL  # chosen on the recipe's folds: as it is
    assert manifest.neighbour_prior == dataclasses.replace(
        PRIOR, chosen_on="commands from t.json (on default, of this recipe)"
    )


def test_a_bundle_of_another_recipe_is_left_as_it_is(tiny_bundle, tmp_path):
    source = source_bundle(tiny_bundle[1], tmp_path / "default", preset="cpu-refit-arm")
    target = tmp_path / "b"
    shutil.copytree(tiny_bundle[1], target)
    before = (target / "manifest.json").read_bytes()
    assert recipe.carry(target, read_manifest(source / "manifest.json"), "default") is None
    assert (target / "manifest.json").read_bytes() == before


def test_export_with_no_flags_gives_a_checkpoint_of_the_default_recipe_its_threshold_and_prior(
    tiny_bundle, tmp_path, monkeypatch, capsys
):
    from rprae_rt import cli
    from rprae_train import cli as train_cli

    ckpt, tiny = tiny_bundle
    monkeypatch.setattr(train_cli, "DEFAULT_BUNDLE", source_bundle(tiny, tmp_path / "default"))
    out = tmp_path / "b"
    assert cli.main(["export", "--checkpoint", str(ckpt), "--out", str(out), "--no-evaluation", "--no-lexicon"]) == 0
    manifest = read(out).manifest
    assert manifest.refusal == REFUSAL and manifest.neighbour_prior == PRIOR
    said = capsys.readouterr().out
    assert f"{out}: refusal threshold 0.8000 ({REFUSAL.chosen_on})" in said
    assert f"{out}: neighbour prior verb 0.75/0.05 ({PRIOR.chosen_on})" in said


def test_export_into_the_default_bundle_itself_keeps_its_threshold_and_prior(tiny_bundle, tmp_path, monkeypatch):
    from rprae_rt import cli
    from rprae_train import cli as train_cli

    ckpt, tiny = tiny_bundle
    default = source_bundle(tiny, tmp_path / "default")
    monkeypatch.setattr(train_cli, "DEFAULT_BUNDLE", default)
    assert (
        cli.main(["export", "--checkpoint", str(ckpt), "--out", str(default), "--no-evaluation", "--no-lexicon"]) == 0
    )
    manifest = read(default).manifest
    assert manifest.refusal == REFUSAL and manifest.neighbour_prior == PRIOR


def test_export_names_a_checkpoint_of_another_recipe_and_writes_neither(tiny_bundle, tmp_path, capsys):
    from rprae_rt import cli

    out = tmp_path / "b"
    ckpt = tiny_bundle[0]
    assert cli.main(["export", "--checkpoint", str(ckpt), "--out", str(out), "--no-evaluation", "--no-lexicon"]) == 0
    manifest = read(out).manifest
    assert manifest.refusal is None and manifest.neighbour_prior is None
    said = capsys.readouterr().out
    assert f"{out}: not of the default bundle's recipe" in said and f"{out}: refusal threshold none" in said


def test_export_chooses_the_threshold_on_the_runs_it_is_given(reproduction, tiny_bundle, tmp_path, monkeypatch):
    import json

    from rprae_rt import cli
    from rprae_train import cli as train_cli

    ckpt, tiny = tiny_bundle
    monkeypatch.setattr(train_cli, "DEFAULT_BUNDLE", source_bundle(tiny, tmp_path / "default"))
    result = json.loads((reproduction / "runs" / "rprae-glove-6b-50d-fold4-seed0" / "evaluation.json").read_text())
    result["grounding"] = [
        {"word": w, "group": g, "centred": {"nearest": n, "cosine": c}}
        for w, g, n, c in [("shove", "push", "push", 0.9), ("drag", "pull", "red", 0.6)]
    ]
    evaluation = tmp_path / "evaluation.json"
    evaluation.write_text(json.dumps(result))
    out = tmp_path / "b"
    args = ["export", "--checkpoint", str(ckpt), "--out", str(out), "--no-evaluation", "--no-lexicon"]
    assert cli.main([*args, "--threshold-from", str(evaluation)]) == 0
    manifest = read(out).manifest
    assert manifest.refusal is not None and manifest.refusal.threshold == 0.75  # between 0.6 and 0.9
    assert manifest.neighbour_prior == PRIOR  # not chosen here: the recipe's
