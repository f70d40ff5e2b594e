"""rprae_rt.act / rprae_rt.describe on the default bundle shipped inside the package."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from tests import bundles

import rprae_rt
from rprae_rt import bundle as bundle_files
from rprae_rt import default, nao, separation, vocabulary


def test_the_default_bundle_ships_checked_and_small():
    b = bundle_files.read(rprae_rt.DEFAULT_BUNDLE)  # every sha256 checked
    assert sum(f.stat().st_size for f in b.path.iterdir()) <= 30_000_000  # the word encoder is 23 MB of it
    training = b.manifest.training
    assert (training["fold"], training["actions"], training["preset"], training["model"]) == (
        0,
        "all",
        "cpu-refit-arm",
        "rprae",
    )
    assert sorted(b.manifest.trained_words) == sorted(w for w in b.manifest.groups)  # every word trained on


def test_the_manifest_carries_the_bundles_own_evaluation():
    evaluation = bundle_files.read(rprae_rt.DEFAULT_BUNDLE).manifest.evaluation
    assert evaluation["fold"] == 0 and evaluation["actions_trained_on"] == "all"
    for split in ("train", "test"):
        row = evaluation["summary"][split]
        assert 0.0 <= row["experiment1"] <= 1.0 and row["dtw"]["0"] > 0
        assert row["speed"]["3"] is None  # no word was held out, so no case has unseen words


def test_act_works_right_after_install():
    a = rprae_rt.act("push red fast")
    assert a.words == ("push", "red", "fast") and a.joints.shape == (a.steps, 10) and a.joints.dtype == np.float32
    assert rprae_rt.act("push red fast").joints.tobytes() == a.joints.tobytes()  # the loaded model is reused
    assert default.model() is default.model(rprae_rt.DEFAULT_BUNDLE)


def test_a_command_with_words_never_paired_with_actions_is_grounded():
    a = rprae_rt.act("thrust cardinal swiftly", scene=("red", "green"))
    trained = set(default.model().manifest.trained_words)
    assert [g.word for g in a.grounding] == ["thrust", "cardinal", "swiftly"] and all(
        g.nearest in trained for g in a.grounding
    )
    crimson = rprae_rt.act("shove crimson hastily", scene=("red", "green"))  # two words outside Table I
    assert [default.model().manifest.groups[g.nearest] for g in crimson.grounding] == ["push", "red", "fast"]


def test_the_shipped_neighbour_prior_draws_new_verbs_and_adverbs_but_never_a_trained_word():
    m = default.model()
    prior = m.manifest.neighbour_prior
    assert prior is not None and set(prior.parts) == {"verb", "adverb"} and "thesaurus" in prior.chosen_on
    words, parts = ["press", "red", "quickly"], ["verb", "adjective", "adverb"]
    assert m._drawn(m._embed(words), words, parts)[1] == [0]  # in evaluation (act_batch): press, outside Table I
    press = rprae_rt.act("press red quickly")
    assert press.drawn == () and press.grounding[0].nearest in m.manifest.trained_words  # act(): as it was read


@pytest.fixture(scope="module")
def by_embeddings(tmp_path_factory):
    """The default bundle without its lexicon: words outside the synonym table grounded by embeddings alone."""
    return rprae_rt.load(bundles.without_lexicon(tmp_path_factory.mktemp("b") / "b"))


def test_a_weakly_grounded_word_is_refused_with_its_best_guesses_unless_not_strict(by_embeddings):
    threshold = by_embeddings.manifest.refusal.threshold
    with pytest.raises(ValueError, match=r"'push vermilion fast' is refused: .* read 'vermilion' at similarity 0\.5"):
        by_embeddings.act("push vermilion fast", scene=("red", "green"))
    guessed = by_embeddings.act("push vermilion fast", scene=("red", "green"), strict=False)
    vermilion = guessed.grounding[1]
    assert vermilion.similarity < threshold and vermilion.guesses[0] == (vermilion.nearest, vermilion.similarity)
    assert len({default.model().manifest.groups[w] for w, _ in vermilion.guesses}) == 3
    assert rprae_rt.act("shove reddish swiftly", scene=("red", "green")).words[1] == "reddish"  # Table I: never weak


def test_words_whose_nearest_give_a_part_twice_take_the_parts_the_command_leaves_them(by_embeddings):
    # nudge and gently are both nearest a colour ('tawny'); the command's verb and adverb are missing
    with pytest.raises(ValueError, match=r"'nudge red gently' is refused: .* read 'nudge' at similarity 0\.[0-4]"):
        by_embeddings.act("nudge red gently", scene=("red", "green"))
    guessed = by_embeddings.act("nudge red gently", scene=("red", "green"), strict=False)
    assert [(g.word, g.part_of_speech, g.assigned) for g in guessed.grounding] == [
        ("nudge", "verb", True),
        ("red", "adjective", False),
        ("gently", "adverb", True),
    ]
    with pytest.raises(
        ValueError,
        match=r"gives 2 words for the verb \('push' and 'pull'\).* 'nudge' -> adjective yellow "
        r"\(embeddings: nearest trained word 'tawny', similarity 0\.[5-9]",
    ):
        by_embeddings.act("push pull nudge", scene=("red", "green"), strict=False)  # a table word keeps its part


def test_the_lexicon_grounds_what_the_embeddings_misread(by_embeddings):
    assert by_embeddings.ground("nudge")[0].group != "push"
    (nudge,) = default.model().ground("nudge")
    assert (nudge.group, nudge.source) == ("push", "thesaurus")


VERBS, SPEEDS = ("push", "pull", "slide"), ("slowly", "fast")


def seen_word_commands():
    """Every scene, verb, color in the scene and speed, in the base words: 72 commands, the side of the color's cube."""
    for scene in default.model().scenes:
        for verb in VERBS:
            for arm, color in zip(("left", "right"), scene):
                for speed in SPEEDS:
                    yield scene, f"{verb} {color} {speed}", (verb, arm, speed)


