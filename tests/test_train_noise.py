"""rprae_train.noise: noise on the retrofit layer's input spares held-out words and the directions between groups."""

from __future__ import annotations

import pytest
import torch

from rprae_rt import nao
from rprae_train import config, embeddings, train
from rprae_train.folds import Fold
from rprae_train.noise import RetrofitNoise
from rprae_train.synonyms import BOS_EOS, GROUPS, PARTS_OF_SPEECH, TOKENS, word_set

import fake_nao

VECTORS = torch.randn(41, 12, generator=torch.Generator().manual_seed(0))


def index(word: str) -> int:
    return TOKENS.index(word)


def test_held_out_words_and_bos_eos_get_no_noise_and_trained_words_do():
    noise = RetrofitNoise.fit(VECTORS, Fold(3), 0.5).sample(torch.Generator().manual_seed(1))
    for t in TOKENS:
        quiet = t == BOS_EOS or t in word_set(3)
        assert (noise[index(t)].abs().max() == 0) == quiet, t


def test_noise_does_not_move_words_along_the_directions_between_trained_groups():
    fold = Fold(2)
    noise = RetrofitNoise.fit(VECTORS, fold, 1.0).sample(torch.Generator().manual_seed(1))
    for groups in PARTS_OF_SPEECH.values():
        means = [VECTORS[[index(w) for w in fold.words(g, seen=True)]].mean(dim=0) for g in groups]
        for m in means[1:]:
            assert (noise @ (m - means[0])).abs().max() < 1e-4
    assert noise.abs().max() > 0.01


def test_scale_is_a_fraction_of_the_distance_to_the_nearest_other_group():
    n = RetrofitNoise.fit(VECTORS, Fold(1), 0.5)
    rivals = [w for g in ("green", "yellow") for w in GROUPS[g] if w not in word_set(1)]
    nearest = min(float((VECTORS[index("reddish")] - VECTORS[index(w)]).norm()) for w in rivals)
    assert float(n.scale[index("reddish")]) == pytest.approx(0.5 * nearest / 12**0.5, rel=1e-5)


def test_training_draws_the_same_noise_for_a_seed_and_iteration_and_none_when_off(tmp_path):
    emb = embeddings.load(fake_nao.write_embeddings(tmp_path / "small.txt"))
    sequences = nao.load(fake_nao.write(tmp_path / "nao", patterns=(0, 1, 2, 40)))

    def trainer(model: str = "rprae", noise: float = 0.5) -> train.Trainer:
        return train.Trainer(
            train.Run(model, config.preset("tiny", model=model, embed_dim=emb.dim, retrofit_noise=noise), 2, 7, emb),
            sequences,
        )

    a, b = trainer(), trainer()
    b.iteration = 3
    first, again, later = a.noise_sample(), trainer().noise_sample(), b.noise_sample()
    assert first is not None and later is not None and torch.equal(first, again) and not torch.equal(first, later)
    assert trainer(noise=0.0).noise_sample() is None and trainer("prae").noise_sample() is None


def test_negative_noise_is_refused():
    with pytest.raises(ValueError, match="retrofit_noise must be a finite number >= 0, got -1"):
        config.TrainConfig(retrofit_noise=-1.0)


def test_only_the_named_parts_of_speech_get_noise():
    noise = RetrofitNoise.fit(VECTORS, Fold(4), 0.5, parts=("adverb",)).sample(torch.Generator().manual_seed(1))
    for t in TOKENS:
        loud = t != BOS_EOS and t not in word_set(4) and t in GROUPS["slowly"] + GROUPS["fast"]
        assert (noise[index(t)].abs().max() > 0) == loud, t


def test_unknown_parts_of_speech_are_refused_and_a_checkpoints_list_reads_back():
    with pytest.raises(
        ValueError,
        match="retrofit_noise_on must name parts of speech among verb, adjective, adverb, got \\('adverbs',\\)",
    ):
        config.TrainConfig(retrofit_noise_on=("adverbs",))
    with pytest.raises(ValueError, match="retrofit_noise_on"):
        config.TrainConfig(retrofit_noise_on=())
    cfg = config.TrainConfig(retrofit_noise=1.0, retrofit_noise_on=("adverb",))
    assert config.TrainConfig.from_dict({**cfg.to_dict(), "retrofit_noise_on": ["adverb"]}) == cfg


def test_the_noise_preset_trains_prae_exactly_as_cpu_does():
    noisy = config.preset("cpu-noise", model="rprae").train
    assert noisy.retrofit_noise > 0 and noisy.retrofit_noise_on == ("adverb",)
    assert config.preset("cpu-noise", model="prae").train == config.preset("cpu", model="prae").train
    assert config.preset("cpu-noise", model="prae").model == config.preset("cpu", model="prae").model
