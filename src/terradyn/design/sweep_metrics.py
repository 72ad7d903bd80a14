"""The metrics of one sweep chunk: forces at all depths -> the table's columns.

A chunk is a run of consecutive shape indices of a family, computed as one
batch: the shapes' bodies are built at once, and the batched kernel
(:mod:`terradyn.design.kernel`) gives their force-depth curves for each
intrusion angle, with shadowing when the spec asks for it.  Per shape and
angle the table holds:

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

With ``uncertainty=N`` (a material with an ensemble) the table also has, for
``fz_N``, ``fx_N``, ``work_J`` and ``stress_Pa``, the 5%, 50% and 95%
quantiles over ``N`` laws drawn from the ensemble (seed 0): ``fz_N_p05``,
``fz_N_p50``, ``fz_N_p95`` and so on.  They are exact and cheap, because these
metrics are linear in the force curve and the curve is linear in the law's
coefficients: per-term metrics from one binning pass
(:func:`terradyn.design.kernel.translation_term_metrics`), then every draw as
a combination, in blocks of :data:`TERM_BLOCK` shapes so that memory stays
bounded whatever the chunk size.  The peaks (``fz_peak_N``, ``fx_peak_N``)
are maxima over depth, not linear: they would need every draw's whole
curve, and have no interval columns.

Forces are per footpad of the family's out-of-plane ``width`` (default 1 cm).
With ``keep_curves`` a chunk also gives the long-format curves
``shape, gamma_deg, depth_m, fx_N, fz_N``.  Nothing here touches files or
processes: :mod:`terradyn.design.sweeps` runs the chunks and stores them.
"""

from __future__ import annotations

import contextlib
import contextvars
from dataclasses import dataclass

import numpy as np

from terradyn.binning import combined_quantiles
from terradyn.design.families import FootpadFamily, enclosed_area
from terradyn.design.kernel import (
    TERM_METRICS,
    submersion_of,
    translation_force_curves,
    translation_moments,
    translation_term_metrics,
)
from terradyn.design.sweep_spec import SweepSpec
from terradyn.geometry.elements import Elements
from terradyn.kinematics import direction_from_intrusion_angle
from terradyn.shadowing import screened_translation
from terradyn.translation import BAND_INTERVAL, draws_of, term_vertical_scales

__all__ = [
    "INTERVAL_METRICS",
    "TERM_BLOCK",
    "ChunkJob",
    "chunk_columns",
    "reused_geometry",
    "sweep_chunk",
]

#: the chunks' geometry kept by :func:`reused_geometry` in this context, or None
_REUSED = contextvars.ContextVar("terradyn_reused_geometry", default=None)


@contextlib.contextmanager
def reused_geometry():
    """Within the block, sweeps in this thread build each chunk's geometry once.

    A chunk's elements, section and submersion (:func:`submersion_of`) depend
    on the family, the shapes and the depths only, not on the material, the
    angles or the shadowing, and its screened set at an angle on its leading
    set only; sweeps of one family (the study's main, comparison and
    shadowless sweeps) then share them.  Kept until the block ends, so its
    memory is the geometry of every chunk a sweep in the block ran: 0.83 MB
    per 100 shapes of the default family at 101 depths (elements 0.47 MB,
    submersion 0.36 MB; measured on a chunk of 1,000 shapes), about 65 MB for
    its 7776 shapes.  Chunks run by other processes or threads build their
    own.  The numbers are the same (the same arrays).
    """
    token = _REUSED.set({})
    try:
        yield
    finally:
        _REUSED.reset(token)


def _screening(body, direction):
    """``screening(leading)`` for :func:`translation_force_curves` that keeps the
    screened set of ``body`` along ``direction`` per leading set in
    :func:`reused_geometry`'s store; None outside such a block (the default
    screening)."""
    store = _REUSED.get()
    if store is None:
        return None

    def screening(leading):
        key = ("screened", id(body), direction.tobytes(), leading.tobytes())
        entry = store.get(key)
        if entry is not None and entry[0] is body:
            return entry[1]
        shaded = screened_translation(
            body.centres, body.normals, body.lengths, direction, leading, closed=body.closed
        )
        store[key] = (body, shaded)
        return shaded

    return screening


