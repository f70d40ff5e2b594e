"""export/to_onnx.py and rprae_train.bundle.export: the bundle's graphs agree with the
PyTorch model on all 432 NAO sequences."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import onnxruntime as ort
import pytest
import torch

from rprae_rt import arrays, nao
from rprae_train.bundle import export
from rprae_train.data.synonym_table import GROUPS, TOKENS
from rprae_train.model.rprae import BOS_EOS_ID
from rprae_train.training import checkpoint

pytestmark = pytest.mark.nao
TOL = 1e-4


def session(bundle: Path, name: str) -> ort.InferenceSession:
    return ort.InferenceSession(str(bundle / name), providers=["CPUExecutionProvider"])


def test_parity_with_pytorch_on_all_nao_sequences(tiny_bundle, nao_data):
    ckpt, bundle = tiny_bundle
    model, _ = checkpoint.load_model(ckpt)
    seqs = nao.load(nao_data)
    padded, lengths_np = arrays.pad([s.joints for s in seqs])
    joints, lengths = torch.from_numpy(padded), torch.from_numpy(lengths_np)
    images = torch.from_numpy(np.stack([s.image for s in seqs]))
    with torch.no_grad():
        z_act = model.action.encode(joints, images, lengths)
        said = model.describe(z_act)
        ids = torch.tensor([[TOKENS.index(GROUPS[g][0]) for g in s.groups] for s in seqs])
        z_dsc = model.encode_description(ids)
        acted, steps = model.act(z_dsc, joints[:, 0], images)
        table = model.token_vectors

    o_z_act = session(bundle, "action_encoder.onnx").run(
        None, {"joints": joints.numpy(), "image": images.numpy(), "lengths": lengths.numpy()}
    )[0]
    np.testing.assert_allclose(o_z_act, z_act.numpy(), atol=TOL, rtol=0)
    o_said = session(bundle, "description_decoder.onnx").run(None, {"z": z_act.numpy()})[0]
    np.testing.assert_array_equal(o_said, said.numpy())

    bos = torch.full((len(seqs), 1), BOS_EOS_ID)
    raw = table[torch.cat([bos, ids, bos], dim=1)].numpy()  # (B, 5, E) pre-trained vectors
    embedded = (
        session(bundle, "retrofit.onnx").run(None, {"vectors": raw.reshape(-1, raw.shape[-1])})[0].reshape(raw.shape)
    )
    o_z_dsc = session(bundle, "description_encoder.onnx").run(None, {"words": embedded})[0]
    np.testing.assert_allclose(o_z_dsc, z_dsc.numpy(), atol=TOL, rtol=0)
    o_joints, o_stop = session(bundle, "action_decoder.onnx").run(
        None, {"z": z_dsc.numpy(), "start": joints[:, 0].numpy(), "image": images.numpy()}
    )
    np.testing.assert_allclose(o_joints, acted.numpy(), atol=TOL, rtol=0)
    from rprae_rt.model import _length

    assert [_length(s, 0.5) for s in o_stop] == steps.tolist()


def test_manifest_lists_every_file_with_its_checksum(tiny_bundle):
    _, bundle = tiny_bundle
    manifest = json.loads((bundle / "manifest.json").read_text())
    assert manifest["format_version"] == 2 and manifest["opset"] == 17
    assert set(manifest["files"]) == {p.name for p in bundle.iterdir()} - {"manifest.json"}
    assert manifest["words"][:40] == [w for ws in GROUPS.values() for w in ws] and len(manifest["words"]) == 340
    assert set(manifest["scenes"]) == {
        "red,yellow",
        "green,red",
        "yellow,green",
        "yellow,red",
        "red,green",
        "green,yellow",
    }
    assert manifest["training"]["fold"] == 2 and list(manifest["parts_of_speech"]) == ["verb", "adjective", "adverb"]
    assert "shove" not in manifest["trained_words"] and "push" in manifest["trained_words"]


@pytest.mark.parametrize("command", [["export/to_onnx.py"], ["-m", "rprae_rt.cli", "export"]])
def test_the_export_script_and_command_refuse_a_missing_checkpoint(tmp_path, command):
    repo = Path(__file__).resolve().parents[1]
    args = ["--checkpoint", str(tmp_path / "none.pt"), "--out", str(tmp_path / "b")]
    res = subprocess.run([sys.executable, *command, *args], capture_output=True, text=True, cwd=repo)
    assert res.returncode == 2 and res.stderr.startswith("rprae: error: ") and "checkpoint not found" in res.stderr
    assert not (tmp_path / "b").exists()


def test_a_checkpoint_that_stores_its_scenes_exports_without_the_dataset(tiny_bundle, tmp_path):
    from rprae_train.data import embeddings

    ckpt, bundle = tiny_bundle
    manifest = export.export_bundle(ckpt, embeddings.load(), None, tmp_path / "b", n_frequent=300)
    with_data, without = json.loads((bundle / "manifest.json").read_text()), json.loads(manifest.read_text())
    assert without["scenes"] == with_data["scenes"] and without["initial_posture"] == with_data["initial_posture"]
    assert without["files"] == with_data["files"]


def test_manifest_evaluation_is_computed_on_the_bundle_and_agrees_with_the_checkpoint(tiny_bundle, nao_data, tmp_path):
    import shutil

    from rprae_train.bundle import export
    from rprae_train.evaluation import experiments

    ckpt, bundle = tiny_bundle
    copy = tmp_path / "bundle"
    shutil.copytree(bundle, copy)
    seqs = nao.load(nao_data)
    stored = export.add_evaluation(copy / "manifest.json", seqs)
    assert json.loads((copy / "manifest.json").read_text())["evaluation"] == stored
    assert stored["fold"] == 2 and stored["actions_trained_on"] == "train"
    torch_side = json.loads(json.dumps(experiments.checkpoint_report(ckpt, seqs)["summary"]))
    for split in ("train", "test"):
        ours, theirs = stored["summary"][split], torch_side[split]
        assert ours["experiment1"] == pytest.approx(theirs["experiment1"], abs=0.01)
        for n in ("0", "1", "2", "3"):
            assert ours["dtw"][n] == pytest.approx(theirs["dtw"][n], rel=1e-3)
            assert ours["speed"][n] == pytest.approx(theirs["speed"][n], abs=0.01)
            assert ours["proxy"][n] == pytest.approx(theirs["proxy"][n], abs=0.01)
    assert set(stored["test_by_unseen_word"]) == {words[1] for words in GROUPS.values()}  # word set 2


@pytest.fixture(scope="module")
def sentence_encoder_run(nao_data, tmp_path_factory):
    """(checkpoint, embeddings): a tiny rPRAE on a 340-word sentence-encoder table in 20 dimensions."""
    from rprae_train import config
    from rprae_train.data import embeddings
    from rprae_train.training import train

    root = tmp_path_factory.mktemp("minilm")
    emb = embeddings.sentence_encoder(words=300, dim=20, cache=root / "cache")
    t = train.Trainer(train.Run("rprae", config.preset("tiny", embed_dim=emb.dim), 2, 0, emb), nao.load(nao_data))
    t.step()
    checkpoint.save(root / "checkpoint.pt", t.state())
    return root / "checkpoint.pt", emb


def test_a_sentence_encoder_bundle_carries_its_word_encoder_and_acts_on_any_word(sentence_encoder_run, tmp_path):
    import rprae_rt

    ckpt, emb = sentence_encoder_run
    manifest = json.loads(export.export_bundle(ckpt, emb, None, tmp_path / "b", n_frequent=100).read_text())
    assert {manifest["word_encoder"]["graph"], manifest["word_encoder"]["tokenizer"]} <= set(manifest["files"])
    assert len(manifest["words"]) == 140
    model = rprae_rt.load(tmp_path / "b")
    assert "unhurriedly" not in manifest["words"]
    assert [g.encoded for g in model.ground("push unhurriedly")] == [False, True]


def test_a_bundle_exported_without_the_encoder_can_be_given_it(sentence_encoder_run, tiny_bundle, tmp_path):
    from rprae_rt.bundle import read
    from rprae_train.data import embeddings

    ckpt, emb = sentence_encoder_run
    export.export_bundle(ckpt, emb, None, tmp_path / "b", encoder=False)
    before = read(tmp_path / "b").manifest
    assert before.word_encoder is None and len(before.words) == 340
    export._vocabulary(emb, tmp_path / "b", 100, True)  # as if the call had crashed before its manifest
    with pytest.raises(ValueError, match="sha256 does not match"):
        read(tmp_path / "b")
    export.add_word_encoder(tmp_path / "b", emb, n_frequent=100)  # the same call again completes it
    after = read(tmp_path / "b").manifest  # every checksum holds
    assert after.word_encoder is not None and after.words == before.words[:140]
    assert {k: v for k, v in after.files.items() if k in before.files and k != "embeddings.npy"} == {
        k: v for k, v in before.files.items() if k != "embeddings.npy"
    }  # the graphs are untouched
    with pytest.raises(ValueError, match="was trained with embeddings"):
        export.add_word_encoder(tiny_bundle[1], emb)
    with pytest.raises(ValueError, match="are a fixed table"):
        export.add_word_encoder(tiny_bundle[1], embeddings.load())


def test_an_arm_gated_decoder_is_exported_with_its_gate(nao_data, tmp_path):
    from dataclasses import replace

    from rprae_rt.model import _length
    from rprae_train import config
    from rprae_train.bundle import export
    from rprae_train.data import embeddings
    from rprae_train.training import train

    emb = embeddings.load()
    sequences = nao.load(nao_data)
    tiny = config.preset("tiny", embed_dim=emb.dim)
    gated = replace(tiny, model=replace(tiny.model, arm_gate=True))
    t = train.Trainer(train.Run("rprae", gated, 2, 0, emb), sequences)
    for _ in range(3):
        t.step()
    checkpoint.save(tmp_path / "checkpoint.pt", t.state())
    export.export_bundle(tmp_path / "checkpoint.pt", emb, sequences, tmp_path / "bundle", n_frequent=300)
    model, _ = checkpoint.load_model(tmp_path / "checkpoint.pt")
    padded, lengths = arrays.pad([s.joints for s in sequences])
    joints, images = torch.from_numpy(padded), torch.from_numpy(np.stack([s.image for s in sequences]))
    with torch.no_grad():
        z = model.action.encode(joints, images, torch.from_numpy(lengths))
        acted, steps = model.act(z, joints[:, 0], images)
    o_joints, o_stop = session(tmp_path / "bundle", "action_decoder.onnx").run(
        None, {"z": z.numpy(), "start": joints[:, 0].numpy(), "image": images.numpy()}
    )
    np.testing.assert_allclose(o_joints, acted.numpy(), atol=TOL, rtol=0)
    assert [_length(s, 0.5) for s in o_stop] == steps.tolist()


@pytest.mark.parametrize("dim", [50, 384])
def test_the_table_beside_a_word_encoder_keeps_its_byte_budget_whatever_the_dimension(dim):
    words = export.table_words(dim, encoder=True)
    assert words * dim * 2 <= export.ENCODER_TABLE_BYTES < (words + 1) * dim * 2
    assert export.table_words(384, encoder=True) == 1_000
    assert export.table_words(dim, encoder=False) == export.TABLE_WORDS


def test_a_bundle_given_a_lexicon_grounds_words_outside_its_table_through_its_trained_ones(tiny_bundle, tmp_path):
    import shutil

    import rprae_rt

    copy = tmp_path / "bundle"
    shutil.copytree(tiny_bundle[1], copy)
    before = json.loads((copy / "manifest.json").read_text())["files"]
    manifest, counts = export.add_lexicon(copy)
    after = json.loads(manifest.read_text())
    assert counts["grounded"] > 500 and counts["refused"] > 500
    assert after["lexicon"]["table"] == export.LEXICON and "WordNet" in after["lexicon"]["source"]
    assert {k: v for k, v in after["files"].items() if k != export.LEXICON} == before  # nothing else rewritten
    model = rprae_rt.load(copy)
    trained = set(after["trained_words"])
    (nudge,) = model.ground("nudge")  # fold 2 holds shove out: nudge is read from push's other words
    assert nudge.source == "thesaurus" and nudge.group == "push" and nudge.nearest in trained - {"shove"}
    with pytest.raises(ValueError, match="'blue': WordNet: blue .* is a kind of chromatic color"):
        model.act("push blue fast")
    assert model.lexicon is not None and not set(model.lexicon.words()) & set(after["groups"])  # the table's own


def test_an_export_over_a_bundle_leaves_none_of_its_files_that_the_manifest_does_not_list(tiny_bundle, tmp_path):
    import shutil

    from rprae_train.data import embeddings

    ckpt, bundle = tiny_bundle
    out = tmp_path / "b"
    shutil.copytree(bundle, out)
    for name in ("word_encoder.onnx", "tokenizer.json", "lexicon.json.gz"):
        (out / name).write_bytes(b"an earlier export's")
    export.export_bundle(ckpt, embeddings.load(), None, out, n_frequent=300)
    manifest = json.loads((out / "manifest.json").read_text())
    assert set(manifest["files"]) == {p.name for p in out.iterdir()} - {"manifest.json"}
