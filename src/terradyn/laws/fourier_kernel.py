"""The compiled Fourier sum of the 2D law and its coefficient table.

:func:`harmonic_table` rewrites the coefficients of any term set (see
:mod:`terradyn.laws.fourier_terms`) as a table over products of the
harmonics of ``2 beta`` and of ``gamma``; :func:`fourier_alpha` (compiled)
sums that table from the cos and sin of the two angles, without any
trigonometric evaluation.  It is the only implementation of the Fourier sum:
:class:`terradyn.laws.fourier.FourierLaw` and the fused stress loops of the
core call it (or :func:`first_order_alpha`, its written-out 2 x 3 x 3 form);
the tests check it against :func:`terradyn.laws.fourier_terms.design_matrix`.
"""

from __future__ import annotations

import numpy as np

from terradyn.jit import compiled
from terradyn.laws.fourier_terms import COSINE_COMPONENTS, VERTICAL_COMPONENTS, parse_term

__all__ = [
    "first_order_alpha",
    "fourier_alpha",
    "fourier_alpha_arrays",
    "harmonic_table",
    "is_first_order",
]


@compiled
def _rotation_power(cos, sin, power):
    """cos and sin of ``power`` times an angle given by its cos and sin."""
    if power == 0:
        return 1.0, 0.0
    c, s = cos, (sin if power > 0 else -sin)
    result_c, result_s = c, s
    for _ in range(abs(power) - 1):
        result_c, result_s = result_c * c - result_s * s, result_s * c + result_c * s
    return result_c, result_s


