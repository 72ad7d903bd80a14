"""Read a plate-experiment folder (manifest CSV + one CSV per trial).

The format is described in ``docs/experiments.md``.  Every refusal raises
:class:`ExperimentFileError` (a ``ValueError``) whose message starts with
``<file>:<line>:``.  Rows of a trial file with a missing value (an empty field
or ``nan``) are dropped with a :class:`DroppedRowsWarning` that lists their
line numbers (``nan="drop"``, the default), or refused (``nan="refuse"``).

A dataset stays in its folder: the manifest and every ``file`` it names must
resolve (symlinks followed, :meth:`pathlib.Path.resolve`) inside the dataset
folder.  Absolute paths, ``..`` and symlinks that lead out are refused naming
the manifest line, before anything outside is opened, so no error can quote a
foreign file.  Duplicates are found on the resolved paths (``./b.csv`` and
``b.csv`` are the same file: refused as a duplicate).
"""

from __future__ import annotations

import csv
import hashlib
import math
import warnings
from pathlib import Path

import numpy as np

from terradyn.checks import check_choice
from terradyn.experiments.dataset import KINDS, ExperimentDataset, Trial, grid_key
from terradyn.experiments.units import (
    FORCE_UNITS,
    LENGTH_UNITS,
    SPEED_UNITS,
    TIME_UNITS,
    split_unit,
)
from terradyn.io.text import read_text_strict

__all__ = ["MANIFEST_NAME", "NAN_POLICIES", "DroppedRowsWarning", "ExperimentFileError", "read"]

#: the manifest's file name inside a dataset folder
MANIFEST_NAME = "manifest.csv"
#: what to do with rows that have a missing value
NAN_POLICIES = ("drop", "refuse")
_MISSING = {"", "nan"}


class ExperimentFileError(ValueError):
    """An experiment file that cannot be read; the message names file and line."""


class DroppedRowsWarning(UserWarning):
    """Rows with missing values were dropped; the message lists file and lines."""


def _where(path, line):
    return f"{path}:{line}" if line is not None else f"{path}"


def _fail(path, line, message):
    raise ExperimentFileError(f"{_where(path, line)}: {message}")


def _numbered_rows(path):
    """``(metadata, [(line number, fields), ...])`` of a CSV file; ``#`` lines
    before the header are ``key: value`` metadata, blank lines are skipped."""
    text = read_text_strict(path, error=ExperimentFileError)  # a BOM is accepted
    metadata = {}
    rows = []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            if not rows and ":" in stripped:
                key, value = stripped[1:].split(":", 1)
                metadata[key.strip()] = value.strip()
            continue
        rows.append((number, line))
    return metadata, rows


# ---------------------------------------------------------------- manifest

_MANIFEST_REQUIRED = ("trial_id", "file", "kind", "beta_deg", "gamma_deg", "repeat")
_MANIFEST_LENGTHS = (
    "plate_length", "plate_width", "start_depth", "drag_depth", "depth_min", "depth_max",
)  # fmt: skip


def _unit_columns(path, line, header, quantity, units, *, required):
    """Index and SI scale of the column ``<quantity>_<unit>``, or (None, None)."""
    found = [(i, split_unit(name, quantity)) for i, name in enumerate(header)]
    found = [(i, unit) for i, unit in found if unit is not None]
    # 'depth' must not match 'depth_min_cm' etc.: those name other quantities
    found = [(i, u) for i, u in found if not any(u.startswith(f"{s}_") for s in ("min", "max"))]
    if len(found) > 1:
        names = [header[i] for i, _ in found]
        _fail(path, line, f"more than one column for {quantity!r}: {names}")
    if not found:
        if required:
            _fail(
                path,
                line,
                f"missing column {quantity}_<unit> (unit one of {list(units)}); "
                f"header is {','.join(header)!r}",
            )
        return None, None
    index, unit = found[0]
    check_choice(
        unit, units, f"column {header[index]!r}", what="unit", where=_where(path, line),
        error=ExperimentFileError,
    )  # fmt: skip
    return index, units[unit]


