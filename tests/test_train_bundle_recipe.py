"""rprae_train.bundle.recipe: a bundle of the default bundle's recipe that holds no word out gets its refusal
threshold and neighbour prior, at export and from `rprae export` with no flags."""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import pytest

from rprae_rt import cli
from rprae_rt.bundle import read, read_manifest
from rprae_rt.manifest import Draw, Manifest, NeighbourPrior, Refusal
from rprae_train import cli as train_cli
from rprae_train.bundle import recipe
from rprae_train.bundle.export import write_manifest

pytestmark = pytest.mark.nao
REFUSAL = Refusal(0.8, "40 held-out Table I words of this recipe")
PRIOR = NeighbourPrior({"verb": Draw(0.75, 0.05)}, "commands from t.json")
QUICK = ["--no-evaluation", "--no-lexicon"]


def source_bundle(bundle: Path, folder: Path, **training: object) -> Path:
    """A copy of the bundle folder `bundle` with a threshold and a prior, its run record updated by `training`."""
    shutil.copytree(bundle, folder)
    m = read_manifest(folder / "manifest.json")
    record = {**m.training, **training}
    write_manifest(
        folder / "manifest.json", dataclasses.replace(m, refusal=REFUSAL, neighbour_prior=PRIOR, training=record)
    )
    return folder


def carried(bundle: Path, source: Path, tmp_path: Path) -> tuple[str | None, Path]:
    target = tmp_path / "b"
    shutil.copytree(bundle, target)
    return recipe.carry(target, read_manifest(source / "manifest.json"), "the default bundle"), target


def test_a_re_export_of_the_same_model_gets_the_threshold_and_prior_as_they_are(tiny_whole_bundle, tmp_path):
    why, target = carried(tiny_whole_bundle[1], source_bundle(tiny_whole_bundle[1], tmp_path / "default"), tmp_path)
    manifest = read(target).manifest  # every checksum still holds
    assert why is None and manifest.refusal == REFUSAL and manifest.neighbour_prior == PRIOR


def other_weights(manifest: Manifest) -> Manifest:
    """`manifest` as if its retrofit graph held other weights."""
    return dataclasses.replace(manifest, files={**manifest.files, "retrofit.onnx": "0" * 64})


def test_a_re_export_whose_run_record_and_word_table_differ_is_still_the_same_model(tiny_whole_bundle, tmp_path):
    source = source_bundle(tiny_whole_bundle[1], tmp_path / "default", retired_field=0.0)
    path = source / "manifest.json"
    m = read_manifest(path)
    write_manifest(path, dataclasses.replace(m, files={**m.files, "embeddings.npy": "0" * 64}))
    why, target = carried(tiny_whole_bundle[1], source, tmp_path)
    assert why is None and read_manifest(target / "manifest.json").neighbour_prior == PRIOR


def test_bundles_with_other_graphs_are_other_models():
    m = read_manifest(train_cli.DEFAULT_BUNDLE / "manifest.json")
    assert recipe.same_model(m, m) and not recipe.same_model(m, other_weights(m))
    files = {n: h for n, h in m.files.items() if n != "word_encoder.onnx"}
    assert not recipe.same_model(m, dataclasses.replace(m, files=files))


def test_another_model_of_the_recipe_names_the_one_its_prior_was_chosen_on_once(tiny_whole_bundle, tmp_path):
    source = source_bundle(tiny_whole_bundle[1], tmp_path / "default", seed=7)
    path = source / "manifest.json"
    write_manifest(path, other_weights(read_manifest(path)))
    why, target = carried(tiny_whole_bundle[1], source, tmp_path)
    manifest = read_manifest(target / "manifest.json")
    assert why is None and manifest.refusal == REFUSAL  # chosen on the recipe's folds: as it is
    run = f"seed 7, fold 0, iteration {manifest.training['iteration']}"
    note = f"commands from t.json (chosen on the default bundle: {run})"
    assert manifest.neighbour_prior == dataclasses.replace(PRIOR, chosen_on=note)
    again = tmp_path / "again"
    shutil.copytree(tiny_whole_bundle[1], again)
    write_manifest(
        again / "manifest.json",
        dataclasses.replace(read_manifest(again / "manifest.json"), training={**manifest.training, "seed": 8}),
    )
    assert recipe.carry(again, other_weights(manifest), "b") is None
    assert read_manifest(again / "manifest.json").neighbour_prior == manifest.neighbour_prior


