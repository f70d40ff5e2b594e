"""Export a training checkpoint as a runtime bundle (ONNX graphs + manifest.json).

    python export/to_onnx.py --checkpoint runs/rprae-f4/checkpoint.pt --out bundles/rprae-f4 --data ../shared/datasets/prae_nao

The embeddings the checkpoint names are loaded again and checked against its
record; the dataset gives the scenes and the initial posture.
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
    args = p.parse_args(argv)
    try:
        from rprae_train import checkpoint, data, embeddings, export
    except ModuleNotFoundError as e:
        print(f"export needs the training tools ({e.name} is missing): pip install '.[train]'", file=sys.stderr)
        return 2
    try:
        meta = checkpoint.read(args.checkpoint)
        emb = embeddings.load(args.embeddings or meta["embeddings"]["name"].split(" (")[0])
        manifest = export.export_bundle(Path(args.checkpoint), emb, data.load(args.data), Path(args.out), n_frequent=args.words)
    except (FileNotFoundError, ValueError, KeyError) as e:
        print(f"export: error: {e}", file=sys.stderr)
        return 2
    print(f"bundle: {manifest.parent} ({sum(f.stat().st_size for f in manifest.parent.iterdir()) / 1e6:.1f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
