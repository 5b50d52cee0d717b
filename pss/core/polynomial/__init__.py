"""The polynomial predictor (linear aerodynamics): roots, solution curves, folds, Hopf points, branches, grid, critical controls."""