def test_a_bundle_of_another_recipe_is_left_as_it_is(tiny_whole_bundle, tmp_path):
    source = source_bundle(tiny_whole_bundle[1], tmp_path / "default", preset="cpu-refit-arm")
    before = (tiny_whole_bundle[1] / "manifest.json").read_bytes()
    why, target = carried(tiny_whole_bundle[1], source, tmp_path)
    assert why == "is not of the recipe of the default bundle (preset 'tiny', not 'cpu-refit-arm')"
    assert (target / "manifest.json").read_bytes() == before


def test_a_fold_model_is_left_without_as_its_held_out_words_chose_the_threshold(
    tiny_whole_bundle, tiny_bundle, tmp_path
):
    why, target = carried(tiny_bundle[1], source_bundle(tiny_whole_bundle[1], tmp_path / "default"), tmp_path)
    assert why == "holds out 8 words (fold 2), as the models that chose them"
    manifest = read(target).manifest
    assert manifest.refusal is None and manifest.neighbour_prior is None


def test_export_with_no_flags_gives_a_model_of_the_default_recipe_its_threshold_and_prior(
    tiny_whole_bundle, tmp_path, monkeypatch, capsys
):
    ckpt, bundle = tiny_whole_bundle
    monkeypatch.setattr(train_cli, "DEFAULT_BUNDLE", source_bundle(bundle, tmp_path / "default"))
    out = tmp_path / "b"
    assert cli.main(["export", "--checkpoint", str(ckpt), "--out", str(out), *QUICK]) == 0
    manifest = read(out).manifest
    assert manifest.refusal == REFUSAL and manifest.neighbour_prior == PRIOR
    said = capsys.readouterr().out
    assert f"{out}: refusal threshold 0.8000 ({REFUSAL.chosen_on})" in said
    assert f"{out}: neighbour prior verb 0.75/0.05 ({PRIOR.chosen_on})" in said and "not carried" not in said


def test_export_into_the_default_bundle_itself_keeps_its_threshold_and_prior(tiny_whole_bundle, tmp_path, monkeypatch):
    ckpt, bundle = tiny_whole_bundle
    default = source_bundle(bundle, tmp_path / "default")
    monkeypatch.setattr(train_cli, "DEFAULT_BUNDLE", default)
    assert cli.main(["export", "--checkpoint", str(ckpt), "--out", str(default), *QUICK]) == 0
    manifest = read(default).manifest
    assert manifest.refusal == REFUSAL and manifest.neighbour_prior == PRIOR


def test_export_chooses_the_threshold_on_the_fold_bundles_it_is_given(
    tiny_whole_bundle, tiny_bundle, tmp_path, monkeypatch, capsys
):
    ckpt, bundle = tiny_whole_bundle
    monkeypatch.setattr(train_cli, "DEFAULT_BUNDLE", source_bundle(bundle, tmp_path / "default", preset="cpu"))
    out = tmp_path / "b"
    assert (
        cli.main(
            ["export", "--checkpoint", str(ckpt), "--out", str(out), *QUICK, "--threshold-from", str(tiny_bundle[1])]
        )
        == 0
    )
    manifest = read(out).manifest
    assert manifest.refusal is not None and manifest.refusal.chosen_on.startswith("8 held-out Table I words")
    assert manifest.neighbour_prior is None
    said = capsys.readouterr().out
    assert "the default bundle's threshold and prior are not carried; choose them with --thesaurus\n" in said


def test_export_refuses_a_bad_source_before_it_writes_anything(
    tiny_whole_bundle, tiny_bundle, tmp_path, monkeypatch, capsys
):
    ckpt = tiny_whole_bundle[0]
    out = tmp_path / "b"
    other = source_bundle(tiny_bundle[1], tmp_path / "other", preset="cpu")
    assert (
        cli.main(["export", "--checkpoint", str(ckpt), "--out", str(out), *QUICK, "--threshold-from", str(other)]) == 2
    )
    assert "not of the bundle's recipe: preset 'cpu', not 'tiny'" in capsys.readouterr().err
    thesaurus = tmp_path / "t.json"
    thesaurus.write_text(json.dumps({"groups": {"push": ["nudge"]}}))
    monkeypatch.delenv("RPRAE_DATA", raising=False)
    assert (
        cli.main(["export", "--checkpoint", str(ckpt), "--out", str(out), *QUICK, "--thesaurus", str(thesaurus)]) == 2
    )
    assert "--thesaurus acts its commands on the NAO recordings: give --data" in capsys.readouterr().err
    assert not out.exists()
