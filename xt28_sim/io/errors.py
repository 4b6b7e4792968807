"""The error of the bag code: a bag, or a message or type in one, that cannot be used."""

from __future__ import annotations

from xt28_metrics.errors import InputError


class BagError(InputError):
    """A bag or message type that cannot be used."""
