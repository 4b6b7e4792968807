"""The errors of the metrics: signals and weightings they cannot be computed from."""

from xt28_common.errors import InputError


class SignalError(InputError):
    """A signal the metrics cannot be computed from (too short, not finite, wrong shape)."""


class WeightingError(InputError):
    """An unknown weighting, or a sampling rate the realisation does not support."""
