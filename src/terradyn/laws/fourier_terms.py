"""Term names and term sets of the 2D Fourier law (Li, Zhang and Goldman 2013).

Each coefficient is a *term* ``(component, m, n)`` with component in
``A, B`` (for ``alpha_z``) and ``C, D`` (for ``alpha_x``); with the phase
``phi = 2 m beta + n gamma``::

    alpha_z = sum A_mn cos(phi) + B_mn sin(phi)
    alpha_x = sum C_mn cos(phi) + D_mn sin(phi)

This module names terms (:func:`format_term`, :func:`parse_term`), holds the
named sets (:data:`LI2013_TERMS`, :data:`FULL_TERMS`, :func:`term_set`) and
evaluates the basis functions of a set in NumPy (:func:`design_matrix`: the
least-squares matrix of the fits and the angle-based reference of the
compiled sum in :mod:`terradyn.laws.fourier_kernel`).

The full series written with ``m = -1..1, n = 0..1`` holds duplicates:
``cos(-2 beta) = cos(2 beta)``, ``sin(-2 beta) = -sin(2 beta)`` and
``sin(0) = 0``.  :data:`FULL_TERMS` keeps the nine independent functions per
component (18 coefficients); a fit onto the literal 24-term list would be
rank-deficient.
"""

from __future__ import annotations

import re

import numpy as np

__all__ = [
    "COSINE_COMPONENTS",
    "FULL_TERMS",
    "LI2013_TERMS",
    "VERTICAL_COMPONENTS",
    "check_table_size",
    "design_matrix",
    "format_term",
    "parse_term",
    "term_set",
]

_TERM_PATTERN = re.compile(r"^\s*([ABCD])\s*\[\s*(-?\d+)\s*,\s*(-?\d+)\s*\]\s*$")

#: the components whose basis function is ``cos(phi)`` (the others: ``sin(phi)``)
COSINE_COMPONENTS = frozenset("AC")
#: the components that add to ``alpha_z`` (the others: to ``alpha_x``)
VERTICAL_COMPONENTS = frozenset("AB")


def format_term(component, m, n):
    """Name of a term, ``"A[1,0]"`` style.

    Examples
    --------
    >>> format_term("B", -1, 1)
    'B[-1,1]'
    """
    return f"{component}[{int(m)},{int(n)}]"


def parse_term(name):
    """Parse ``"A[1,0]"`` into ``("A", 1, 0)``.

    Raises
    ------
    ValueError
        If the name is not of the form ``X[m,n]`` with X in A, B, C, D.

    Examples
    --------
    >>> parse_term("D[1,0]")
    ('D', 1, 0)
    """
    match = _TERM_PATTERN.match(str(name))
    if match is None:
        raise ValueError(
            f"term {name!r} is not of the form 'X[m,n]' with X one of A, B, C, D "
            "and integers m, n (for example 'A[1,0]' or 'B[-1,1]')"
        )
    return match.group(1), int(match.group(2)), int(match.group(3))


#: the nine terms of the first-order "generic" law of Li et al. (2013)
LI2013_TERMS = (
    "A[0,0]", "A[1,0]", "B[1,1]", "B[0,1]", "B[-1,1]",
    "C[1,1]", "C[0,1]", "C[-1,1]", "D[1,0]",
)  # fmt: skip


def _full_terms():
    pairs_cos = [(0, 0), (1, 0), (1, 1), (0, 1), (-1, 1)]
    pairs_sin = [(1, 0), (1, 1), (0, 1), (-1, 1)]
    terms = []
    for cos_name, sin_name in (("A", "B"), ("C", "D")):
        terms += [format_term(cos_name, m, n) for m, n in pairs_cos]
        terms += [format_term(sin_name, m, n) for m, n in pairs_sin]
    return tuple(terms)


#: the 18 independent terms of the series m = -1..1, n = 0..1 (powder study eqs. 1-2)
FULL_TERMS = _full_terms()

_NAMED_SETS = {"li2013": LI2013_TERMS, "full": FULL_TERMS}


def term_set(terms):
    """Resolve a term set given by name (``"li2013"``, ``"full"``) or as names.

    Parameters
    ----------
    terms : str or iterable of str
        A named set or term names such as ``"A[1,0]"``.

    Returns
    -------
    tuple of str
        Canonical term names, in the given order.

    Raises
    ------
    ValueError
        For an unknown set name, a malformed term, or a repeated term.
    """
    if isinstance(terms, str):
        if terms not in _NAMED_SETS:
            raise ValueError(
                f"terms: unknown term set {terms!r}; expected one of "
                f"{sorted(_NAMED_SETS)} or a list of names like 'A[1,0]'"
            )
        return _NAMED_SETS[terms]
    names = tuple(format_term(*parse_term(name)) for name in terms)
    if not names:
        raise ValueError("terms: the term set is empty")
    seen = set()
    for name in names:
        if name in seen:
            raise ValueError(f"terms: term {name} appears more than once")
        seen.add(name)
    return names


def design_matrix(terms, attack_angle, intrusion_angle):
    """Basis functions of a term set evaluated at (beta, gamma).

    Parameters
    ----------
    terms : sequence of str
        Term names (see :func:`term_set`).
    attack_angle, intrusion_angle : array_like
        ``beta`` and ``gamma`` [rad], broadcast together to shape ``(...)``.

    Returns
    -------
    numpy.ndarray, shape (..., k)
        Column ``j`` is ``cos(phi_j)`` for A/C terms and ``sin(phi_j)`` for
        B/D terms, ``phi_j = 2 m_j beta + n_j gamma``.
    """
    parsed = [parse_term(name) for name in terms]
    beta, gamma = np.broadcast_arrays(
        np.asarray(attack_angle, dtype=float), np.asarray(intrusion_angle, dtype=float)
    )
    # each distinct (m, n) phase is computed once, then cos or sin taken
    pairs = sorted({(m, n) for _, m, n in parsed})
    m = np.array([p[0] for p in pairs], dtype=float)
    n = np.array([p[1] for p in pairs], dtype=float)
    phase = 2.0 * beta[..., None] * m + gamma[..., None] * n
    cos, sin = np.cos(phase), np.sin(phase)
    index = {pair: i for i, pair in enumerate(pairs)}
    columns = [
        (cos if c in COSINE_COMPONENTS else sin)[..., index[(mm, nn)]] for c, mm, nn in parsed
    ]
    return np.stack(columns, axis=-1)


def check_table_size(terms, *, name):
    """Refuse terms whose harmonic coefficient table would exceed the memory
    budget (:func:`terradyn.memory.check_size`), before it is allocated.

    Parameters
    ----------
    terms : sequence of (str, int, int)
        Parsed terms (:func:`parse_term`); an empty sequence passes.
    name : str
        What the terms came from, for the message (an option or a field).

    Raises
    ------
    ValueError
        A table of ``(2 max|m| + 1) x (2 max|n| + 1)`` complex entries (16
        bytes each) over the budget.
    """
    from terradyn.memory import check_size

    if not terms:
        return
    size_m = max(abs(m) for _, m, _ in terms)
    size_n = max(abs(n) for _, _, n in terms)
    check_size(16.0 * (2 * size_m + 1) * (2 * size_n + 1), name=name,
               what=f"harmonics up to m = {size_m}, n = {size_n}")  # fmt: skip
