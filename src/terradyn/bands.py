"""Uncertainty bands of a translation's force-depth curve, from the material's
:class:`~terradyn.ensemble.LawEnsemble`.

:func:`force_bands` draws ``samples`` coefficient vectors from the ensemble
(the draws of :meth:`terradyn.Material.sample` with the same ``seed``) and
reports, at every depth, the nominal force (the material's own law), the
median of the draws and a central interval, for the force and the moment.

How (``method="linear"``, the default).  A Fourier law's stress is linear in
its coefficients, and which elements lead and which are screened depends on
the geometry and the direction only.  So the force and moment curves of any
coefficient vector ``c`` are ``sum_j c_j F_j(D)``, with ``F_j`` the curve of
the law with a single unit coefficient (term ``j``): one
:func:`~terradyn.translation.force_vs_depth` per term, then one
``(N, n_terms) x (n_terms, k, .)`` product for all draws.  In 3D a 2D law
goes through the Treers et al. (2021) projection, which is linear in the 2D
stresses; its lateral coefficient ``alpha_y`` (0.2035 times the law's
``alpha_z(0, 90 deg)`` by default) is one more basis curve, that of a
projection with a zero 2D law and ``alpha_y = 1``.

A cohesive offset ``c0`` [Pa] acts as the extra depth ``s = c0 / alpha_z(0,
90 deg)`` on every submerged element, so a draw's curve is ``F(D) + s W(D)``
with ``W = sum_j c_j W_j`` linear again (``W_j`` the stress on the submerged
elements per unit extra depth).  ``W_j`` is measured exactly as ``(F_j(s = 1
m) - F_j) / 1 m``, from the unit-term law given the cohesive offset of its
own vertical scale (for a term with no vertical scale, through its sum with
the term of the largest one); the scalar ``s`` of every draw is then its
offset over its own vertical scale.  This costs a second run per term, only
when some draw has an offset.

``method="members"`` evaluates the sampled materials one by one (``samples``
runs): the reference the linear route is tested against to 1e-10.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terradyn.forces import vertical_scale
from terradyn.geometry.elements import Elements
from terradyn.laws.projection import TREERS2021_LATERAL_RATIO, ProjectedLaw
from terradyn.material import Material
from terradyn.translation import force_vs_depth

__all__ = ["BAND_METHODS", "ForceBands", "force_bands"]

#: how :func:`force_bands` evaluates the draws
BAND_METHODS = ("linear", "members")


@dataclass(frozen=True, eq=False)
class ForceBands:
    """Force and moment of a translation with their uncertainty, at every depth.

    Attributes
    ----------
    depth : numpy.ndarray, shape (k,)
        Depths of the body's lowest point [m].
    nominal, median, low, high : numpy.ndarray, shape (k, d)
        Force [N]: the material's own law; the median of the draws; the
        ``interval`` quantiles of the draws.
    moment_nominal, moment_median, moment_low, moment_high : numpy.ndarray
        The same for the moment [N m], shape (k,) in 2D (counter-clockwise)
        or (k, 3) in 3D.
    members : int
        Number of draws.
    interval : tuple of float
        The central interval's quantiles ``(low, high)`` [-].
    method : str
        ``"linear"`` or ``"members"`` (:data:`BAND_METHODS`).
    """

    depth: np.ndarray
    nominal: np.ndarray
    median: np.ndarray
    low: np.ndarray
    high: np.ndarray
    moment_nominal: np.ndarray
    moment_median: np.ndarray
    moment_low: np.ndarray
    moment_high: np.ndarray
    members: int
    interval: tuple
    method: str

    __hash__ = None


def _count(value, name):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name}: expected a whole number of draws >= 1, got {value!r}")
    return int(value)


def _interval(value):
    try:
        low, high = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(
            f"interval: expected two quantiles (low, high) in [0, 1], got {value!r}"
        ) from None
    if not (0.0 <= low < high <= 1.0):
        raise ValueError(f"interval: expected quantiles 0 <= low < high <= 1, got ({low}, {high})")
    return low, high


def _curves(body, material, options):
    """Force and moment columns (k, d + moment columns) of one run."""
    h = force_vs_depth(body, material, **options)
    moment = h.moment[:, None] if h.moment.ndim == 1 else h.moment
    return np.concatenate([h.force, moment], axis=1)


def _offsets(material, count, drawn):
    """The draws' cohesive offsets [Pa], as :meth:`Material.sample` gives them."""
    if drawn is None:
        drawn = np.full(count, material.cohesive_offset)
    return np.maximum(np.asarray(drawn, dtype=float), 0.0)


