"""A finished run's checkpoint, rewound to the end of Algorithm 1, so that `rprae train --resume` refits its
decoder again with other refit settings.

    python docs/reproduction/experiments/rewind_refit.py RUN_DIR OUT_DIR
    rprae train --data ../shared/datasets/prae_nao --fold K --model rprae --preset cpu-refit \
        --embeddings minilm-l6-v2 --seed S [--refit-weight-decay W] --resume --out OUT_DIR

The refit changes only the action decoder, and re-initializes it from the run's seed on its first iteration,
so the rewound checkpoint (RUN_DIR's last, its iteration set to Algorithm 1's count and the refit's optimizer
dropped; log.jsonl cut there) trains the same decoder as the original refit but for its batches: the sampler
is where the finished run left it. So compare with a rewind refitted with the original settings, not with the
run itself.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from rprae_rt.files import write_text
from rprae_train.training import checkpoint


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("out", type=Path)
    args = ap.parse_args()
    state = checkpoint.read(args.run / "checkpoint.pt")
    end = int(state["train_config"]["iterations"])
    if not state["train_config"].get("decoder_refit") or int(state["iteration"]) <= end:
        raise SystemExit(f"{args.run}: no decoder refit to rewind (iteration {state['iteration']}, Algorithm 1 {end})")
    state["iteration"] = end
    state["optimizers"]["decoder"] = None
    state["finished"] = False
    args.out.mkdir(parents=True, exist_ok=True)
    checkpoint.save(args.out / "checkpoint.pt", state)
    lines = (args.run / "log.jsonl").read_text().splitlines()
    write_text(args.out / "log.jsonl", "".join(f"{x}\n" for x in lines if json.loads(x)["iteration"] <= end))
    print(f"{args.out}: {args.run}'s checkpoint at iteration {end}")


if __name__ == "__main__":
    main()