@pytest.mark.nao
def test_every_seen_word_command_moves_the_right_arm_the_right_way_at_the_right_speed(nao_behaviors):
    """Metric 3's proxy on the shipped model: verb and arm of the DTW-nearest recording, speed by length."""
    from rprae_rt import dtw
    from rprae_train.evaluation import metrics

    recordings = [r.joints for r in nao_behaviors]
    commands = list(seen_word_commands())
    assert len(commands) == 72
    actions = [rprae_rt.act(text, scene=scene) for scene, text, _ in commands]
    nearest = dtw.matrix([a.joints for a in actions], recordings).argmin(axis=1)
    achieved = [
        nao.movement(nao_behaviors[k].pattern)[:2] == want[:2] and (a.steps <= 30) == (want[2] == "fast")
        for a, k, (_, _, want) in zip(actions, nearest, commands)
    ]
    assert np.mean(achieved) >= 0.95, [c[1:] for c, ok in zip(commands, achieved) if not ok]
    still = [metrics.still_arm_motion(a.joints, arm) for a, (_, _, (_, arm, _)) in zip(actions, commands)]
    assert max(still) < 0.02  # the other arm stays as still as in the recordings (~0.02; 0.000 measured: the arm gate)


def test_describe_of_act_names_the_commands_groups():
    groups = default.model().manifest.groups
    commands = list(seen_word_commands())
    named = [
        [groups.get(w) for w in rprae_rt.describe(rprae_rt.act(text, scene=scene).joints, scene=scene).split()]
        == text.split()
        for scene, text, _ in commands
    ]
    assert np.mean(named) >= 0.95, [c[1] for c, ok in zip(commands, named) if not ok]


@pytest.mark.nao
def test_describe_of_every_recording_names_its_description_groups(nao_behaviors):
    groups = default.model().manifest.groups

    def names_its_groups(r) -> bool:
        words = rprae_rt.describe(r.joints, scene=(r.left_color, r.right_color)).split()
        return [groups.get(w) for w in words] == list(r.groups)

    assert np.mean([names_its_groups(r) for r in nao_behaviors]) >= 0.95  # the shipped model: 100% measured


def test_bundle_argument_takes_a_path_or_a_model(tiny_bundle):
    path = tiny_bundle[1]
    by_path = rprae_rt.act("push red fast", bundle=path)
    by_model = rprae_rt.act("push red fast", bundle=rprae_rt.load(path))
    np.testing.assert_array_equal(by_path.joints, by_model.joints)
    with pytest.raises(FileNotFoundError, match="no bundle at"):
        rprae_rt.act("push red fast", bundle=path.parent / "nowhere")


def test_default_act_and_describe_need_no_torch():
    code = (
        "import sys; sys.modules['torch'] = None\n"
        "import rprae_rt, json\n"
        "a = rprae_rt.act('push red fast')\n"
        "print(json.dumps([a.steps, rprae_rt.describe(a.joints)]))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    steps, text = json.loads(out.stdout)
    assert steps >= 2 and len(text.split()) >= 1


def test_cli_act_uses_the_default_model():
    out = subprocess.run(
        [sys.executable, "-m", "rprae_rt.cli", "act", "push red fast", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert result["words"] == ["push", "red", "fast"] and len(result["joints"]) == result["steps"]


def test_the_retrofit_keeps_the_trained_groups_apart():
    sep = vocabulary.separation(default.model())
    after = sep["retrofitted"]
    within = after["within a group"]
    assert within > after["between groups, same part of speech"] and within > after["between parts of speech"]
    assert set(sep) == {"pre-trained", "retrofitted"}
    for part in ("verb", "adjective", "adverb"):
        # A collapsed run's colours: 0.97 within, 0.96 between (docs/reproduction/notebook.md).
        assert after[f"{part}s: within a group"] > after[f"{part}s: between groups"] + separation.COLLAPSE_MARGIN, part
    assert separation.collapsed(after) == {}
