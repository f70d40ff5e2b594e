"""Does a run's course depend on the torch it trains under? The same recipe, fold and seed, N iterations, under
each given Python (each with its own torch), twice under the first; the weights compared bitwise.

    python docs/reproduction/experiments/torch_versions.py --python python /work/venv215/bin/python

(a second torch beside the first: `python -m venv --system-site-packages DIR && DIR/bin/pip install --no-deps
torch==2.15.0`, which reuses the installed CUDA libraries). Default: rPRAE, `cpu-refit-arm`, MiniLM, fold 1,
seed 0, 300 iterations on the NAO data.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

STEPS = """
import sys, numpy as np, torch
from rprae_rt import nao
from rprae_train import config
from rprae_train.data import embeddings
from rprae_train.training import train
iterations, out, data, fold, seed = int(sys.argv[1]), sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
emb = embeddings.load("minilm-l6-v2")
p = config.preset("cpu-refit-arm", model="rprae", embed_dim=emb.dim)
t = train.Trainer(train.Run("rprae", p, fold, seed, emb), nao.load(data))
for _ in range(iterations):
    t.step()
np.savez(out, **{k: v.numpy() for k, v in t.model.state_dict().items()})
print(torch.__version__)
"""


def trained(python: str, out: Path, args: argparse.Namespace) -> tuple[str, dict[str, np.ndarray]]:
    cmd = [python, "-c", STEPS, str(args.iterations), str(out), args.data, str(args.fold), str(args.seed)]
    version = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip().splitlines()[-1]
    with np.load(out) as w:
        return version, dict(w)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--python", nargs="+", default=[sys.executable], help="interpreters, each with its own torch")
    ap.add_argument("--data", default="../shared/datasets/prae_nao")
    ap.add_argument("--iterations", type=int, default=300)
    ap.add_argument("--fold", type=int, default=1)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    print(f"rPRAE cpu-refit-arm, MiniLM, fold {args.fold}, seed {args.seed}, {args.iterations} iterations")
    with tempfile.TemporaryDirectory() as tmp:
        runs = [trained(p, Path(tmp) / f"{k}.npz", args) for k, p in enumerate([args.python[0], *args.python])]
    (base_version, base), *others = runs
    for version, weights in others:
        diff = max(float(np.abs(weights[k] - base[k]).max()) for k in base)
        same = "bitwise the same" if diff == 0 else f"largest weight difference {diff:.3g}"
        print(f"torch {base_version} -> torch {version}: {same}")


if __name__ == "__main__":
    main()
