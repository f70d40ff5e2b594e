"""A bundle's lexicon: words outside its synonym table grounded at export by a thesaurus and WordNet.

The table (gzip-compressed JSON, built by rprae_train.data.lexicon from the bundle's trained words) maps a word to
its group and the trained word it is acted as, or to a refusal (a colour or movement that is not the
bundle's: "blue", "lift"), with the evidence, e.g. "thesaurus: linked with leisurely, slowly". The runtime
reads it with the standard library; the lexicons themselves are needed only at export.

    {"format": 1, "groups": [...], "trained": [...], "sources": [...],
     "words": {"nudge": [group index, source index, trained index, evidence], "blue": [-1, 1, -1, evidence]}}
"""

from __future__ import annotations

import json
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from rprae_rt.bundle import no_duplicate_keys

FORMAT = 1
SOURCES = ("thesaurus", "wordnet")  # what may ground a word in a table (rprae_rt.reading's names)
MAX_BYTES = 64 << 20  # decompressed: a table of every English word is a few MB
MAX_EVIDENCE = 300  # characters of one word's evidence


@dataclass(frozen=True)
class Entry:
    group: str | None  # None: refused, as a word of another kind than the bundle's groups
    source: str  # "thesaurus" or "wordnet"
    acts_as: str | None  # the trained word of `group` the word is acted as (None when refused)
    evidence: str  # why, in words


class Table:
    """word -> Entry; a word the lexicons did not answer is absent."""

    def __init__(self, entries: dict[str, Entry]) -> None:
        self._entries = entries

    def __len__(self) -> int:
        return len(self._entries)

    def get(self, word: str) -> Entry | None:
        return self._entries.get(word)

    def words(self) -> list[str]:
        """The words the table answers (grounded or refused), sorted."""
        return sorted(self._entries)

    @classmethod
    def from_bytes(cls, data: bytes, name: str, group_of: Mapping[str, str]) -> Table:
        """The table file `name`'s bytes, checked against the bundle's trained words (`group_of`: trained word ->
        its group); ValueError naming the file and the first bad entry."""
        parsed = _parsed(data, name)
        version = parsed.get("format")
        if type(version) is not int or version != FORMAT:
            raise ValueError(f"{name}: a lexicon table of format {version!r:.20}; this runtime reads format {FORMAT}")
        try:
            names = _texts(parsed["groups"], "groups")
            words = _texts(parsed["trained"], "trained")
            sources = _texts(parsed["sources"], "sources")
            raw = parsed["words"]
            if not isinstance(raw, dict):
                raise ValueError(f"words must be an object, got {type(raw).__name__}")
        except KeyError as e:
            raise ValueError(f"{name}: a lexicon table needs {e}") from None
        except ValueError as e:
            raise ValueError(f"{name}: {e}") from None
        if not set(sources) <= set(SOURCES):
            raise ValueError(f"{name}: sources are some of {', '.join(SOURCES)}, got {', '.join(sources):.80}")
        stray = sorted(set(names) - set(group_of.values())) + sorted(set(words) - set(group_of))
        if stray:
            raise ValueError(f"{name}: names {stray[0]!r}, which is not one of the bundle's groups or trained words")
        entries = {w: _entry(w, v, names, sources, words, name) for w, v in raw.items()}
        for w, entry in entries.items():
            if entry.acts_as is not None and group_of[entry.acts_as] != entry.group:
                raise ValueError(
                    f"{name}: {w!r} reads as {entry.group} but is acted as {entry.acts_as!r}, a word of another group"
                )
        return cls(entries)


def _parsed(data: bytes, name: str) -> dict[str, Any]:
    """gzip-compressed JSON, at most MAX_BYTES once decompressed, without duplicate keys."""
    inflate = zlib.decompressobj(wbits=31)
    try:
        text = inflate.decompress(data, MAX_BYTES)
        if inflate.unconsumed_tail:
            raise ValueError(f"more than {MAX_BYTES} bytes decompressed")
        if not inflate.eof or inflate.unused_data:
            raise ValueError("truncated, or bytes after its end")
        parsed = json.loads(text, object_pairs_hook=no_duplicate_keys)
    except (zlib.error, ValueError, RecursionError) as e:
        raise ValueError(f"{name}: not a gzip-compressed JSON lexicon table ({e})") from None
    if not isinstance(parsed, dict):
        raise ValueError(f"{name}: a lexicon table is a JSON object, got {type(parsed).__name__}")
    return parsed


def _texts(v: Any, what: str) -> list[str]:
    if not isinstance(v, list):
        raise ValueError(f"{what} must be a list of strings, got {type(v).__name__}")
    return [_text(x, f"each of {what}") for x in v]


def _text(v: Any, what: str) -> str:
    if not isinstance(v, str) or not v:
        raise ValueError(f"{what} must be a non-empty string, got {v!r:.40}")
    return v


def _entry(word: str, v: Any, groups: list[str], sources: list[str], trained: list[str], name: str) -> Entry:
    ok = isinstance(v, list) and len(v) == 4 and all(type(i) is int for i in v[:3]) and isinstance(v[3], str)
    if ok:
        g, s, t, evidence = v
        refused = g == -1 and t == -1
        ok = (refused or (0 <= g < len(groups) and 0 <= t < len(trained))) and 0 <= s < len(sources)
        ok = ok and 0 < len(evidence) <= MAX_EVIDENCE and word.isalpha() and word.islower()
    if not ok:
        raise ValueError(
            f"{name}: word {word!r:.40} must be a lower-case word -> [group, source, trained word, evidence] "
            f"(indices in range, -1 for both group and trained word when refused), got {v!r:.80}"
        )
    if refused:
        return Entry(None, sources[s], None, evidence)
    return Entry(groups[g], sources[s], trained[t], evidence)