def _chunk_geometry(family, start, stop, depths):
    """``(indices, body, section, submersion)`` of shapes ``start .. stop - 1``:
    built, or taken from :func:`reused_geometry`'s store."""
    store = _REUSED.get()
    key = (id(family), int(start), int(stop), np.asarray(depths, dtype=float).tobytes())
    entry = None if store is None else store.get(key)
    if entry is not None and entry[0] is family:  # (the family is held: its id stays its own)
        return entry[1:]
    indices = np.arange(int(start), int(stop), dtype=np.int64)
    free = family.control_depths(indices)  # (B, m)
    body = family.elements_from_depths(free)
    section = enclosed_area(body)
    submersion = submersion_of(body, depths)  # the same for every angle
    if store is not None:
        store[key] = (family, indices, body, section, submersion)
    return indices, body, section, submersion

#: shapes per block of the interval columns (memory: about 8 kB per shape and
#: 1000 draws); a chunk of at most this many shapes reuses its bodies
TERM_BLOCK = 1024

#: the metrics with interval columns (``<name>_p05``, ``_p50``, ``_p95``)
INTERVAL_METRICS = ("fz_N", "fx_N", "work_J", "stress_Pa")

#: quantiles of the interval columns and their suffixes
_QUANTILES = (BAND_INTERVAL[0], 0.5, BAND_INTERVAL[1])
_SUFFIXES = tuple(f"p{round(100 * q):02d}" for q in _QUANTILES)


@dataclass(frozen=True)
class ChunkJob:
    """What a worker needs of a :class:`SweepSpec` to compute chunks.

    ``material`` is the whole Material (it pickles), so that its cohesive
    offset reaches the kernel; ``depths`` [m] and ``intrusion_angles_deg``
    [deg] are the spec's, computed once.
    """

    family: FootpadFamily
    material: object
    intrusion_angles: tuple
    intrusion_angles_deg: tuple
    depths: np.ndarray
    shadowing: bool
    keep_curves: bool
    uncertainty: int | None = None

    @classmethod
    def from_spec(cls, spec):
        """The job of a :class:`SweepSpec`."""
        return cls(
            spec.family,
            spec.material,
            spec.intrusion_angles,
            spec.intrusion_angles_deg,
            spec.depths,
            spec.shadowing,
            spec.keep_curves,
            spec.uncertainty,
        )


