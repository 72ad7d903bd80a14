"""Straight-line least squares with uncertainties, vectorised over columns."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LineFit", "fit_line"]


@dataclass(frozen=True)
class LineFit:
    """``y = slope * x + intercept`` fitted by ordinary least squares.

    Attributes
    ----------
    slope, intercept : numpy.ndarray, shape (m,)
        Per column of ``y`` [units of y per unit x, units of y].
    slope_error, intercept_error : numpy.ndarray, shape (m,)
        Standard errors from the residual scatter (NaN with 2 points).
    r_squared : numpy.ndarray, shape (m,)
        Coefficient of determination (NaN when y is constant).
    count : int
        Number of points.
    """

    slope: np.ndarray
    intercept: np.ndarray
    slope_error: np.ndarray
    intercept_error: np.ndarray
    r_squared: np.ndarray
    count: int


def fit_line(x, y, *, intercept="fit"):
    """Fit a straight line to each column of ``y`` against ``x``.

    Parameters
    ----------
    x : array_like, shape (k,)
    y : array_like, shape (k,) or (k, m)
    intercept : {"fit", "zero"}
        ``"fit"``: ``y = slope x + intercept`` (default); ``"zero"``: a line
        through the origin, ``y = slope x`` (intercept 0, its error NaN,
        ``slope_error`` from ``RSS / (k - 1)``, ``r_squared`` about the mean
        of ``y`` so that it compares with the free line's).

    Returns
    -------
    LineFit
        Arrays of shape (m,) (m = 1 for 1D ``y``).

    Raises
    ------
    ValueError
        For fewer than 2 points (1 through the origin), all ``x`` equal
        (all zero through the origin), or an unknown ``intercept``.

    Examples
    --------
    >>> fit = fit_line([0.0, 1.0, 2.0], [1.0, 3.0, 5.0])
    >>> float(fit.slope[0]), float(fit.intercept[0]), float(fit.r_squared[0])
    (2.0, 1.0, 1.0)
    >>> float(fit_line([1.0, 2.0], [2.0, 4.0], intercept="zero").slope[0])
    2.0
    """
    if intercept not in ("fit", "zero"):
        raise ValueError(f"intercept: expected 'fit' or 'zero', got {intercept!r}")
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    y = y[:, None] if y.ndim == 1 else y
    count = x.size
    if intercept == "zero":
        return _line_through_origin(x, y)
    if count < 2 or y.shape[0] != count:
        raise ValueError(f"x, y: expected at least 2 matching points, got {count} and {y.shape}")
    x_mean = x.mean()
    dx = x - x_mean
    sxx = float(dx @ dx)
    if sxx == 0:
        raise ValueError("x: all points at the same x; a line cannot be fitted")
    y_mean = y.mean(axis=0)
    slope = dx @ (y - y_mean) / sxx
    intercept = y_mean - slope * x_mean
    residual = y - (slope * x[:, None] + intercept)
    rss = np.sum(residual**2, axis=0)
    tss = np.sum((y - y_mean) ** 2, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        variance = rss / (count - 2) if count > 2 else np.full_like(rss, np.nan)
        slope_error = np.sqrt(variance / sxx)
        intercept_error = np.sqrt(variance * (1.0 / count + x_mean**2 / sxx))
        r_squared = np.where(tss > 0, 1.0 - rss / np.where(tss > 0, tss, 1.0), np.nan)
    return LineFit(slope, intercept, slope_error, intercept_error, r_squared, count)


def _line_through_origin(x, y):
    count = x.size
    if count < 1 or y.shape[0] != count:
        raise ValueError(f"x, y: expected at least 1 matching point, got {count} and {y.shape}")
    sxx = float(x @ x)
    if sxx == 0:
        raise ValueError("x: all points at x = 0; a line through the origin cannot be fitted")
    slope = x @ y / sxx
    residual = y - slope * x[:, None]
    rss = np.sum(residual**2, axis=0)
    tss = np.sum((y - y.mean(axis=0)) ** 2, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        variance = rss / (count - 1) if count > 1 else np.full_like(rss, np.nan)
        slope_error = np.sqrt(variance / sxx)
        r_squared = np.where(tss > 0, 1.0 - rss / np.where(tss > 0, tss, 1.0), np.nan)
    zeros = np.zeros_like(slope)
    return LineFit(slope, zeros, slope_error, np.full_like(slope, np.nan), r_squared, count)
