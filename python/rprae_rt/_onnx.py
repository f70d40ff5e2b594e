"""What the runtime reads of an ONNX file itself, without the onnx package: whether every tensor it holds is
inside it, and its graph's float initializers.

An ONNX file is a protobuf ModelProto; the few fields read here have kept their numbers since ONNX 1.0
(onnx/onnx.proto). onnxruntime resolves a tensor's external data against the working directory when a
graph is loaded from bytes, which would run data no checksum covers: a bundle's graphs must hold all of
theirs.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

# For each message that can hold tensors: field number -> the message type of that field.
_HOLDS_TENSORS = {
    "model": {7: "graph", 20: "training", 25: "function"},
    "graph": {1: "node", 5: "tensor", 15: "sparse"},
    "node": {5: "attribute"},
    "function": {7: "node"},
    "training": {1: "graph", 2: "graph"},
    "attribute": {5: "tensor", 6: "graph", 10: "tensor", 11: "graph", 22: "sparse", 23: "sparse"},
    "sparse": {1: "tensor", 2: "tensor"},
}
_TENSOR_NAME, _TENSOR_DIMS, _TENSOR_TYPE, _TENSOR_FLOATS, _TENSOR_RAW = 8, 1, 2, 4, 9
_TENSOR_EXTERNAL, _TENSOR_LOCATION = 13, 14
_FLOAT = 1  # TensorProto.FLOAT


class OnnxError(ValueError):
    """The bytes are not an ONNX file the runtime may load."""


def check_self_contained(data: bytes) -> None:
    """OnnxError when `data` is not a protobuf message or a tensor in it keeps its data in another file."""
    try:
        _walk(memoryview(data), "model")
    except RecursionError:
        raise OnnxError("not an ONNX graph: its messages are nested too deeply") from None


def initializers(data: bytes) -> dict[str, np.ndarray]:
    """The float32 initializers of the model's main graph, by name (copies, C order)."""
    out = {}
    for field, value in _fields(memoryview(data)):
        if field == 7 and isinstance(value, memoryview):
            for f, tensor in _fields(value):
                if f == 5 and isinstance(tensor, memoryview):
                    name, array = _float_tensor(tensor)
                    if array is not None:
                        out[name] = array
    return out


def _walk(message: memoryview, kind: str) -> None:
    if kind == "tensor":
        for field, value in _fields(message):
            if field == _TENSOR_EXTERNAL or (field == _TENSOR_LOCATION and value == 1):
                raise OnnxError(
                    "a tensor keeps its data in another file (ONNX external data), which no checksum covers"
                )
        return
    holds = _HOLDS_TENSORS[kind]
    for field, value in _fields(message):
        if field in holds and isinstance(value, memoryview):
            _walk(value, holds[field])


def _float_tensor(message: memoryview) -> tuple[str, np.ndarray | None]:
    name, dims, dtype, raw = "", [], 0, b""
    floats: list[np.ndarray] = []
    for field, value in _fields(message):
        if field == _TENSOR_NAME and isinstance(value, memoryview):
            name = bytes(value).decode("utf-8", "replace")
        elif field == _TENSOR_DIMS:
            dims += list(_packed_varints(value)) if isinstance(value, memoryview) else [value]
        elif field == _TENSOR_TYPE and isinstance(value, int):
            dtype = value
        elif field == _TENSOR_RAW and isinstance(value, memoryview):
            raw = bytes(value)
        elif field == _TENSOR_FLOATS and isinstance(value, memoryview):  # packed, or one fixed32 each
            floats.append(np.frombuffer(value, "<f4"))
    if dtype != _FLOAT:
        return name, None
    flat = np.frombuffer(raw, "<f4") if raw else np.concatenate([np.empty(0, "<f4"), *floats])
    if flat.size != int(np.prod(dims)):
        raise OnnxError(f"tensor {name!r} holds {flat.size} values for its shape {tuple(dims)}")
    return name, flat.astype(np.float32).reshape(dims)


def _fields(buf: memoryview) -> Iterator[tuple[int, int | memoryview]]:
    """(field number, value) of each field of the message `buf`: an int for a varint, else its bytes."""
    i, end = 0, len(buf)
    while i < end:
        key, i = _varint(buf, i)
        field, wire = key >> 3, key & 7
        if wire == 0:
            value, i = _varint(buf, i)
            yield field, value
            continue
        if wire == 2:
            size, i = _varint(buf, i)
        elif wire in (1, 5):
            size = 8 if wire == 1 else 4
        else:
            raise OnnxError(f"not an ONNX graph: protobuf wire type {wire} at byte {i}")
        if i + size > end:
            raise OnnxError("not an ONNX graph: a field runs past the end of the file (truncated?)")
        yield field, buf[i : i + size]
        i += size


def _varint(buf: memoryview, i: int) -> tuple[int, int]:
    value = shift = 0
    while True:
        if i >= len(buf) or shift > 63:
            raise OnnxError("not an ONNX graph: a protobuf number is cut off or too long")
        byte = buf[i]
        value |= (byte & 0x7F) << shift
        i += 1
        if byte < 0x80:
            return value, i
        shift += 7


def _packed_varints(buf: memoryview) -> Iterator[int]:
    i = 0
    while i < len(buf):
        value, i = _varint(buf, i)
        yield value
