# Studies layer: sweeps, metrics and reports of the paper's studies.
