"""Plausibility checks of a body and its depths: warnings that name the value.

A wrong unit is the commonest silent mistake with a user's own inputs: a
millimetre mesh read as metres is a 200 m footpad, and ``depths=[5]`` meant
as 5 cm is 5 m, 170 plate lengths deep.  These checks do not refuse (a
10 m body or a very deep probe can be meant); they warn with a
:class:`PlausibilityWarning` that names the value and the bound:

* a body whose size (its largest extent along an axis) is above
  :data:`LARGEST_BODY` (5 m) or below :data:`SMALLEST_BODY` (1 mm);
* depths beyond :data:`DEPTHS_IN_BODY_SIZES` (10) body sizes;
* (touchdown) a peak deceleration above :data:`PEAK_DECELERATION` (50 g).
"""

from __future__ import annotations

import warnings

import numpy as np

__all__ = [
    "DEPTHS_IN_BODY_SIZES",
    "LARGEST_BODY",
    "PEAK_DECELERATION",
    "SMALLEST_BODY",
    "STANDARD_GRAVITY",
    "PlausibilityWarning",
    "check_body_size",
    "check_deceleration",
    "check_depths",
]

#: a body larger than this warns [m]
LARGEST_BODY = 5.0
#: a body smaller than this warns [m]
SMALLEST_BODY = 1e-3
#: depths beyond this many body sizes warn [-]
DEPTHS_IN_BODY_SIZES = 10.0
#: standard gravity, the unit "g" of decelerations [m/s^2]
STANDARD_GRAVITY = 9.80665
#: a peak deceleration above this warns [m/s^2] (50 g)
PEAK_DECELERATION = 50 * STANDARD_GRAVITY


class PlausibilityWarning(UserWarning):
    """An input or result outside the range a user most likely meant."""


def _size(body):
    """Largest extent of the body's corners (of its centres without corners) [m]."""
    if body.corners is None:
        size = np.asarray(body.size(), dtype=float)
        return float(size.max()) if size.size else 0.0
    corners = body.corners.reshape(-1, body.corners.shape[-3] * body.corners.shape[-2],
                                   body.dimension)  # fmt: skip
    return float(np.ptp(corners, axis=-2).max())


def check_body_size(body, *, name="body", stacklevel=2):
    """Warn when a body is larger than 5 m or smaller than 1 mm.

    Parameters
    ----------
    body : Elements
        2D or 3D, single or batched (the largest member is checked).
    name : str
        Argument name for the message.
    stacklevel : int
        As for :func:`warnings.warn`, counted from the caller.

    Returns
    -------
    float
        The body's size [m].

    Warns
    -----
    PlausibilityWarning
        Naming the size, the bound and the likely cause (a length unit).

    Examples
    --------
    >>> import warnings, terradyn as td
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     size = check_body_size(td.geometry.disk(diameter=200.0))
    >>> print(caught[0].message)  # doctest: +ELLIPSIS
    body: size 200 m (largest extent) is larger than 5 m; check the length unit of its ...
    """
    size = _size(body)
    if size > LARGEST_BODY:
        warnings.warn(
            f"{name}: size {size:.3g} m (largest extent) is larger than {LARGEST_BODY:g} m; "
            "check the length unit of its coordinates (a millimetre file read as metres is "
            "1000 times too large)",
            PlausibilityWarning,
            stacklevel=stacklevel + 1,
        )
    elif 0 < size < SMALLEST_BODY:
        warnings.warn(
            f"{name}: size {size:.3g} m (largest extent) is smaller than "
            f"{SMALLEST_BODY * 1e3:g} mm; check the length unit of its coordinates (a metre "
            "file read as millimetres is 1000 times too small)",
            PlausibilityWarning,
            stacklevel=stacklevel + 1,
        )
    return size


def check_depths(body, depths, *, name="depths", stacklevel=2):
    """Warn when depths go beyond 10 body sizes (depths in cm passed as metres).

    Parameters
    ----------
    body : Elements
    depths : array_like
        Depths [m].
    name : str
        Argument name for the message.
    stacklevel : int
        As for :func:`warnings.warn`, counted from the caller.

    Warns
    -----
    PlausibilityWarning
        Naming the deepest depth, the body size and their ratio.

    Examples
    --------
    >>> import warnings, terradyn as td
    >>> plate = td.geometry.plate(length=0.03, width=0.03)
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     check_depths(plate, [5.0])             # 5 cm meant; 5 m given
    >>> print(caught[0].message)  # doctest: +ELLIPSIS
    depths: the deepest, 5 m, is 167 body sizes (0.03 m) below the surface, more than 10; ...
    """
    depths = np.asarray(depths, dtype=float)
    finite = depths[np.isfinite(depths)]
    size = _size(body)
    if finite.size == 0 or size <= 0:
        return
    deepest = float(finite.max())
    if deepest > DEPTHS_IN_BODY_SIZES * size:
        warnings.warn(
            f"{name}: the deepest, {deepest:.3g} m, is {deepest / size:.3g} body sizes "
            f"({size:.3g} m) below the surface, more than {DEPTHS_IN_BODY_SIZES:g}; depths are "
            "in metres (5 cm is 0.05)",
            PlausibilityWarning,
            stacklevel=stacklevel + 1,
        )


def check_deceleration(peak_deceleration, *, name="peak_deceleration", stacklevel=2):
    """Warn when a peak deceleration is above 50 g.

    Parameters
    ----------
    peak_deceleration : float
        [m/s^2].
    name : str
        Quantity name for the message.
    stacklevel : int
        As for :func:`warnings.warn`, counted from the caller.

    Warns
    -----
    PlausibilityWarning
        Naming the value in m/s^2 and in g.
    """
    value = float(peak_deceleration)
    if value > PEAK_DECELERATION:
        warnings.warn(
            f"{name}: {value:.3g} m/s^2 ({value / STANDARD_GRAVITY:.3g} g) is above "
            f"{PEAK_DECELERATION / STANDARD_GRAVITY:g} g; check the pad's size and length unit, "
            "the mass and the speed",
            PlausibilityWarning,
            stacklevel=stacklevel + 1,
        )
