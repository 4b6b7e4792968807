"""Errors for input that xt28 cannot use; each message names the problem.

`InputError` is the one base class: the `xt28` command turns it into a one-line message and exit
status 2. Errors of any other type are bugs and keep their traceback.
"""


class InputError(ValueError):
    """Bad input to xt28: a file, a signal, an option or a parameter."""


class CsvError(InputError):
    """A CSV file that cannot be used: missing, unreadable, malformed or non-numeric."""


class SignalError(InputError):
    """A signal the metrics cannot be computed from (too short, not finite, wrong shape)."""


class WeightingError(InputError):
    """An unknown weighting, or a sampling rate the realisation does not support."""
