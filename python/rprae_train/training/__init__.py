"""Training one model on one fold (the paper's Algorithm 1): the loop, its checkpoints, what it ran on."""