def sweep_chunk(spec, start, stop):
    """Compute shapes ``start`` to ``stop - 1`` of a sweep (all angles).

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
    return chunk_columns(ChunkJob.from_spec(spec), start, stop)


def chunk_columns(job, start, stop):
    """:func:`sweep_chunk` on a checked :class:`ChunkJob` (what workers run).

    Parameters
    ----------
    job : ChunkJob
    start, stop : int
        Shape index range (not checked).

    Returns
    -------
    columns, curves
        As :func:`sweep_chunk`.
    """
    family = job.family
    depths = job.depths
    indices, body, section, submersion = _chunk_geometry(family, start, stop, depths)
    bottom = np.arange(body.count) < family.n_elements  # (n,)
    intervals = None if job.uncertainty is None else _Intervals(job, submersion, len(indices))
    per_gamma = []
    curves = []
    for gamma in job.intrusion_angles:
        direction = direction_from_intrusion_angle(gamma)
        force, heights, active = translation_force_curves(
            body,
            job.material,
            direction,
            depths,
            shadowing=job.shadowing,
            submersion=submersion,
            with_active=True,
            screening=_screening(body, direction),
        )
        metrics = _angle_metrics(force, heights, body.areas, bottom, depths)
        if intervals is not None:
            metrics.update(intervals.columns(body, direction, active, metrics["area_m2"]))
        per_gamma.append(metrics)
        curves.append(force)
    n_gamma = len(job.intrusion_angles)
    columns = {
        "shape": np.repeat(indices, n_gamma),
        "gamma_deg": np.tile(np.asarray(job.intrusion_angles_deg), len(indices)),
    }
    for name in per_gamma[0]:
        columns[name] = np.stack([g[name] for g in per_gamma], axis=1).ravel()
    columns["section_m2"] = np.repeat(section, n_gamma)
    free_cm = family.control_depths_cm(indices)
    for k in range(family.n_free):
        columns[f"control_{k + 1}_cm"] = np.repeat(free_cm[:, k], n_gamma)
    curve_columns = None
    if job.keep_curves:
        curve_columns = _curve_columns(curves, indices, job.intrusion_angles_deg, depths)
    return columns, curve_columns


def _angle_metrics(force, heights, areas, bottom, depths):
    """The per-shape metrics of one intrusion angle.

    ``force`` (B, k, 2) [N] and ``heights`` (B, n) [m] from the kernel,
    ``areas`` (B, n) [m^2], ``bottom`` (n,) marks the bottom curve's elements,
    ``depths`` (k,) [m].  Returns the metric columns (B,) by name.
    """
    fx, fz = force[..., 0], force[..., 1]  # (B, k)
    submerged = (heights < depths[-1]) & bottom
    area = np.sum(areas * submerged, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        stress = np.where(area > 0, fz[:, -1] / np.where(area > 0, area, 1.0), np.nan)
    peak_x = np.take_along_axis(fx, np.argmax(np.abs(fx), axis=1)[:, None], axis=1)[:, 0]
    return {
        "fz_N": fz[:, -1],
        "fx_N": fx[:, -1],
        "fz_peak_N": fz.max(axis=1),
        "fx_peak_N": peak_x,
        "area_m2": area,
        "stress_Pa": stress,
        "work_J": _trapezoid(fz, depths),
    }


def _trapezoid(values, x):
    """The trapezoid rule along the last axis of ``values`` (shapes, depths) over
    ``x``, in the order of ``scipy.integrate.trapezoid`` (same numbers, bit for
    bit) without importing ``scipy.integrate`` (0.3-0.6 s of CPU)."""
    d = np.diff(np.asarray(x, dtype=float))
    return np.sum(d[None, :] * (values[:, 1:] + values[:, :-1]) / 2.0, axis=1)


def _curve_columns(curves, indices, intrusion_angles_deg, depths):
    """Long-format curves of a chunk from the forces (B, k, 2) [N] per angle."""
    stacked = np.stack(curves, axis=1)  # (B, G, k, 2)
    n_gamma = len(intrusion_angles_deg)
    k = len(depths)
    return {
        "shape": np.repeat(indices, n_gamma * k),
        "gamma_deg": np.tile(np.repeat(np.asarray(intrusion_angles_deg), k), len(indices)),
        "depth_m": np.tile(depths, len(indices) * n_gamma),
        "fx_N": stacked[..., 0].ravel(),
        "fz_N": stacked[..., 1].ravel(),
    }


class _Intervals:
    """The interval columns of a chunk: the draws and the element moments once,
    then per intrusion angle the per-term metrics and their quantiles over
    the draws, in blocks of :data:`TERM_BLOCK` shapes."""

    def __init__(self, job, submersion, count):
        material = job.material
        self.material = material
        self.coefficients, offsets = draws_of(material, job.uncertainty, 0)
        scales = term_vertical_scales(type(material.law), material.ensemble.terms)
        scale = self.coefficients @ scales
        with np.errstate(divide="ignore", invalid="ignore"):
            self.shifts = np.where(offsets != 0, offsets / np.where(offsets != 0, scale, 1.0), 0)
        self.moments = translation_moments(submersion, job.depths)  # (B, n, 4)
        self.count = count

    def columns(self, body, direction, active, area):
        """The interval columns of one angle, (B,) each by name."""
        values = np.empty((len(_QUANTILES), self.count, len(TERM_METRICS)))
        for start in range(0, self.count, TERM_BLOCK):
            block = slice(start, start + TERM_BLOCK)
            part = body if self.count <= TERM_BLOCK else _rows(body, block)
            metrics, slopes = translation_term_metrics(
                part, self.material, direction, self.moments[block], active[block]
            )

            def flat(per_term):  # (b, T, m) -> (T, b m)
                return np.moveaxis(per_term, 1, 0).reshape(per_term.shape[1], -1)

            quantiles = combined_quantiles(self.coefficients, flat(metrics), _QUANTILES,
                                           shifts=self.shifts, slopes=flat(slopes))  # fmt: skip
            values[:, block] = quantiles.reshape(len(_QUANTILES), -1, len(TERM_METRICS))
        columns = {}
        position = {name: i for i, name in enumerate(TERM_METRICS)}
        for name in INTERVAL_METRICS:
            for q, suffix in enumerate(_SUFFIXES):
                if name == "stress_Pa":  # Fz over a fixed area: the quantiles of Fz, scaled
                    fz = values[q, :, position["fz_N"]]
                    with np.errstate(invalid="ignore", divide="ignore"):
                        column = np.where(area > 0, fz / np.where(area > 0, area, 1.0), np.nan)
                else:
                    column = values[q, :, position[name]]
                columns[f"{name}_{suffix}"] = column
        return columns


def _rows(body, block):
    """Shapes ``block`` of a batched body (the arrays the term metrics read)."""
    return Elements(body.centres[block], body.normals[block], body.areas[block],
                    corners=body.corners[block], width=body.width)  # fmt: skip
