"""rprae_train.config: loss weights, the stop head's gradient, and configs written before a field existed."""

from __future__ import annotations

from dataclasses import replace

import pytest

from rprae_train import config
from rprae_train.config import LossWeights, ModelConfig, TrainConfig


def test_every_preset_trains_the_stop_head_detached_with_unit_weights_and_clipped_gradients():
    for name, p in config.PRESETS.items():
        weights = LossWeights(arm=1.0) if p.model.arm_gate else LossWeights()  # the arm head's term, where it is
        assert p.train.detach_stop and p.train.loss_weights == weights and p.train.grad_clip == 1.0, name
    with pytest.raises(ValueError, match="grad_clip must be a finite number >= 0"):
        TrainConfig(grad_clip=-1.0)


def test_loss_weights_parse_from_the_command_line_form():
    assert LossWeights.parse("stop=0.1") == LossWeights(stop=0.1)
    assert LossWeights.parse(" action=2, binding=0 ") == LossWeights(action=2.0, binding=0.0)
    shipped = config.PRESETS["cpu-refit-arm"].train.loss_weights  # the arm gate's term stays on
    assert LossWeights.parse("stop=0.1", shipped) == LossWeights(stop=0.1, arm=1.0)
    with pytest.raises(ValueError, match="TERM among description, action, stop, binding, arm, got 'joints=2'"):
        LossWeights.parse("joints=2")
    with pytest.raises(ValueError, match="got 'stop'"):
        LossWeights.parse("stop")
    with pytest.raises(ValueError, match="loss weight 'stop' must be a number, got 'x'"):
        LossWeights.parse("stop=x")
    for bad in ("stop=-1", "stop=inf", "stop=nan"):
        with pytest.raises(ValueError, match="loss weight 'stop' must be a finite number >= 0"):
            LossWeights.parse(bad)


def test_a_config_round_trips_and_an_older_one_reads_as_it_was_trained():
    cfg = TrainConfig(loss_weights=LossWeights(stop=0.1), detach_stop=False)
    assert TrainConfig.from_dict(cfg.to_dict()) == cfg
    older = TrainConfig().to_dict()
    del older["loss_weights"], older["detach_stop"], older["grad_clip"]
    assert TrainConfig.from_dict(older) == TrainConfig(detach_stop=False, grad_clip=0.0)  # as it was trained then


def test_a_config_with_retired_options_loads_where_they_hold_what_every_kept_recipe_trained_with():
    train = {**TrainConfig().to_dict(), **config.RETIRED_TRAIN, "retrofit_noise_on": ("verb", "adjective", "adverb")}
    train["loss_weights"] = {**train["loss_weights"], **config.RETIRED_LOSS}
    assert TrainConfig.from_dict(train) == TrainConfig()
    assert ModelConfig.from_dict({**ModelConfig().to_dict(), "retrofit_residual": False}) == ModelConfig()
    for part, key, value in [
        ("train", "unpaired", "meaning"),
        ("train", "retrofit_noise", 0.5),
        ("train", "joint_from", 3000),
        ("model", "retrofit_residual", True),
        ("loss", "crossed", 1.0),
    ]:
        if part == "model":
            build = lambda: ModelConfig.from_dict({**ModelConfig().to_dict(), key: value})  # noqa: E731
        elif part == "loss":
            build = lambda: TrainConfig.from_dict({**train, "loss_weights": {**train["loss_weights"], key: value}})  # noqa: E731
        else:
            build = lambda: TrainConfig.from_dict({**train, key: value})  # noqa: E731
        with pytest.raises(
            ValueError, match=rf"trained with {key}={value!r}, an experiment .* commit {config.RETIRED_AT}"
        ):
            build()


def test_the_decoder_refit_is_off_unless_asked_and_adds_its_iterations():
    assert TrainConfig().decoder_refit == 0 and TrainConfig(iterations=10).total_iterations == 10
    assert TrainConfig(iterations=10, decoder_refit=4).total_iterations == 14
    older = TrainConfig().to_dict()
    del older["decoder_refit"]
    assert TrainConfig.from_dict(older).decoder_refit == 0
    with pytest.raises(ValueError, match="decoder_refit must be 0 .none. or more iterations, got -1"):
        TrainConfig(decoder_refit=-1)


def test_the_cli_sets_the_loss_weights_and_the_decoder_refit_of_a_run(tmp_path):
    from rprae_rt import cli
    from rprae_train.training import checkpoint

    import fake_nao

    root = fake_nao.write(tmp_path / "nao", patterns=(0, 1, 3, 2, 40))
    emb = fake_nao.write_embeddings(tmp_path / "emb.txt")
    args = [
        "train",
        "--data",
        str(root),
        "--fold",
        "3",
        "--preset",
        "tiny",
        "--embeddings",
        str(emb),
        "--iterations",
        "1",
        "--quiet",
    ]
    out = ["--out", str(tmp_path / "a"), "--loss-weights", "stop=0.1", "--decoder-refit", "2"]
    assert cli.main([*args, *out]) == 0
    stored = TrainConfig.from_dict(checkpoint.read(tmp_path / "a" / "checkpoint.pt")["train_config"])
    assert stored.loss_weights == LossWeights(stop=0.1) and stored.decoder_refit == 2
    assert checkpoint.read(tmp_path / "a" / "checkpoint.pt")["iteration"] == 3  # 1 + the refit's 2
    assert cli.main([*args, "--out", str(tmp_path / "b"), "--loss-weights", "stop=-1"]) == 2
    assert cli.main([*args, "--out", str(tmp_path / "c"), "--decoder-refit", "-1"]) == 2


