"""rprae_rt.manifest: a bundle's manifest is read field by field, and every bad field is named."""

from __future__ import annotations

import copy
import json
from typing import Any

import pytest

import rprae_rt
from rprae_rt.manifest import FORMAT_VERSION, Manifest, ManifestError

SHIPPED = json.loads((rprae_rt.DEFAULT_BUNDLE / "manifest.json").read_text())


def edited(path: str, value: Any) -> dict[str, Any]:
    """The shipped manifest with the field at `path` ("a:b": key b of field a) set to `value` (None for absent)."""
    d = copy.deepcopy(SHIPPED)
    *parents, last = path.split(":")
    target = d
    for p in parents:
        target = target[p]
    if value is None:
        del target[last]
    else:
        target[last] = value
    return d


def test_the_shipped_manifest_reads_back_unchanged():
    m = Manifest.from_dict(SHIPPED)
    assert m.format_version == FORMAT_VERSION and m.words_per_command == 3
    assert list(m.parts_of_speech) == ["verb", "adjective", "adverb"]
    assert m.part_of_speech("slowly") == "adverb" and m.part_of_speech("green") == "adjective"
    assert m.to_dict() == SHIPPED


def test_object_nouns_are_optional_for_older_bundles():
    assert Manifest.from_dict(edited("object_nouns", None)).object_nouns == []
    assert "cube" in Manifest.from_dict(SHIPPED).object_nouns


def test_a_refusal_threshold_is_optional():
    assert Manifest.from_dict(edited("refusal", None)).refusal is None
    assert -1.0 <= Manifest.from_dict(SHIPPED).refusal.threshold <= 1.0


def test_a_neighbour_prior_is_optional_and_reads_back():
    assert Manifest.from_dict(edited("neighbour_prior", None)).neighbour_prior is None
    d = edited("neighbour_prior", {"parts": {"verb": {"share": 0.75, "temperature": 0.05}}, "chosen_on": "x"})
    m = Manifest.from_dict(d)
    assert m.neighbour_prior is not None and m.neighbour_prior.parts["verb"].share == 0.75
    assert m.to_dict() == d


def test_a_word_encoder_is_optional_and_names_two_of_the_files():
    assert Manifest.from_dict(edited("word_encoder", None)).word_encoder is None
    encoder = Manifest.from_dict(SHIPPED).word_encoder
    assert encoder is not None and {encoder.graph, encoder.tokenizer} <= set(SHIPPED["files"])


