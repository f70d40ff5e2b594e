"""The paper's Experiments 1 and 2 and their metrics, for a checkpoint or a bundle, and the probes of words outside
the data."""
