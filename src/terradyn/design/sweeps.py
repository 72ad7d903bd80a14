"""Running a design sweep: chunks, workers or Dask, in memory or into a folder.

What a sweep computes is a :class:`~terradyn.design.sweep_spec.SweepSpec`
(:mod:`terradyn.design.sweep_spec`); the columns of one chunk come from
:mod:`terradyn.design.sweep_metrics`.  This module runs the chunks and keeps
them.

Runs are chunked: a chunk is a run of consecutive shape indices computed as
one batch (:func:`terradyn.design.sweep_metrics.chunk_columns`).  With an
output folder, every chunk is written atomically as
``chunks/chunk-NNNNNN.parquet`` beside a ``manifest.json`` of the sweep's
parameters, and the table is assembled into ``sweep.parquet`` (streamed chunk
by chunk: memory stays bounded by the chunk size, whatever the family size).
A run on a folder that holds the same sweep skips the finished chunks; a
folder that holds a different sweep (or anything else) is refused before
anything is written, and so is a folder that another run is writing (an OS
file lock, ``.sweep.lock``).  Each chunk's SHA-256 is checked on resume: a
chunk whose files do not match is computed again, with a
:class:`ChunkRecomputedWarning` naming it.  The manifest is written with the
first chunk, so a run that fails before it leaves no manifest (and no folder
it created).  Chunks run in this process, in ``workers`` local processes, or
on a Dask distributed cluster (``scheduler``); the table is the same
whichever runs them.  The sweep folder itself (manifest, chunks, lock,
assembly) is :mod:`terradyn.io.sweep_store`; the process-pool and Dask runner
is :mod:`terradyn.execution`.

``SweepSpec``, ``SweepResult``, ``DEFAULT_INTRUSION_ANGLES`` and
``sweep_chunk`` are re-exported here from their modules, so that imports from
``terradyn.design.sweeps`` keep working.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from terradyn import validity
from terradyn.design.sweep_metrics import ChunkJob, chunk_columns, sweep_chunk
from terradyn.design.sweep_spec import DEFAULT_INTRUSION_ANGLES, SweepResult, SweepSpec
from terradyn.execution import run_tasks
from terradyn.io import sweep_store as store_files
from terradyn.io.sweep_store import CURVES_NAME, DEFAULT_CHUNK_SIZE, MANIFEST_NAME, TABLE_NAME

__all__ = [
    "DEFAULT_INTRUSION_ANGLES",
    "MANIFEST_NAME",
    "TABLE_NAME",
    "ChunkRecomputedWarning",
    "SweepResult",
    "SweepSpec",
    "check_folder",
    "sweep",
    "sweep_chunk",
]

#: files the study writes into its sweep folder (their temporaries are cleaned too)
_STUDY_NAMES = ("summary.md", "report.html")


class ChunkRecomputedWarning(UserWarning):
    """A chunk file on disk could not be used (checksum mismatch, unreadable,
    wrong rows) and is computed again; the message names the chunk."""


def check_folder(spec, output, *, chunk_size=None):
    """Check that ``output`` can take this sweep, writing nothing.

    Returns
    -------
    int or None
        The chunk size of the sweep already in the folder, or None for a new
        (absent or empty) folder.

    Raises
    ------
    ValueError
        If the folder holds a different sweep, a different chunk size, or
        anything that is not a sweep.
    """
    return store_files.prepare_folder(
        Path(output), spec.to_dict(), size=spec.family.size, chunk_size=chunk_size, write=False
    )


def _run_chunks(spec, todo, store, *, workers, scheduler):
    """Compute the chunks ``todo`` [(index, start, stop)], calling
    ``store(index, columns, curves)`` as each finishes (in this process)."""
    run_tasks(
        chunk_columns,
        ChunkJob.from_spec(spec),
        todo,
        lambda index, result: store(index, *result),
        workers=workers,
        scheduler=scheduler,
    )


def _check_count(value, name, minimum):
    if isinstance(value, bool) or int(value) != value:
        raise TypeError(f"{name}: expected an integer, got {value!r}")
    if int(value) < minimum:
        raise ValueError(f"{name}: expected at least {minimum}, got {value}")
    return int(value)


def sweep(
    spec,
    *,
    output=None,
    chunk_size=None,
    workers=1,
    scheduler=None,
    csv=False,
    load=True,
    progress=None,
):
    """Run a design sweep, in memory or into a resumable output folder.

    Parameters
    ----------
    spec : SweepSpec
        What to compute.
    output : str or Path, optional
        Sweep folder.  Without it the sweep runs in memory.
    chunk_size : int, optional
        Shapes per chunk (default 1024, or the folder's when resuming).
    workers : int
        Local worker processes (1: run in this process).
    scheduler : str or distributed.Client, optional
        Dask distributed scheduler address (or a client) to run the chunks on.
    csv : bool
        Also write ``sweep.csv`` (output folder only).
    load : bool
        Return the table (False for huge sweeps: read ``sweep.parquet``).
    progress : callable, optional
        Called as ``progress(finished_chunks, total_chunks)``.

    Returns
    -------
    SweepResult

    Examples
    --------
    >>> import numpy as np
    >>> import terradyn as td
    >>> family = td.design.default_family(levels=(0.01, 0.02), columns=(0.03,))
    >>> spec = SweepSpec(family, td.materials.get("li2013-generic"), intrusion_angles=[np.pi / 2])
    >>> result = sweep(spec)
    >>> result.table.num_rows, result.table.column("shape").to_pylist()
    (2, [0, 1])
    """
    if not isinstance(spec, SweepSpec):
        raise TypeError(f"spec: expected a SweepSpec, got {type(spec).__name__}")
    workers = _check_count(workers, "workers", 1)
    if chunk_size is not None:
        chunk_size = _check_count(chunk_size, "chunk_size", 1)
    if scheduler is not None and workers > 1:
        raise ValueError("workers, scheduler: give either local workers or a Dask scheduler")
    validity.check(
        spec.material, intrusion_angle=np.asarray(spec.intrusion_angles), depth=spec.max_depth
    )
    if output is None:
        return _sweep_in_memory(spec, chunk_size, workers, scheduler, progress)
    directory = Path(output)
    record = spec.to_dict()
    size = spec.family.size
    store_files.prepare_folder(directory, record, size=size, chunk_size=chunk_size, write=False)
    created = not directory.exists()
    directory.mkdir(parents=True, exist_ok=True)
    try:
        with store_files.folder_lock(directory):
            # checked again under the lock: another run may have started meanwhile
            stored = store_files.prepare_folder(
                directory, record, size=size, chunk_size=chunk_size, write=False
            )
            new = stored is None
            if new:
                stored = DEFAULT_CHUNK_SIZE if chunk_size is None else chunk_size
            return _sweep_into(
                spec, directory, stored, new, workers, scheduler, csv, load, progress
            )
    except BaseException:
        # a run that stored nothing in a new folder leaves no manifest, lock or folder
        store_files.discard_unstarted(directory, created=created)
        raise


def _sweep_into(spec, directory, chunk_size, new, workers, scheduler, csv, load, progress):
    """The part of :func:`sweep` that writes into a checked, locked folder
    (``new``: no manifest yet; it is written when the first chunk is stored)."""
    ranges = store_files.chunk_ranges(spec.family.size, chunk_size)
    store_files.remove_stale(directory, names=_STUDY_NAMES)  # left by a killed run
    rows = len(spec.intrusion_angles)
    curve_rows = rows * spec.n_depths if spec.keep_curves else None
    todo = []
    for r in ranges:
        done, problem = store_files.chunk_status(
            directory, *r, rows_per_shape=rows, curve_rows_per_shape=curve_rows
        )
        if problem is not None:
            warnings.warn(
                f"sweep folder {directory}: chunk {r[0]} (shapes {r[1]} to {r[2] - 1}) is "
                f"recomputed: {problem}",
                ChunkRecomputedWarning,
                stacklevel=3,
            )
        if not done:
            todo.append(r)
    finished = len(ranges) - len(todo)
    if progress is not None:
        progress(finished, len(ranges))
    counter = {"done": finished, "manifest": not new}

    def store(index, columns, curves):
        if not counter["manifest"]:
            store_files.write_manifest(
                directory, spec.to_dict(), size=spec.family.size, chunk_size=chunk_size
            )
            counter["manifest"] = True
        store_files.store_chunk(directory, index, columns, curves)
        counter["done"] += 1
        if progress is not None:
            progress(counter["done"], len(ranges))

    _run_chunks(spec, todo, store, workers=workers, scheduler=scheduler)
    metadata = store_files.table_metadata(spec.to_dict())
    table_path = store_files.assemble(directory, ranges, TABLE_NAME, "chunk", metadata)
    if spec.keep_curves:
        store_files.assemble(directory, ranges, CURVES_NAME, "curves", metadata)
    table = curves = None
    if csv:
        store_files.write_csv(directory, ranges, directory / store_files.CSV_NAME)
    if load:
        table = store_files.read_table(table_path)
    if load and spec.keep_curves:
        curves = store_files.read_table(directory / CURVES_NAME)
    return SweepResult(spec, table, curves, directory, len(ranges), len(todo), finished)


def _sweep_in_memory(spec, chunk_size, workers, scheduler, progress):
    chunk_size = DEFAULT_CHUNK_SIZE if chunk_size is None else chunk_size
    ranges = store_files.chunk_ranges(spec.family.size, chunk_size)
    parts = {}

    def store(index, columns, curves):
        parts[index] = (columns, curves)
        if progress is not None:
            progress(len(parts), len(ranges))

    _run_chunks(spec, ranges, store, workers=workers, scheduler=scheduler)
    metadata = store_files.table_metadata(spec.to_dict())
    order = sorted(parts)
    table = store_files.concat_tables([parts[i][0] for i in order], metadata)
    curves = None
    if spec.keep_curves:
        curves = store_files.concat_tables([parts[i][1] for i in order])
    return SweepResult(spec, table, curves, None, len(ranges), len(ranges), 0)
