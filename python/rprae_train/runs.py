"""One run of a reproduction plan: trained (or resumed) and evaluated, or its existing evaluation checked.

An evaluation is the whole of a finished run that a report needs: a folder that
keeps only the evaluation files (docs/reproduction/*/runs/ in the repository)
continues a reproduction on another machine, and an evaluation written under
another recipe (model or training config) is refused, not mixed in.
"""

from __future__ import annotations

import json
from typing import Any

from rprae_rt._files import write_text
from rprae_rt.nao import Recording
from rprae_train import results
from rprae_train.plan import EVALUATION, LOG, RunSpec, Settings, train_seconds
from rprae_train.results import RunResult


def execute(spec: RunSpec, settings: Settings, sequences: list[Recording] | None = None) -> RunResult:
    """Train (or resume) one run and evaluate it; returns its evaluation, also written to evaluation.json.
    `sequences`: the recordings of settings.data, when the caller has them."""
    from rprae_rt import nao
    from rprae_train import config, embeddings, evaluate, train

    folder = settings.folder(spec)
    done = folder / EVALUATION
    if done.is_file():
        return same_recipe(results.read(done), spec, settings, str(done))
    if sequences is None:
        sequences = nao.load(settings.data)
    emb = embeddings.load(spec.embeddings)
    preset = config.preset(settings.preset, model=spec.model, embed_dim=emb.dim, schedule=spec.schedule)
    ckpt = train.train(
        train.Run(spec.model, preset, spec.fold, spec.seed, emb, device=settings.device),
        sequences,
        folder,
        resume=True,
        progress=False,
    )
    result: RunResult = {
        **evaluate.checkpoint_report(ckpt, sequences),
        "name": spec.name,
        "label": spec.label,
        "train_seconds": train_seconds(folder / LOG),
    }
    write_text(done, json.dumps(result, indent=1))
    return result


def evaluated(
    specs: list[RunSpec], settings: Settings, sequences: list[Recording] | None = None
) -> dict[str, RunResult]:
    """The runs of `specs` whose evaluation exists, read (and their recipe checked) by `execute`: a reproduction
    reads them itself rather than hand them to a worker, which would queue them behind the ones that train
    (or, on another machine, train them again)."""
    return {s.name: execute(s, settings, sequences) for s in specs if (settings.folder(s) / EVALUATION).is_file()}


def same_recipe(result: RunResult, spec: RunSpec, settings: Settings, source: str) -> RunResult:
    """`result` when it was trained as `spec` under `settings.preset` would be; else ValueError naming what differs.
    The recipe is the model and training configuration, not the preset's name: a PRAE run of `cpu` is one of
    `cpu-residual` too (config.preset gives PRAE the same configuration under both)."""
    from rprae_train import config

    run = result["run"]
    want = config.preset(
        settings.preset, model=spec.model, embed_dim=run["model_config"]["embed_dim"], schedule=spec.schedule
    )
    pairs = [
        *_differences(
            "model_config", config.ModelConfig.from_dict(run["model_config"]).to_dict(), want.model.to_dict()
        ),
        *_differences(
            "train_config", config.TrainConfig.from_dict(run["train_config"]).to_dict(), want.train.to_dict()
        ),
    ]
    differ = [f"{name} {got!r}, this plan's {wanted!r}" for name, got, wanted in pairs if got != wanted]
    if differ:
        raise ValueError(
            f"{source} was trained under another recipe ({'; '.join(differ)}): delete its run folder to train it "
            "again, or reproduce into another --out"
        )
    return result


def _differences(part: str, got: dict[str, Any], wanted: dict[str, Any]) -> list[tuple[str, Any, Any]]:
    return [(f"{part}.{k}", got.get(k), v) for k, v in wanted.items()]
