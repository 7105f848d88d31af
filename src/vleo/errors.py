"""Exceptions that carry a message naming the offending value."""


class VleoInputError(ValueError):
    """Bad user input: a value outside its physical or contractual range."""
