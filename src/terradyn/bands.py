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
the law with a single unit coefficient (term ``j``).  All the ``F_j`` come
from ONE core pass (:func:`terradyn.translation.translation_terms`): the
leading test, the shadowing and the submersion once, every term's element
weights as binning columns of the same pass.  In 3D a 2D law goes through
the Treers et al. (2021) projection, which is linear in the 2D stresses;
its lateral coefficient ``alpha_y`` (0.2035 times the law's ``alpha_z(0, 90
deg)`` by default) is one more basis column.

A cohesive offset ``c0`` [Pa] acts as the extra depth ``s = c0 / alpha_z(0,
90 deg)`` on every submerged element, adding ``s w_n f_n`` to an element of
weight ``w_n`` and submerged fraction ``f_n``: so a draw's curve is ``F(D) +
s W(D)`` with ``W = sum_j c_j W_j``, ``W_j(D) = sum_n w_jn f_n(D)`` the same
weights as step columns of the same pass (exact, no second run); ``s`` is
the draw's offset over its own vertical scale ``c . alpha_z_j(0, 90 deg)``.

The draws are then combined and their quantiles taken column by column in
one compiled loop (:func:`terradyn.binning.combined_quantiles`): no ``(N,
depths)`` array and no BLAS call.  Measured in ``benchmarks/bench_bands.py``.

``method="members"`` evaluates the sampled materials one by one (``samples``
runs): the reference the linear route is tested against to 1e-12.
"""

from __future__ import annotations

import numpy as np

from terradyn.checks import whole_number
from terradyn.geometry.elements import Elements
from terradyn.history import ForceBands
from terradyn.material import Material
from terradyn.translation import BAND_INTERVAL, _force_vs_depth, force_vs_depth

__all__ = ["BAND_METHODS", "ForceBands", "force_bands"]

#: how :func:`force_bands` evaluates the draws
BAND_METHODS = ("linear", "members")


def _count(value, name):
    return whole_number(value, name, minimum=1)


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


def _columns(history):
    """Force and moment columns (k, d + moment columns) of one history."""
    moment = history.moment[:, None] if history.moment.ndim == 1 else history.moment
    return np.concatenate([history.force, moment], axis=1)


def force_bands(
    body,
    material,
    *,
    depths,
    intrusion_angle=None,
    direction=None,
    samples=200,
    interval=BAND_INTERVAL,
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
    :func:`terradyn.force_vs_depth`.  Module notes: the draws cost one
    extra core pass with every term as a binning column, not one run per
    draw.  ``force_vs_depth(..., uncertainty=N)`` gives the same bands
    (``seed=0``, 5-95%) as its ``bands``.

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
    if method == "linear":
        return _force_vs_depth(
            body, material, moment_point=None, inertia=False, speed=None, return_stresses=False,
            uncertainty=samples, seed=seed, interval=(low, high), **options,
        ).bands  # fmt: skip
    history = force_vs_depth(body, material, **options)  # checks the arguments; nominal
    if method == "members":
        members = material.sample(samples, seed=seed)
        curves = np.stack([_columns(force_vs_depth(body, m, **options)) for m in members])
        lower, middle, upper = np.quantile(curves, [low, 0.5, high], axis=0)
        return ForceBands.from_columns(history, lower, middle, upper, samples, (low, high), method)
