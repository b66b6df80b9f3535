"""Where outputs go: nothing a user wrote is overwritten without ``--force``."""

from __future__ import annotations

from pathlib import Path

from strainwave.errors import UsageError


def check_writable(path: Path, force: bool) -> None:
    """Refuse to overwrite a user's file unless ``--force`` was given, and never write over a folder."""
    if path.is_dir():
        raise UsageError(f"{path} is a folder; give a file name")
    if path.exists() and not force:
        raise UsageError(f"{path} exists; pass --force to overwrite it")
