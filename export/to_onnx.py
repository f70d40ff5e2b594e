"""Export a training checkpoint as a runtime bundle (ONNX graphs + manifest.json).

    python export/to_onnx.py --checkpoint runs/rprae-f4/checkpoint.pt --out bundles/rprae-f4 --data ../shared/datasets/prae_nao

The embeddings the checkpoint names are loaded again and checked against its
record; the dataset gives the scenes and the initial posture. The bundle is
then evaluated by onnxruntime on the checkpoint's fold and the result stored
in its manifest (about half a minute; --no-evaluation skips it).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--checkpoint", required=True)
    p.add_argument("--out", required=True, help="the bundle folder to write")
    p.add_argument("--data", help="the NAO dataset (for scenes and the initial posture); default $RPRAE_DATA")
    p.add_argument("--embeddings", help="where the checkpoint's embeddings are (default: the name it records)")
    p.add_argument("--words", type=int, default=50_000, help="frequent words in the bundle's table beside the 40 of the dataset")
    p.add_argument("--no-evaluation", action="store_true", help="leave the manifest's evaluation empty")
    args = p.parse_args(argv)
    try:
        from rprae_train import checkpoint, data, embeddings, export
    except ModuleNotFoundError as e:
        print(f"export needs the training tools ({e.name} is missing): pip install '.[train]'", file=sys.stderr)
        return 2
    try:
        meta = checkpoint.read(args.checkpoint)
        emb = embeddings.load(args.embeddings) if args.embeddings else embeddings.load_recorded(meta["embeddings"]["name"])
        sequences = data.load(args.data)
        manifest = export.export_bundle(Path(args.checkpoint), emb, sequences, Path(args.out), n_frequent=args.words)
        if not args.no_evaluation:
            evaluation = export.add_evaluation(manifest, sequences)
            summary, re = evaluation["summary"], evaluation["reenact"]
            print(f"reenactment (every recording): verb and arm {re['movement']:.3f}, speed {re['speed']:.3f}, dtw {re['dtw']:.3f}, still arm {re['still']:.3f}")
            print("evaluation (test actions, 0 unseen words): " + ", ".join(f"{k} {summary['test'][k]['0'] if isinstance(summary['test'][k], dict) else summary['test'][k]:.3f}" for k in ("experiment1", "dtw", "speed", "proxy")))
    except (FileNotFoundError, ValueError, KeyError) as e:
        print(f"export: error: {e}", file=sys.stderr)
        return 2
    print(f"bundle: {manifest.parent} ({sum(f.stat().st_size for f in manifest.parent.iterdir()) / 1e6:.1f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
