"""Subcommands of this area (placeholder until the area lands)."""


def register(subparsers) -> None:
    """Add this module's subcommands to the ``strainwave`` parser."""
