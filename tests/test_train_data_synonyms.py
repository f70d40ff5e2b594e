"""rprae_train.data.synonyms: Table I."""

import pytest

from rprae_train.data import synonyms


def test_forty_words_in_eight_groups_of_five_plus_bos_eos():
    assert len(synonyms.WORDS) == len(set(synonyms.WORDS)) == 40
    assert len(synonyms.TOKENS) == 41 and synonyms.TOKENS[-1] == synonyms.BOS_EOS
    assert all(len(ws) == 5 and ws[0] == g for g, ws in synonyms.GROUPS.items())


def test_word_sets_partition_the_vocabulary():
    sets = [synonyms.word_set(k) for k in range(1, 6)]
    assert all(len(s) == 8 for s in sets)
    assert set().union(*sets) == set(synonyms.WORDS)
    assert synonyms.word_set(4) >= {"tardily", "rapidly", "yank", "coral"}
    with pytest.raises(ValueError, match="1..5, got 6"):
        synonyms.word_set(6)


def test_group_of():
    assert synonyms.group_of("thrust") == "push"
    assert synonyms.group_of("olive") == "green"
    with pytest.raises(ValueError, match="'purple' is not in the vocabulary"):
        synonyms.group_of("purple")


def test_the_thesaurus_list_holds_new_words_of_every_group_each_in_one_group():
    """tests/data/thesaurus.json (WordNet 3.0): synonyms for the open-vocabulary tests, none of them Table I's."""
    import json
    from pathlib import Path

    thesaurus = json.loads((Path(__file__).parent / "data" / "thesaurus.json").read_text())
    assert "WordNet 3.0" in thesaurus["source"]
    groups = thesaurus["groups"]
    assert set(groups) == set(synonyms.GROUPS) and all(groups.values())
    words = [w for ws in groups.values() for w in ws]
    assert len(words) == len(set(words)) and not set(words) & set(synonyms.WORDS)
    assert all(w.isalpha() and w.islower() for w in words)
