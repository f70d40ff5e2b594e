"""rprae training and evaluation (PyTorch): the NAO data and its folds, the
rPRAE and PRAE models, their training, the paper's metrics. Installed with
``pip install ".[train]"``.

Depends on the runtime package (`rprae_rt`), never the other way round.
"""
