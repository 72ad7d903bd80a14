"""The cohesive offset of a medium from the intercepts of an alpha table.

terradyn models a cohesive offset as EXTRA DEPTH (:attr:`terradyn.Material.
cohesive_offset`, :func:`terradyn.forces.cohesive_depth`): every submerged leading
element feels the frictional stress of ``depth + c / alpha_z(0, 90 deg)``,
the Mohr-Coulomb "attraction" ``c cot(phi)`` acting as extra overburden.  A
plate trial's stress against depth is then a line whose intercept is the
slope times that extra depth::

    intercept(beta, gamma) = alpha(beta, gamma) * c / alpha_z(0, 90 deg)

for both components.  :func:`fit_cohesive_offset` estimates ``c`` by least squares
of the cells' mean intercepts (x and z pooled) on ``alpha / alpha_z(0, 90
deg)`` of the fitted law, a straight line through the origin, with the
classical standard error ``sqrt(s^2 / sum(u^2))``, ``s^2 = RSS / (m - 1)``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["fit_cohesive_offset"]


def fit_cohesive_offset(intercepts, alphas, vertical_scale):
    """Least-squares cohesive offset from intercepts in the extra-depth model.

    Parameters
    ----------
    intercepts : array_like, shape (m,)
        Mean intercepts of stress against depth (x and z components of every
        cell, any order) [Pa]; NaN entries are left out.
    alphas : array_like, shape (m,)
        The fitted law's slope at the same cell and component [N/m^3].
    vertical_scale : float
        The fitted law's ``alpha_z(0, 90 deg)`` [N/m^3].

    Returns
    -------
    cohesive_offset, standard_error : float
        [Pa]; NaN when the data cannot determine it (no finite intercepts,
        all slopes zero, a vertical scale that is not positive), standard
        error NaN with a single point.

    Examples
    --------
    Two cells whose intercepts are exactly ``alpha * 300 Pa / 2e5 N/m^3``:

    >>> c, se = fit_cohesive_offset([150.0, 450.0, 300.0], [1e5, 3e5, 2e5], 2e5)
    >>> round(c, 9), round(se, 9)
    (300.0, 0.0)
    """
    intercepts = np.asarray(intercepts, dtype=float).ravel()
    alphas = np.asarray(alphas, dtype=float).ravel()
    if intercepts.shape != alphas.shape:
        raise ValueError(
            f"intercepts, alphas: expected arrays of the same shape, got {intercepts.shape} "
            f"and {alphas.shape}"
        )
    scale = float(vertical_scale)
    valid = np.isfinite(intercepts) & np.isfinite(alphas)
    if not (np.isfinite(scale) and scale > 0) or not valid.any():
        return float("nan"), float("nan")
    u = alphas[valid] / scale  # extra depth per unit cohesive_offset [m/Pa] times stress per depth
    y = intercepts[valid]
    suu = float(u @ u)
    if suu == 0:
        return float("nan"), float("nan")
    cohesive_offset = float(u @ y) / suu
    count = int(valid.sum())
    if count < 2:
        return cohesive_offset, float("nan")
    residual = y - cohesive_offset * u
    variance = float(residual @ residual) / (count - 1)
    return cohesive_offset, float(np.sqrt(variance / suu))
