"""Command-line helpers shared by the commands: progress bars, report folders, inputs."""

from __future__ import annotations

import contextlib
from pathlib import Path

from terradyn.io.outputs import output_folder

__all__ = ["material_input", "progress", "report_folder"]


def material_input(text):
    """The file a material option reads, or None for a preset name (for
    :func:`terradyn.io.outputs.check_outputs`)."""
    from terradyn import materials

    if text is None or str(text) in materials.names():
        return None
    return Path(text)


@contextlib.contextmanager
def report_folder(path, *, command="report", option="--report/-o"):
    """Yield a temporary folder whose files are moved into ``path`` when the block succeeds.

    On an error the temporary folder is removed and ``path`` is untouched.
    Files already in ``path`` that the report does not write are kept; a file
    the report writes replaces an existing one only if terradyn wrote that
    one (it is listed in the folder's ``.terradyn-output`` marker), see
    :func:`terradyn.io.outputs.output_folder`.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ValueError(f"{option}: {path} exists and is not a folder")
    with output_folder(path, command=command, option=option) as temporary:
        yield temporary


def progress(iterable, *, description, total=None):
    """A tqdm progress bar on stderr (terradyn's CLI and long jobs only)."""
    from tqdm import tqdm

    return tqdm(iterable, desc=description, total=total, leave=False, disable=None)
