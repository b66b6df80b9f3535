"""Errors a user can act on.

Every problem with the user's input is raised as :class:`DesignError`, whose message names the
offending parameter (the design-file key where there is one) and the rule it breaks. The command
line turns it into one line on stderr and exit code 2, never a traceback. The exit codes of every
command are :data:`EXIT_CODES`.
"""

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
EXIT_NO_PASSING_DESIGN = 3
EXIT_INTERRUPTED = 130

#: Exit code -> meaning, for every command (printed by ``strainwave --help``; README, "Exit codes").
EXIT_CODES = {
    EXIT_OK: "success (for design: it ran; whether the checks pass is in its output)",
    EXIT_INTERNAL: "an internal error (a bug: a Python traceback; please report it)",
    EXIT_BAD_INPUT: "bad input or an output that cannot be written: one line names the parameter and the "
                    "rule, and nothing was written",
    EXIT_NO_PASSING_DESIGN: "optimise found no design that passes every check (the best one found is "
                            "still written, headed with the checks it fails)",
    EXIT_INTERRUPTED: "interrupted (Ctrl-C)",
}


def exit_codes_text() -> str:
    """The exit codes as help text."""
    import textwrap
    return "exit codes:\n" + "\n".join(textwrap.fill(meaning, 79, initial_indent=f"  {code:<4d}", subsequent_indent=" " * 6)
                                        for code, meaning in EXIT_CODES.items())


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


class OptionError(UsageError):
    """A bad value of an option that the command line and the Python API share: ``option`` is its
    Python name (``lead_angle_deg``), written ``--lead-angle-deg`` on the command line."""

    def __init__(self, option: str, rule: str):
        self.option = option
        self.rule = rule
        super().__init__(f"--{option.replace('_', '-')} {rule}")


class ConvergenceError(GeometryError):
    """A numerical solver did not reach its stated tolerance (it never returns an unconverged value)."""
