"""Least-squares fit of an alpha table onto a Fourier term set.

``alpha_z`` is fitted by the A/B terms and ``alpha_x`` by the C/D terms, each
by ordinary least squares on :func:`terradyn.laws.design_matrix` evaluated at
the cells' (beta, gamma) and the cells' mean slopes (the study fits the
means of three trials).  Standard errors are the classical ones,
``sqrt(diag(s^2 (X^T X)^-1))`` with ``s^2 = RSS / (cells - terms)`` per
component (NaN without residual degrees of freedom).

Bootstrap confidence intervals resample the repeats of every cell with
replacement (the same draw for alpha_x and alpha_z, i.e. whole trials),
refit, and take percentiles.  Because the bootstrap of a mean of ``n``
values has variance ``(n - 1)/n`` of the sampling variance, each resampled
cell mean is moved away from the cell mean by ``sqrt(n / (n - 1))`` (the
rescaled bootstrap), which brings the coverage of the intervals close to
nominal even with the study's three repeats.  Cells with one repeat do not
vary.  The random generator is seeded (``seed``).

The cohesive offset of the fitted :class:`~terradyn.Material` comes from the
table's intercepts in the core's extra-depth model (see
:mod:`terradyn.fitting.cohesive_offset`): ``intercept = alpha * c / alpha_z(0, 90
deg)``, least squares over the x and z intercepts of every cell, on the
fitted law's alpha.
"""

from __future__ import annotations

import datetime
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from terradyn._version import __version__
from terradyn.conventions import N_PER_CM3
from terradyn.fitting.cohesive_offset import fit_cohesive_offset
from terradyn.fitting.table import AlphaTable
from terradyn.laws import FourierLaw, design_matrix, term_set
from terradyn.material import Material

__all__ = ["FitResult", "fit_law", "undetermined_terms"]

_RANK_TOLERANCE = 1e-9


def _version():
    return __version__


def undetermined_terms(terms, attack_angle, intrusion_angle):
    """Terms that a grid of (beta, gamma) cells cannot determine.

    A term is undetermined when the design matrix has a null-space direction
    with a non-zero component on it (so its coefficient can change without
    changing the fit).

    Parameters
    ----------
    terms : sequence of str
        Terms of one component (all A/B or all C/D).
    attack_angle, intrusion_angle : array_like, shape (c,)
        [rad].

    Returns
    -------
    tuple of str
        Empty when the grid determines every term.

    Examples
    --------
    >>> undetermined_terms(["A[0,0]", "B[0,1]"], [0.0, 0.0], [np.pi / 2, np.pi / 2])
    ('A[0,0]', 'B[0,1]')
    """
    terms = tuple(terms)
    matrix = design_matrix(terms, attack_angle, intrusion_angle)
    if matrix.ndim != 2:
        matrix = matrix.reshape(-1, len(terms))
    _, singular, vt = np.linalg.svd(matrix, full_matrices=True)
    scale = singular[0] if singular.size else 1.0
    rank = int(np.sum(singular > _RANK_TOLERANCE * max(scale, 1e-300) * max(matrix.shape)))
    null = vt[rank:]  # (k - rank, k)
    if null.size == 0:
        return ()
    weight = np.sqrt(np.sum(null**2, axis=0))
    return tuple(name for name, w in zip(terms, weight, strict=True) if w > 1e-6)


