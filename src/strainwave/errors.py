"""Errors a user can act on.

Every problem with the user's input is raised as :class:`DesignError`, whose message names the
offending parameter (the design-file key where there is one) and the rule it breaks. The command
line turns it into one line on stderr and exit code 2, never a traceback.
"""


class DesignError(ValueError):
    """Bad or inconsistent design input; ``key`` is the design-file key concerned."""

    def __init__(self, key: str, rule: str):
        self.key = key
        self.rule = rule
        super().__init__(f"{key}: {rule}" if key else rule)


class GeometryError(RuntimeError):
    """The input is well-formed but its geometry cannot be built (no envelope, no contact point).

    The optimiser treats it as a failed candidate with this message as the reason.
    """


class UsageError(Exception):
    """A command-line or output problem the user can fix (an output that exists, a bad option)."""


class ConvergenceError(GeometryError):
    """A numerical solver did not reach its stated tolerance (it never returns an unconverged value)."""
