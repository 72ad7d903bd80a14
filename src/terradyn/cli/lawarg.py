"""Command-line helpers shared by the fitting commands: progress bars, report folders."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

__all__ = ["progress", "report_folder"]


@contextlib.contextmanager
def report_folder(path):
    """Yield a temporary folder that replaces ``path`` when the block succeeds.

    On an error the temporary folder is removed and ``path`` is untouched.
    Files already in ``path`` that the report does not write are kept.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ValueError(f"--report/-o: {path} exists and is not a folder")
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent))
    try:
        yield temporary
        path.mkdir(exist_ok=True)
        for item in temporary.iterdir():
            os.replace(item, path / item.name)
    finally:
        shutil.rmtree(temporary, ignore_errors=True)


def progress(iterable, *, description, total=None):
    """A tqdm progress bar on stderr (terradyn's CLI and long jobs only)."""
    from tqdm import tqdm

    return tqdm(iterable, desc=description, total=total, leave=False, disable=None)
