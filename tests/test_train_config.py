"""rprae_train.config: loss weights, the stop head's gradient, and configs written before a field existed."""

from __future__ import annotations

from dataclasses import replace

import pytest

from rprae_train import config
from rprae_train.config import LossWeights, TrainConfig


def test_every_preset_trains_the_stop_head_detached_with_unit_weights_and_clipped_gradients():
    for name, p in config.PRESETS.items():
        weights = LossWeights(arm=1.0) if p.model.arm_gate else LossWeights()  # the arm head's term, where it is
        assert p.train.detach_stop and p.train.loss_weights == weights and p.train.grad_clip == 1.0, name
    with pytest.raises(ValueError, match="grad_clip must be a finite number >= 0"):
        TrainConfig(grad_clip=-1.0)


def test_loss_weights_parse_from_the_command_line_form():
    assert LossWeights.parse("stop=0.1") == LossWeights(stop=0.1)
    assert LossWeights.parse(" action=2, binding=0 ") == LossWeights(action=2.0, binding=0.0)
    with pytest.raises(ValueError, match="TERM among description, action, stop, binding, crossed, arm, got 'joints=2'"):
        LossWeights.parse("joints=2")
    with pytest.raises(ValueError, match="got 'stop'"):
        LossWeights.parse("stop")
    with pytest.raises(ValueError, match="loss weight 'stop' must be a number, got 'x'"):
        LossWeights.parse("stop=x")
    for bad in ("stop=-1", "stop=inf", "stop=nan"):
        with pytest.raises(ValueError, match="loss weight 'stop' must be a finite number >= 0"):
            LossWeights.parse(bad)


def test_a_config_round_trips_and_an_older_one_reads_as_it_was_trained():
    cfg = TrainConfig(loss_weights=LossWeights(stop=0.1), detach_stop=False, unpaired="meaning")
    assert TrainConfig.from_dict(cfg.to_dict()) == cfg
    older = TrainConfig().to_dict()
    del older["loss_weights"], older["detach_stop"], older["grad_clip"], older["unpaired"]
    assert TrainConfig.from_dict(older) == TrainConfig(detach_stop=False, grad_clip=0.0)  # as it was trained then
    no_crossed = TrainConfig().to_dict()
    del no_crossed["loss_weights"]["crossed"]
    assert TrainConfig.from_dict(no_crossed) == TrainConfig()  # the term did not exist: weight 0


def test_unpaired_combinations_are_by_pattern_or_by_meaning():
    assert TrainConfig().unpaired == "pattern"
    with pytest.raises(ValueError, match="unpaired must be 'pattern' or 'meaning', got 'groups'"):
        TrainConfig(unpaired="groups")  # type: ignore[arg-type]


def test_the_decoder_refit_is_off_unless_asked_and_adds_its_iterations():
    assert TrainConfig().decoder_refit == 0 and TrainConfig(iterations=10).total_iterations == 10
    assert TrainConfig(iterations=10, decoder_refit=4).total_iterations == 14
    older = TrainConfig().to_dict()
    del older["decoder_refit"]
    assert TrainConfig.from_dict(older).decoder_refit == 0
    with pytest.raises(ValueError, match="decoder_refit must be 0 .none. or more iterations, got -1"):
        TrainConfig(decoder_refit=-1)
    assert TrainConfig().refit_noise == 0.0 and all(p.train.refit_noise == 0.0 for p in config.PRESETS.values())
    del older["refit_noise"]
    assert TrainConfig.from_dict(older).refit_noise == 0.0
    for bad in (-0.1, float("inf"), float("nan")):
        with pytest.raises(ValueError, match="refit_noise must be a finite number >= 0"):
            TrainConfig(refit_noise=bad)
    assert all(p.train.refit_weight_decay == 0.0 for p in config.PRESETS.values())
    del older["refit_weight_decay"]
    assert TrainConfig.from_dict(older).refit_weight_decay == 0.0
    for bad in (-0.1, float("inf"), float("nan")):
        with pytest.raises(ValueError, match="refit_weight_decay must be a finite number >= 0"):
            TrainConfig(refit_weight_decay=bad)


def test_the_retrofit_layer_learns_at_the_autoencoders_rate_unless_told():
    assert all(p.train.retrofit_lr is None for p in config.PRESETS.values())
    older = TrainConfig().to_dict()
    del older["retrofit_lr"]
    assert TrainConfig.from_dict(older).retrofit_lr is None
    for bad in (0.0, -1e-3, float("inf")):
        with pytest.raises(ValueError, match="retrofit_lr must be a finite number > 0"):
            TrainConfig(retrofit_lr=bad)


def test_the_cli_sets_weights_the_stop_gradient_and_n_ini_of_a_run(tmp_path):
    from rprae_rt import cli
    from rprae_train import checkpoint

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
    assert (
        cli.main(
            [
                *args,
                "--out",
                str(tmp_path / "a"),
                "--loss-weights",
                "stop=0.1",
                "--stop-gradient",
                "shared",
                "--n-ini",
                "7",
                "--unpaired",
                "meaning",
                "--decoder-refit",
                "2",
                "--refit-noise",
                "0.05",
                "--refit-weight-decay",
                "0.1",
            ]
        )
        == 0
    )
    stored = TrainConfig.from_dict(checkpoint.read(tmp_path / "a" / "checkpoint.pt")["train_config"])
    assert stored.loss_weights == LossWeights(stop=0.1) and not stored.detach_stop and stored.n_ini == 7
    assert stored.unpaired == "meaning" and stored.decoder_refit == 2 and stored.refit_noise == 0.05
    assert stored.refit_weight_decay == 0.1
    assert checkpoint.read(tmp_path / "a" / "checkpoint.pt")["iteration"] == 3  # 1 + the refit's 2
    assert cli.main([*args, "--out", str(tmp_path / "b"), "--loss-weights", "stop=-1"]) == 2
    assert cli.main([*args, "--out", str(tmp_path / "c"), "--decoder-refit", "-1"]) == 2
    assert cli.main([*args, "--out", str(tmp_path / "d"), "--refit-noise", "-0.1"]) == 2


@pytest.mark.parametrize("field", ["iterations", "batch", "n_ch", "checkpoint_every", "threads"])
def test_counts_below_one_are_refused(field):
    with pytest.raises(ValueError, match=f"{field} must be at least 1, got 0"):
        TrainConfig(**{field: 0})


def test_the_train_command_warns_of_a_run_whose_retrofit_layer_collapsed_a_part_of_speech(
    tmp_path, capsys, monkeypatch
):
    from rprae_rt import cli
    from rprae_train.model import RPRAE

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
    from rprae_train.model import RPRAE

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


def test_prae_trains_alike_under_presets_that_differ_only_in_the_retrofit_layer_it_does_not_have():
    """So that one set of PRAE runs is the baseline of cpu, cpu-noise, cpu-residual and cpu-warm (rprae_train.runs)."""
    cpu = config.preset("cpu", model="prae", embed_dim=50)
    for name in ("cpu-noise", "cpu-residual", "cpu-residual-noise", "cpu-warm"):
        assert config.preset(name, model="prae", embed_dim=50) == replace(cpu, name=name)
        assert config.preset(name, embed_dim=50) != replace(config.preset("cpu", embed_dim=50), name=name)


def test_the_residual_noise_preset_trains_rprae_jointly_and_prae_as_every_preset_does():
    assert config.preset("cpu-residual-noise", embed_dim=50).train.schedule == "joint"
    assert config.preset("cpu-residual-noise", model="prae", embed_dim=50).train.schedule == "alternate"
