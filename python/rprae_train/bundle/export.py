"""Export a checkpoint as a runtime bundle: ONNX graphs plus one manifest (see rprae_rt.bundle).

Graphs (opset `OPSET`, named inputs and outputs, batch as a dynamic axis):

| file | inputs | outputs |
|---|---|---|
| retrofit.onnx | vectors (N, E) | embedded (N, E) (identity for PRAE) |
| description_encoder.onnx | words (B, 5, E) embedded | z (B, Z) |
| action_decoder.onnx | z (B, Z), start (B, 10), image (B, 10) | joints (B, S, 10), stop (B, S) probabilities |
| action_encoder.onnx | joints (B, T, 10), image (B, 10), lengths (B,) int64 | z (B, Z) |
| description_decoder.onnx | z (B, Z) | tokens (B, 4) int64 |

The action decoder's S = max_steps steps are unrolled inside its graph, so
one act() is three session runs. The bundle also holds the pre-trained
vectors of the dataset's words and the most frequent words of the
embeddings (float16), the scenes (mean initial image per cube arrangement),
and the initial posture (mean first row). With the sentence encoder's
embeddings it holds the encoder too (rprae_train.bundle.word_encoder), which embeds
any word outside the table; the table is then smaller (`table_words`), as
the encoder takes 1-2 ms a word where the table takes nothing.
"""

from __future__ import annotations

import dataclasses
import json
import warnings
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from rprae_rt import nao, reading
from rprae_rt.bundle import GRAPHS, read_manifest, sha256
from rprae_rt.files import atomic, write_text
from rprae_rt.manifest import FORMAT_VERSION, Manifest, WordEncoder
from rprae_rt.manifest import Lexicon as LexiconEntry
from rprae_rt.nao import Recording
from rprae_train.bundle import word_encoder
from rprae_train.data.embeddings import Embeddings, frequent_words
from rprae_train.data.folds import Fold
from rprae_train.data.lexicon import Reading
from rprae_train.data.synonym_table import BOS_EOS, COLORS, PARTS_OF_SPEECH, TOKENS, WORDS, group_of
from rprae_train.model.rprae import DESCRIPTION_LENGTH, RPRAE
from rprae_train.training import checkpoint

OPSET = 17
TABLE_WORDS = 50_000  # frequent words in the table of a bundle without a word encoder
ENCODER_TABLE_BYTES = 768_000  # the float16 table beside a word encoder: 1,000 words of 384 dimensions


def table_words(dim: int, encoder: bool) -> int:
    """How many frequent words a bundle's table holds by default: beside a word encoder, as many as fit
    `ENCODER_TABLE_BYTES` (the encoder's 23 MB and the table share the bundle's 30 MB)."""
    return ENCODER_TABLE_BYTES // (2 * dim) if encoder else TABLE_WORDS


class _Retrofit(nn.Module):
    def __init__(self, m: RPRAE) -> None:
        super().__init__()
        self.m = m

    def forward(self, vectors: torch.Tensor) -> torch.Tensor:
        return self.m.embed(vectors) + 0.0  # "+ 0" keeps PRAE's identity a real graph


class _DescriptionEncoder(nn.Module):
    """`DescriptionRAE.encode` as one bidirectional LSTM node: every description has the same
    length, so the backward LSTM over each reversed sequence is the LSTM's reverse direction."""

    def __init__(self, m: RPRAE) -> None:
        super().__init__()
        enc = m.description.encoder
        self.lstm = nn.LSTM(
            enc.forward_lstm.input_size, enc.forward_lstm.hidden_size, batch_first=True, bidirectional=True
        )
        with torch.no_grad():
            for name, value in enc.forward_lstm.named_parameters():
                getattr(self.lstm, name).copy_(value)
                getattr(self.lstm, f"{name}_reverse").copy_(getattr(enc.backward_lstm, name))
        self.to_z = enc.to_z

    def forward(self, words: torch.Tensor) -> torch.Tensor:
        h = self.lstm(words)[1][0]  # (2, B, U): final forward and backward states
        z: torch.Tensor = self.to_z(torch.cat([h[0], h[1]], dim=1))
        return z


