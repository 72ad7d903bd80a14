"""The sweep kernel: forces on a batch of bodies translated along one direction.

This is :func:`terradyn.translation.translation_forces` specialised to what a
design sweep needs (forces at every depth, nothing per element), and made
faster by exact reformulations of the core:

* **Shadowing with parallel rays**: the core's
  :func:`terradyn.shadowing.screened_translation` (interval stabbing; the
  same answer as the general ray test).
* **Force at every depth by binning.**  ``F(D) = sum_n w_n max(0, D - h_n)``
  once a segment is wholly under (in its crossing window, the closed form
  of :mod:`terradyn.clipping`) is piecewise linear in the depth ``D``:
  ``D W(D) - H(D)``, where ``W`` and ``H`` are cumulative sums over depth
  of ``w`` and ``w h`` binned by the depth at which each element submerges
  (:class:`terradyn.binning.Submersion`, the core's binning, shared with
  :func:`terradyn.force_vs_depth`).  That costs ``O(n + k)`` per body
  instead of ``O(n k)``, and it is shared by every direction of motion.
* **The law** is the core's :func:`terradyn.forces.stress_per_depth`, which
  evaluates a Fourier law without any trigonometry.

The angles, the leading test and the stress direction come from
:mod:`terradyn.conventions`, so the conventions stay in one place.
``tests/test_design_sweep.py`` checks the kernel against per-shape calls of
:func:`terradyn.force_vs_depth` and against the core's batched
:func:`~terradyn.translation.translation_forces`.  Like the core, the kernel
trusts its inputs.
"""

from __future__ import annotations

import numpy as np

from terradyn.binning import Submersion
from terradyn.conventions import element_frame
from terradyn.forces import cohesive_depth, stress_per_depth
from terradyn.laws.fourier import FourierLaw
from terradyn.shadowing import screened_translation
from terradyn.translation import term_stress_per_depth, term_sums

__all__ = [
    "Submersion",
    "submersion_of",
    "translation_force_curves",
    "translation_moments",
    "translation_stress_per_depth",
    "translation_term_metrics",
]

#: the metrics of :func:`translation_term_metrics`, in order (all linear in the curve)
TERM_METRICS = ("fx_N", "fz_N", "work_J")


def translation_force_curves(body, law, direction, depths, *, shadowing=True, submersion=None,
                             with_active=False, screening=None):  # fmt: skip
    """Net force on every body of a batch at every depth of a translation.

    Parameters
    ----------
    body : Elements
        Batch of shape ``(B,)``: centres ``(B, n, 2)``; closed or two-sided.
    law : stress law
        ``alpha(beta, gamma) -> (alpha_x, alpha_z)`` [N/m^3].
    direction : numpy.ndarray, shape (2,)
        Unit direction of motion.
    depths : numpy.ndarray, shape (k,)
        Depths of each body's lowest point below the free surface [m].
    shadowing : bool
        Screen leading elements with another part of the body in front.
    submersion : Submersion, optional
        :func:`submersion_of` this body and these depths, to reuse across
        directions of motion.
    with_active : bool
        Also return the active areas (the areas of the unscreened elements,
        (B, n) [m^2]; they do not depend on the law).
    screening : callable, optional
        ``screening(leading) -> screened`` (B, n) for this body and
        direction, to reuse the screened set across laws; default
        :func:`~terradyn.shadowing.screened_translation`.

    Returns
    -------
    force : numpy.ndarray, shape (B, k, 2)
        (Fx, Fz) [N], as ``translation_forces(...).force``.
    heights : numpy.ndarray, shape (B, n)
        Height of each element centre above the body's lowest point [m].
    """
    direction = np.asarray(direction, dtype=float)
    depths = np.asarray(depths, dtype=float)
    per_depth, leading = translation_stress_per_depth(
        body.normals, direction, law, closed=body.closed
    )
    active = body.areas
    if shadowing:
        if screening is None:
            shaded = screened_translation(
                body.centres, body.normals, body.lengths, direction, leading, closed=body.closed
            )
        else:
            shaded = screening(leading)
        active = active * ~shaded
    weights = per_depth * active[..., None]  # (B, n, 2)
    if submersion is None:
        submersion = submersion_of(body, depths)
    force = submersion.force(weights, offset=cohesive_depth(law))
    if with_active:
        return force, submersion.heights, active
    return force, submersion.heights