def _linear(body, material, coefficients, offsets, options):
    """Curves (N, k, columns) of every draw from per-term curves."""
    terms = material.ensemble.terms
    law_type = type(material.law)
    three = body.dimension == 3
    count = len(terms)

    def law(vector, lateral):
        # only the terms in use: a one-term law's tables are built fast
        used = np.flatnonzero(vector)
        used = used if used.size else np.array([0])
        planar = law_type(tuple(terms[i] for i in used), vector[used])
        return ProjectedLaw(planar, lateral=lateral) if three else planar

    # basis: every unit term (3D: projected without lateral stress), and in 3D
    # the lateral stress alone (zero 2D law, alpha_y = 1)
    eye = np.eye(count)
    basis = [(eye[j], 0.0) for j in range(count)]
    weights = coefficients
    if three:
        basis.append((np.zeros(count), 1.0))
        scale_2d = np.array([float(law(row, 0.0).alpha(0.0, np.pi / 2)[1]) for row in eye])
        weights = np.concatenate(
            [coefficients, TREERS2021_LATERAL_RATIO * (coefficients @ scale_2d)[:, None]], axis=1
        )
    laws = [law(vector, lateral) for vector, lateral in basis]
    curves = np.stack([_curves(body, b, options) for b in laws])  # (n_basis, k, c)
    result = np.einsum("nb,bkc->nkc", weights, curves)
    if not np.any(offsets > 0):
        return result
    scales = np.array([vertical_scale(b) for b in laws])  # linear in the weights
    largest = int(np.argmax(np.abs(scales)))
    if scales[largest] == 0:
        raise ValueError(
            f"material {material.name!r}: a cohesive offset needs a vertical scale "
            "alpha_z(0, 90 deg), and no term of the law has one"
        )

    def slope(index):
        """Per unit extra depth [N/m], from the run shifted by s = +-1 m."""
        vector, lateral = basis[index]
        own = curves[index]
        scale = scales[index]
        extra = None
        if abs(scale) <= 1e-12 * abs(scales[largest]):  # no vertical scale: borrow one
            vector = vector + basis[largest][0]
            lateral = lateral + basis[largest][1]
            own = own + curves[largest]
            scale = scale + scales[largest]
            extra = largest
        shifted = Material("band-term", law(vector, lateral), cohesive_offset=abs(scale))
        per_depth = (_curves(body, shifted, options) - own) * np.sign(scale)
        return per_depth if extra is None else per_depth - slopes[extra]

    slopes = {largest: slope(largest)}
    for index in range(len(basis)):
        if index not in slopes:
            slopes[index] = slope(index)
    per_depth = np.stack([slopes[i] for i in range(len(basis))])
    shift = np.divide(offsets, weights @ scales, out=np.zeros_like(offsets), where=offsets > 0)
    return result + shift[:, None, None] * np.einsum("nb,bkc->nkc", weights, per_depth)


