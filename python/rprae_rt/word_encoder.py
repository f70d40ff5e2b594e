"""A bundle's word encoder: any word -> the vector the bundle's table would give it (torch-free).

The graph and tokenizer are written by export (rprae_train.word_encoder); the
tokenizer is run by the ``tokenizers`` package. A word costs one run of the
graph (1-2 ms), and its vector is remembered (up to `CACHE` words).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Sequence
from pathlib import Path

import numpy as np

CACHE = 4096


class WordEncoder:
    def __init__(self, graph: Path, tokenizer: Path, threads: int = 1) -> None:
        import onnxruntime as ort
        from tokenizers import Tokenizer

        self.graph, self.tokenizer = graph, tokenizer
        try:
            self._tokenizer = Tokenizer.from_file(str(tokenizer))
        except Exception as e:  # tokenizers raises its own Exception type for a malformed file
            raise ValueError(f"{tokenizer}: not a tokenizers tokenizer.json ({e})") from None
        self._tokenizer.no_padding()
        options = ort.SessionOptions()
        options.intra_op_num_threads = threads
        options.inter_op_num_threads = 1
        self._session = ort.InferenceSession(str(graph), options, providers=["CPUExecutionProvider"])
        self._cache: OrderedDict[str, np.ndarray] = OrderedDict()
        self._lock = threading.Lock()

    def __call__(self, words: Sequence[str]) -> np.ndarray:
        """`words` -> (len(words), E) float32 vectors."""
        with self._lock:
            known = {w: self._cache[w] for w in words if w in self._cache}
        new = [w for w in dict.fromkeys(words) if w not in known]
        if new:
            known.update(zip(new, self._encode(new)))
            with self._lock:
                self._cache.update((w, known[w]) for w in new)
                while len(self._cache) > CACHE:
                    self._cache.popitem(last=False)
        return np.stack([known[w] for w in words])

    def _encode(self, words: list[str]) -> np.ndarray:
        # One word per run: the int8 graph quantizes its activations per run, so a batch would make
        # a word's vector depend on the words beside it (and on their padding).
        return np.concatenate([self._encode_one(w) for w in words])

    def _encode_one(self, word: str) -> np.ndarray:
        ids = np.asarray([self._tokenizer.encode(word).ids], np.int64)
        vectors: np.ndarray = self._session.run(None, {"input_ids": ids, "attention_mask": np.ones_like(ids)})[0]
        return vectors.astype(np.float32)