@pytest.mark.parametrize(
    "path, value, message",
    [
        ("format_version", 1, "unknown bundle format version 1"),
        ("stop_threshold", float("nan"), "stop_threshold must be a probability strictly between 0 and 1, got nan"),
        ("stop_threshold", 1.0, "stop_threshold must be a probability"),
        ("stop_threshold", "0.5", "stop_threshold must be a probability"),
        ("max_steps", 1, r"max_steps must be an integer in \[2, 10000\], got int 1"),
        ("max_steps", 10**30, r"max_steps must be an integer in \[2, 10000\], got int 1000000000000000000000000000000"),
        ("max_steps", True, "max_steps must be an integer"),
        ("refusall", {"threshold": 0.5, "chosen_on": "x"}, r"unknown field 'refusall' \(did you mean 'refusal'\?\)"),
        ("word_encoder:extra", "x", "word_encoder has an unknown field 'extra'"),
        ("initial_posture", [1e39] + [0.0] * 9, r"initial_posture\[0\] must be a number finite in float32"),
        ("initial_posture", [0.0] * 9 + [1.5], r"initial_posture\[9\] is 1.5: joints are in normalized units"),
        ("scenes:red,yellow", [0.0, -1e39] + [0.0] * 8, r"scenes\['red,yellow'\]\[1\] must be a number finite in"),
        ("bos_eos", [1e300, 0.0], r"bos_eos\[0\] must be a number finite in float32"),
        ("opset", 17.0, "opset must be an integer"),
        ("files", ["retrofit.onnx"], "files must be a JSON object, got list"),
        ("files", None, "missing files"),
        ("files:/etc/passwd", "0" * 64, "files: '/etc/passwd' is not a plain file name in the bundle folder"),
        ("files:..", "0" * 64, "files: '..' is not a plain file name"),
        ("files:retrofit.onnx", "abc", r"files\['retrofit.onnx'\] must be a sha256 in 64 lowercase hex digits"),
        ("groups", None, "missing groups"),
        ("groups", [], "groups must be a JSON object, got list"),
        ("groups:push", 3, r"groups\['push'\] must be a non-empty string, got int 3"),
        ("groups:push", "blue", "groups' values: 'blue' not in parts_of_speech"),
        ("words", [], "words must be a non-empty list of strings"),
        ("words", ["push", "push"], "words lists 'push' twice"),
        ("trained_words", ["push", "zzz"], "trained_words: 'zzz' not in words"),
        ("bos_eos", [0.0, float("inf")], r"bos_eos\[1\] must be a number finite in float32 .*, got inf"),
        ("bos_eos", [], "bos_eos is empty"),
        ("initial_posture", [0.0] * 9, "initial_posture must be 10 numbers, got list"),
        (
            "scenes:redyellow",
            [0.0] * 10,
            "scenes: key 'redyellow' must be 'left,right' with two of the colors red, green, yellow",
        ),
        ("scenes:red,blue", [0.0] * 10, "scenes: key 'red,blue' must be"),
        ("scenes:red,yellow", [0.0] * 3, r"scenes\['red,yellow'\] must be 10 numbers"),
        ("tokens", ["push", "pull"], "bos_eos_token '<BOS/EOS>' is not one of the tokens"),
        ("colors", ["red", "blue"], "colors: 'blue' not in parts_of_speech"),
        ("parts_of_speech:adverb", ["slowly", "push"], "parts_of_speech must list each group once"),
        ("evaluation", [1], "evaluation must be a JSON object"),
        ("object_nouns", "cube", "object_nouns must be a list of strings"),
        ("object_nouns", ["cube", "cube"], "object_nouns lists 'cube' twice"),
        ("object_nouns", ["Cube"], "object_nouns: 'Cube' must be a lowercase word outside the synonym table"),
        ("object_nouns", ["red"], "object_nouns: 'red' must be a lowercase word"),
        ("word_encoder", "word_encoder.onnx", "word_encoder must be a JSON object or null, got str"),
        ("word_encoder:tokenizer", None, "word_encoder: missing tokenizer"),
        ("word_encoder:graph", "other.onnx", "word_encoder: 'other.onnx' is not one of the files"),
        ("word_encoder:source", "", r"word_encoder.source must be a non-empty string"),
        ("refusal:threshold", 2, r"refusal.threshold must be a cosine in \[-1, 1\], got 2"),
        ("refusal:threshold", "0.5", r"refusal.threshold must be a cosine"),
        ("refusal:chosen_on", None, "refusal must be an object with threshold and chosen_on"),
        ("neighbour_prior", {"parts": {}}, "neighbour_prior must be an object with parts and chosen_on"),
        (
            "neighbour_prior",
            {"parts": {"verb": {"share": 0.5}}, "chosen_on": "x"},
            r"neighbour_prior.parts\['verb'\] must be an object with share and temperature",
        ),
        (
            "neighbour_prior",
            {"parts": {"verb": {"share": -0.1, "temperature": 0.1}}, "chosen_on": "x"},
            r"neighbour_prior.parts\['verb'\].share must be in \[0, 1\], got -0.1",
        ),
        (
            "neighbour_prior",
            {"parts": {"verb": {"share": 0.5, "temperature": float("inf")}}, "chosen_on": "x"},
            "temperature must be a number > 0 finite in float32 .*, got float inf",
        ),
        (
            "neighbour_prior",
            {"parts": {"verb": {"share": 0.5, "temperature": 1e-300}}, "chosen_on": "x"},
            "temperature must be a number > 0 finite in float32",
        ),
        (
            "neighbour_prior",
            {"parts": {"noun": {"share": 0.5, "temperature": 0.1}}, "chosen_on": "x"},
            "neighbour_prior.parts: 'noun' not in parts_of_speech",
        ),
    ],
)
def test_a_bad_field_is_named(path, value, message):
    with pytest.raises(ManifestError, match=message):
        Manifest.from_dict(edited(path, value))


@pytest.mark.parametrize("value", [None, [], "manifest", 3])
def test_a_manifest_that_is_not_an_object(value):
    with pytest.raises(ManifestError, match="must be a JSON object"):
        Manifest.from_dict(value)


def test_deeply_nested_json_is_a_clear_error(tmp_path):
    bundle = tmp_path / "deep"
    bundle.mkdir()
    (bundle / "manifest.json").write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(ValueError, match="manifest.json: not a bundle manifest .JSON nested too deeply."):
        rprae_rt.load(bundle)
