"""Hostile bundles for the runtime's tests: the default bundle copied with one thing changed, its checksums kept
true unless a test says otherwise. Needs the onnx package for graph edits, not torch."""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import rprae_rt
from rprae_rt import bundle as bundle_files

ENCODER_FILES = ("word_encoder.onnx", "tokenizer.json")


def copy(dst: Path, encoder: bool = False) -> Path:
    """The default bundle copied to `dst`; without its word encoder (6 of its 30 MB) unless `encoder`."""
    skip = () if encoder else ENCODER_FILES
    shutil.copytree(rprae_rt.DEFAULT_BUNDLE, dst, ignore=lambda _, names: [n for n in names if n in skip])
    if not encoder:
        edit_manifest(dst, lambda m: _drop_encoder(m))
    return dst


def without_lexicon(dst: Path) -> Path:
    """The default bundle (with its word encoder) copied to `dst` without its lexicon table: words outside the
    synonym table are then grounded by their embeddings alone."""
    copy(dst, encoder=True)
    manifest = json.loads((dst / "manifest.json").read_text())
    if manifest.get("lexicon"):
        (dst / manifest["lexicon"]["table"]).unlink()
        del manifest["files"][manifest["lexicon"]["table"]]
        manifest["lexicon"] = None
        (dst / "manifest.json").write_text(json.dumps(manifest))
    return dst


def edit_manifest(bundle: Path, edit: Callable[[dict[str, Any]], None]) -> Path:
    manifest = json.loads((bundle / "manifest.json").read_text())
    edit(manifest)
    (bundle / "manifest.json").write_text(json.dumps(manifest))
    return bundle


def write_file(bundle: Path, name: str, data: bytes) -> Path:
    """`data` as the bundle file `name`, listed in the manifest with its sha256."""
    (bundle / name).write_bytes(data)
    digest = bundle_files.sha256(bundle / name)
    return edit_manifest(bundle, lambda m: m["files"].__setitem__(name, digest))


def map_output(bundle: Path, graph: str, output: str, nodes: Callable[[str, str], list[Any]], *extra: Any) -> Path:
    """The graph `graph` of `bundle` with its output `output` computed anew by `nodes(old, new)` (onnx NodeProtos
    reading the old output's tensor `old` and writing `new`), `extra` initializers added; checksum updated."""
    import onnx

    model = onnx.load(str(bundle / graph))
    old = f"{output}_before"
    for node in model.graph.node:
        node.output[:] = [old if o == output else o for o in node.output]
        node.input[:] = [old if i == output else i for i in node.input]
    model.graph.node.extend(nodes(old, output))
    model.graph.initializer.extend(extra)
    return write_file(bundle, graph, model.SerializeToString())


def edit_graph(bundle: Path, graph: str, edit: Callable[[Any], None]) -> Path:
    """The graph `graph` of `bundle` as `edit(model)` changed it (an onnx ModelProto); checksum updated."""
    import onnx

    model = onnx.load(str(bundle / graph))
    edit(model)
    return write_file(bundle, graph, model.SerializeToString())


def _drop_encoder(m: dict[str, Any]) -> None:
    m["word_encoder"] = None
    for name in ENCODER_FILES:
        del m["files"][name]
