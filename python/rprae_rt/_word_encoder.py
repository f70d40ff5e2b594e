"""A bundle's word encoder: any word -> the vector the bundle's table would give it (torch-free).

The graph and tokenizer are written by export (rprae_train.bundle.word_encoder); the
tokenizer is run by the ``tokenizers`` package, 0.x or 1.x. A word costs one
run of the graph (1-2 ms), and its vector is remembered (up to `CACHE` words).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Sequence
from typing import Any

import numpy as np

from rprae_rt import _graphs

CACHE = 4096
# WordPiece continuations that make a word of a word ("measured" + "##ly"): a rare word splits so, nonsense rarely
SUFFIXES = ("##ly", "##ily", "##ingly", "##y", "##s", "##es", "##ed", "##d", "##er", "##est", "##ness", "##ish")


class WordEncoder:
    """`graph` and `tokenizer` are the bytes of the bundle's files of those names (as checked against its
    manifest); `dim` the embedding dimension the vectors must have."""

    def __init__(self, graph: bytes, tokenizer: bytes, names: tuple[str, str], dim: int, threads: int = 1) -> None:
        import onnxruntime as ort

        self.graph, self.tokenizer = names
        self._tokenizer = _tokenizer(tokenizer, self.tokenizer)
        self._suffixes = frozenset(i for t in SUFFIXES if (i := self._tokenizer.token_to_id(t)) is not None)
        ids, the = self._tokenizer.encode("the").ids, self._tokenizer.encode("the the").ids  # one token in English
        self._special_before = next((k for k, (a, b) in enumerate(zip(ids, the)) if a != b), len(ids)) - 1
        self._special_after = len(ids) - 1 - self._special_before
        options = ort.SessionOptions()
        options.intra_op_num_threads = threads
        options.inter_op_num_threads = 1
        self._graph = _graphs.Graph(graph, self.graph, options, _graphs.PORTS["word_encoder.onnx"])
        self.dim = dim
        self._cache: OrderedDict[str, np.ndarray] = OrderedDict()
        self._lock = threading.Lock()
        self._probe(ids)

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

    def is_word(self, word: str) -> bool:
        """The tokenizer reads `word` as one of its words, alone or with an English suffix ("measured" + "##ly"),
        not in pieces as it reads nonsense ("blorf": b, ##lor, ##f)."""
        ids = self._tokenizer.encode(word).ids
        pieces = ids[self._special_before : len(ids) - self._special_after]
        return len(pieces) == 1 or (len(pieces) == 2 and pieces[1] in self._suffixes)

    def _encode(self, words: list[str]) -> np.ndarray:
        # One word per run: the int8 graph quantizes its activations per run, so a batch would make
        # a word's vector depend on the words beside it (and on their padding).
        return np.concatenate([self._run(self._tokenizer.encode(w).ids, repr(w)) for w in words])

    def _run(self, ids: list[int], what: str) -> np.ndarray:
        feed = np.asarray([ids], np.int64)
        vectors = self._graph.run(input_ids=feed, attention_mask=np.ones_like(feed))[0]
        if vectors.shape != (1, self.dim):
            raise ValueError(
                f"{self.graph}: embeds {what} as shape {vectors.shape}; the bundle's vectors are (1, {self.dim})"
            )
        return vectors.astype(np.float32)

    def _probe(self, the_ids: list[int]) -> None:
        """The vectors have the table's dimension (`the_ids`: the ids of "the"), and every id the tokenizer can
        give is one the graph embeds."""
        self._run(the_ids, repr("the"))
        last = self._tokenizer.get_vocab_size() - 1
        try:
            self._run([last], f"{self.tokenizer}'s last token id {last}")
        except ValueError as e:
            raise ValueError(f"{self.graph} does not fit {self.tokenizer}: {e}") from None


def _tokenizer(data: bytes, name: str) -> Any:
    """An object whose `encode(word).ids` are the word's token ids, without padding, and whose `token_to_id` reads
    its vocabulary: tokenizers 0.x's Tokenizer itself, 1.x's CompiledTokenizer it compiles to."""
    from tokenizers import Tokenizer

    try:
        tokenizer: Any = Tokenizer.from_str(data.decode("utf-8"))
        if hasattr(tokenizer, "compile"):
            tokenizer.padding = None
            return tokenizer.compile()
        tokenizer.no_padding()
        return tokenizer
    except Exception as e:  # tokenizers raises its own Exception type for a malformed file
        raise ValueError(f"{name}: not a tokenizers tokenizer.json ({_graphs.first_line(e)})") from None