def _number(path, line, text, column, *, optional=False):
    text = text.strip()
    if text == "":
        if optional:
            return None
        _fail(path, line, f"column {column!r}: missing value")
    try:
        value = float(text)
    except ValueError:
        _fail(path, line, f"column {column!r}: non-numeric value {text!r}")
    if not math.isfinite(value):
        _fail(path, line, f"column {column!r}: non-finite value {text!r}")
    return value


def _inside(root, path):
    """True when ``path`` resolves (symlinks followed) inside the folder ``root`` (resolved)."""
    return path.resolve().is_relative_to(root)


def _read_manifest(folder, root, require_rods):
    path = folder / MANIFEST_NAME
    if not path.is_file():
        raise FileNotFoundError(f"{folder}: no {MANIFEST_NAME} (the dataset's manifest)")
    if not _inside(root, path):
        _fail(path, None, "a symlink that resolves outside the dataset folder; refused")
    metadata, rows = _numbered_rows(path)
    if not rows:
        _fail(path, None, "empty manifest; expected a header line")
    parsed = list(csv.reader([line for _, line in rows]))
    header_line = rows[0][0]
    header = [name.strip() for name in parsed[0]]
    for name in _MANIFEST_REQUIRED:
        if name not in header:
            _fail(path, header_line, f"missing column {name!r}; header is {','.join(header)!r}")
    for name in header:
        if name.startswith(("beta_", "gamma_")) and name not in ("beta_deg", "gamma_deg"):
            _fail(path, header_line, f"column {name!r}: unknown unit; angles are given in _deg")
    speed_column = _unit_columns(path, header_line, header, "speed", SPEED_UNITS, required=True)
    length_columns = {
        name: _unit_columns(path, header_line, header, name, LENGTH_UNITS, required=False)
        for name in _MANIFEST_LENGTHS
    }
    index = {name: header.index(name) for name in _MANIFEST_REQUIRED}
    entries = []
    for (line, _), fields in zip(rows[1:], parsed[1:], strict=True):
        if len(fields) != len(header):
            _fail(path, line, f"expected {len(header)} fields, got {len(fields)}")

        def text(name, fields=fields):
            return fields[index[name]].strip()

        def length(name, line=line, fields=fields):
            column, scale = length_columns[name]
            if column is None:
                return None
            value = _number(path, line, fields[column], header[column], optional=True)
            return None if value is None else value * scale

        kind = text("kind")
        check_choice(
            kind, KINDS, "column 'kind'", what="kind", where=_where(path, line),
            error=ExperimentFileError,
        )  # fmt: skip
        trial_id = text("trial_id")
        if not trial_id:
            _fail(path, line, "column 'trial_id': missing value")
        file_name = text("file")
        if not file_name:
            _fail(path, line, "column 'file': missing value")
        if Path(file_name).is_absolute():
            _fail(
                path, line,
                f"column 'file': {file_name!r} is an absolute path; expected a path relative "
                "to the dataset folder, inside it",
            )  # fmt: skip
        resolved = (folder / file_name).resolve()
        if not resolved.is_relative_to(root):
            _fail(
                path, line,
                f"column 'file': {file_name!r} resolves outside the dataset folder ('..' or a "
                "symlink); a dataset's files must stay inside its folder",
            )  # fmt: skip
        beta = _number(path, line, text("beta_deg"), "beta_deg")
        gamma = _number(path, line, text("gamma_deg"), "gamma_deg")
        if not -90.0 < beta <= 90.0:
            _fail(path, line, f"column 'beta_deg': {beta:g} is outside (-90, 90]")
        if not -90.0 <= gamma <= 90.0:
            _fail(
                path, line,
                f"column 'gamma_deg': {gamma:g} is outside [-90, 90] (negative: extraction)",
            )  # fmt: skip
        repeat = _number(path, line, text("repeat"), "repeat")
        if repeat != int(repeat):
            _fail(path, line, f"column 'repeat': expected an integer, got {text('repeat')!r}")
        speed = _number(path, line, fields[speed_column[0]], header[speed_column[0]])
        speed *= speed_column[1]
        if speed <= 0:
            _fail(path, line, f"column {header[speed_column[0]]!r}: expected a positive speed")
        plate_length, plate_width = length("plate_length"), length("plate_width")
        if kind == "plate":
            for name, value in (("plate_length", plate_length), ("plate_width", plate_width)):
                if value is None:
                    _fail(path, line, f"a plate trial needs column {name}_<unit> with a value")
                if value <= 0:
                    _fail(path, line, f"column {name}: expected a positive length")
        drag_depth = length("drag_depth")
        if gamma == 0.0 and drag_depth is None:
            _fail(path, line, "a horizontal drag (gamma_deg = 0) needs drag_depth_<unit>")
        if gamma != 0.0 and drag_depth is not None:
            _fail(path, line, "drag_depth is only for horizontal drags (gamma_deg = 0)")
        if drag_depth is not None and drag_depth <= 0:
            _fail(path, line, "column drag_depth: expected a positive depth")
        low, high = length("depth_min"), length("depth_max")
        if (low is None) != (high is None):
            _fail(path, line, "depth window: give both depth_min and depth_max, or neither")
        if low is not None and not low < high:
            _fail(path, line, f"depth window: depth_min must be below depth_max, got {low}, {high}")
        start_depth = length("start_depth")
        entries.append(
            {
                "line": line,
                "trial_id": trial_id,
                "file": file_name,
                "resolved": resolved,
                "kind": kind,
                "attack_angle": math.radians(beta),
                "intrusion_angle": math.radians(gamma),
                "speed": speed,
                "repeat": int(repeat),
                "plate_length": float("nan") if plate_length is None else plate_length,
                "plate_width": float("nan") if plate_width is None else plate_width,
                "start_depth": 0.0 if start_depth is None else start_depth,
                "drag_depth": drag_depth,
                "depth_window": None if low is None else (low, high),
            }
        )
    if not entries:
        _fail(path, None, "the manifest lists no trials")
    _check_unique(path, entries, require_rods)
    return path, metadata, entries