@dataclass(frozen=True)
class FitResult:
    """A Fourier law fitted to an alpha table.

    Attributes
    ----------
    material : Material
        The fitted law with its provenance; ``terradyn.materials.save(material, path)`` writes
        the JSON that ``terradyn force`` reads.
    terms : tuple of str
    coefficients, standard_errors : Mapping of str to float
        Per term [N/m^3].
    confidence_intervals : Mapping of str to (float, float)
        Bootstrap percentile intervals at ``confidence`` [N/m^3].
    confidence : float
    r_squared, r_squared_x, r_squared_z : float
        Over both components (residuals pooled, each about its own mean),
        and per component [-].
    rmse, rmse_x, rmse_z : float
        Root-mean-square residual of the cell means [N/m^3].
    residuals : numpy.ndarray, shape (c, 2)
        Cell mean minus fit, (alpha_x, alpha_z) [N/m^3].
    table : AlphaTable
    bootstrap : numpy.ndarray, shape (b, k)
        The bootstrap coefficients [N/m^3] (empty with ``bootstrap=0``).
    cohesive_offset, cohesive_offset_error : float
        Least-squares cohesive offset from the intercepts and its classical standard
        error [Pa] (NaN when not estimated); ``material.cohesive_offset`` is this
        value, or 0 when it is NaN or negative (the provenance says so).  The
        classical error treats the 2c intercepts as independent; the x and z
        intercepts of a cell share their trials, so prefer the interval.
    cohesive_offset_interval : (float, float)
        Bootstrap percentile interval of the cohesive offset at ``confidence`` [Pa]
        (the same resamples of whole trials as the coefficients; NaN without
        bootstrap).
    """

    material: Material
    terms: tuple
    coefficients: Mapping
    standard_errors: Mapping
    confidence_intervals: Mapping
    confidence: float
    r_squared: float
    r_squared_x: float
    r_squared_z: float
    rmse: float
    rmse_x: float
    rmse_z: float
    residuals: np.ndarray = field(repr=False)
    table: AlphaTable = field(repr=False)
    bootstrap: np.ndarray = field(repr=False)
    cohesive_offset: float = float("nan")
    cohesive_offset_error: float = float("nan")
    cohesive_offset_interval: tuple = (float("nan"), float("nan"))

    def __post_init__(self):
        object.__setattr__(self, "cohesive_offset", float(self.cohesive_offset))
        object.__setattr__(self, "cohesive_offset_error", float(self.cohesive_offset_error))
        interval = tuple(float(v) for v in self.cohesive_offset_interval)
        object.__setattr__(self, "cohesive_offset_interval", interval)
        for name in ("coefficients", "standard_errors"):
            values = {k: float(v) for k, v in getattr(self, name).items()}
            object.__setattr__(self, name, MappingProxyType(values))
        intervals = {k: (float(a), float(b)) for k, (a, b) in self.confidence_intervals.items()}
        object.__setattr__(self, "confidence_intervals", MappingProxyType(intervals))
        for name in ("residuals", "bootstrap"):
            array = np.array(getattr(self, name), dtype=float)
            array.setflags(write=False)
            object.__setattr__(self, name, array)


def _component_fit(terms, table, values, name):
    if not terms:
        return np.zeros(0), np.zeros(0), np.zeros_like(values), None
    missing = undetermined_terms(terms, table.attack_angle, table.intrusion_angle)
    if missing:
        raise ValueError(
            f"terms: the grid of {len(table)} (beta, gamma) cells cannot determine the "
            f"{name} terms {list(missing)}; measure more attack/intrusion angles or fit "
            "fewer terms"
        )
    matrix = design_matrix(terms, table.attack_angle, table.intrusion_angle)
    coefficients, *_ = np.linalg.lstsq(matrix, values, rcond=None)
    residual = values - matrix @ coefficients
    dof = len(values) - len(terms)
    inverse = np.linalg.inv(matrix.T @ matrix)
    if dof > 0:
        errors = np.sqrt(np.diag(inverse) * (residual @ residual) / dof)
    else:
        errors = np.full(len(terms), np.nan)
    return coefficients, errors, residual, np.linalg.pinv(matrix)


