"""rprae_train.bundle.refusal_threshold: the threshold that keeps right groundings and refuses wrong ones, written
into a bundle."""

from __future__ import annotations

import pytest

import rprae_rt
from rprae_rt.bundle import read
from rprae_rt.manifest import Refusal
from rprae_train.bundle import recipe, refusal_threshold
from rprae_train.bundle.refusal_threshold import Sample


def test_the_threshold_keeps_the_most_right_and_refuses_the_most_wrong():
    samples = [Sample("a", 0.95, True), Sample("b", 0.9, True), Sample("c", 0.85, True)]
    samples += [Sample("d", 0.7, False), Sample("e", 0.5, False), Sample("f", 0.97, False)]
    threshold, how = refusal_threshold.choose(samples)
    assert threshold == pytest.approx(0.775)  # halfway between the lowest right one and the wrong one below it
    assert how.endswith("keeps 3 of 3 right groundings, refuses 2 of 3 wrong ones")


def test_a_threshold_needs_right_and_wrong_groundings():
    with pytest.raises(ValueError, match="needs right and wrong groundings: 1 right, 0 wrong"):
        refusal_threshold.choose([Sample("a", 0.9, True)])


@pytest.mark.nao
def test_held_out_words_are_grounded_by_their_nearest_trained_word_and_the_threshold_lands(tiny_bundle, tmp_path):
    import shutil

    bundle = tmp_path / "b"
    shutil.copytree(tiny_bundle[1], bundle)
    model = rprae_rt.load(bundle)
    samples = refusal_threshold.held_out(model)
    assert sorted(s.word for s in samples) == sorted(set(model.manifest.groups) - set(model.manifest.trained_words))
    refusal_threshold.set_threshold(bundle, Refusal(0.5, "a test"))
    assert read(bundle).manifest.refusal == Refusal(0.5, "a test")  # every checksum still holds


@pytest.mark.nao
def test_an_evaluation_grounds_the_held_out_words_as_the_exported_bundle_does(tiny_bundle):
    from rprae_train.data.folds import Fold
    from rprae_train.evaluation import experiments
    from rprae_train.training import checkpoint

    ckpt, bundle = tiny_bundle
    model, meta = checkpoint.load_model(ckpt)
    from_evaluation = refusal_threshold.evaluated(
        {"grounding": experiments.grounding(model, Fold(meta.fold))}, "evaluation"
    )
    from_bundle = sorted(refusal_threshold.held_out(rprae_rt.load(bundle)), key=lambda s: s.word)
    assert [(s.word, s.right) for s in from_evaluation] == [(s.word, s.right) for s in from_bundle]
    # torch against onnxruntime in float32; removing the mean the words share leaves a cosine good to ~1e-4
    assert [s.similarity for s in from_evaluation] == pytest.approx([s.similarity for s in from_bundle], abs=5e-4)


def test_an_older_evaluation_without_the_centred_reading_is_refused_by_name():
    older = {"grounding": [{"word": "shove", "group": "push", "pretrained": {}, "retrofitted": {}}]}
    with pytest.raises(ValueError, match="runs/x/evaluation.json: an older evaluation, whose grounding of shove"):
        refusal_threshold.evaluated(older, "runs/x/evaluation.json")


def test_a_source_of_another_recipe_is_refused_by_name():
    bundle = {"preset": "cpu-refit-arm", "model": "rprae", "embeddings": {"name": "minilm-l6-v2 (50000 words)"}}
    recipe.same_recipe(bundle, {**bundle, "fold": 3, "seed": 1}, "fold 3")  # folds and seeds differ: one recipe
    with pytest.raises(ValueError, match="fold 3: not of the bundle's recipe: preset 'cpu', not 'cpu-refit-arm'"):
        recipe.same_recipe(bundle, {**bundle, "preset": "cpu"}, "fold 3")


@pytest.mark.nao
def test_set_threshold_reads_the_runs_evaluations(reproduction, tiny_bundle, tmp_path):
    import json
    import shutil
    import subprocess
    import sys

    bundle = tmp_path / "b"
    shutil.copytree(tiny_bundle[1], bundle)
    result = json.loads((reproduction / "runs" / "rprae-glove-6b-50d-fold4-seed0" / "evaluation.json").read_text())
    result["grounding"] = [
        {"word": w, "group": g, "centred": {"nearest": n, "cosine": c}}
        for w, g, n, c in [("shove", "push", "push", 0.9), ("reddish", "red", "red", 0.8), ("drag", "pull", "red", 0.6)]
    ]
    evaluation = tmp_path / "evaluation.json"
    evaluation.write_text(json.dumps(result))
    rprae = [sys.executable, "-m", "rprae_rt.cli", "set-threshold", str(bundle), "--from", str(evaluation)]
    res = subprocess.run(rprae, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert read(bundle).manifest.refusal == Refusal(
        0.7,
        "3 held-out Table I words grounded by models of this recipe that never saw them: "
        "keeps 2 of 2 right groundings, refuses 1 of 1 wrong ones",
    )
    result["run"]["preset"] = "cpu"
    evaluation.write_text(json.dumps(result))
    res = subprocess.run(rprae, capture_output=True, text=True)
    assert res.returncode == 2 and f"{evaluation}: not of the bundle's recipe: preset 'cpu'" in res.stderr


@pytest.mark.nao
def test_set_threshold_names_a_source_that_is_not_json(tiny_bundle, tmp_path):
    import subprocess
    import sys

    bad = tmp_path / "evaluation.json"
    bad.write_text("{")
    rprae = [sys.executable, "-m", "rprae_rt.cli", "set-threshold", str(tiny_bundle[1]), "--from", str(bad)]
    res = subprocess.run(rprae, capture_output=True, text=True)
    assert res.returncode == 2 and f"{bad}: not an evaluation.json" in res.stderr and "Traceback" not in res.stderr
