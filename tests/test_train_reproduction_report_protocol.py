"""A report's Protocol says what the preset's configuration has, and nothing it lacks."""

from __future__ import annotations

from dataclasses import replace

from rprae_train.config import PRESETS
from rprae_train.reproduction import report_protocol


def test_the_joint_schedule_is_stated_where_the_preset_has_it():
    joint = replace(PRESETS["cpu"], name="joint", train=replace(PRESETS["cpu"].train, schedule="joint"))
    assert report_protocol.recipe(PRESETS["cpu"]) == "" and "the joint schedule" in report_protocol.recipe(joint)


def test_it_says_when_the_action_decoder_was_refitted():
    assert "re-initialized" not in report_protocol.stop_and_clip(PRESETS["cpu"])
    said = report_protocol.stop_and_clip(PRESETS["cpu-refit-arm"])
    assert "after Algorithm 1's 12,000 iterations the action decoder is re-initialized" in said
    assert "alone for 6,000 more on the frozen action encoder's latent (" in said


def test_it_says_when_the_action_decoder_gates_the_arms():
    assert report_protocol.arm_gate(PRESETS["cpu"]) == ""
    said = report_protocol.arm_gate(PRESETS["cpu-refit-arm"])
    assert "an arm head on it gates each arm" in said and "loss weight 1;" in said


def test_the_section_names_the_data_the_preset_and_what_each_cell_averages():
    distances = {"same pattern": 1.22, "other speed": 1.71, "other": 41.81}
    said = report_protocol.section(PRESETS["cpu-refit-arm"], "data/nao", distances, "one run per fold")
    assert said.startswith("## Protocol\n")
    assert "combinations of the same action pattern are not treated as unpaired" in said
    assert "(`data/nao`)" in said and "1.22 for the same pattern" in said and "41.81 for another" in said
    assert "the `cpu-refit-arm` preset is smaller than the paper's" in said and said.endswith("one run per fold.")
    assert "the `paper` preset is the paper's" in report_protocol.section(PRESETS["paper"], "d", distances, "x")
