"""A bundle that does not fit its manifest, or whose files change after they were checked, is refused with an
error that names the file, field or graph: at load(), or, for what only a run shows, before its output is used."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest
from onnx import TensorProto, helper, numpy_helper

import bundles
import rprae_rt
from rprae_rt import bundle as bundle_files


@pytest.fixture
def bundle(tmp_path):
    return bundles.copy(tmp_path / "bundle")


@pytest.fixture
def encoder_bundle(tmp_path):
    return bundles.copy(tmp_path / "bundle", encoder=True)


def test_the_copy_loads_and_acts(bundle):
    assert rprae_rt.load(bundle).act("push red fast").words == ("push", "red", "fast")


def test_a_key_given_twice_is_refused(bundle):
    text = (bundle / "manifest.json").read_text()
    (bundle / "manifest.json").write_text(text.replace('"max_steps": 50', '"max_steps": 50, "max_steps": 40', 1))
    with pytest.raises(ValueError, match="manifest.json: the key 'max_steps' is given twice in one object"):
        rprae_rt.load(bundle)


def test_an_integer_too_long_to_read_is_a_clear_error(bundle):
    text = (bundle / "manifest.json").read_text()
    (bundle / "manifest.json").write_text(text.replace('"max_steps": 50', '"max_steps": ' + "9" * 5000, 1))
    with pytest.raises(ValueError, match="manifest.json: not valid JSON .*digits"):
        rprae_rt.load(bundle)


def test_a_manifest_that_is_a_link_is_refused(bundle, tmp_path):
    outside = tmp_path / "elsewhere.json"
    (bundle / "manifest.json").rename(outside)
    (bundle / "manifest.json").symlink_to(outside)
    with pytest.raises(ValueError, match="manifest.json: a bundle file must be a regular file inside the bundle"):
        rprae_rt.load(bundle)


def test_an_embeddings_header_is_checked_before_anything_is_allocated(bundle):
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(header, {"descr": "<f2", "fortran_order": False, "shape": (10**13, 384)})
    bundles.write_file(bundle, "embeddings.npy", header.getvalue() + b"\0" * 64)
    with pytest.raises(
        ValueError, match=r"embeddings.npy: must be a float table of shape \(\d+, 384\).*10000000000000"
    ):
        rprae_rt.load(bundle)


def test_a_truncated_embeddings_table_is_refused(bundle):
    data = (bundle / "embeddings.npy").read_bytes()
    bundles.write_file(bundle, "embeddings.npy", data[:-100])
    with pytest.raises(ValueError, match=r"embeddings.npy: holds \d+ bytes of data for its float16 .*truncated"):
        rprae_rt.load(bundle)


def test_a_graph_with_external_data_is_refused(bundle):
    def external(model):
        tensor = model.graph.initializer[0]
        tensor.data_location = TensorProto.EXTERNAL
        tensor.external_data.add(key="location", value="weights.bin")
        tensor.ClearField("raw_data")

    bundles.edit_graph(bundle, "retrofit.onnx", external)
    with pytest.raises(ValueError, match="retrofit.onnx: a tensor keeps its data in another file .ONNX external data"):
        rprae_rt.load(bundle)


def test_a_graph_that_is_not_onnx_is_named(bundle):
    bundles.write_file(bundle, "action_encoder.onnx", b"\x08\x08" + b"\xff" * 20)
    with pytest.raises(ValueError, match="action_encoder.onnx: not an ONNX graph"):
        rprae_rt.load(bundle)


def test_a_renamed_input_is_named_at_load(bundle):
    def rename(model):
        model.graph.input[0].name = "x"
        for node in model.graph.node:
            node.input[:] = ["x" if i == "vectors" else i for i in node.input]

    bundles.edit_graph(bundle, "retrofit.onnx", rename)
    with pytest.raises(
        ValueError, match=r"retrofit.onnx: its inputs must be vectors \(float\); the graph has x \(float\)"
    ):
        rprae_rt.load(bundle)


def test_a_missing_output_is_named_at_load(bundle):
    bundles.edit_graph(bundle, "action_decoder.onnx", lambda model: model.graph.output.pop())
    with pytest.raises(ValueError, match=r"action_decoder.onnx: its outputs must be joints \(float\), stop \(float\)"):
        rprae_rt.load(bundle)


def _slice(axis: int, end: int):
    """An output's first `end` entries along `axis`."""
    starts, ends, axes = (
        numpy_helper.from_array(np.array([v], np.int64), f"slice_{n}")
        for n, v in (("starts", 0), ("ends", end), ("axes", axis))
    )
    return (
        lambda old, new: [helper.make_node("Slice", [old, "slice_starts", "slice_ends", "slice_axes"], [new])],
        starts,
        ends,
        axes,
    )


