"""When two shapes tie: the order of a metric judged member by member, or by 5 %.

With an ensemble of laws (``Material.ensemble``; one sweep per member or one
linear combination of per-term forces) every shape has a metric per member,
an array ``(N, shapes)``.  Shape A beats shape B in the members where its
metric is larger; the two **tie when their order changes within the
ensemble**: A beats B in some members and B beats A in others (by default any
change; ``confidence`` < 1 allows a few dissenting members).  This judges the
order member by member, never by whether two intervals overlap: two shapes
whose intervals overlap can still keep their order in every member, when
their metrics move together.

Without an ensemble (nominal values only, ``(shapes,)``) two shapes tie when
they differ by under ``relative`` (default 5 %) of the larger magnitude.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DEFAULT_TIES", "TieRule", "beats_fraction"]


def beats_fraction(metrics, a, b):
    """Fraction of the ensemble's members in which shape ``a`` beats ``b``.

    Parameters
    ----------
    metrics : array_like, shape (N, shapes)
        The metric of every shape under every member (larger is better).
    a, b : int
        Columns of the two shapes.

    Returns
    -------
    float
        ``mean(metrics[:, a] > metrics[:, b])`` in [0, 1].

    Examples
    --------
    >>> beats_fraction([[1.0, 2.0], [3.0, 2.0], [4.0, 2.0], [5.0, 2.0]], 0, 1)
    0.75
    """
    values = np.asarray(metrics, dtype=float)
    if values.ndim != 2:
        raise ValueError(f"metrics: expected shape (members, shapes), got {values.shape}")
    return float(np.mean(values[:, a] > values[:, b]))


@dataclass(frozen=True)
class TieRule:
    """When two shapes tie.

    Parameters
    ----------
    relative : float
        Without an ensemble: tie when ``|m_a - m_b| < relative * max(|m_a|, |m_b|)``.
    confidence : float
        With an ensemble: tie unless one shape beats the other in at least
        this fraction of the members (1: any change of order is a tie).
    """

    relative: float = 0.05
    confidence: float = 1.0

    def __post_init__(self):
        if not 0 <= self.relative < 1:
            raise ValueError(f"relative: expected a fraction in [0, 1), got {self.relative}")
        if not 0.5 < self.confidence <= 1:
            raise ValueError(f"confidence: expected a fraction in (0.5, 1], got {self.confidence}")

    def tied(self, metrics, a, b):
        """Whether shapes ``a`` and ``b`` tie.

        Parameters
        ----------
        metrics : array_like, shape (shapes,) or (N, shapes)
            Nominal metrics, or per-member metrics of an ensemble.
        a, b : int

        Examples
        --------
        >>> rule = TieRule()
        >>> rule.tied([1.0, 0.97], 0, 1), rule.tied([1.0, 0.9], 0, 1)
        (True, False)
        >>> rule.tied([[1.0, 0.9], [1.1, 0.95]], 0, 1)   # the order never changes
        False
        >>> rule.tied([[1.0, 0.9], [0.9, 0.95]], 0, 1)
        True
        """
        values = np.asarray(metrics, dtype=float)
        if a == b:
            return True
        if values.ndim == 2:
            fraction = beats_fraction(values, a, b)
            return bool(1 - self.confidence < fraction < self.confidence) or bool(
                fraction == 0 and np.all(values[:, a] == values[:, b])
            )
        larger = max(abs(values[a]), abs(values[b]))
        return bool(abs(values[a] - values[b]) < self.relative * larger or larger == 0)

    def describe(self, ensemble=False):
        """The rule in words (for summaries)."""
        if ensemble:
            return (
                "two shapes tie when their order changes within the law's ensemble, member by "
                "member"
            )
        return f"two shapes tie when they differ by under {self.relative:.0%} (no ensemble)"


#: the default rule: 5 % without an ensemble, any change of order with one
DEFAULT_TIES = TieRule()