def translation_stress_per_depth(normals, direction, law, *, closed=True):
    """:func:`terradyn.forces.stress_per_depth` for one direction of motion.

    The core's trig-free path already evaluates a Fourier law with a few
    multiply-adds per element, so this only broadcasts the direction.

    Returns
    -------
    per_depth : numpy.ndarray, shape (..., n, 2)
        [N/m^3], zero on trailing elements.
    leading : numpy.ndarray of bool, shape (..., n)
    """
    normals = np.asarray(normals, dtype=float)
    velocities = np.broadcast_to(np.asarray(direction, dtype=float), normals.shape)
    return stress_per_depth(normals, velocities, law, closed=closed)


def submersion_of(body, depths):
    """:class:`Submersion` of a batched body (heights of the centres and of the
    segment ends above its lowest point: each segment carries its submerged
    part, as in :func:`terradyn.force_vs_depth`)."""
    lowest = body.lowest_height()[..., None]
    heights = body.centres[..., 1] - lowest
    return Submersion(heights, depths, corner_heights=body.corners[..., 1] - lowest[..., None])


def translation_moments(submersion, depths):
    """Depth and fraction moments (B, n, 4) of every element for the sweep's
    linear metrics (:meth:`terradyn.binning.Submersion.element_moments`): its
    effective depth at the final depth and its trapezoid integral over the
    depths [m, m^2], then the same of its submerged fraction [-, m].  They
    depend on the bodies and depths only: one per chunk, for every angle."""
    depths = np.asarray(depths, dtype=float)
    last = np.zeros(depths.size)
    last[-1] = 1.0
    spacing = np.diff(depths) / 2
    trapezoid_weights = np.concatenate([spacing, [0.0]]) + np.concatenate([[0.0], spacing])
    return submersion.element_moments([last, trapezoid_weights])


def translation_term_metrics(body, material, direction, moments, active):
    """Per-term metrics of a batch of translations: the linear route of a
    sweep's uncertainty.

    The metrics of :data:`TERM_METRICS` (Fx and Fz at the final depth, the
    work of Fz by the trapezoid rule) are linear functionals of the force
    curve, so each is ``sum_n w_n G_n`` over the elements, ``w_n`` the
    element's force per depth and ``G_n`` its depth moment
    (:func:`translation_moments`; the fraction moments give the slopes per
    unit cohesive depth).  The moments do not depend on the law, nor do the
    leading and screened sets, so every unit term of
    ``material.ensemble.terms`` costs a few weighted sums
    (:func:`terradyn.translation.term_sums`).  A draw's metric is then
    ``sum_j c_j (m_j + s m'_j)`` (:func:`terradyn.binning.combined_quantiles`).

    Parameters
    ----------
    body : Elements
        Batch ``(B,)`` of 2D bodies.
    material : Material
        With an ensemble.
    direction : numpy.ndarray, shape (2,)
    moments : numpy.ndarray, shape (B, n, 4)
        :func:`translation_moments` of the bodies and depths.
    active : numpy.ndarray, shape (B, n)
        Areas of the unscreened elements [m^2] (``translation_force_curves(...,
        with_active=True)``).

    Returns
    -------
    metrics, slopes : numpy.ndarray, shape (B, T, 3)
        [N, N, J] per unit coefficient, and per unit cohesive depth and
        coefficient [N/m, N/m, J/m].
    """
    terms = tuple(material.ensemble.terms)
    direction = np.asarray(direction, dtype=float)
    velocities = np.broadcast_to(direction, body.normals.shape)
    *cosines, sign, leading = element_frame(body.normals, velocities, closed=body.closed)
    weights = moments * (active * leading)[..., None]
    law_type = type(material.law)
    if law_type is FourierLaw:
        sums = term_sums(terms, cosines, sign, weights)  # (B, T, 2, 4)
    else:  # any other linear law: its unit laws' stresses, then the same sums
        per_depth = term_stress_per_depth(body.normals, velocities, law_type, terms,
                                          closed=body.closed)[0]  # fmt: skip
        sums = np.einsum("...ntc,...nm->...tcm", per_depth, weights)

    def metrics(part):  # Fx at the end, Fz at the end, work of Fz
        return np.stack([sums[..., 0, part], sums[..., 1, part], sums[..., 1, part + 1]], -1)

    return metrics(0), metrics(2)
