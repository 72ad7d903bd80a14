"""Output paths and output folders: what a command may write, and where.

Two rules keep a user's files safe:

* :func:`check_outputs`: no output of a command may resolve (``Path.resolve``:
  symlinks followed; hard links caught by ``os.path.samefile``) to one of its
  inputs or to another of its outputs.  The refusal is one line naming both
  options and the path, raised before anything is written.
* :func:`output_folder`: a folder terradyn writes carries a marker file,
  ``.terradyn-output`` (JSON: the command, the terradyn version and the files
  it wrote).  Only the files listed there are ever replaced or removed; a file
  that is not listed is never replaced, a file is never replaced by a folder,
  and a dataset folder (``replace=True``, as ``simulate-experiment
  --overwrite``) that is not empty is written only when it carries the marker.

New files are written into a temporary folder inside the target folder
(``.terradyn-tmp-*``, removed at the start of every run into that folder) and
moved into place one by one (``os.replace``, atomic per file); when a move
fails, the old files are put back.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from pathlib import Path

from terradyn._version import __version__
from terradyn.io.atomic import write_text_atomic

__all__ = [
    "MARKER_NAME",
    "TEMPORARY_PREFIX",
    "OutputError",
    "check_outputs",
    "check_replaceable",
    "folder_content",
    "marked_files",
    "output_folder",
    "remove_own_temporaries",
]

#: the marker file of a folder written by terradyn
MARKER_NAME = ".terradyn-output"
#: prefix of terradyn's temporary folders inside an output folder
TEMPORARY_PREFIX = ".terradyn-tmp-"
MARKER_FORMAT = "terradyn-output"


class OutputError(ValueError):
    """An output that would replace an input, another output, or a file that
    terradyn did not write; printed as one line by the command line."""


# ---------------------------------------------------------------- outputs vs inputs
def _paths(value):
    if value is None:
        return []
    if isinstance(value, (str, os.PathLike)):
        return [Path(value)]
    return [Path(item) for item in value if item is not None]


def _same(first, second):
    """True if ``first`` and ``second`` (resolved) are one path or one file."""
    if first.resolve() == second.resolve():
        return True
    try:
        return os.path.samefile(first, second)
    except OSError:  # one of them does not exist
        return False


def check_outputs(outputs, inputs=None):
    """Refuse outputs that are inputs or each other.

    Parameters
    ----------
    outputs : dict of str -> path-like, list of path-like or None
        Option name (as the user writes it, e.g. ``"-o/--output"``) -> the
        path(s) it writes; None entries are skipped.
    inputs : dict of str -> path-like, list of path-like or None, optional
        Option name -> the path(s) it reads (a dataset: its folder and every
        file of it); inputs that do not exist are skipped.

    Raises
    ------
    OutputError
        If an output resolves (symlinks included) to an input or to another
        output; the message names both options and the path.
    """
    written = [(name, path) for name, value in outputs.items() for path in _paths(value)]
    read = [
        (name, path)
        for name, value in (inputs or {}).items()
        for path in _paths(value)
        if path.exists()
    ]
    for out_name, out_path in written:
        for in_name, in_path in read:
            if _same(out_path, in_path):
                raise OutputError(
                    f"{out_name}, {in_name}: the output {out_path} is the input "
                    f"{in_path}; refusing to overwrite an input, give another output path"
                )
    for i, (first_name, first) in enumerate(written):
        for second_name, second in written[i + 1 :]:
            if _same(first, second):
                raise OutputError(
                    f"{first_name}, {second_name}: both write {first}; give each output "
                    "its own path"
                )


# ---------------------------------------------------------------- the marker
def _read_marker(folder):
    """The marker record of ``folder``, or None (absent or not terradyn's)."""
    path = Path(folder) / MARKER_NAME
    if not path.is_file():
        return None
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(record, dict) or record.get("format") != MARKER_FORMAT:
        return None
    return record


def _plain(name):
    return (
        isinstance(name, str)
        and name not in ("", ".", "..", MARKER_NAME)
        and (Path(name).name == name and "/" not in name and "\\" not in name)
    )


def marked_files(folder):
    """The names listed in the marker of ``folder`` (files terradyn wrote
    there), or None when the folder carries no terradyn marker."""
    record = _read_marker(folder)
    if record is None:
        return None
    files = record.get("files", [])
    return {name for name in files if _plain(name)} if isinstance(files, list) else set()


def _write_marker(folder, command, files):
    record = {
        "format": MARKER_FORMAT,
        "command": command,
        "version": __version__,
        "files": sorted(files),
    }
    write_text_atomic(Path(folder) / MARKER_NAME, json.dumps(record, indent=2) + "\n")


def remove_own_temporaries(folder):
    """Remove the temporary folders a killed run left in ``folder`` (only
    terradyn's own pattern, ``.terradyn-tmp-*``, directly inside it)."""
    folder = Path(folder)
    if not folder.is_dir():
        return
    for stale in folder.glob(f"{TEMPORARY_PREFIX}*"):
        if stale.is_dir() and not stale.is_symlink():
            shutil.rmtree(stale, ignore_errors=True)
        else:
            with contextlib.suppress(FileNotFoundError):
                stale.unlink()


def folder_content(folder):
    """Entries of ``folder`` other than the marker and terradyn's temporaries."""
    return [
        entry
        for entry in folder.iterdir()
        if entry.name != MARKER_NAME and not entry.name.startswith(TEMPORARY_PREFIX)
    ]


def _remove(path):
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    else:
        path.unlink()


def check_replaceable(folder, names, *, option="-o/--output"):
    """Check, writing nothing, that ``names`` can be written into ``folder``
    (by :func:`output_folder` in report mode): ``folder`` is absent or a
    folder, and each name is absent or listed in its marker.

    Raises
    ------
    OutputError
        Naming the first file that terradyn did not write, or the file in the
        folder's place.
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputError(
            f"{option}: {folder} is a file, not a folder; terradyn never replaces a file "
            "with a folder"
        )
    if not folder.is_dir():
        return
    own = marked_files(folder) or set()
    for name in names:
        target = folder / name
        if (target.exists() or target.is_symlink()) and name not in own:
            raise OutputError(
                f"{option}: {target} exists and was not written by terradyn; refusing to "
                "replace it (move it away or give another folder)"
            )


# ---------------------------------------------------------------- output folders
@contextlib.contextmanager
def output_folder(path, *, command, option="-o/--output", replace=False):
    """Yield a temporary folder whose entries are moved into ``path`` on success.

    Parameters
    ----------
    path : path-like
        The output folder (created with its parents when absent).
    command : str
        The command that writes (recorded in the marker).
    option : str
        The option that named ``path``, for error messages.
    replace : bool
        True: the folder is the command's whole output (a dataset): a
        non-empty folder is used only when it carries terradyn's marker, and
        the files the marker lists that this run does not write again are
        removed.  False (a report): files are added to any folder, the files
        listed in the marker are replaced, and nothing else is removed.

    Raises
    ------
    OutputError
        If ``path`` is a file; if (``replace``) it is a non-empty folder
        without the marker; or if a file this run writes exists and was not
        written by terradyn (checked after the block, before anything is
        moved).  On any error, ``path`` is left as it was (a folder this run
        created is removed).
    """
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise OutputError(
            f"{option}: {folder} is a file, not a folder; terradyn never replaces a file "
            "with a folder"
        )
    own = marked_files(folder) if folder.is_dir() else None
    if replace and folder.is_dir() and own is None and folder_content(folder):
        raise OutputError(
            f"{option}: folder {folder} is not empty and was not written by terradyn (it has "
            f"no {MARKER_NAME} marker); refusing to replace its files, give a new or empty folder"
        )
    own = set() if own is None else own
    created = not folder.exists()
    folder.mkdir(parents=True, exist_ok=True)
    remove_own_temporaries(folder)
    temporary = Path(tempfile.mkdtemp(prefix=TEMPORARY_PREFIX, suffix=".tmp", dir=folder))
    try:
        yield temporary
        _move_into(folder, temporary, own, command=command, option=option, replace=replace)
    except BaseException:
        shutil.rmtree(temporary, ignore_errors=True)
        if created and not folder_content(folder):
            with contextlib.suppress(OSError):
                (folder / MARKER_NAME).unlink(missing_ok=True)
                folder.rmdir()
        raise
    shutil.rmtree(temporary, ignore_errors=True)


def _move_into(folder, temporary, own, *, command, option, replace):
    new = sorted(entry.name for entry in temporary.iterdir())
    for name in new:
        target = folder / name
        if (target.exists() or target.is_symlink()) and name not in own:
            raise OutputError(
                f"{option}: {target} exists and was not written by terradyn; refusing to "
                "replace it (move it away or give another folder)"
            )
    old = [name for name in sorted(own) if (folder / name).exists() or (folder / name).is_symlink()]
    aside = old if replace else [name for name in old if name in new]
    _write_marker(folder, command, own | set(new))  # covers old and new files meanwhile
    backup = Path(tempfile.mkdtemp(prefix=TEMPORARY_PREFIX, suffix=".old", dir=folder))
    moved_aside, moved_in = [], []
    try:
        for name in aside:
            os.replace(folder / name, backup / name)
            moved_aside.append(name)
        for name in new:
            os.replace(temporary / name, folder / name)
            moved_in.append(name)
    except BaseException:
        for name in moved_in:
            with contextlib.suppress(OSError):
                _remove(folder / name)
        for name in moved_aside:
            with contextlib.suppress(OSError):
                os.replace(backup / name, folder / name)
        with contextlib.suppress(OSError):
            _write_marker(folder, command, own)
        shutil.rmtree(backup, ignore_errors=True)
        raise
    kept = set(new) if replace else own | set(new)
    _write_marker(folder, command, kept)
    shutil.rmtree(backup, ignore_errors=True)
