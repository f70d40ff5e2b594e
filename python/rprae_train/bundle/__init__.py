"""Making a runtime bundle: a checkpoint exported to ONNX, and what a bundle carries beside its graphs (word encoder,
lexicon table, refusal threshold, neighbour prior)."""