def _check_unique(path, entries, require_rods=True):
    seen_ids, seen_files, seen_trials = {}, {}, {}
    for entry in entries:
        line = entry["line"]
        if entry["trial_id"] in seen_ids:
            _fail(
                path, line,
                f"duplicate trial_id {entry['trial_id']!r} (first at line "
                f"{seen_ids[entry['trial_id']]})",
            )  # fmt: skip
        seen_ids[entry["trial_id"]] = line
        # the same file however it is written ('./b.csv', 'b.csv', a symlink to it)
        if entry["resolved"] in seen_files:
            first_line, first_name = seen_files[entry["resolved"]]
            same = "" if first_name == entry["file"] else f", the same file as {first_name!r}"
            _fail(
                path, line,
                f"duplicate file {entry['file']!r} (first at line {first_line}{same})",
            )  # fmt: skip
        seen_files[entry["resolved"]] = (line, entry["file"])
        key = (entry["kind"], entry["repeat"], *_entry_key(entry))
        if key in seen_trials:
            _fail(
                path,
                line,
                f"duplicate trial: {entry['kind']} repeat {entry['repeat']} at the same beta, "
                f"gamma (and drag depth) as line {seen_trials[key]}",
            )
        seen_trials[key] = line
    rod_keys = {_entry_key(e) for e in entries if e["kind"] == "rod-only"}
    for entry in entries if require_rods else ():
        if entry["kind"] == "plate" and _entry_key(entry) not in rod_keys:
            _fail(
                path,
                entry["line"],
                f"plate trial {entry['trial_id']!r} has no rod-only run at the same beta_deg, "
                "gamma_deg (and drag depth); for data without rod runs read with "
                "require_rods=False and fit with subtract_rod=False (CLI: --no-rod)",
            )


def _entry_key(entry):
    return grid_key(entry["attack_angle"], entry["intrusion_angle"], entry["drag_depth"])