def force_bands(
    body,
    material,
    *,
    depths,
    intrusion_angle=None,
    direction=None,
    samples=200,
    interval=(0.05, 0.95),
    seed=0,
    shadowing=True,
    method="linear",
):
    """Force-depth curve of a translation with its uncertainty (2D or 3D).

    Draws ``samples`` laws from ``material.ensemble`` (with
    :meth:`terradyn.ensemble.LawEnsemble.draw`, the draws of
    :meth:`terradyn.Material.sample` for the same ``seed``, negative
    cohesive offsets taken as 0 Pa like there) and takes, at every depth,
    their median and the ``interval`` quantiles, beside the nominal curve of
    :func:`terradyn.force_vs_depth`.  Module notes: the draws cost one run
    per term (two with cohesive offsets), not one per draw.

    Parameters
    ----------
    body : Elements
        A single body, 2D or 3D.
    material : Material
        With an ensemble (a fitted Fourier law).
    depths : array_like, shape (k,)
        Depths of the body's lowest point below the surface [m].
    intrusion_angle : float, optional
        Intrusion angle [rad]; or give ``direction``.
    direction : array_like, shape (d,), optional
        Direction of motion (any non-zero length).
    samples : int
        Number of draws (default 200).
    interval : (float, float)
        Quantiles of the central interval (default 5% and 95%).
    seed : int or numpy.random.Generator
        Seed of the draws; the same seed gives the same bands.
    shadowing : bool
        As in :func:`terradyn.force_vs_depth`.
    method : {"linear", "members"}
        ``"linear"``: per-term curves combined (module notes); ``"members"``:
        one run per drawn material (slow; the reference).

    Returns
    -------
    ForceBands

    Raises
    ------
    ValueError
        If the material has no ensemble (there is no uncertainty to band; a
        band of zero width would pass for a certain law), or for a bad
        ``samples``, ``interval`` or ``method`` (and as
        :func:`terradyn.force_vs_depth` for the other arguments).
    TypeError
        If ``material`` is not a :class:`~terradyn.Material`.

    Examples
    --------
    >>> import numpy as np, terradyn as td
    >>> from terradyn.ensemble import LawEnsemble
    >>> law = td.laws.FourierLaw(("A[0,0]",), [1.0e6])
    >>> members = LawEnsemble(law.terms, [[0.9e6], [1.0e6], [1.1e6]], seed=0)
    >>> m = td.Material("m", law, ensemble=members)
    >>> plate = td.geometry.plate(length=0.025, width=0.038)
    >>> b = force_bands(plate, m, intrusion_angle=np.pi / 2, depths=[0.05], interval=(0, 1))
    >>> [round(float(v[0, 1]), 2) for v in (b.low, b.nominal, b.high)]
    [42.75, 47.5, 52.25]
    """
    if not isinstance(material, Material):
        raise TypeError(
            "material: expected a terradyn.Material with an ensemble, got "
            f"{type(material).__name__}"
        )
    if material.ensemble is None:
        raise ValueError(
            f"material {material.name!r}: no ensemble, so no uncertainty bands (fit the law "
            "with a bootstrap, or give Material(..., ensemble=...))"
        )
    if not isinstance(body, Elements):
        raise TypeError(f"body: expected terradyn.geometry.Elements, got {type(body).__name__}")
    samples = _count(samples, "samples")
    low, high = _interval(interval)
    if method not in BAND_METHODS:
        raise ValueError(f"method: expected one of {list(BAND_METHODS)}, got {method!r}")
    options = dict(depths=depths, intrusion_angle=intrusion_angle, direction=direction,
                   shadowing=bool(shadowing))  # fmt: skip
    nominal = _curves(body, material, options)
    if method == "members":
        curves = np.stack([_curves(body, m, options) for m in material.sample(samples, seed=seed)])
    else:
        coefficients, drawn = material.ensemble.draw(samples, seed=seed)
        offsets = _offsets(material, samples, drawn)
        curves = _linear(body, material, coefficients, offsets, options)
    lower, middle, upper = np.quantile(curves, [low, 0.5, high], axis=0)
    d = body.dimension

    def moment(values):
        return values[:, d] if d == 2 else values[:, d:]

    return ForceBands(
        np.asarray(depths, dtype=float).copy(), nominal[:, :d], middle[:, :d], lower[:, :d],
        upper[:, :d], moment(nominal), moment(middle), moment(lower), moment(upper), samples,
        (low, high), method,
    )  # fmt: skip
