"""Noise on the retrofit layer's input while training (TrainConfig.retrofit_noise; 0, the paper, turns it off).

The retrofit layer learns from the trained words only, and an unseen word
lands wherever the layer happens to send it, even when its pre-trained
neighbours are its synonyms. Gaussian noise on each trained word's vector
makes the layer map a neighbourhood of the word, not a point. Isotropic noise
blurs close vectors (the colours of the MiniLM table) until the description
autoencoder loses them, so the noise is kept off the directions that separate
the trained groups (the differences of their mean vectors within each part of
speech). Its scale per word is a fraction of the distance to the nearest
trained word of another group of its part of speech; held-out words, BOS/EOS
and the parts of speech not named get none. Measured in docs/reproduction/.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import torch

from rprae_train.folds import Fold
from rprae_train.synonyms import PARTS_OF_SPEECH, TOKENS, group_of, part_of_speech


@dataclass(frozen=True)
class RetrofitNoise:
    scale: torch.Tensor  # (41, 1): each token's std per dimension
    projector: torch.Tensor  # (E, E): onto the directions that do not separate trained groups

    @classmethod
    def fit(
        cls, vectors: torch.Tensor, fold: Fold, fraction: float, parts: Iterable[str] = PARTS_OF_SPEECH
    ) -> RetrofitNoise:
        """`vectors` (41, E) the tokens' pre-trained vectors; only the fold's trained words shape the noise,
        and only words of `parts` (verb, adjective, adverb) get it."""
        v = vectors.double()
        parts = set(parts)
        trained = [TOKENS.index(w) for w in fold.trained_words]
        scale = torch.zeros(len(TOKENS), 1, dtype=torch.float64)
        for i in trained:
            if part_of_speech(group_of(TOKENS[i])) not in parts:
                continue
            others = [j for j in trained if _rival(TOKENS[i], TOKENS[j])]
            scale[i] = fraction * torch.cdist(v[i : i + 1], v[others]).min() / v.shape[1] ** 0.5
        separating = []
        for groups in PARTS_OF_SPEECH.values():
            means = [v[[i for i in trained if group_of(TOKENS[i]) == g]].mean(dim=0) for g in groups]
            separating += [m - means[0] for m in means[1:]]
        q = torch.linalg.qr(torch.stack(separating).T)[0]
        projector = torch.eye(v.shape[1], dtype=torch.float64) - q @ q.T
        return cls(scale.float(), projector.float())

    def sample(self, generator: torch.Generator) -> torch.Tensor:
        """(41, E) noise to add to the pre-trained vectors for one iteration."""
        return (
            torch.randn(self.scale.shape[0], self.projector.shape[0], generator=generator) * self.scale
        ) @ self.projector


def _rival(word: str, other: str) -> bool:
    """Another group of the same part of speech."""
    g, h = group_of(word), group_of(other)
    return g != h and part_of_speech(g) == part_of_speech(h)
