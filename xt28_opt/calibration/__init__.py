"""Calibration: fitting the model's parameters to measurements (targets or a bag), below the
study and over the generic optimiser core (its evaluators). The problems (what is fitted), the
fit (least squares, identifiability, statistics) and the outputs; `xt28 calibrate` is its
command."""
