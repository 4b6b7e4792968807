"""Errors for input that xt28 cannot use; each message names the problem.

`InputError` is the one base class: the `xt28` command turns it into a one-line message and exit
status 2. Errors of any other type are bugs and keep their traceback.
"""


class InputError(ValueError):
    """Bad input to xt28: a file, a signal, an option, a parameter or a message."""


class CsvError(InputError):
    """A CSV file that cannot be used: missing, unreadable, malformed or non-numeric."""


class BagError(InputError):
    """A bag, or a message or message type in one, that cannot be used."""
