"""rprae training and evaluation (PyTorch). Installed with ``pip install ".[train]"``.

- `data`: Table I's synonym groups, the paper's five folds, pre-trained word embeddings, the lexicons;
- `model`: rPRAE and PRAE, and the training objective;
- `training`: the paper's Algorithm 1 on one fold, resumable, and its checkpoints;
- `evaluation`: the paper's Experiments 1 and 2 and their metrics, for a checkpoint or a bundle;
- `bundle`: making a runtime bundle: a checkpoint exported, its word encoder, lexicon table and thresholds;
- `reproduction`: `rprae reproduce`, its runs and its report against the paper;
- `config` (settings and presets) and `cli` (the training commands of `rprae`).

Depends on the runtime package (`rprae_rt`), never the other way round.
"""
