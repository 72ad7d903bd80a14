"""Argument checks shared by the friendly layer: one wording for every module."""

from __future__ import annotations

import numpy as np

__all__ = ["positive", "readonly"]


def readonly(values, *, dtype=float):
    """A copy of ``values`` as a read-only NumPy array."""
    array = np.array(values, dtype=dtype)
    array.setflags(write=False)
    return array


def positive(value, name, *, unit="", allow_zero=False):
    """``value`` as a float, checked finite and positive (or >= 0).

    Parameters
    ----------
    value : object
        What the caller passed.
    name : str
        Argument name for the message.
    unit : str, optional
        Unit shown in brackets in the message, e.g. ``"m"``.
    allow_zero : bool, optional
        Accept 0.

    Raises
    ------
    TypeError
        If ``value`` is a bool or not a number.
    ValueError
        If it is not finite, negative, or 0 when zero is not allowed.

    Examples
    --------
    >>> positive(2, "radius", unit="m")
    2.0
    """
    bracket = f" [{unit}]" if unit else ""
    if isinstance(value, bool):
        raise TypeError(f"{name}: expected a number{bracket}, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected a number{bracket}, got {value!r}") from None
    if not np.isfinite(number) or number < 0 or (number == 0 and not allow_zero):
        expected = "a finite value >= 0" if allow_zero else "a positive finite value"
        raise ValueError(f"{name}: expected {expected}{bracket}, got {number}")
    return number
