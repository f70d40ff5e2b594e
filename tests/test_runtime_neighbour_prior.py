"""rprae_rt.neighbour_prior: an untrained word drawn toward the trained words of its part of speech."""

from __future__ import annotations

import numpy as np
import pytest

from rprae_rt import neighbour_prior
from rprae_rt.manifest import Draw, ManifestError, NeighbourPrior

# trained words: two verbs and an adverb, in 3 dimensions
TRAINED = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], np.float32)
PARTS = ["verb", "verb", "adverb"]


def prior(share: float, temperature: float = 0.01, part: str = "verb") -> NeighbourPrior:
    return NeighbourPrior({part: Draw(share, temperature)}, "test")


def test_no_share_and_parts_not_named_are_left_as_they_are():
    v = np.array([[0.9, 0.2, 0.1]], np.float32)
    np.testing.assert_array_equal(neighbour_prior.draw(v, ["verb"], TRAINED, PARTS, prior(0.0)), v)
    np.testing.assert_array_equal(neighbour_prior.draw(v, ["adverb"], TRAINED, PARTS, prior(1.0)), v)


def test_a_full_share_at_a_low_temperature_becomes_the_nearest_trained_word_at_the_words_own_length():
    v = np.array([[2.0, 0.4, 0.2]], np.float32)
    out = neighbour_prior.draw(v, ["verb"], TRAINED, PARTS, prior(1.0))
    np.testing.assert_allclose(out[0], [np.linalg.norm(v), 0.0, 0.0], atol=1e-4)


def test_only_trained_words_of_the_same_part_of_speech_are_neighbours():
    v = np.array([[0.1, 0.2, 0.9]], np.float32)  # nearest the adverb, but read as a verb
    out = neighbour_prior.draw(v, ["verb"], TRAINED, PARTS, prior(1.0))
    assert out[0, 2] == pytest.approx(0.0, abs=1e-4) and out[0, 1] > out[0, 0]


def test_a_share_moves_the_word_part_of_the_way():
    v = np.array([[0.0, 0.6, 0.8]], np.float32)
    half = neighbour_prior.draw(v, ["verb"], TRAINED, PARTS, prior(0.5))[0]
    full = neighbour_prior.draw(v, ["verb"], TRAINED, PARTS, prior(1.0))[0]
    np.testing.assert_allclose(half, 0.5 * v[0] + 0.5 * full, atol=1e-6)


def test_a_higher_temperature_mixes_more_neighbours():
    v = np.array([[0.8, 0.6, 0.0]], np.float32)
    sharp = neighbour_prior.draw(v, ["verb"], TRAINED, PARTS, prior(1.0, 0.01))[0]
    soft = neighbour_prior.draw(v, ["verb"], TRAINED, PARTS, prior(1.0, 10.0))[0]
    assert sharp[1] < 0.01 < soft[1]


def test_a_spec_is_parsed_and_a_bad_item_named():
    p = neighbour_prior.parse("verb=0.75/0.05, adverb=0.5/0.1", "by hand")
    assert p.parts == {"verb": Draw(0.75, 0.05), "adverb": Draw(0.5, 0.1)} and p.chosen_on == "by hand"
    with pytest.raises(ValueError, match="item 'verb=0.75' must be part=share/temperature"):
        neighbour_prior.parse("verb=0.75", "x")
    with pytest.raises(ManifestError, match=r"share must be in \[0, 1\], got 2.0"):
        neighbour_prior.parse("verb=2/0.1", "x")
    with pytest.raises(ManifestError, match="temperature must be a number > 0 finite in float32 .*, got float 0.0"):
        neighbour_prior.parse("verb=0.5/0", "x")


def test_a_prior_written_as_a_spec_parses_back_exactly():
    p = neighbour_prior.parse("verb=0.123456789/0.05,adverb=1/0.3", "by hand")
    assert neighbour_prior.spec(p) == "verb=0.123456789/0.05,adverb=1.0/0.3"
    assert neighbour_prior.parse(neighbour_prior.spec(p), "by hand") == p
