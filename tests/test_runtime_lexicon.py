"""rprae_rt.lexicon: a bundle's lexicon table, read and checked, and how act() grounds and acts through it."""

from __future__ import annotations

import gzip
import json

import numpy as np
import pytest
from tests import bundles

import rprae_rt
from rprae_rt import lexicon, vocabulary

GROUP_OF = {"push": "push", "shove": "push", "pull": "pull", "red": "red", "slowly": "slowly"}


def table_bytes(words, groups=("pull", "push", "red"), trained=("pull", "push", "shove"), **extra) -> bytes:
    doc = {"format": 1, "groups": list(groups), "trained": list(trained), "sources": ["thesaurus", "wordnet"]}
    return gzip.compress(json.dumps({**doc, "words": words, **extra}).encode())


def test_a_table_maps_a_word_to_its_group_and_the_trained_word_it_is_acted_as():
    t = lexicon.Table.from_bytes(
        table_bytes({"nudge": [1, 0, 2, "thesaurus: linked with shove"], "blue": [-1, 1, -1, "a colour"]}),
        "lexicon.json.gz",
        GROUP_OF,
    )
    assert t.get("nudge") == lexicon.Entry("push", "thesaurus", "shove", "thesaurus: linked with shove")
    assert t.get("blue") == lexicon.Entry(None, "wordnet", None, "a colour")
    assert t.get("crimson") is None and len(t) == 2


@pytest.mark.parametrize(
    "data, message",
    [
        (b"not gzip", "not a gzip-compressed JSON"),
        (gzip.compress(b"[1, 2]"), "a lexicon table is a JSON object"),
        (gzip.compress(b'{"format": 1, "format": 2}'), "the key 'format' is given twice in one object"),
        (table_bytes({}, format=2), "a lexicon table of format 2; this runtime reads format 1"),
        (table_bytes({}, format=True), "of format True"),
        (gzip.compress(b'{"format": 1, "groups": "push", "trained": [], "sources": []}'), "groups must be a list"),
        (table_bytes({}, sources=["embeddings"]), "sources are some of thesaurus, wordnet"),
        (table_bytes({})[:-6], "truncated, or bytes after its end"),
        (table_bytes({}) + b"junk", "truncated, or bytes after its end"),
        (table_bytes({"nudge": [9, 0, 2, "x"]}), "'nudge' must be a lower-case word"),
        (table_bytes({"nudge": [1, 0, 2, ""]}), "'nudge' must be"),
        (table_bytes({"nudge": [1, 5, 2, "x"]}), "'nudge' must be"),
        (table_bytes({"nudge": [1, 0, -1, "x"]}), "'nudge' must be"),
        (table_bytes({"Nudge": [1, 0, 2, "x"]}), "'Nudge' must be"),
        (table_bytes({"nudge": [1.0, 0, 2, "x"]}), "'nudge' must be"),
        (table_bytes({"nudge": [1, 0, 0, "x"]}), "'nudge' reads as push but is acted as 'pull'"),
        (table_bytes({}, groups=["blue"]), "names 'blue'"),
        (table_bytes({}, trained=["tug"]), "names 'tug'"),
        (gzip.compress(b" " * (lexicon.MAX_BYTES + 1)), "more than"),
    ],
)
def test_a_bad_table_is_refused_naming_the_file_and_the_entry(data, message):
    with pytest.raises(ValueError, match="^lexicon.json.gz: ") as e:
        lexicon.Table.from_bytes(data, "lexicon.json.gz", GROUP_OF)
    assert message in str(e.value)


@pytest.fixture(scope="module")
def default():
    m = rprae_rt.load(rprae_rt.DEFAULT_BUNDLE)
    assert m.manifest.lexicon is not None and m.lexicon is not None, "the default bundle carries a lexicon"
    return m


def test_the_default_bundle_grounds_ordinary_synonyms_through_its_lexicon(default):
    nudge, crimson, sluggishly = default.ground("nudge crimson sluggishly")
    assert (nudge.group, nudge.source) == ("push", "thesaurus") and "linked with" in nudge.evidence
    assert (crimson.group, sluggishly.group) == ("red", "slowly")
    assert all(g.nearest in default.manifest.trained_words and g.similarity == 1.0 for g in (nudge, crimson))
    assert "acted as" in nudge.why() and nudge.evidence in nudge.why()


