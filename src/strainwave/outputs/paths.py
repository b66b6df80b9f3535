"""Where outputs go: nothing a user wrote is overwritten without ``--force``."""

from __future__ import annotations

import tempfile
from pathlib import Path

from strainwave.errors import UsageError


def check_writable(path: Path, force: bool, create_folder: bool = False) -> None:
    """Refuse to overwrite a user's file unless ``--force`` was given, never write over a folder, and
    refuse a file whose folder does not exist (``create_folder``: one the writer makes) or is not writable."""
    if path.is_dir():
        raise UsageError(f"{path} is a folder; give a file name")
    if path.exists() and not force:
        raise UsageError(f"{path} exists; pass --force to overwrite it")
    check_folder_writable(path.parent, create=create_folder)


def check_folder_writable(folder: Path, create: bool = True) -> None:
    """Refuse, before any work, a folder outputs cannot be written into.

    ``create``: the folder may be missing (it is made when writing), so its nearest existing
    ancestor must be a writable folder; otherwise the folder itself must exist and be writable.
    """
    folder = Path(folder) if str(folder) else Path(".")
    probe = folder
    if create:
        while not probe.exists() and probe != probe.parent:
            probe = probe.parent
    if not probe.exists():
        raise UsageError(f"folder {folder} does not exist; create it first")
    if not probe.is_dir():
        raise UsageError(f"{probe} is not a folder")
    try:
        # A real write, not os.access: that answers yes to root everywhere, /proc included.
        with tempfile.TemporaryFile(dir=probe):
            pass
    except OSError as exc:
        raise UsageError(f"folder {probe} is not writable ({exc.strerror or exc})") from None
