"""A report's Protocol says what the preset's configuration has, and nothing it lacks."""

from __future__ import annotations

from dataclasses import replace

from rprae_train import protocol
from rprae_train.config import PRESETS


def test_the_retrofit_noise_is_stated_for_a_preset_that_has_it():
    assert protocol.noise(PRESETS["cpu"]) == "" and protocol.noise(PRESETS["paper"]) == ""
    said = protocol.noise(PRESETS["cpu-noise"])
    assert "(parts of speech: adverb) before the retrofit layer" in said and "about 0.5 x as long" in said


def test_a_residual_retrofit_layer_the_joint_schedule_and_a_warm_up_are_stated_where_the_preset_has_them():
    def recipe(name: str) -> str:
        return protocol.recipe(PRESETS[name])

    assert recipe("cpu") == "" and recipe("cpu-noise") == ""
    assert "residual" in recipe("cpu-residual") and "joint schedule" not in recipe("cpu-residual")
    assert "residual" in recipe("cpu-residual-noise") and "the joint schedule" in recipe("cpu-residual-noise")
    assert "alone for the first 2,000 iterations" in recipe("cpu-warm") and "residual" not in recipe("cpu-warm")


def test_it_says_which_combinations_the_binding_loss_does_not_treat_as_unpaired():
    assert protocol.unpaired(PRESETS["cpu"]) == "combinations of the same action pattern"
    assert "descriptions mean the same" in protocol.unpaired(PRESETS["cpu-meaning"])


def test_it_says_when_the_action_decoder_was_refitted():
    assert "decoder_refit" not in protocol.stop_and_clip(PRESETS["cpu-meaning"])
    said = protocol.stop_and_clip(PRESETS["cpu-meaning-refit"])
    assert "after Algorithm 1's 12,000 iterations the action decoder is re-initialized" in said
    assert "alone for 6,000 more" in said
    assert "noise" not in said.split("alone for")[1].split(";")[0]


def test_it_states_the_refit_noise_and_weight_decay():
    p = PRESETS["cpu-refit"]
    noisy = replace(p, name="noisy", train=replace(p.train, refit_noise=0.05, refit_weight_decay=0.1))
    assert (
        "alone for 6,000 more on the frozen action encoder's latent with Gaussian noise of standard deviation 0.05 "
        "on each dimension, with AdamW's weight decay 0.1 (" in protocol.stop_and_clip(noisy)
    )


def test_it_says_when_the_action_decoder_gates_the_arms():
    assert protocol.arm_gate(PRESETS["cpu-refit"]) == ""
    said = protocol.arm_gate(PRESETS["cpu-refit-arm"])
    assert "an arm head on it gates each arm" in said and "loss weight 1;" in said


def test_the_section_names_the_data_the_preset_and_what_each_cell_averages():
    distances = {"same pattern": 1.22, "other speed": 1.71, "other": 41.81}
    said = protocol.section(PRESETS["cpu-refit-arm"], "data/nao", distances, "one run per fold")
    assert said.startswith("## Protocol\n")
    assert "(`data/nao`)" in said and "1.22 for the same pattern" in said and "41.81 for another" in said
    assert "the `cpu-refit-arm` preset is smaller than the paper's" in said and said.endswith("one run per fold.")
    assert "the `paper` preset is the paper's" in protocol.section(PRESETS["paper"], "d", distances, "x")