def _bootstrap_means(table, resamples, rng, names=("alpha_x", "alpha_z")):
    """Rescaled-bootstrap cell means of ``names``, shape (b, c, len(names)); the same
    draw of whole trials for every quantity."""
    values = np.stack([table.repeats[name] for name in names], -1)  # (c, r, q)
    # valid repeats first in every cell (the NaN padding may sit anywhere; AlphaTable
    # guarantees that alpha_x and alpha_z are missing together)
    order = np.argsort(np.isnan(table.repeats["alpha_x"]), axis=1, kind="stable")  # (c, r)
    values = np.take_along_axis(values, order[..., None], axis=1)
    counts = table.trial_count  # (c,)
    width = values.shape[1]
    draw = np.floor(rng.random((resamples, len(table), width)) * counts[:, None]).astype(int)
    picked = np.take_along_axis(values[None], draw[..., None], axis=2)  # (b, c, r, q)
    used = (np.arange(width)[None, :] < counts[:, None])[None, :, :, None]
    means = np.sum(np.where(used, picked, 0.0), axis=2) / counts[None, :, None]
    centre = np.nanmean(values, axis=1)  # (c, q)
    with np.errstate(divide="ignore", invalid="ignore"):
        inflate = np.where(counts > 1, np.sqrt(counts / np.maximum(counts - 1, 1)), 0.0)
    return centre + inflate[None, :, None] * (means - centre)


