"""The data a model learns from: Table I's synonym groups, the paper's five folds, pre-trained word embeddings."""
