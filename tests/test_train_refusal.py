"""rprae_train.refusal: the threshold that keeps right groundings and refuses wrong ones, written into a bundle."""

from __future__ import annotations

import pytest

import rprae_rt
from rprae_rt.bundle import read
from rprae_rt.manifest import Refusal
from rprae_train import refusal
from rprae_train.refusal import Sample


def test_the_threshold_keeps_the_most_right_and_refuses_the_most_wrong():
    samples = [Sample("a", 0.95, True), Sample("b", 0.9, True), Sample("c", 0.85, True)]
    samples += [Sample("d", 0.7, False), Sample("e", 0.5, False), Sample("f", 0.97, False)]
    threshold, how = refusal.choose(samples)
    assert threshold == pytest.approx(0.775)  # halfway between the lowest right one and the wrong one below it
    assert how.endswith("keeps 3 of 3 right groundings, refuses 2 of 3 wrong ones")


def test_a_threshold_needs_right_and_wrong_groundings():
    with pytest.raises(ValueError, match="needs right and wrong groundings: 1 right, 0 wrong"):
        refusal.choose([Sample("a", 0.9, True)])


@pytest.mark.nao
def test_held_out_words_are_grounded_by_their_nearest_trained_word_and_the_threshold_lands(tiny_bundle, tmp_path):
    import shutil

    bundle = tmp_path / "b"
    shutil.copytree(tiny_bundle[1], bundle)
    model = rprae_rt.load(bundle)
    samples = refusal.held_out(model)
    assert sorted(s.word for s in samples) == sorted(set(model.manifest.groups) - set(model.manifest.trained_words))
    refusal.set_threshold(bundle, Refusal(0.5, "a test"))
    assert read(bundle).manifest.refusal == Refusal(0.5, "a test")  # every checksum still holds
