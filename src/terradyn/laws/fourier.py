"""2D stress laws of the Fourier form of Li, Zhang and Goldman (2013).

Each coefficient is a *term* ``(component, m, n)`` with component in
``A, B`` (for ``alpha_z``) and ``C, D`` (for ``alpha_x``); with the phase
``phi = 2 m beta + n gamma``::

    alpha_z = sum A_mn cos(phi) + B_mn sin(phi)
    alpha_x = sum C_mn cos(phi) + D_mn sin(phi)

A law is data: any set of terms, so the nine-term "generic" law of Li et al.
and the full ``m = -1..1, n = 0..1`` series of the powder study (Kerimoglu et
al., eqs. 1-2) are the same object with different term sets.

The full series written with ``m = -1..1, n = 0..1`` holds duplicates:
``cos(-2 beta) = cos(2 beta)``, ``sin(-2 beta) = -sin(2 beta)`` and
``sin(0) = 0``.  :data:`FULL_TERMS` keeps the nine independent functions per
component (18 coefficients); a fit onto the literal 24-term list would be
rank-deficient.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from terradyn.checks import readonly

__all__ = [
    "FULL_TERMS",
    "LI2013_TERMS",
    "FourierLaw",
    "design_matrix",
    "format_term",
    "parse_term",
    "term_set",
]

_TERM_PATTERN = re.compile(r"^\s*([ABCD])\s*\[\s*(-?\d+)\s*,\s*(-?\d+)\s*\]\s*$")
_COSINE = {"A": True, "B": False, "C": True, "D": False}
_VERTICAL = {"A": True, "B": True, "C": False, "D": False}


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
    columns = [(cos if _COSINE[c] else sin)[..., index[(mm, nn)]] for c, mm, nn in parsed]
    return np.stack(columns, axis=-1)


def _rotation_power(cos, sin, power):
    """cos and sin of ``power`` times an angle given by its cos and sin."""
    if power == 0:
        return 1.0, 0.0
    c, s = cos, sin if power > 0 else -sin
    result_c, result_s = c, s
    for _ in range(abs(power) - 1):
        result_c, result_s = result_c * c - result_s * s, result_s * c + result_c * s
    return result_c, result_s


def _phase_functions(pairs, cos_2b, sin_2b, cos_g, sin_g):
    """``{(m, n): (cos(phi), sin(phi))}``, ``phi = 2 m beta + n gamma``, from the
    cos and sin of ``2 beta`` and ``gamma`` by angle addition: no trigonometric
    evaluation at all, for any term set (equal to direct evaluation to rounding).
    """
    out = {}
    for m, n in pairs:
        c, s = _rotation_power(cos_2b, sin_2b, m)
        if n == 0:
            out[(m, n)] = (c, s)
            continue
        cn, sn = _rotation_power(cos_g, sin_g, n)
        out[(m, n)] = (c * cn - s * sn, s * cn + c * sn)
    return out


@dataclass(frozen=True)
class FourierLaw:
    """A 2D stress law of the Li (2013) Fourier form.

    Parameters
    ----------
    terms : tuple of str
        Term names, e.g. ``("A[0,0]", "A[1,0]", ...)``.
    values : numpy.ndarray, shape (k,)
        Coefficients [N/m^3], in the order of ``terms``.

    Examples
    --------
    >>> law = FourierLaw.from_mapping({"A[0,0]": 1.0e6})
    >>> ax, az = law.alpha(0.0, np.pi / 2)
    >>> float(ax), float(az)
    (0.0, 1000000.0)
    """

    terms: tuple[str, ...]
    values: np.ndarray = field(repr=False)
    kind = "fourier2d"

    def __post_init__(self):
        terms = term_set(self.terms)
        values = readonly(self.values)
        if values.shape != (len(terms),):
            raise ValueError(
                f"values: expected {len(terms)} coefficients for {len(terms)} terms, "
                f"got shape {values.shape}"
            )
        object.__setattr__(self, "terms", terms)
        object.__setattr__(self, "values", values)

    @classmethod
    def from_mapping(cls, coefficients: Mapping[str, float], *, scale=1.0):
        """Build from ``{"A[0,0]": value, ...}``, values times ``scale`` [N/m^3]."""
        names = list(coefficients)
        return cls(tuple(names), np.array([coefficients[k] for k in names], float) * scale)

    def to_mapping(self, *, scale=1.0):
        """Coefficients as ``{term: value / scale}``."""
        pairs = zip(self.terms, self.values, strict=True)
        return {name: float(value) / scale for name, value in pairs}

    def coefficient(self, name):
        """One coefficient by name [N/m^3]; 0 for a term the law does not hold."""
        key = format_term(*parse_term(name))
        return float(self.values[self.terms.index(key)]) if key in self.terms else 0.0

    def scaled(self, factor):
        """The same law with every coefficient times ``factor``."""
        return FourierLaw(self.terms, self.values * float(factor))

    def alpha(self, attack_angle, intrusion_angle):
        """Stress per unit depth of the leading face.

        Parameters
        ----------
        attack_angle, intrusion_angle : array_like
            ``beta`` and ``gamma`` [rad], broadcasting.

        Returns
        -------
        alpha_x, alpha_z : numpy.ndarray
            [N/m^3]; ``alpha_x > 0`` is drag, ``alpha_z > 0`` supports.
        """
        beta, gamma = np.broadcast_arrays(
            np.asarray(attack_angle, dtype=float), np.asarray(intrusion_angle, dtype=float)
        )
        two_beta = 2.0 * beta
        return self.alpha_from_cosines(
            np.cos(two_beta), np.sin(two_beta), np.cos(gamma), np.sin(gamma)
        )

    def alpha_from_cosines(self, cos_2beta, sin_2beta, cos_gamma, sin_gamma):
        """:meth:`alpha` from the cos and sin of ``2 beta`` and ``gamma``.

        The core calls this with values computed from normals and velocities
        without any trigonometry (:func:`terradyn.conventions.element_frame`);
        the law is then a few multiply-adds per element.

        Parameters
        ----------
        cos_2beta, sin_2beta, cos_gamma, sin_gamma : numpy.ndarray
            Broadcasting arrays [-].

        Returns
        -------
        alpha_x, alpha_z : numpy.ndarray
            [N/m^3].
        """
        # summed term by term: a loop over the few terms, not over elements
        shape = np.broadcast_shapes(
            *(np.shape(a) for a in (cos_2beta, sin_2beta, cos_gamma, sin_gamma))
        )
        parsed = [parse_term(name) for name in self.terms]
        functions = _phase_functions(
            {(m, n) for _, m, n in parsed}, cos_2beta, sin_2beta, cos_gamma, sin_gamma
        )
        alpha_x, alpha_z = np.zeros(shape), np.zeros(shape)
        for (component, m, n), value in zip(parsed, self.values, strict=True):
            target = alpha_z if _VERTICAL[component] else alpha_x
            target += value * functions[(m, n)][0 if _COSINE[component] else 1]
        return alpha_x, alpha_z

    def to_dict(self, *, unit_scale=1.0):
        """JSON-ready coefficients grouped by component."""
        grouped: dict[str, dict[str, float]] = {}
        for name, value in zip(self.terms, self.values, strict=True):
            component, m, n = parse_term(name)
            grouped.setdefault(component, {})[f"{m},{n}"] = float(value) / unit_scale
        return grouped

    @classmethod
    def from_dict(cls, grouped: Mapping[str, Mapping[str, float]], *, unit_scale=1.0):
        """Inverse of :meth:`to_dict`; values times ``unit_scale`` [N/m^3]."""
        names: list[str] = []
        values: list[float] = []
        for component, entries in grouped.items():
            for key, value in entries.items():
                names.append(format_term(*parse_term(f"{component}[{key}]")))
                values.append(value)
        return cls(tuple(names), np.array(values, dtype=float) * unit_scale)


def coefficients_in(law: FourierLaw, terms: Iterable[str]):
    """Coefficients of ``law`` on another term list (0 where absent) [N/m^3]."""
    return np.array([law.coefficient(name) for name in terms])
