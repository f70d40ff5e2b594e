"""rprae_train.evaluation.synonym_commands: thesaurus-synonym commands over every scene, acted and scored by the
proxy."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from rprae_rt import default
from rprae_train.evaluation import synonym_commands
from rprae_train.evaluation.synonym_commands import Command

SCENE = ("red", "yellow")


def test_every_part_of_speech_set_is_replaced_and_every_word_used():
    todo = synonym_commands.commands({"push": ["nudge"], "red": ["crimson", "scarlet"]}, [SCENE])
    base = [c for c in todo if not c.replaced]
    assert len(base) == 3 * 2 * 2 and all(c.scene == SCENE for c in todo)
    assert Command("nudge crimson fast", SCENE, ("push", "red", "fast"), ("verb", "adjective")) in todo
    assert Command("nudge scarlet fast", SCENE, ("push", "red", "fast"), ("verb", "adjective")) in todo
    assert Command("push scarlet slowly", SCENE, ("push", "red", "slowly"), ("adjective",)) in todo
    assert not [c for c in todo if "adverb" in c.replaced]  # no adverb in this thesaurus
    assert len([c for c in todo if c.replaced == ("verb",)]) == 2 * 2  # push with red or yellow, two speeds


@pytest.mark.nao
def test_the_base_words_are_achieved_and_a_refusal_is_a_failure(nao_behaviors):
    model = default.model()
    todo = [c for c in synonym_commands.commands({"push": ["nudge"]}, model.scenes) if not c.replaced]
    assert all(o.achieved and o.refused is None for o in synonym_commands.run(model, todo, nao_behaviors))
    refused = Command("push green fast", SCENE, ("push", "green", "fast"), ())  # green is not in the scene
    (outcome,) = synonym_commands.run(model, [refused], nao_behaviors)
    assert not outcome.achieved and "not in the scene" in outcome.refused


@pytest.mark.nao
def test_the_command_prints_the_achieved_share_by_number_of_thesaurus_words(nao_data, tmp_path):
    (tmp_path / "t.json").write_text(json.dumps({"groups": {"fast": ["rapidly"]}}))  # a Table I word: trained on
    res = subprocess.run(
        [sys.executable, "-m", "rprae_rt.cli", "synonyms", "--thesaurus", str(tmp_path / "t.json")],
        capture_output=True,
        text=True,
        env={**os.environ, "RPRAE_DATA": str(nao_data)},
        timeout=300,
    )
    assert res.returncode == 0, res.stderr
    assert "| 0 | 72 | 100.0% | 0.0% | 0.0% |" in res.stdout and "| 1 | 36 |" in res.stdout