@pytest.mark.parametrize("field", ["iterations", "batch", "n_ch", "checkpoint_every", "threads"])
def test_counts_below_one_are_refused(field):
    with pytest.raises(ValueError, match=f"{field} must be at least 1, got 0"):
        TrainConfig(**{field: 0})


def test_the_train_command_warns_of_a_run_whose_retrofit_layer_collapsed_a_part_of_speech(
    tmp_path, capsys, monkeypatch
):
    from rprae_rt import cli
    from rprae_train.model.rprae import RPRAE

    import fake_nao

    root = fake_nao.write(tmp_path / "nao", patterns=(0, 1, 3, 2, 40))
    emb = fake_nao.write_embeddings(tmp_path / "emb.txt")
    args = ["train", "--data", str(root), "--fold", "3", "--preset", "tiny", "--embeddings", str(emb)]
    args += ["--iterations", "1", "--quiet"]
    monkeypatch.setattr(RPRAE, "collapsed_groups", lambda self, words: {})
    assert cli.main([*args, "--out", str(tmp_path / "a")]) == 0
    assert "warning" not in capsys.readouterr().err
    monkeypatch.setattr(RPRAE, "collapsed_groups", lambda self, words: {"adjective": (0.93, 0.92)})
    assert cli.main([*args, "--out", str(tmp_path / "b")]) == 0
    err = capsys.readouterr().err
    assert "warning:" in err and "onto one another (mean cosine adjectives 0.93 within" in err


def test_a_run_asked_to_stop_if_collapsed_stops_there_with_its_checkpoint_and_resumes_regardless(
    tmp_path, capsys, monkeypatch
):
    import torch

    from rprae_rt import cli
    from rprae_train.model.rprae import RPRAE

    import fake_nao

    root = fake_nao.write(tmp_path / "nao", patterns=(0, 1, 3, 2, 40))
    emb = fake_nao.write_embeddings(tmp_path / "emb.txt")
    args = ["train", "--data", str(root), "--fold", "3", "--preset", "tiny", "--embeddings", str(emb)]
    args += ["--iterations", "4", "--quiet", "--stop-if-collapsed", "3"]

    def iteration(out):
        return torch.load(out / "checkpoint.pt", weights_only=True)["iteration"]

    monkeypatch.setattr(RPRAE, "collapsed_groups", lambda self, words: {})
    assert cli.main([*args, "--out", str(tmp_path / "kept")]) == 0 and iteration(tmp_path / "kept") == 4
    capsys.readouterr()
    monkeypatch.setattr(RPRAE, "collapsed_groups", lambda self, words: {"adjective": (0.93, 0.92)})
    out = tmp_path / "stopped"
    assert cli.main([*args, "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert (
        "at iteration 3 the retrofit layer maps a part of speech's groups onto one another "
        "(mean cosine adjectives 0.93 within" in err
    )
    assert iteration(out) == 3 and len((out / "log.jsonl").read_text().splitlines()) == 3
    assert cli.main([*args, "--out", str(out), "--resume"]) == 0 and iteration(out) == 4
    assert cli.main([*args[:-1], "5", "--out", str(tmp_path / "late")]) == 2
    assert "stop_if_collapsed must be an iteration 1..4 of this run, got 5" in capsys.readouterr().err


def test_the_train_command_refuses_counts_below_one(tmp_path, capsys):
    from rprae_rt import cli

    for flag in ("--iterations", "--threads", "--checkpoint-every"):
        for bad in ("0", "-3"):
            with pytest.raises(SystemExit) as exit_:
                cli.main(["train", "--fold", "1", "--out", str(tmp_path), flag, bad])
            assert (
                exit_.value.code == 2
                and f"argument {flag}: must be a positive integer, got {bad}" in capsys.readouterr().err
            )


def test_prae_has_no_retrofit_layer_and_trains_by_the_alternate_schedule():
    """So that one set of PRAE runs is the baseline of rPRAE and of its ablation (rprae_train.reproduction.runs)."""
    for name in config.PRESETS:
        prae = config.preset(name, model="prae", embed_dim=50)
        assert not prae.model.retrofit and prae.train.schedule == "alternate" and prae.train.n_ini == 1


def test_the_presets_are_the_papers_the_shipped_recipe_its_baseline_and_the_tests():
    assert set(config.PRESETS) == {"paper", "cpu", "cpu-refit-arm", "tiny"}
    assert config.DEFAULT_PRESET == "cpu-refit-arm"
    shipped, plain = config.PRESETS["cpu-refit-arm"], config.PRESETS["cpu"]
    assert replace(shipped.model, arm_gate=False) == plain.model
    assert replace(shipped.train, decoder_refit=0, loss_weights=LossWeights()) == plain.train
