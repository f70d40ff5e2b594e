"""Export a training checkpoint as a runtime bundle (ONNX graphs + manifest.json): `rprae export`.

    python export/to_onnx.py --checkpoint runs/rprae-f4/checkpoint.pt --out bundles/rprae-f4 \
        --data ../shared/datasets/prae_nao

The same operation as ``rprae export ...`` (rprae_train.cli.export_command):
the embeddings the checkpoint names are loaded again and checked against its
record, the dataset gives the scenes and the initial posture, a checkpoint of
the default bundle's recipe gets its refusal threshold and neighbour prior, and
the bundle is evaluated by onnxruntime on the checkpoint's fold, the result
stored in its manifest (about half a minute; --no-evaluation skips it).
"""

from __future__ import annotations

import sys

from rprae_rt.cli import main

if __name__ == "__main__":
    sys.exit(main(["export", *sys.argv[1:]]))