@compiled
def _harmonic(cos, sin, index):
    """Entry ``index`` of ``(1, cos x, sin x, cos 2x, sin 2x, ...)`` from cos x, sin x."""
    if index == 0:
        return 1.0
    c, s = _rotation_power(cos, sin, (index + 1) // 2)
    return c if index % 2 == 1 else s


@compiled
def fourier_alpha(cos_2beta, sin_2beta, cos_gamma, sin_gamma, table):
    """``(alpha_x, alpha_z)`` of one element from the cos and sin of ``2 beta``
    and ``gamma`` (compiled; the only implementation of the Fourier sum).

    ``alpha_c = sum_ij table[c, i, j] U_i W_j`` with ``U = (1, cos 2beta,
    sin 2beta, cos 4beta, ...)`` and ``W = (1, cos gamma, sin gamma, ...)``
    (:func:`harmonic_table`; :attr:`terradyn.laws.fourier.FourierLaw.table`):
    no trigonometric evaluation, for any term set.
    The table of every term set with ``|m|, |n| <= 1`` (the Li 2013 and full
    sets) is 2 x 3 x 3, and is written out: 18 multiply-adds per element.
    """
    if is_first_order(table):
        return first_order_alpha(cos_2beta, sin_2beta, cos_gamma, sin_gamma, table)
    return _general_alpha(cos_2beta, sin_2beta, cos_gamma, sin_gamma, table)


@compiled
def is_first_order(table):
    """Whether a table is 2 x 3 x 3 (every term has ``|m|, |n| <= 1``)."""
    return table.shape[1] == 3 and table.shape[2] == 3


@compiled
def first_order_alpha(u1, u2, w1, w2, k):
    """:func:`fourier_alpha` of a 2 x 3 x 3 table ``k``, written out.  Loops
    over many elements call this directly when :func:`is_first_order` (a
    branch to the general loop inside them halves their speed: measured)."""
    alpha_x = (
        (k[0, 0, 0] + k[0, 0, 1] * w1 + k[0, 0, 2] * w2)
        + (k[0, 1, 0] + k[0, 1, 1] * w1 + k[0, 1, 2] * w2) * u1
        + (k[0, 2, 0] + k[0, 2, 1] * w1 + k[0, 2, 2] * w2) * u2
    )
    alpha_z = (
        (k[1, 0, 0] + k[1, 0, 1] * w1 + k[1, 0, 2] * w2)
        + (k[1, 1, 0] + k[1, 1, 1] * w1 + k[1, 1, 2] * w2) * u1
        + (k[1, 2, 0] + k[1, 2, 1] * w1 + k[1, 2, 2] * w2) * u2
    )
    return alpha_x, alpha_z


@compiled
def _general_alpha(cos_2beta, sin_2beta, cos_gamma, sin_gamma, table):
    """:func:`fourier_alpha` of any table: a loop over its harmonics."""
    alpha_x = 0.0
    alpha_z = 0.0
    for i in range(table.shape[1]):
        u = _harmonic(cos_2beta, sin_2beta, i)
        for j in range(table.shape[2]):
            product = u * _harmonic(cos_gamma, sin_gamma, j)
            alpha_x += table[0, i, j] * product
            alpha_z += table[1, i, j] * product
    return alpha_x, alpha_z


@compiled
def _alpha_loop(cos_2beta, sin_2beta, cos_gamma, sin_gamma, table, alpha_x, alpha_z):
    if is_first_order(table):
        for i in range(alpha_x.shape[0]):
            alpha_x[i], alpha_z[i] = first_order_alpha(
                cos_2beta[i], sin_2beta[i], cos_gamma[i], sin_gamma[i], table
            )
    else:
        for i in range(alpha_x.shape[0]):
            alpha_x[i], alpha_z[i] = fourier_alpha(
                cos_2beta[i], sin_2beta[i], cos_gamma[i], sin_gamma[i], table
            )


def harmonic_table(terms, values):
    """The coefficients of a term set as the table of :func:`fourier_alpha`.

    With ``a = 2 |m| beta``, ``b = |n| gamma`` and the signs ``s_m``, ``s_n``
    of m and n: ``cos(phi) = cos a cos b - s_m s_n sin a sin b`` and
    ``sin(phi) = s_m sin a cos b + s_n cos a sin b``, so every term is a sum of
    products ``U_i W_j``; ``cos`` of harmonic ``k`` sits at index ``2k - 1``,
    ``sin`` at ``2k`` (index 0 is the constant).

    Parameters
    ----------
    terms : sequence of str
        Term names.
    values : array_like, shape (k,)
        Coefficients [N/m^3].

    Returns
    -------
    numpy.ndarray, shape (2, 2 max|m| + 1, 2 max|n| + 1)
        Row 0 for ``alpha_x``, row 1 for ``alpha_z`` [N/m^3].

    Examples
    --------
    >>> harmonic_table(["A[0,0]", "C[1,1]"], [2.0, 3.0])[:, :, :].tolist()[1][0]
    [2.0, 0.0, 0.0]
    """
    parsed = [parse_term(name) for name in terms]
    size_m = max(abs(m) for _, m, _ in parsed)
    size_n = max(abs(n) for _, _, n in parsed)
    table = np.zeros((2, 2 * size_m + 1, 2 * size_n + 1))
    for (component, m, n), value in zip(parsed, np.asarray(values, dtype=float), strict=True):
        row = 1 if component in VERTICAL_COMPONENTS else 0
        sign_m, sign_n, a, b = np.sign(m), np.sign(n), abs(m), abs(n)
        cos_a, sin_a = (2 * a - 1, 2 * a) if a else (0, None)
        cos_b, sin_b = (2 * b - 1, 2 * b) if b else (0, None)
        if component in COSINE_COMPONENTS:
            table[row, cos_a, cos_b] += value
            if a and b:
                table[row, sin_a, sin_b] -= sign_m * sign_n * value
        else:
            if a:
                table[row, sin_a, cos_b] += sign_m * value
            if b:
                table[row, cos_a, sin_b] += sign_n * value
    return table


def fourier_alpha_arrays(table, cos_2beta, sin_2beta, cos_gamma, sin_gamma):
    """:func:`fourier_alpha` on arrays: broadcast, flatten, one compiled loop.

    Parameters
    ----------
    table : numpy.ndarray, shape (2, i, j)
        :func:`harmonic_table` of a law [N/m^3].
    cos_2beta, sin_2beta, cos_gamma, sin_gamma : array_like
        Broadcasting arrays [-].

    Returns
    -------
    alpha_x, alpha_z : numpy.ndarray
        [N/m^3], each of the broadcast shape.
    """
    arrays = np.broadcast_arrays(
        *(np.asarray(a, dtype=float) for a in (cos_2beta, sin_2beta, cos_gamma, sin_gamma))
    )
    shape = arrays[0].shape
    flat = [np.ascontiguousarray(a.reshape(-1)) for a in arrays]
    alpha_x, alpha_z = np.empty(flat[0].size), np.empty(flat[0].size)
    _alpha_loop(*flat, table, alpha_x, alpha_z)
    return alpha_x.reshape(shape), alpha_z.reshape(shape)
