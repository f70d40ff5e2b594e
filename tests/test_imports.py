"""The layout's promise: the runtime imports neither the training package nor torch."""

from __future__ import annotations

import subprocess
import sys

RUNTIME = ["rprae_rt", "rprae_rt.dtw", "rprae_rt.trajectory", "rprae_rt.nao", "rprae_rt.cli", "rprae_rt.bundle", "rprae_rt.model"]


def test_runtime_imports_no_training_code_and_no_torch():
    code = f"import sys\nfor m in {RUNTIME!r}: __import__(m)\nprint(sorted(m for m in sys.modules if m.split('.')[0] in ('torch', 'rprae_train')))"
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip() == "[]"


def test_training_package_ships_in_the_same_distribution():
    import rprae_train

    assert rprae_train.__doc__
