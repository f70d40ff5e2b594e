"""`rprae reproduce`: the plan of runs, each run trained and evaluated, and the report against the paper."""
