"""The memory budget: sizes checked before they are allocated.

A request whose estimated working memory exceeds the budget is refused with a
:class:`MemoryBudgetError` (a ``ValueError``) that names the argument, the
estimated size and the budget, instead of failing later with ``MemoryError``
(or swapping the machine to a halt).

The budget is :data:`DEFAULT_BUDGET_GB` (4 GB) unless the environment variable
``TERRADYN_MEMORY_BUDGET_GB`` sets another value (the command line's
``--memory-budget-gb`` sets it for one run).
"""

from __future__ import annotations

import math
import os

__all__ = [
    "BUDGET_VARIABLE",
    "DEFAULT_BUDGET_GB",
    "MemoryBudgetError",
    "budget_bytes",
    "check_size",
    "format_bytes",
]

#: the default memory budget [GB] (1 GB = 1e9 bytes)
DEFAULT_BUDGET_GB = 4.0

#: the environment variable that changes the budget [GB]
BUDGET_VARIABLE = "TERRADYN_MEMORY_BUDGET_GB"


class MemoryBudgetError(ValueError):
    """A size whose estimated memory exceeds the budget."""


def _budget_gb(value, name):
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a positive number of GB, got {value!r}") from None
    if not math.isfinite(number) or number <= 0:
        raise ValueError(f"{name}: expected a positive finite number of GB, got {value!r}")
    return number


def budget_bytes(budget_gb=None):
    """The memory budget [bytes]: ``budget_gb``, else the environment's, else 4 GB.

    Raises
    ------
    ValueError
        If the budget (argument or ``TERRADYN_MEMORY_BUDGET_GB``) is not a
        positive finite number.
    """
    if budget_gb is not None:
        return _budget_gb(budget_gb, "memory budget") * 1e9
    text = os.environ.get(BUDGET_VARIABLE)
    if text is None or not text.strip():
        return DEFAULT_BUDGET_GB * 1e9
    return _budget_gb(text, BUDGET_VARIABLE) * 1e9


def format_bytes(size):
    """``1.5e9`` -> ``"1.5 GB"`` (decimal units)."""
    size = float(size)
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if size >= scale:
            return f"{size / scale:.3g} {unit}"
    return f"{size:.3g} B"


def check_size(nbytes, *, name, what="", budget_gb=None):
    """Refuse a request whose estimated memory ``nbytes`` exceeds the budget.

    Parameters
    ----------
    nbytes : float
        Estimated working memory of the request [bytes] (may be a float: the
        product of huge counts is not truncated).
    name : str
        The argument or option that sets the size, for the message.
    what : str, optional
        What is allocated, e.g. ``"101 depths x 64 elements"``.
    budget_gb : float, optional
        The budget [GB]; default :func:`budget_bytes`.

    Returns
    -------
    float
        ``nbytes``.

    Raises
    ------
    MemoryBudgetError
        If ``nbytes`` exceeds the budget.

    Examples
    --------
    >>> check_size(8e6, name="steps")
    8000000.0
    """
    nbytes = float(nbytes)
    budget = budget_bytes(budget_gb)
    if not nbytes <= budget:
        detail = f" ({what})" if what else ""
        raise MemoryBudgetError(
            f"{name}: needs about {format_bytes(nbytes)}{detail}, more than the memory budget "
            f"of {format_bytes(budget)}; use a smaller value or raise the budget "
            f"(--memory-budget-gb, or {BUDGET_VARIABLE})"
        )
    return nbytes
