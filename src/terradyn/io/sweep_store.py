"""The sweep folder: manifest, chunk files, lock, resume and assembly.

A sweep folder holds ``manifest.json`` (the sweep's parameters as a JSON
record and the chunk layout), ``chunks/chunk-NNNNNN.parquet`` (and
``chunks/curves-NNNNNN.parquet`` when curves are kept), each written
atomically, and the assembled ``sweep.parquet`` (``curves.parquet``, and
``sweep.csv`` on request), streamed chunk by chunk so that memory stays
bounded by the chunk size.  A folder holding the same record resumes (the
finished chunks are kept); a folder holding a different one, or anything
that is not a sweep, is refused before anything is written; a folder another
run is writing is refused by an OS file lock (``.sweep.lock``).

This module stores columns (mappings of name to array) and JSON records; it
knows nothing of what a sweep computes (:mod:`terradyn.design.sweeps`).
"""

from __future__ import annotations

import contextlib
import json
import os
from pathlib import Path

from terradyn.io.atomic import atomic_path, write_text_atomic

__all__ = [
    "CHUNK_DIR",
    "CURVES_NAME",
    "DEFAULT_CHUNK_SIZE",
    "FORMAT",
    "LOCK_NAME",
    "MANIFEST_NAME",
    "TABLE_NAME",
    "VERSION",
    "assemble",
    "chunk_done",
    "chunk_path",
    "chunk_ranges",
    "concat_tables",
    "folder_lock",
    "prepare_folder",
    "read_table",
    "remove_stale",
    "store_chunk",
    "table_metadata",
    "to_table",
    "write_csv",
]

#: file names inside a sweep folder
MANIFEST_NAME = "manifest.json"
#: held (an OS file lock, released when the run ends or dies) while a run writes
LOCK_NAME = ".sweep.lock"
TABLE_NAME = "sweep.parquet"
CURVES_NAME = "curves.parquet"
CSV_NAME = "sweep.csv"
CHUNK_DIR = "chunks"
DEFAULT_CHUNK_SIZE = 1024
FORMAT = "terradyn-sweep"
VERSION = 1


# ---------------------------------------------------------------- arrow
def _arrow():
    import pyarrow
    import pyarrow.parquet

    return pyarrow, pyarrow.parquet


def table_metadata(record):
    """The schema metadata of a sweep table with the sweep ``record``."""
    return {"format": FORMAT, "version": VERSION, "sweep": record}


def to_table(columns, metadata=None):
    """A :class:`pyarrow.Table` of ``columns`` (name -> array), with ``metadata``
    (JSON-ready) under the schema key ``terradyn.sweep``."""
    pa, _ = _arrow()
    table = pa.table({name: pa.array(values) for name, values in columns.items()})
    if metadata is not None:
        table = table.replace_schema_metadata({"terradyn.sweep": json.dumps(metadata)})
    return table


def concat_tables(parts, metadata=None):
    """The tables of ``parts`` (each columns, name -> array) one after another."""
    pa, _ = _arrow()
    table = pa.concat_tables([to_table(part) for part in parts])
    if metadata is not None:
        table = table.replace_schema_metadata({"terradyn.sweep": json.dumps(metadata)})
    return table


def read_table(path):
    """A Parquet file as a :class:`pyarrow.Table`."""
    _, pq = _arrow()
    return pq.read_table(path)


def _write_parquet(table, path):
    _, pq = _arrow()
    with atomic_path(path) as temporary:
        pq.write_table(table, temporary)


# ---------------------------------------------------------------- layout
def chunk_ranges(size, chunk_size):
    """``[(index, start, stop)]`` of the chunks of ``size`` shapes."""
    starts = range(0, size, chunk_size)
    return [(i, s, min(size, s + chunk_size)) for i, s in enumerate(starts)]


def chunk_path(directory, index, kind="chunk"):
    """Path of chunk ``index`` (``kind`` "chunk" or "curves")."""
    return Path(directory) / CHUNK_DIR / f"{kind}-{index:06d}.parquet"


def _normalise(record):
    return json.loads(json.dumps(record))


def _differences(old, new, prefix=""):
    if isinstance(old, dict) and isinstance(new, dict):
        keys = sorted(set(old) | set(new))
        out = []
        for key in keys:
            out += _differences(old.get(key), new.get(key), f"{prefix}{key}.")
        return out
    return [] if old == new else [prefix.rstrip(".")]


