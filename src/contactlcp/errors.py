"""The one exception type for bad input.

Numerical outcomes (no solution, a mechanism, a step limit) are not errors: they are
statuses in a result object, with an explanation.
"""


class ModelError(ValueError):
    """Bad input: the message names the field, body, element or node and says what to do."""


class Interrupted(BaseException):
    """SIGTERM while a command runs, raised like Ctrl-C's KeyboardInterrupt (and, like it,
    not an ``Exception``: no ``except Exception`` swallows it) so that every ``finally``
    runs before the command exits: a half-written output set is removed, a study keeps
    its finished cases. ``signum`` the signal."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum
