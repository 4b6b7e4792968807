"""The seed paper's study on the optimiser: design spaces, the evaluation of one design by a
recorded run, the study (fronts per system and terrain, verification on the detailed tyre,
Table 1), its config and its report. Above the generic optimiser core of `xt28_opt` (NSGA-II
with checkpoints, evaluators, study tables), which knows nothing of the XT28."""
