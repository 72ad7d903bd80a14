"""Design sweeps: every shape of a footpad family intruded at several angles.

Each shape is translated with its attack angle held (``beta = 0``: the top
edge stays level) from first contact (its lowest point at the free surface)
to ``max_depth``, along ``(cos gamma, -sin gamma)`` for each intrusion angle
``gamma``, with shadowing on.  Per shape and angle the table holds:

============== ==========================================================
column         meaning
============== ==========================================================
shape          index of the shape in its family
gamma_deg      intrusion angle [deg] (90 = straight down)
fz_N, fx_N     vertical / horizontal force at the final depth [N]
fz_peak_N      largest vertical force over the intrusion [N]
fx_peak_N      horizontal force where its magnitude is largest [N]
area_m2        contact area: surface area of the bottom curve below the
               free surface at the final depth [m^2] (the top edge, where
               the leg attaches, is not counted)
stress_Pa      ``fz_N / area_m2`` [Pa] (NaN when nothing is submerged)
work_J         ``integral of Fz d(depth)`` over the intrusion, trapezoid
               rule [J]
section_m2     area enclosed by the outline in the x-z plane [m^2]
control_k_cm   depth of free control point k below the top edge [cm]
============== ==========================================================

Forces are per footpad of the family's out-of-plane ``width`` (default 1 cm).

Runs are chunked: a chunk is a run of consecutive shape indices computed as
one batch (:mod:`terradyn.design.kernel`).  With an output folder, every
chunk is written atomically as ``chunks/chunk-NNNNNN.parquet`` beside a
``manifest.json`` of the sweep's parameters, and the table is assembled into
``sweep.parquet`` (streamed chunk by chunk: memory stays bounded by the chunk
size, whatever the family size).  A run on a folder that holds the same sweep
skips the finished chunks; a folder that holds a different sweep (or anything
else) is refused before anything is written, and so is a folder that another
run is writing (an OS file lock, ``.sweep.lock``).  Each chunk's SHA-256 is
checked on resume: a chunk whose files do not match is computed again, with a
:class:`ChunkRecomputedWarning` naming it.  The manifest is written with the
first chunk, so a run that fails before it leaves no manifest (and no folder
it created).  Chunks run in this process,
in ``workers`` local processes, or on a Dask distributed cluster
(``scheduler``); the table is the same whichever runs them.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.integrate import trapezoid

from terradyn.design.families import FootpadFamily, enclosed_area
from terradyn.design.kernel import submersion_of, translation_force_curves
from terradyn.execution import run_tasks
from terradyn.io import sweep_store as store_files
from terradyn.io.material_json import material_to_dict
from terradyn.io.sweep_store import CURVES_NAME, DEFAULT_CHUNK_SIZE, MANIFEST_NAME, TABLE_NAME
from terradyn.kinematics import direction_from_intrusion_angle
from terradyn.material import Material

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


#: intrusion angles of the powder study's footpad sweep (20, 45, 90 deg) [rad]
DEFAULT_INTRUSION_ANGLES = tuple(float(v) for v in np.radians((20.0, 45.0, 90.0)))


@dataclass(frozen=True)
class SweepSpec:
    """What a sweep computes (everything that changes its table).

    Parameters
    ----------
    family : FootpadFamily
    material : Material
    intrusion_angles : tuple of float
        Intrusion angles [rad] in [-pi/2, pi/2].
    max_depth : float
        Final depth of each shape's lowest point [m], > 0.
    n_depths : int
        Depth samples from 0 to ``max_depth`` (inclusive), >= 2.
    shadowing : bool
    keep_curves : bool
        Also keep force-depth curves (``curves.parquet``).
    """

    family: FootpadFamily
    material: Material
    intrusion_angles: tuple = DEFAULT_INTRUSION_ANGLES
    max_depth: float = 0.05
    n_depths: int = 101
    shadowing: bool = True
    keep_curves: bool = False

    def __post_init__(self):
        if not isinstance(self.family, FootpadFamily):
            raise TypeError(f"family: expected a FootpadFamily, got {type(self.family).__name__}")
        if not isinstance(self.material, Material):
            raise TypeError(f"material: expected a Material, got {type(self.material).__name__}")
        gammas = np.atleast_1d(np.asarray(self.intrusion_angles, dtype=float))
        if gammas.ndim != 1 or gammas.size == 0:
            raise ValueError(
                f"intrusion_angles: expected a non-empty list of angles [rad], got {gammas}"
            )
        bad = ~np.isfinite(gammas) | (np.abs(gammas) > np.pi / 2 + 1e-12)
        if np.any(bad):
            raise ValueError(
                "intrusion_angles: expected angles in [-90, 90] deg, got "
                f"{np.degrees(gammas[bad]).round(6).tolist()} deg"
            )
        if len(set(gammas.tolist())) != gammas.size:
            raise ValueError(
                f"intrusion_angles: repeated angles in {np.degrees(gammas).round(6).tolist()}"
            )
        max_depth = float(self.max_depth)
        if not np.isfinite(max_depth) or max_depth <= 0:
            raise ValueError(f"max_depth: expected a positive final depth [m], got {max_depth}")
        if isinstance(self.n_depths, bool) or int(self.n_depths) != self.n_depths:
            raise TypeError(f"n_depths: expected an integer, got {self.n_depths!r}")
        if int(self.n_depths) < 2:
            raise ValueError(f"n_depths: expected at least 2 depth samples, got {self.n_depths}")
        object.__setattr__(self, "intrusion_angles", tuple(float(g) for g in gammas))
        object.__setattr__(self, "max_depth", max_depth)
        object.__setattr__(self, "n_depths", int(self.n_depths))
        object.__setattr__(self, "shadowing", bool(self.shadowing))
        object.__setattr__(self, "keep_curves", bool(self.keep_curves))

    @property
    def depths(self):
        """Depth samples of the lowest point [m], ``(n_depths,)``."""
        return np.linspace(0.0, self.max_depth, self.n_depths)

    @property
    def intrusion_angles_deg(self):
        """Intrusion angles [deg], rounded to 1e-9 deg (as in the table)."""
        return tuple(float(v) for v in np.round(np.degrees(self.intrusion_angles), 9))

    def to_dict(self):
        """JSON-ready record of the sweep (the manifest's ``sweep`` entry)."""
        return {
            "family": self.family.to_dict(),
            "material": material_to_dict(self.material),
            "gammas_rad": list(self.intrusion_angles),
            "max_depth_m": self.max_depth,
            "n_depths": self.n_depths,
            "shadowing": self.shadowing,
            "keep_curves": self.keep_curves,
            "attack_angle_rad": 0.0,
        }


@dataclass(frozen=True)
class SweepResult:
    """Outcome of :func:`sweep`.

    Attributes
    ----------
    spec : SweepSpec
    table : pyarrow.Table or None
        The sweep table (None when ``load=False``).
    curves : pyarrow.Table or None
        Long table ``shape, gamma_deg, depth_m, fx_N, fz_N`` when kept and loaded.
    directory : pathlib.Path or None
        The output folder, if any.
    chunks_total, chunks_computed, chunks_skipped : int
        Chunk counts of this run (skipped = found finished on disk).
    """

    spec: SweepSpec
    table: object
    curves: object = None
    directory: Path | None = None
    chunks_total: int = 0
    chunks_computed: int = 0
    chunks_skipped: int = 0


@dataclass(frozen=True)
class _Job:
    """What a worker needs of a spec.  ``material`` is the whole Material (it
    pickles), so that its cohesive offset reaches the kernel."""

    family: FootpadFamily
    material: object
    intrusion_angles: tuple
    intrusion_angles_deg: tuple
    depths: np.ndarray
    shadowing: bool
    keep_curves: bool


def _job(spec):
    return _Job(
        spec.family,
        spec.material,
        spec.intrusion_angles,
        spec.intrusion_angles_deg,
        spec.depths,
        spec.shadowing,
        spec.keep_curves,
    )


def sweep_chunk(spec, start, stop):
    """Compute shapes ``start .. stop - 1`` of a sweep (all angles).

    Parameters
    ----------
    spec : SweepSpec
    start, stop : int
        Shape index range, ``0 <= start < stop <= family.size``.

    Returns
    -------
    columns : dict of str -> numpy.ndarray
        The table's columns, rows ordered by shape then angle.
    curves : dict of str -> numpy.ndarray or None
        Long-format curves when ``spec.keep_curves``.
    """
    if not isinstance(spec, SweepSpec):
        raise TypeError(f"spec: expected a SweepSpec, got {type(spec).__name__}")
    size = spec.family.size
    if not (0 <= int(start) < int(stop) <= size):
        raise ValueError(f"start, stop: expected 0 <= start < stop <= {size}, got {start}, {stop}")
    return _compute(_job(spec), start, stop)


def _compute(spec, start, stop):
    """:func:`sweep_chunk` on a :class:`_Job` (runs in workers)."""
    family = spec.family
    indices = np.arange(int(start), int(stop), dtype=np.int64)
    free = family.control_depths(indices)  # (B, m)
    body = family.elements_from_depths(free)
    depths = spec.depths
    bottom = np.arange(body.count) < family.n_elements  # (n,)
    section = enclosed_area(body)
    submersion = submersion_of(body, depths)  # the same for every angle
    per_gamma = []
    curves = []
    for gamma in spec.intrusion_angles:
        direction = direction_from_intrusion_angle(gamma)
        force, heights = translation_force_curves(
            body,
            spec.material,
            direction,
            depths,
            shadowing=spec.shadowing,
            submersion=submersion,
        )
        fx, fz = force[..., 0], force[..., 1]  # (B, k)
        submerged = (heights < depths[-1]) & bottom
        area = np.sum(body.areas * submerged, axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            stress = np.where(area > 0, fz[:, -1] / np.where(area > 0, area, 1.0), np.nan)
        peak_x = np.take_along_axis(fx, np.argmax(np.abs(fx), axis=1)[:, None], axis=1)[:, 0]
        per_gamma.append(
            {
                "fz_N": fz[:, -1],
                "fx_N": fx[:, -1],
                "fz_peak_N": fz.max(axis=1),
                "fx_peak_N": peak_x,
                "area_m2": area,
                "stress_Pa": stress,
                "work_J": trapezoid(fz, depths, axis=1),
            }
        )
        curves.append(force)
    n_gamma = len(spec.intrusion_angles)
    columns = {
        "shape": np.repeat(indices, n_gamma),
        "gamma_deg": np.tile(np.asarray(spec.intrusion_angles_deg), len(indices)),
    }
    for name in per_gamma[0]:
        columns[name] = np.stack([g[name] for g in per_gamma], axis=1).ravel()
    columns["section_m2"] = np.repeat(section, n_gamma)
    free_cm = family.control_depths_cm(indices)
    for k in range(family.n_free):
        columns[f"control_{k + 1}_cm"] = np.repeat(free_cm[:, k], n_gamma)
    curve_columns = None
    if spec.keep_curves:
        stacked = np.stack(curves, axis=1)  # (B, G, k, 2)
        k = len(depths)
        curve_columns = {
            "shape": np.repeat(indices, n_gamma * k),
            "gamma_deg": np.tile(np.repeat(np.asarray(spec.intrusion_angles_deg), k), len(indices)),
            "depth_m": np.tile(depths, len(indices) * n_gamma),
            "fx_N": stacked[..., 0].ravel(),
            "fz_N": stacked[..., 1].ravel(),
        }
    return columns, curve_columns


# ---------------------------------------------------------------- files and runners
# the sweep folder (manifest, chunks, lock, assembly) is terradyn.io.sweep_store; the
# process-pool and Dask runner is terradyn.execution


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


def _compute_task(job, start, stop):
    return _compute(job, start, stop)


def _run_chunks(spec, todo, store, *, workers, scheduler):
    """Compute the chunks ``todo`` [(index, start, stop)], calling
    ``store(index, columns, curves)`` as each finishes (in this process)."""
    run_tasks(
        _compute_task,
        _job(spec),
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