# ---------------------------------------------------------------- trial files

_TRIAL_COLUMNS = (
    ("time", TIME_UNITS, True),
    ("fx", FORCE_UNITS, True),
    ("fz", FORCE_UNITS, True),
    ("depth", LENGTH_UNITS, False),
)


def _column(path, numbers, rows, index, name):
    """Column ``index`` of split rows as floats; NaN for missing values."""
    texts = np.char.strip(np.array([row[index] for row in rows], dtype=str))
    missing = np.isin(np.char.lower(texts), list(_MISSING))
    texts = np.where(missing, "nan", texts)
    try:
        values = texts.astype(float)
    except ValueError:
        for number, text in zip(numbers, texts, strict=True):
            try:
                float(text)
            except ValueError:
                _fail(path, number, f"column {name!r}: non-numeric value {str(text)!r}")
        raise  # pragma: no cover - astype and float disagree
    bad = ~np.isfinite(values) & ~missing
    if bad.any():
        first = int(np.flatnonzero(bad)[0])
        _fail(path, numbers[first], f"column {name!r}: non-finite value {str(texts[first])!r}")
    return values


def _header(path):
    """Line number and column names of a trial file's header, or (None, None)."""
    try:
        with path.open(encoding="utf-8-sig") as handle:  # a BOM is accepted
            for number, line in enumerate(handle, start=1):
                stripped = line.strip()
                if stripped and not stripped.startswith("#"):
                    return number, [name.strip() for name in stripped.split(",")]
    except UnicodeDecodeError:
        pass  # the careful path reports it
    return None, None


def _read_clean(path, columns, header_line, width):
    """Fast path for a file without missing values or errors; None otherwise
    (the careful path then finds and reports the problem with its line).

    Taken only when every data line after the header has exactly ``width``
    fields and no ``#`` anywhere (``np.loadtxt`` would otherwise accept
    extra or missing fields in unused columns and inline ``#`` text).
    """
    used = [(quantity, index, scale) for quantity, (index, scale) in columns.items()
            if index is not None]  # fmt: skip
    try:
        lines = path.read_text(encoding="utf-8-sig").splitlines()[header_line:]
    except UnicodeDecodeError:
        return None
    lines = np.array([line for line in lines if line.strip()], dtype=str)
    if lines.size < 2:
        return None
    if np.any(np.char.count(lines, "#") > 0) or np.any(np.char.count(lines, ",") != width - 1):
        return None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            table = np.loadtxt(
                lines, delimiter=",", usecols=[index for _, index, _ in used], ndmin=2,
            )  # fmt: skip
    except (ValueError, IndexError):
        return None
    if table.shape[0] != lines.size or not np.isfinite(table).all():
        return None
    if np.any(np.diff(table[:, 0]) <= 0):
        return None
    values = {quantity: table[:, i] * scale for i, (quantity, _, scale) in enumerate(used)}
    force = np.stack([values["fx"], values["fz"]], axis=1)
    return values["time"], force, values.get("depth"), ()