def test_a_word_grounded_by_the_lexicon_is_acted_as_its_trained_word(default, tmp_path):
    a = default.act("nudge crimson sluggishly")
    assert {g.source for g in a.grounding} <= {"thesaurus", "wordnet"}
    as_trained = default.act(" ".join(g.nearest for g in a.grounding))
    np.testing.assert_array_equal(a.joints, as_trained.joints)
    without = rprae_rt.load(bundles.without_lexicon(tmp_path / "b"))  # the embeddings read nudge otherwise
    assert without.ground("nudge")[0].group != "push"


def test_inflections_read_as_their_lemma(default):
    pushed, slid = default.ground("pushed slid")
    assert (pushed.group, slid.group) == ("push", "slide") and "form of" in pushed.evidence


def test_unrelated_words_and_other_senses_of_a_trained_word_are_not_grounded_by_the_lexicon(default):
    said = {w: default.lexicon.get(w) for w in ("crime", "horde", "abstinence", "fasting", "banana")}
    assert all(e is None or e.group is None for e in said.values()), said


@pytest.mark.parametrize(
    "text, word, why",
    [
        ("push table fast", "table", "its embedding reads it as red, but WordNet lists table as no adjective"),
        (
            "push blorf fast",
            "blorf",
            "no word this bundle knows: outside its lexicon, and its word encoder reads it only in pieces",
        ),
        ("push red qwzx", "qwzx", "no word this bundle knows"),
    ],
)
def test_an_unrelated_word_or_nonsense_is_refused_not_read_as_its_nearest_group(default, text, word, why):
    """Before, the embeddings read "table" as red (0.87) and "blorf" as yellow (0.89), above the threshold."""
    with pytest.raises(ValueError, match=f"'{word}': {why}"):
        default.act(text)
    (g,) = default.ground(word)
    assert g.refused.startswith(why)


@pytest.mark.parametrize("text, word", [("push blue fast", "blue"), ("lift red fast", "lift")])
def test_a_colour_or_movement_that_is_not_the_bundles_is_refused_naming_why(default, text, word):
    with pytest.raises(ValueError, match=f"'{word}': WordNet: {word}") as e:
        default.act(text)
    assert "strict=False" in str(e.value)
    (g,) = default.ground(word)
    assert g.refused and "refused" in g.why()


def test_without_strict_a_refused_word_is_guessed_from_its_embedding(default):
    a = default.act("push blue fast", strict=False)
    assert a.grounding[1].source == "embeddings" and a.grounding[1].refused


def test_a_lexicon_file_changed_after_its_checksum_is_refused(tmp_path):
    b = bundles.copy(tmp_path / "b")
    (b / "lexicon.json.gz").write_bytes(table_bytes({}))
    with pytest.raises(ValueError, match="lexicon.json.gz"):
        rprae_rt.load(b)


def test_the_manifest_names_a_lexicon_among_its_files(tmp_path):
    b = bundles.copy(tmp_path / "b")
    bundles.edit_manifest(b, lambda m: m.__setitem__("lexicon", {"table": "missing.json.gz", "source": "x"}))
    with pytest.raises(ValueError, match="lexicon: 'missing.json.gz' is not one of the files"):
        rprae_rt.load(b)
    bundles.edit_manifest(b, lambda m: m.__setitem__("lexicon", {"table": "lexicon.json.gz"}))
    with pytest.raises(ValueError, match="lexicon must be an object with table and source"):
        rprae_rt.load(b)


def test_a_bundle_given_a_lexicon_reads_through_it(tmp_path):
    b = bundles.copy(tmp_path / "b")
    bundles.write_file(b, "lex.json.gz", _small_table())
    bundles.edit_manifest(b, lambda m: m.__setitem__("lexicon", {"table": "lex.json.gz", "source": "a test"}))
    m = rprae_rt.load(b)
    a = m.act("nudge red fast")
    assert a.grounding[0].group == "push" and a.grounding[0].nearest == "shove"
    np.testing.assert_array_equal(a.joints, m.act("shove red fast").joints)
    assert vocabulary.pretrained_nearest(m, "nudge") == ("shove",)  # without a word encoder: its vector is shove's
    with pytest.raises(ValueError, match="'azure': a colour this bundle lacks; and the bundle, without a word enc"):
        m.act("push azure fast", strict=False)


def _small_table() -> bytes:
    m = rprae_rt.load(rprae_rt.DEFAULT_BUNDLE).manifest
    groups = sorted(set(m.groups.values()))
    trained = sorted(m.trained_words)
    words = {
        "nudge": [groups.index("push"), 0, trained.index("shove"), "thesaurus: linked with shove"],
        "azure": [-1, 1, -1, "a colour this bundle lacks"],
    }
    return table_bytes(words, groups=groups, trained=trained)
