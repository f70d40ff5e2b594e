"""Two checkpoints of one fold act a test recording's first seen description: their joints beside the recording's.

    python docs/reproduction/experiments/arm_figure.py --data ../shared/datasets/prae_nao CHECKPOINT_A CHECKPOINT_B \
        --pattern 2 [--session INDEX] [--labels A B] --out FIGURE.png

Left arm joints are drawn in the upper row, right arm joints in the lower; solid generated, dashed recorded.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from rprae_rt import nao  # noqa: E402
from rprae_rt.files import atomic  # noqa: E402
from rprae_train.data.folds import Fold  # noqa: E402
from rprae_train.evaluation.agents import ModelAgent  # noqa: E402
from rprae_train.training import checkpoint  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", help="the NAO dataset (PRAE layout); default $RPRAE_DATA")
    ap.add_argument("checkpoints", nargs=2)
    ap.add_argument("--pattern", type=int, required=True)
    ap.add_argument("--session", type=int, default=0, help="which of the pattern's recordings, by index (default 0)")
    ap.add_argument("--labels", nargs=2, help="what to call the two checkpoints (default: their presets)")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    recording = [r for r in nao.load(args.data) if r.pattern == args.pattern][args.session]
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True, sharey=True)
    for i, (column, path) in enumerate(zip(axes.T, args.checkpoints)):
        model, meta = checkpoint.load_model(path)
        label = args.labels[i] if args.labels else meta.preset
        description = next(Fold(meta.fold).descriptions(recording, seen=True))
        acted = ModelAgent(model).act([description], recording.image[None], recording.joints[:1])[0]
        for ax, (arm, joints) in zip(column, nao.ARM_COLUMNS.items()):
            for j in range(joints.start, joints.stop):
                line = ax.plot(acted[:, j], lw=1.5)[0]
                ax.plot(recording.joints[:, j], lw=1, ls="--", color=line.get_color())
            ax.set_title(f'{label} fold {meta.fold}: "{" ".join(description)}", {arm} arm', fontsize=9)
        column[1].set_xlabel("step")
    axes[0, 0].set_ylabel("joint angle (normalized)")
    fig.suptitle(
        f"pattern {recording.pattern} ({recording.split}), session {recording.session}: the {recording.arm} arm "
        "moves; solid generated, dashed recorded"
    )
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    with atomic(args.out) as tmp:
        fig.savefig(tmp, dpi=100, bbox_inches="tight", format="png")
    print(args.out)


if __name__ == "__main__":
    main()