def _read_trial_file(path, *, nan):
    header_line, header = _header(path)
    if header_line is not None:
        columns = {}
        for quantity, units, required in _TRIAL_COLUMNS:
            columns[quantity] = _unit_columns(
                path, header_line, header, quantity, units, required=required
            )
        clean = _read_clean(path, columns, header_line, len(header))
        if clean is not None:
            return clean
    _, rows = _numbered_rows(path)
    if not rows:
        _fail(path, None, "empty file; expected a header time_s,fx_N,fz_N")
    header_line = rows[0][0]
    header = [name.strip() for name in rows[0][1].split(",")]
    columns = {}
    for quantity, units, required in _TRIAL_COLUMNS:
        columns[quantity] = _unit_columns(
            path, header_line, header, quantity, units, required=required
        )
    numbers = [number for number, _ in rows[1:]]
    split = [line.split(",") for _, line in rows[1:]]
    if not split:
        _fail(path, None, "no data rows after the header")
    counts = np.fromiter((len(row) for row in split), dtype=int, count=len(split))
    wrong = np.flatnonzero(counts != len(header))
    if wrong.size:
        first = int(wrong[0])
        _fail(path, numbers[first], f"expected {len(header)} fields, got {counts[first]}")
    values = {}
    for quantity, (index, scale) in columns.items():
        if index is not None:
            values[quantity] = _column(path, numbers, split, index, header[index]) * scale
    stacked = np.stack(list(values.values()), axis=1)
    missing = np.isnan(stacked).any(axis=1)
    dropped = tuple(numbers[i] for i in np.flatnonzero(missing))
    if dropped:
        if nan == "refuse":
            _fail(path, dropped[0], "missing value (empty or nan) in a used column")
        keep = ~missing
        values = {k: v[keep] for k, v in values.items()}
        numbers = [n for n, k in zip(numbers, keep, strict=True) if k]
        listed = ", ".join(map(str, dropped[:20])) + (" ..." if len(dropped) > 20 else "")
        warnings.warn(
            f"{path}: dropped {len(dropped)} row(s) with missing values at lines {listed}",
            DroppedRowsWarning,
            stacklevel=4,
        )
    time = values["time"]
    if time.size < 2:
        _fail(path, None, f"expected at least 2 complete rows, got {time.size}")
    steps = np.flatnonzero(np.diff(time) <= 0)
    if steps.size:
        i = int(steps[0]) + 1
        _fail(
            path,
            numbers[i],
            f"time is not strictly increasing ({time[i - 1]!r} then {time[i]!r} s)",
        )
    force = np.stack([values["fx"], values["fz"]], axis=1)
    return time, force, values.get("depth"), dropped


def read(folder, *, nan="drop", require_rods=True):
    """Read a plate-experiment dataset folder.

    Parameters
    ----------
    folder : str or path
        Folder holding ``manifest.csv`` and the trial files it names.
    nan : {"drop", "refuse"}
        Rows of a trial file with a missing value (empty field or ``nan``):
        drop them with a :class:`DroppedRowsWarning` listing their lines
        (default, the lines are kept in ``Trial.dropped_lines``), or refuse.
    require_rods : bool
        Refuse a plate trial without a rod-only run at its beta, gamma (and
        drag depth), default; False for data that have no rod runs (then fit
        with ``alpha_table(..., subtract_rod=False)``, CLI ``--no-rod``).

    Returns
    -------
    ExperimentDataset
        Frozen; angles in radians, lengths in metres, speeds in m/s, forces in
        N.  ``sha256`` hashes the manifest and trial files as read.

    Raises
    ------
    ExperimentFileError
        ``<file>:<line>: ...`` for a missing column, non-numeric value,
        non-monotonic time, unknown unit, a plate trial without its rod-only
        run, duplicate trials (files compared after resolving), a file outside
        the folder, and the other checks in ``docs/experiments.md``.
    FileNotFoundError
        If the folder, manifest or a trial file does not exist.
    """
    check_choice(nan, NAN_POLICIES, "nan")
    folder = Path(folder)
    if not folder.is_dir():
        raise FileNotFoundError(f"dataset folder {folder} does not exist")
    root = folder.resolve()
    manifest_path, metadata, entries = _read_manifest(folder, root, bool(require_rods))
    digest = hashlib.sha256(manifest_path.read_bytes())
    trials = []
    for entry in entries:
        path = folder / entry["file"]
        if not entry.pop("resolved").is_file():
            _fail(manifest_path, entry["line"], f"trial file {entry['file']!r} does not exist")
        digest.update(entry["file"].encode())
        digest.update(path.read_bytes())
        time, force, depth, dropped = _read_trial_file(path, nan=nan)
        settings = {k: v for k, v in entry.items() if k != "line"}
        trials.append(
            Trial(time=time, force=force, measured_depth=depth, dropped_lines=dropped, **settings)
        )
    return ExperimentDataset(tuple(trials), metadata, str(folder), digest.hexdigest())