@pytest.mark.parametrize(
    "graph, output, axis, end, message",
    [
        (
            "retrofit.onnx",
            "embedded",
            1,
            50,
            r"retrofit.onnx: its output 'embedded' has shape \(1, 50\) where the "
            r"bundle needs \(1, 384\)",
        ),
        ("action_decoder.onnx", "joints", 2, 7, r"action_decoder.onnx: its output 'joints' has shape \(1, 50, 7\)"),
        ("action_decoder.onnx", "stop", 1, 20, r"action_decoder.onnx: its output 'stop' has shape \(1, 20\)"),
        (
            "action_encoder.onnx",
            "z",
            1,
            20,
            r"action_encoder.onnx: its output 'z' has shape \(1, 20\) where .* \(1, 100\)",
        ),
        (
            "description_decoder.onnx",
            "tokens",
            1,
            2,
            r"description_decoder.onnx: its output 'tokens' has shape \(1, 2\)",
        ),
    ],
)
def test_an_output_of_the_wrong_shape_is_named_at_load(bundle, graph, output, axis, end, message):
    nodes, *extra = _slice(axis, end)
    bundles.map_output(bundle, graph, output, nodes, *extra)
    with pytest.raises(ValueError, match=message):
        rprae_rt.load(bundle)


def _times(value: float):
    c = numpy_helper.from_array(np.array(value, np.float32), "times")
    return (lambda old, new: [helper.make_node("Mul", [old, "times"], [new])]), c


@pytest.mark.parametrize(
    "value, message",
    [
        (float("nan"), "action_decoder.onnx: its output 'joints' is not finite"),
        (1e30, r"action_decoder.onnx: its joints leave the normalized range \[-1, 1\]"),
    ],
)
def test_an_action_that_is_not_one_is_refused(bundle, value, message):
    bundles.map_output(bundle, "action_decoder.onnx", "joints", *_times(value))
    with pytest.raises(ValueError, match=message):
        rprae_rt.load(bundle)


def test_a_description_decoder_token_outside_the_tokens_is_refused(bundle):
    minus = numpy_helper.from_array(np.array(-1, np.int64), "minus")
    bundles.map_output(
        bundle,
        "description_decoder.onnx",
        "tokens",
        lambda old, new: [helper.make_node("Mul", [old, "minus"], [new])],
        minus,
    )
    with pytest.raises(
        ValueError, match="description_decoder.onnx: gave token -[0-9]+, outside the bundle's 41 tokens"
    ):
        rprae_rt.load(bundle)


def test_a_word_encoder_of_the_wrong_dimension_is_named(encoder_bundle):
    nodes, *extra = _slice(1, 50)
    bundles.map_output(encoder_bundle, "word_encoder.onnx", "vectors", nodes, *extra)
    model = rprae_rt.load(encoder_bundle)
    with pytest.raises(
        ValueError,
        match=r"word_encoder.onnx: embeds 'the' as shape \(1, 50\); the bundle's vectors "
        r"are \(1, 384\)",
    ):
        model.act("push red gingerly", strict=False)


def test_a_word_encoder_giving_nan_is_refused_not_acted_on(encoder_bundle):
    bundles.map_output(encoder_bundle, "word_encoder.onnx", "vectors", *_times(float("nan")))
    with pytest.raises(ValueError, match="word_encoder.onnx: its output 'vectors' is not finite"):
        rprae_rt.load(encoder_bundle).act("push red gingerly", strict=False)


def test_token_ids_beyond_the_word_encoders_table_are_named(encoder_bundle):
    tokenizer = json.loads((encoder_bundle / "tokenizer.json").read_text())
    vocab = tokenizer["model"]["vocab"]
    vocab.update({f"extra{k}": len(vocab) + k for k in range(10)})
    bundles.write_file(encoder_bundle, "tokenizer.json", json.dumps(tokenizer).encode())
    with pytest.raises(
        ValueError,
        match=r"word_encoder.onnx does not fit tokenizer.json: word_encoder.onnx: "
        r"onnxruntime failed running it",
    ):
        rprae_rt.load(encoder_bundle).act("push red gingerly", strict=False)


@pytest.mark.parametrize("name", bundles.ENCODER_FILES)
def test_a_file_changed_after_load_is_refused_not_used(encoder_bundle, name):
    model = rprae_rt.load(encoder_bundle)  # the word encoder loads on the first word outside the table
    (encoder_bundle / name).write_bytes((encoder_bundle / name).read_bytes() + b" ")
    with pytest.raises(ValueError, match=f"{name}: sha256 does not match the manifest"):
        model.act("push red gingerly", strict=False)


def test_graphs_are_run_from_the_bytes_that_were_checked(bundle):
    model = rprae_rt.load(bundle)
    before = model.act("push red fast").joints
    (bundle / "action_decoder.onnx").write_bytes(b"changed after load")
    np.testing.assert_array_equal(model.act("push red fast").joints, before)
    with pytest.raises(ValueError, match="action_decoder.onnx: sha256 does not match"):
        bundle_files.read(bundle)


@pytest.mark.parametrize("threads", ["2", 0, 1.5, True])
def test_threads_must_be_a_positive_int(bundle, threads):
    with pytest.raises((TypeError, ValueError), match="threads must be"):
        rprae_rt.load(bundle, threads=threads)


def test_a_graph_onnxruntime_cannot_load_is_named(bundle):
    graph = helper.make_graph(
        [helper.make_node("NoSuchOp", ["vectors"], ["embedded"])],
        "g",
        [helper.make_tensor_value_info("vectors", TensorProto.FLOAT, ["n", 384])],
        [helper.make_tensor_value_info("embedded", TensorProto.FLOAT, ["n", 384])],
    )
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    bundles.write_file(bundle, "retrofit.onnx", model.SerializeToString())
    with pytest.raises(ValueError, match="retrofit.onnx: onnxruntime cannot load it"):
        rprae_rt.load(bundle)