def _bootstrap_cohesive_offset(means, fits, vertical, horizontal, table):
    """Cohesive offset of every bootstrap resample, shape (b,): the resampled coefficients'
    alpha against the resampled intercepts (columns 2 and 3 of ``means``)."""
    count = means.shape[0]
    fitted = np.zeros((count, len(table), 2))
    scale = np.zeros(count)
    for index, terms, key in ((0, horizontal, "x"), (1, vertical, "z")):
        if not terms:
            continue
        coefficients = means[..., index] @ fits[key][3].T  # (b, k)
        design = design_matrix(terms, table.attack_angle, table.intrusion_angle)  # (c, k)
        fitted[..., index] = coefficients @ design.T
        if key == "z":
            scale = coefficients @ design_matrix(terms, 0.0, np.pi / 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = fitted / scale[:, None, None]
        return np.sum(u * means[..., 2:4], axis=(1, 2)) / np.sum(u * u, axis=(1, 2))


def _r_squared(residual, values):
    total = np.sum((values - values.mean()) ** 2)
    return float(1.0 - residual @ residual / total) if total > 0 else float("nan")


def fit_law(
    table,
    terms="full",
    *,
    bootstrap=1000,
    confidence=0.95,
    seed=0,
    name="fitted-law",
    date=None,
    cohesive_offset=True,
):
    """Fit a Fourier stress law to an alpha table.

    Parameters
    ----------
    table : AlphaTable
        From :func:`terradyn.fitting.alpha_table` (or read from CSV).
    terms : {"full", "li2013"} or sequence of str
        The study's 18-term series (default), Li's nine-term set, or term
        names such as ``"A[1,0]"``.
    bootstrap : int
        Number of bootstrap resamples over trials (0: no intervals).
    confidence : float
        Level of the bootstrap intervals.
    seed : int
        Seed of the bootstrap's random generator.
    name : str
        Name of the fitted material.
    date : str, optional
        ISO date recorded in the provenance (default: now, UTC).
    cohesive_offset : bool
        Estimate the cohesive offset [Pa] from the table's intercepts (default;
        :mod:`terradyn.fitting.cohesive_offset`).  False, or a table without
        intercepts, gives a material without a cohesive offset.

    Returns
    -------
    FitResult

    Raises
    ------
    ValueError
        If the grid cannot determine some terms (the message names them),
        for an unknown term set, or for a bad option.

    Examples
    --------
    >>> import terradyn as td
    >>> beta = np.radians([-60, -30, 0, 30, 60, 90] * 2)
    >>> gamma = np.radians([45] * 6 + [90] * 6)
    >>> law = td.materials.get("li2013-generic")
    >>> ax, az = law.alpha(beta, gamma)
    >>> table = td.fitting.AlphaTable(beta, gamma, {"alpha_x": ax, "alpha_z": az})
    >>> fit = td.fitting.fit_law(table, "li2013", bootstrap=0)
    >>> round(fit.coefficients["A[0,0]"] / 1e6, 6)       # N/cm^3
    0.206
    """
    if not isinstance(table, AlphaTable):
        raise TypeError(f"table: expected an AlphaTable, got {type(table).__name__}")
    label = terms if isinstance(terms, str) else "custom"
    names = term_set(terms)
    bootstrap = int(bootstrap)
    if bootstrap < 0:
        raise ValueError(f"bootstrap: expected a number of resamples >= 0, got {bootstrap}")
    confidence = float(confidence)
    if not 0 < confidence < 1:
        raise ValueError(f"confidence: expected a level in (0, 1), got {confidence}")
    vertical = [t for t in names if t[0] in "AB"]
    horizontal = [t for t in names if t[0] in "CD"]
    values = {"x": table.alpha_x, "z": table.alpha_z}
    fits = {
        "z": _component_fit(vertical, table, values["z"], "alpha_z (A/B)"),
        "x": _component_fit(horizontal, table, values["x"], "alpha_x (C/D)"),
    }
    coefficients = dict(zip(vertical, fits["z"][0], strict=True))
    coefficients.update(zip(horizontal, fits["x"][0], strict=True))
    errors = dict(zip(vertical, fits["z"][1], strict=True))
    errors.update(zip(horizontal, fits["x"][1], strict=True))
    ordered = tuple(names)
    residuals = np.stack([fits["x"][2], fits["z"][2]], -1)
    rss = {k: float(fits[k][2] @ fits[k][2]) for k in fits}
    tss = {k: float(np.sum((values[k] - values[k].mean()) ** 2)) for k in values}
    used = [k for k, part in (("x", horizontal), ("z", vertical)) if part]
    pooled_total = sum(tss[k] for k in used)
    r_squared = 1.0 - sum(rss[k] for k in used) / pooled_total if pooled_total > 0 else np.nan
    cells = len(table)
    rmse = float(np.sqrt(sum(rss[k] for k in used) / (cells * len(used))))
    samples = np.zeros((0, len(ordered)))
    intervals = {t: (float("nan"), float("nan")) for t in ordered}
    estimate_cohesive_offset = bool(cohesive_offset) and all(
        name in table.repeats for name in ("intercept_x", "intercept_z")
    )
    cohesive_offset_interval = (float("nan"), float("nan"))
    if bootstrap:
        rng = np.random.default_rng(seed)
        names = ["alpha_x", "alpha_z"]
        if estimate_cohesive_offset:
            names += ["intercept_x", "intercept_z"]
        means = _bootstrap_means(table, bootstrap, rng, names)  # (b, c, 2 or 4)
        columns = {}
        if vertical:
            columns.update(zip(vertical, (means[..., 1] @ fits["z"][3].T).T, strict=True))
        if horizontal:
            columns.update(zip(horizontal, (means[..., 0] @ fits["x"][3].T).T, strict=True))
        samples = np.stack([columns[t] for t in ordered], axis=1)
        tail = 100 * (1 - confidence) / 2
        low, high = np.percentile(samples, [tail, 100 - tail], axis=0)
        intervals = {t: (float(a), float(b)) for t, a, b in zip(ordered, low, high, strict=True)}
        if estimate_cohesive_offset:
            resampled = _bootstrap_cohesive_offset(means, fits, vertical, horizontal, table)
            if np.isfinite(resampled).all():
                cohesive_offset_interval = tuple(
                    float(v) for v in np.percentile(resampled, [tail, 100 - tail])
                )
    law = FourierLaw(ordered, np.array([coefficients[t] for t in ordered]))
    cohesive_offset_estimate, cohesive_offset_error = float("nan"), float("nan")
    if estimate_cohesive_offset:
        fitted = np.broadcast_to(law.alpha(table.attack_angle, table.intrusion_angle), (2, cells))
        cohesive_offset_estimate, cohesive_offset_error = fit_cohesive_offset(
            np.concatenate([table.intercept_x, table.intercept_z]),
            fitted.ravel(),
            float(law.alpha(0.0, np.pi / 2)[1]),
        )
    material_cohesive_offset = cohesive_offset_estimate if cohesive_offset_estimate > 0 else 0.0
    when = date or datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    synthetic = table.metadata.get("synthetic") == "true"
    provenance = {
        "method": "terradyn.fitting.fit_law: least squares of cell-mean slopes on the Fourier "
        "design matrix; rescaled bootstrap over trials",
        "software": f"terradyn {_version()}",
        "date": when,
        "data_sha256": table.metadata.get("data_sha256", ""),
        "data_source": table.metadata.get("source", ""),
        "synthetic_data": synthetic,
        "term_set": label,
        "terms": list(ordered),
        "cells": cells,
        "trials": int(table.trial_count.sum()),
        "depth_window_cm": table.metadata.get("depth_window_cm", ""),
        "rod_subtracted": table.metadata.get("rod_subtracted", ""),
        "r_squared": float(r_squared),
        "r_squared_x": _r_squared(fits["x"][2], values["x"]) if horizontal else None,
        "r_squared_z": _r_squared(fits["z"][2], values["z"]) if vertical else None,
        "rmse_N_cm3": rmse / N_PER_CM3,
        "standard_errors_N_cm3": {
            t: (None if np.isnan(errors[t]) else float(errors[t]) / N_PER_CM3) for t in ordered
        },
        "cohesive_offset_Pa": None
        if np.isnan(cohesive_offset_estimate)
        else cohesive_offset_estimate,
        "cohesive_offset_standard_error_Pa": None
        if np.isnan(cohesive_offset_error)
        else cohesive_offset_error,
        "cohesive_offset_confidence_interval_Pa": (
            None if np.isnan(cohesive_offset_interval[0]) else list(cohesive_offset_interval)
        ),
        "cohesive_offset_method": (
            "least squares of the cell-mean intercepts (x and z) on fitted alpha / "
            "alpha_z(0, 90 deg): the extra-depth model of terradyn.Material.cohesive_offset"
            if cohesive_offset
            else "not estimated (cohesive_offset=False)"
        ),
        "cohesive_offset_in_material_Pa": material_cohesive_offset,
        "bootstrap": {"resamples": bootstrap, "seed": seed, "confidence": confidence},
        "confidence_intervals_N_cm3": {
            t: (None if np.isnan(a) else [a / N_PER_CM3, b / N_PER_CM3])
            for t, (a, b) in intervals.items()
        },
    }
    notes = "Fourier law fitted by terradyn to plate-intrusion data"
    if synthetic:
        notes += "; the data are SYNTHETIC (virtual experiments), not a measured medium"
    material = Material(
        name=name,
        law=law,
        citation="fitted with terradyn.fitting.fit_law (method of Kerimoglu et al., "
        "arXiv 2412.05801; Fourier form of Li, Zhang and Goldman 2013)",
        notes=notes,
        provenance=provenance,
        cohesive_offset=material_cohesive_offset,
    )
    return FitResult(
        material=material,
        terms=ordered,
        coefficients=coefficients,
        standard_errors=errors,
        confidence_intervals=intervals,
        confidence=confidence,
        r_squared=float(r_squared),
        r_squared_x=_r_squared(fits["x"][2], values["x"]) if horizontal else float("nan"),
        r_squared_z=_r_squared(fits["z"][2], values["z"]) if vertical else float("nan"),
        rmse=rmse,
        rmse_x=float(np.sqrt(rss["x"] / cells)) if horizontal else float("nan"),
        rmse_z=float(np.sqrt(rss["z"] / cells)) if vertical else float("nan"),
        residuals=residuals,
        table=table,
        bootstrap=samples,
        cohesive_offset=cohesive_offset_estimate,
        cohesive_offset_error=cohesive_offset_error,
        cohesive_offset_interval=cohesive_offset_interval,
    )
