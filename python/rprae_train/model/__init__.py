"""rPRAE and PRAE in PyTorch, and the training objective."""