def prepare_folder(directory, record, *, size, chunk_size, write=True):
    """Check (and with ``write``, create) a sweep folder for ``record``.

    Parameters
    ----------
    directory : path-like
    record : dict
        JSON-ready record of the sweep (what changes its table).
    size : int
        Number of shapes.
    chunk_size : int or None
        Requested chunk size (None: the folder's, or the default).
    write : bool
        Write the manifest of a new folder (False: check only).

    Returns
    -------
    int or None
        The chunk size to use; None for a new folder when ``write`` is False.

    Raises
    ------
    ValueError
        If the folder holds a different sweep, a different chunk size, or
        anything that is not a sweep.
    """
    directory = Path(directory)
    manifest_path = directory / MANIFEST_NAME
    record = _normalise(record)
    if directory.exists() and not directory.is_dir():
        raise ValueError(f"output: {directory} exists and is not a folder")
    if manifest_path.exists():
        try:
            manifest = json.loads(manifest_path.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as error:
            raise ValueError(f"output: cannot read {manifest_path}: {error}") from None
        if not isinstance(manifest, dict) or manifest.get("format") != FORMAT:
            raise ValueError(f"output: {manifest_path} is not a terradyn sweep manifest")
        differs = _differences(manifest.get("sweep"), record)
        if differs:
            raise ValueError(
                f"output: folder {directory} holds a different sweep (differs in "
                f"{', '.join(differs[:6])}); use another folder or the same parameters"
            )
        stored = int(manifest.get("layout", {}).get("chunk_size", 0))
        if chunk_size is not None and int(chunk_size) != stored:
            raise ValueError(
                f"chunk_size: folder {directory} was written with chunk size {stored}, got "
                f"{chunk_size}; resume with the same chunk size"
            )
        return stored
    if directory.exists() and any(directory.iterdir()):
        raise ValueError(
            f"output: folder {directory} is not empty and holds no sweep manifest; "
            "refusing to write into it"
        )
    if not write:
        return None
    chunk_size = DEFAULT_CHUNK_SIZE if chunk_size is None else int(chunk_size)
    manifest = {
        "format": FORMAT,
        "version": VERSION,
        "sweep": record,
        "layout": {
            "chunk_size": chunk_size,
            "chunks": len(chunk_ranges(size, chunk_size)),
            "shapes": size,
        },
    }
    # the manifest first: a run killed between the two still leaves a folder it can resume
    write_text_atomic(manifest_path, json.dumps(manifest, indent=2) + "\n")
    (directory / CHUNK_DIR).mkdir(parents=True, exist_ok=True)
    return chunk_size


@contextlib.contextmanager
def folder_lock(directory):
    """Hold the folder's lock for one run: a second run on the same folder (which
    would remove the first one's unfinished chunk files as stale) is refused.
    The lock is the operating system's (``filelock``), so a killed run leaves
    no stale lock behind."""
    from filelock import FileLock, Timeout

    lock = FileLock(Path(directory) / LOCK_NAME, timeout=0)
    try:
        lock.acquire()
    except Timeout:
        raise ValueError(
            f"output: folder {directory} is in use by another terradyn run; "
            "wait for it to finish, or use another folder"
        ) from None
    try:
        yield
    finally:
        lock.release()


def remove_stale(directory):
    """Remove the temporary chunk files a killed run left (hold the lock)."""
    for stale in (Path(directory) / CHUNK_DIR).glob(".*.tmp"):
        with contextlib.suppress(FileNotFoundError):
            os.remove(stale)


# ---------------------------------------------------------------- chunks
def chunk_done(directory, index, start, stop, *, rows_per_shape, curve_rows_per_shape=None):
    """True if chunk ``index`` (shapes ``start .. stop - 1``) is on disk with
    exactly the expected rows (and its curves file, when
    ``curve_rows_per_shape`` is given)."""
    _, pq = _arrow()
    expected = [(chunk_path(directory, index), rows_per_shape)]
    if curve_rows_per_shape is not None:
        expected.append((chunk_path(directory, index, "curves"), curve_rows_per_shape))
    for path, per_shape in expected:
        if not path.exists():
            return False
        try:
            table = pq.read_table(path, columns=["shape"])
        except Exception:  # an unreadable chunk is recomputed
            return False
        shapes = table.column("shape").to_numpy()
        if (
            table.num_rows != (stop - start) * per_shape
            or shapes.min() != start
            or shapes.max() != stop - 1
        ):
            return False
    return True


def store_chunk(directory, index, columns, curves=None):
    """Write chunk ``index`` (columns, name -> array; curves likewise or None)."""
    if curves is not None:  # curves first: the chunk file marks the chunk finished
        _write_parquet(to_table(curves), chunk_path(directory, index, "curves"))
    _write_parquet(to_table(columns), chunk_path(directory, index))


def assemble(directory, ranges, name, kind, metadata):
    """Stream the chunk files, in order, into one Parquet file (atomically)."""
    _, pq = _arrow()
    target = Path(directory) / name
    with atomic_path(target) as temporary:
        writer = None
        try:
            for index, _, _ in ranges:
                table = pq.read_table(chunk_path(directory, index, kind))
                if writer is None:
                    schema = table.schema.with_metadata({"terradyn.sweep": json.dumps(metadata)})
                    writer = pq.ParquetWriter(temporary, schema)
                writer.write_table(table.replace_schema_metadata(schema.metadata))
        finally:
            if writer is not None:
                writer.close()
    return target


def write_csv(directory, ranges, path):
    """Stream the chunk files, in order, into one CSV file (atomically), so
    that memory stays bounded by the chunk size."""
    import pyarrow.csv

    _, pq = _arrow()
    with atomic_path(path) as temporary:
        writer = None
        try:
            for index, _, _ in ranges:
                table = pq.read_table(chunk_path(directory, index, "chunk"))
                table = table.replace_schema_metadata(None)
                if writer is None:
                    writer = pyarrow.csv.CSVWriter(str(temporary), table.schema)
                writer.write_table(table)
        finally:
            if writer is not None:
                writer.close()
    return Path(path)