class _ActionDecoder(nn.Module):
    """`ActionRAE.decode` with sigmoid stop probabilities, written for few graph nodes per step (onnxruntime's
    cost is per node): sigmoid(x) = (1 + tanh(x / 2)) / 2, so the gates take one tanh of half-scaled
    weights and one affine map, and joints and stop come from one matrix product and one tanh (the stop
    logit's part from z is computed once, into the product's per-row bias). Each step's row (joints,
    tanh of half the stop logit) is fed back whole; its stop column has zero input weight. With the arm
    gate the initial state reads the image too and the row's joints are gated as in the model. The parity
    test holds it to the model."""

    weight: torch.Tensor  # (J + 1 + I + U, 4U): the cell's weights for (row, image, h), gates i, f, o halved
    bias: torch.Tensor  # (4U,)
    scale: torch.Tensor  # (4U,): 0.5 for i, f, o; 1 for g
    shift: torch.Tensor  # (4U,): 0.5 for i, f, o; 0 for g
    head_weight: torch.Tensor  # (U, J + 1): joints and half the stop logit, from h
    head_bias: torch.Tensor  # (J + 1,)
    stop_z: torch.Tensor  # (Z, J + 1): half the stop logit from z (zero for the joints' columns)

    def __init__(self, m: RPRAE) -> None:
        super().__init__()
        self.m = m
        a, units, joints = m.action, m.cfg.units, m.cfg.n_joints
        cell = a.decoder
        sigmoid = torch.ones(4 * units, dtype=torch.bool)
        sigmoid[2 * units : 3 * units] = False  # torch's gate order is i, f, g, o
        half = torch.where(sigmoid, 0.5, 1.0)
        w = cell.weight_ih
        w = torch.cat([w[:, :joints], torch.zeros(4 * units, 1), w[:, joints:], cell.weight_hh], dim=1) * half[:, None]
        self.register_buffer("weight", w.T.detach().clone())
        self.register_buffer("bias", ((cell.bias_ih + cell.bias_hh) * half).detach().clone())
        self.register_buffer("scale", half.clone())
        self.register_buffer("shift", torch.where(sigmoid, 0.5, 0.0))
        stop_h, stop_z = a.stop.weight[:, :units], a.stop.weight[:, units:]
        self.register_buffer("head_weight", torch.cat([a.out.weight, 0.5 * stop_h]).T.detach().clone())
        self.register_buffer("head_bias", torch.cat([a.out.bias, 0.5 * a.stop.bias]).detach().clone())
        self.register_buffer(
            "stop_z", torch.cat([torch.zeros(joints, stop_z.shape[1]), 0.5 * stop_z]).T.detach().clone()
        )

    def forward(self, z: torch.Tensor, start: torch.Tensor, image: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        steps, units, joints = self.m.cfg.max_steps, self.m.cfg.units, self.m.cfg.n_joints
        a = self.m.action
        h, c = a.init_state(z, image)
        head_bias = torch.addmm(self.head_bias, z, self.stop_z)  # (B, J + 1), the same at every step
        first = torch.cat([start, torch.zeros_like(start[:, :1])], dim=1)  # stop probability 0.5, unused
        if a.arm is not None:  # the arm gate, on the joints' columns; the stop column passes (gate 1, start 0)
            arm = a.joint_gate(h)
            gate = torch.cat([arm, torch.ones_like(arm[:, :1])], dim=1)
        row, rows = first, [first]
        for _ in range(1, steps):
            gates = (
                torch.addmm(self.bias, torch.cat([row, image, h], dim=1), self.weight).tanh() * self.scale + self.shift
            )
            i, f, g, o = torch.split(gates, units, dim=1)
            c = f * c + i * g
            h = o * c.tanh()
            row = torch.addmm(head_bias, h, self.head_weight).tanh()
            if a.arm is not None:
                row = first + gate * (row - first)
            rows.append(row)
        out = torch.cat(rows, dim=1).reshape(-1, steps, joints + 1)
        return out[:, :, :joints], out[:, :, joints] * 0.5 + 0.5


class _ActionEncoder(nn.Module):
    def __init__(self, m: RPRAE) -> None:
        super().__init__()
        self.m = m

    def forward(self, joints: torch.Tensor, image: torch.Tensor, lengths: torch.Tensor) -> torch.Tensor:
        return self.m.action.encode(joints, image, lengths)


class _DescriptionDecoder(nn.Module):
    table: torch.Tensor  # (41, E) retrofitted token embeddings, a constant of the graph

    def __init__(self, m: RPRAE) -> None:
        super().__init__()
        self.m = m
        self.register_buffer("table", m.token_table().detach().clone())

    def forward(self, z: torch.Tensor) -> torch.Tensor:
        return self.m.description.decode(z, self.table).argmax(dim=2)


def _graphs(
    m: RPRAE,
) -> dict[str, tuple[nn.Module, tuple[torch.Tensor, ...], list[str], list[str], dict[str, dict[int, str]]]]:
    e, z = m.cfg.embed_dim, m.cfg.z_dim
    b = {0: "batch"}
    return {
        "retrofit.onnx": (
            _Retrofit(m),
            (torch.zeros(3, e),),
            ["vectors"],
            ["embedded"],
            {"vectors": {0: "n"}, "embedded": {0: "n"}},
        ),
        "description_encoder.onnx": (
            _DescriptionEncoder(m),
            (torch.zeros(2, DESCRIPTION_LENGTH, e),),
            ["words"],
            ["z"],
            {"words": b, "z": b},
        ),
        "action_decoder.onnx": (
            _ActionDecoder(m),
            (torch.zeros(2, z), torch.zeros(2, 10), torch.zeros(2, 10)),
            ["z", "start", "image"],
            ["joints", "stop"],
            {"z": b, "start": b, "image": b, "joints": b, "stop": b},
        ),
        "action_encoder.onnx": (
            _ActionEncoder(m),
            (torch.zeros(2, 30, 10), torch.zeros(2, 10), torch.tensor([30, 20])),
            ["joints", "image", "lengths"],
            ["z"],
            {"joints": {0: "batch", 1: "steps"}, "image": b, "lengths": b, "z": b},
        ),
        "description_decoder.onnx": (
            _DescriptionDecoder(m),
            (torch.zeros(2, z),),
            ["z"],
            ["tokens"],
            {"z": b, "tokens": b},
        ),
    }


def export_bundle(
    ckpt: Path,
    emb: Embeddings,
    recordings: list[Recording] | None,
    out: Path,
    *,
    n_frequent: int | None = None,
    encoder: bool = True,
) -> Path:
    """Write the bundle folder `out` (its manifest last, atomically); returns the manifest's path.

    The table holds the 40 words and `n_frequent` frequent ones (default `table_words`); `encoder` adds the
    word encoder when `emb` is the sentence encoder's. The scenes and the initial posture come from the
    checkpoint, or from `recordings` for a checkpoint written before it stored them."""
    model, meta = checkpoint.load_model(ckpt)
    if emb.record().to_dict() != meta.embeddings:
        raise ValueError(f"{ckpt} was trained with embeddings {meta.embeddings}, not {emb.record().to_dict()}")
    scenes, posture = meta.scenes, meta.initial_posture
    if scenes is None or posture is None:
        if recordings is None:
            raise ValueError(
                f"{ckpt} does not store the scenes and the initial posture: give the dataset (--data) to compute them"
            )
        scenes, posture = nao.scenes(recordings), nao.initial_posture(recordings)
    out.mkdir(parents=True, exist_ok=True)
    for optional in (word_encoder.GRAPH, word_encoder.TOKENIZER, LEXICON):  # an earlier export's, in this folder
        (out / optional).unlink(missing_ok=True)
    graphs = _graphs(model)
    assert tuple(graphs) == GRAPHS, "the runtime expects these graphs"
    with torch.no_grad(), warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the exporter's notes on tracing
        for name, (module, args, inputs, outputs, axes) in graphs.items():
            torch.onnx.export(
                module.eval(),
                args,
                str(out / name),
                input_names=inputs,
                output_names=outputs,
                dynamic_axes=axes,
                opset_version=OPSET,
                dynamo=False,
            )
    words, encoded = _vocabulary(emb, out, n_frequent, encoder)
    files = {name: sha256(out / name) for name in (*GRAPHS, "embeddings.npy")}
    if encoded:
        files.update({name: sha256(out / name) for name in (encoded.graph, encoded.tokenizer)})
    manifest = Manifest(
        format_version=FORMAT_VERSION,
        opset=OPSET,
        files=files,
        words=words,
        bos_eos=emb.bos_eos().astype(float).tolist(),
        tokens=list(TOKENS),
        bos_eos_token=BOS_EOS,
        trained_words=list(Fold(meta.fold).trained_words),
        groups={w: group_of(w) for w in WORDS},
        parts_of_speech={pos: list(groups) for pos, groups in PARTS_OF_SPEECH.items()},
        colors=list(COLORS),
        max_steps=model.cfg.max_steps,
        stop_threshold=model.cfg.stop_threshold,
        scenes=scenes,
        initial_posture=posture,
        object_nouns=list(nao.OBJECT_NOUNS),
        word_encoder=encoded,
        training=meta.run_record(),
        evaluation={},  # add_evaluation fills it
    )
    path = out / "manifest.json"
    write_manifest(path, manifest)
    return path


def _vocabulary(
    emb: Embeddings, out: Path, n_frequent: int | None, encoder: bool
) -> tuple[list[str], WordEncoder | None]:
    """Write the table (and the word encoder) into `out`: the table's words, the encoder's manifest entry."""
    encoder = encoder and emb.from_sentence_encoder
    words = frequent_words(emb, table_words(emb.dim, encoder) if n_frequent is None else n_frequent)
    with atomic(out / "embeddings.npy") as tmp, open(tmp, "wb") as f:
        np.save(f, emb.table(words).astype(np.float16))
    return words, word_encoder.export(emb, out, OPSET) if encoder else None


def add_word_encoder(bundle: Path, emb: Embeddings, n_frequent: int | None = None) -> Path:
    """Give the bundle folder `bundle`, exported before bundles had one, the word encoder of its embeddings
    `emb` (checked against its record) and a table of `n_frequent` words; its graphs stay as they are.
    The manifest is written last: a crash before it leaves a bundle that fails its checksums, and the
    same call again completes it."""
    path = bundle / "manifest.json"
    manifest = read_manifest(path)
    if manifest.training.get("embeddings") != emb.record().to_dict():
        raise ValueError(f"{bundle} was trained with embeddings {manifest.training.get('embeddings')}, not {emb.name}")
    if not emb.from_sentence_encoder:
        raise ValueError(f"{emb.name} are a fixed table: only the sentence encoder's embeddings have a word encoder")
    words, encoded = _vocabulary(emb, bundle, n_frequent, True)
    assert encoded is not None
    files = {**manifest.files, **{n: sha256(bundle / n) for n in ("embeddings.npy", encoded.graph, encoded.tokenizer)}}
    write_manifest(path, dataclasses.replace(manifest, files=files, words=words, word_encoder=encoded))
    return path


LEXICON = "lexicon.json.gz"
LEXICON_FORMS = 100_000  # GloVe's most frequent words, beside the lexicons' own entries: their inflections


def add_lexicon(bundle: Path) -> tuple[Path, Counter[str]]:
    """Give the bundle folder `bundle` a lexicon table (rprae_train.data.lexicon) built from its trained words;
    returns the manifest's path and how many words the table grounds and refuses. The table is read back as the
    runtime reads it before the manifest is written, last."""
    from rprae_rt.lexicon import Table
    from rprae_train.data import embeddings, lexicon

    path = bundle / "manifest.json"
    manifest = read_manifest(path)
    groups = {w: manifest.groups[w] for w in manifest.trained_words}
    parts = {g: p for p, gs in manifest.parts_of_speech.items() for g in gs}
    vocabulary = lexicon.Vocabulary(groups, parts)
    moby, wordnet = lexicon.sources()
    forms = lexicon.candidate_forms(moby, wordnet, frequent_words(embeddings.glove_6b_50d(), LEXICON_FORMS))
    never = reading.SKIPPED | set(manifest.object_nouns) | set(manifest.groups)  # read before any lexicon
    reader = embeddings_reader(bundle)
    lex = lexicon.Lexicon(vocabulary, moby, wordnet, embeddings=None if reader is None else reader[0])
    table = lex.table((w for w in forms if w not in never), guessed=None if reader is None else reader[1])
    data = lexicon.encode(table, vocabulary)
    Table.from_bytes(data, LEXICON, groups)
    with atomic(bundle / LEXICON) as tmp:
        tmp.write_bytes(data)
    entry = LexiconEntry(LEXICON, lexicon.environment_note())
    files = {**manifest.files, LEXICON: sha256(bundle / LEXICON)}
    write_manifest(path, dataclasses.replace(manifest, files=files, lexicon=entry))
    return path, Counter("refused" if a.group is None else "grounded" for a in table.values())


def embeddings_reader(bundle: Path) -> tuple[Reading, Callable[[str], bool]] | None:
    """The group the bundle folder `bundle`'s embeddings read a word in, lexicon aside, where its similarity
    reaches the refusal threshold (a word-encoder run), and whether the runtime guesses from a word's
    embedding at all (a word of its table or its word encoder's; a tokenization, no graph run). None without a
    threshold: its lexicon then refuses every word the thesaurus and WordNet disagree on, and leaves every other
    word to the runtime."""
    from rprae_rt.bundle import read
    from rprae_rt.model import Model

    loaded = read(bundle)
    if loaded.manifest.refusal is None:
        return None
    plain = Model(dataclasses.replace(loaded, manifest=dataclasses.replace(loaded.manifest, lexicon=None)))
    threshold = loaded.manifest.refusal.threshold
    table = set(loaded.manifest.words)

    def guessed(word: str) -> bool:
        return word in table or plain.word_encoder().is_word(word)  # else refused, as nonsense is

    def reading(word: str) -> str | None:
        found = plain.ground(word)
        return found[0].group if len(found) == 1 and found[0].similarity >= threshold else None

    return reading, guessed


def add_evaluation(manifest_path: Path, sequences: list[Recording]) -> dict[str, Any]:
    """Evaluate the bundle itself (onnxruntime) on the fold it was trained on and store the result in its manifest."""
    from rprae_train.evaluation import experiments

    result = experiments.bundle_report(manifest_path.parent, sequences)
    manifest = read_manifest(manifest_path)
    training = manifest.training
    evaluation = {
        "computed_on": "this bundle (onnxruntime), every recording of the NAO data and every description of each",
        "fold": training["fold"],
        "actions_trained_on": training["actions"],
        "summary": result["summary"],
        "reenact": result["reenact"],
        "by_parts_of_speech": result["by_parts_of_speech"],
        "test_by_unseen_word": result["test_by_unseen_word"],
    }
    if training["actions"] == "all" and training["fold"] == 0:
        evaluation["note"] = (
            "trained on every action and word: these scores are fits, not estimates; the "
            "cross-validation report (docs/reproduction/README.md) estimates unseen words"
        )
    manifest = dataclasses.replace(manifest, evaluation=_no_nan(evaluation))
    write_manifest(manifest_path, manifest)
    return dict(manifest.evaluation)


def _no_nan(value: Any) -> Any:
    """JSON has no NaN: a cell without cases (e.g. unseen words when none were held out) becomes null."""
    if isinstance(value, dict):
        return {str(k): _no_nan(v) for k, v in value.items()}
    if isinstance(value, float) and value != value:
        return None
    return value


def write_manifest(path: Path, manifest: Manifest) -> None:
    """`manifest` to `path` atomically, once it reads back as the runtime will read it."""
    Manifest.from_dict(json.loads(json.dumps(manifest.to_dict())))  # what the runtime will check
    write_text(path, json.dumps(manifest.to_dict(), indent=1, allow_nan=False))
