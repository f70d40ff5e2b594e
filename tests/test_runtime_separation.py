"""rprae_rt.separation: groups kept apart, a part of speech whose groups collapsed, bad shapes."""

from __future__ import annotations

import numpy as np
import pytest

from rprae_rt import separation

GROUPS = ["push", "push", "pull", "pull", "red", "red", "green", "green"]
PARTS = ["verb"] * 4 + ["adjective"] * 4


def vectors(collapse_colors: bool) -> np.ndarray:
    rng = np.random.default_rng(0)
    centres = {g: rng.normal(size=16) for g in dict.fromkeys(GROUPS)}
    if collapse_colors:
        centres["green"] = centres["red"]
    return np.stack([centres[g] + 0.05 * rng.normal(size=16) for g in GROUPS])


def test_groups_kept_apart_have_not_collapsed():
    measured = separation.separation(vectors(False), GROUPS, PARTS)
    assert measured["within a group"] > 0.9 and measured["adjectives: between groups"] < 0.5
    assert separation.collapsed(measured) == {}


def test_a_part_of_speech_whose_groups_lie_on_one_point_is_named_with_its_cosines():
    found = separation.collapsed(separation.separation(vectors(True), GROUPS, PARTS))
    assert list(found) == ["adjective"]
    within, between = found["adjective"]
    assert within > 0.9 and between > within - separation.COLLAPSE_MARGIN


@pytest.mark.parametrize(
    ("within", "between"),
    [
        (0.9997, 0.853),  # GloVe 50d's retrofitted adverbs on a run with Experiment 1 at 100%: tight, a little apart
        (0.4, 0.0),  # groups spread wide but as far from one another as unrelated words
    ],
)
def test_groups_apart_by_either_measure_have_not_collapsed(within, between):
    assert separation.collapsed({"adverbs: within a group": within, "adverbs: between groups": between}) == {}


@pytest.mark.parametrize(("within", "between"), [(0.978, 0.973), (0.933, 0.928), (float("nan"), float("nan"))])
def test_groups_close_by_both_measures_have_collapsed(within, between):
    found = separation.collapsed({"adjectives: within a group": within, "adjectives: between groups": between})
    assert list(found) == ["adjective"]


def test_a_collapse_is_described_in_one_wording_every_message_shares():
    found = {"adjective": (0.934, 0.921), "verb": (0.5, 0.45)}
    assert (
        separation.describe_collapse(found) == "adjectives 0.93 within, 0.92 between; verbs 0.50 within, 0.45 between"
    )


def test_one_group_and_part_per_vector():
    with pytest.raises(ValueError, match="8 vectors for 7 groups and 8 parts of speech"):
        separation.separation(vectors(False), GROUPS[:7], PARTS)
