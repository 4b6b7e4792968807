"""Errors for input the metrics cannot use; each message names the problem."""


class MetricsInputError(ValueError):
    """Bad input to xt28_metrics: a file, a signal, an option or a parameter."""


class CsvError(MetricsInputError):
    """A CSV file that cannot be used: missing, unreadable, malformed or non-numeric."""


class SignalError(MetricsInputError):
    """A signal the metrics cannot be computed from (too short, not finite, wrong shape)."""


class WeightingError(MetricsInputError):
    """An unknown weighting, or a sampling rate the realisation does not support."""
