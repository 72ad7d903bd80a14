"""The range a material was measured on, and a warning when a prediction leaves it.

A :class:`ValidityRange` (``Material.validity``) records, in SI units and
radians, the attack angles ``beta``, intrusion angles ``gamma``, depths,
speeds and gravity of the experiments a law was measured on, and the medium.
A range is ``(low, high)`` or None when the source gives none ("not
published": nothing is checked for it).

:func:`check` compares the quantities of a prediction with the range and
warns, with a :class:`ValidityWarning` naming the quantity, the value and the
range, once per (material, quantity):

* ``attack_angle`` [rad]: outside ``(low, high)``; the law is pi-periodic in
  beta, so a value is compared modulo pi.
* ``intrusion_angle`` [rad]: outside ``(low, high)`` (below 0: an extraction).
* ``depth`` [m]: beyond the deepest sample.  Depths shallower than the
  shallowest sample are not flagged: every intrusion starts at the surface,
  where the linear law is anchored.
* ``speed`` [m/s]: above the fastest measured speed (slower motions are
  quasi-static too and are not flagged).
* ``gravity`` [m/s^2]: outside the measured gravity (relative tolerance
  1e-6), e.g. a law measured on Earth carried to the Moon by
  :func:`terradyn.gravity.at_gravity`.
* ``froude_number`` [-]: above :data:`FROUDE_LIMIT` = 1.5, for every material
  (with or without a range): above it inertial drag, not quasi-static
  friction, dominates impacts (DEM, Sunday et al. 2022;
  ``reference/literature.md`` s. 5).  :func:`terradyn.medium.froude_number`
  computes it.

"Once" is per material name, gravity and range: the same preset loaded twice
warns once; :func:`forget_warnings` starts afresh.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

__all__ = [
    "FROUDE_LIMIT",
    "QUANTITIES",
    "RANGES",
    "ValidityRange",
    "ValidityWarning",
    "check",
    "forget_warnings",
]

#: Froude number v^2 / (g L) above which inertial drag dominates impacts [-]; the same
#: limit as :data:`terradyn.medium.INERTIAL_FROUDE` (a layer above; a test pins them equal)
FROUDE_LIMIT = 1.5
#: the ranges a ValidityRange holds (SI units, radians)
RANGES = ("attack_angle", "intrusion_angle", "depth", "speed", "gravity")
#: the quantities :func:`check` accepts
QUANTITIES = (*RANGES, "froude_number")

_ANGLE_TOLERANCE = 1e-9  # rad
_LENGTH_TOLERANCE = 1e-9  # m, m/s
_GRAVITY_TOLERANCE = 1e-6  # relative

_WARNED = set()


class ValidityWarning(UserWarning):
    """A prediction outside the range its material was measured on."""


def _pair(value, name):
    if value is None:
        return None
    try:
        low, high = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected (low, high) or None, got {value!r}") from None
    if not (math.isfinite(low) and math.isfinite(high) and low <= high):
        raise ValueError(f"{name}: expected finite low <= high, got {value!r}")
    return (low, high)


@dataclass(frozen=True)
class ValidityRange:
    """The range of the experiments a law was measured on.

    Parameters
    ----------
    attack_angle, intrusion_angle : (float, float) or None
        ``beta`` and ``gamma`` ranges [rad].
    depth : (float, float) or None
        Shallowest and deepest sample depth [m].
    speed : (float, float) or None
        Slowest and fastest speed [m/s].
    gravity : (float, float) or None
        Gravity [m/s^2] (low = high for experiments at one gravity).
    medium : str
        What was measured.
    notes : str
        Where the ranges come from, and which ones are not published.

    Examples
    --------
    >>> r = ValidityRange(intrusion_angle=(0.0, np.pi / 2), medium="sand")
    >>> r.intrusion_angle
    (0.0, 1.5707963267948966)
    """

    attack_angle: tuple | None = None
    intrusion_angle: tuple | None = None
    depth: tuple | None = None
    speed: tuple | None = None
    gravity: tuple | None = None
    medium: str = ""
    notes: str = ""

    def __post_init__(self):
        for name in RANGES:
            object.__setattr__(self, name, _pair(getattr(self, name), name))
        for name in ("depth", "speed", "gravity"):
            pair = getattr(self, name)
            if pair is not None and pair[0] < 0:
                raise ValueError(f"{name}: expected values >= 0, got {pair}")
        if self.gravity is not None and self.gravity[0] <= 0:
            raise ValueError(f"gravity: expected positive values [m/s^2], got {self.gravity}")
        for name in ("medium", "notes"):
            if not isinstance(getattr(self, name), str):
                raise TypeError(f"{name}: expected a string, got {getattr(self, name)!r}")

    def describe(self):
        """One line: the ranges in degrees, cm, cm/s and m/s^2, then those the source
        does not give ("not published: ...").

        Examples
        --------
        >>> ValidityRange(intrusion_angle=(0.0, np.pi / 2), speed=(0.01, 0.01)).describe()
        'gamma 0..90 deg; speed 1 cm/s; not published: beta, depth, g'
        """
        shown, missing = [], []
        for name, label, scale, unit in (
            ("attack_angle", "beta", 180 / math.pi, "deg"),
            ("intrusion_angle", "gamma", 180 / math.pi, "deg"),
            ("depth", "depth", 100.0, "cm"),
            ("speed", "speed", 100.0, "cm/s"),
            ("gravity", "g", 1.0, "m/s^2"),
        ):
            pair = getattr(self, name)
            if pair is None:
                missing.append(label)
                continue
            low, high = (v * scale for v in pair)
            text = f"{low:.4g}" if low == high else f"{low:.4g}..{high:.4g}"
            shown.append(f"{label} {text} {unit}")
        if missing:
            shown.append("not published: " + ", ".join(missing))
        return "; ".join(shown)


def forget_warnings():
    """Forget which (material, quantity) pairs have warned, so they warn again."""
    _WARNED.clear()


def _g(value):
    return f"{value:.4g}"


def _angle_message(label, values, pair, owner, periodic):
    low, high = pair
    tol = _ANGLE_TOLERANCE
    if periodic:
        wrapped = np.mod(values + np.pi / 2, np.pi) - np.pi / 2
        inside = ((wrapped >= low - tol) & (wrapped <= high + tol)) | (
            (wrapped + np.pi >= low - tol) & (wrapped + np.pi <= high + tol)
        )
        compared = wrapped
    else:
        inside = (values >= low - tol) & (values <= high + tol)
        compared = values
    if inside.all():
        return None
    excess = np.where(inside, -np.inf, np.maximum(low - compared, compared - high))
    value = float(compared[int(np.argmax(excess))])
    text = (
        f"{label} {_g(math.degrees(value))} deg outside the measured range "
        f"{_g(math.degrees(low))}..{_g(math.degrees(high))} deg of {owner}"
    )
    if label == "intrusion angle" and value < 0:
        text += " (extraction)"
    return text


def _message(quantity, values, validity, owner):
    if quantity == "froude_number":
        value = float(values.max())
        if value <= FROUDE_LIMIT:
            return None
        return (
            f"Froude number {_g(value)} above {FROUDE_LIMIT:g}: inertial drag dominates "
            f"impacts there (Sunday et al. 2022); the quasi-static law of {owner} leaves it out"
        )
    pair = None if validity is None else getattr(validity, quantity)
    if pair is None:
        return None
    low, high = pair
    if quantity in ("attack_angle", "intrusion_angle"):
        label = quantity.replace("_", " ")
        return _angle_message(label, values, pair, owner, quantity == "attack_angle")
    if quantity == "depth":
        value = float(values.max())
        if value <= high + _LENGTH_TOLERANCE:
            return None
        return f"depth {_g(value)} m beyond the deepest sample {_g(high)} m of {owner}"
    if quantity == "speed":
        value = float(values.max())
        if value <= high + _LENGTH_TOLERANCE:
            return None
        return f"speed {_g(value)} m/s above the fastest measured {_g(high)} m/s of {owner}"
    # gravity
    tol = _GRAVITY_TOLERANCE
    outside = (values < low * (1 - tol)) | (values > high * (1 + tol))
    if not outside.any():
        return None
    value = float(values[int(np.argmax(np.abs(values - (low + high) / 2) * outside))])
    measured = f"{_g(low)}" if low == high else f"range {_g(low)}..{_g(high)}"
    return f"gravity {_g(value)} m/s^2 differs from the measured {measured} m/s^2 of {owner}"


def check(material, **quantities):
    """Warn when a prediction's quantities leave the material's measured range.

    Parameters
    ----------
    material : Material
        Its ``validity`` (None: only the Froude number is checked) and ``name``.
    **quantities : float or array_like
        Any of :data:`QUANTITIES`: ``attack_angle``, ``intrusion_angle`` [rad],
        ``depth`` [m], ``speed`` [m/s], ``gravity`` [m/s^2], ``froude_number``
        [-].  Arrays are checked element-wise (the value farthest outside is
        named); None and NaN entries are skipped.

    Returns
    -------
    tuple of str
        The message of every quantity outside its range (also those that
        warned before and are not repeated).

    Warns
    -----
    ValidityWarning
        Once per (material, quantity), naming the quantity, value and range.

    Raises
    ------
    ValueError
        For an unknown quantity (the message lists the valid ones).

    Examples
    --------
    >>> import warnings, terradyn as td
    >>> m = td.materials.get("demo-powder")
    >>> forget_warnings()
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     _ = check(m, intrusion_angle=np.radians(-30))
    >>> print(caught[0].message)
    intrusion angle -30 deg outside the measured range 0..90 deg of demo-powder (extraction)
    """
    unknown = [name for name in quantities if name not in QUANTITIES]
    if unknown:
        raise ValueError(f"quantities: unknown {unknown}; expected some of {list(QUANTITIES)}")
    validity = getattr(material, "validity", None)
    name = getattr(material, "name", "the material")
    key = (name, getattr(material, "gravity", None), validity)
    messages = []
    for quantity, value in quantities.items():
        if value is None:
            continue
        values = np.asarray(value, dtype=float).ravel()
        values = values[np.isfinite(values)]
        if values.size == 0:
            continue
        message = _message(quantity, values, validity, name)
        if message is None:
            continue
        messages.append(message)
        if (key, quantity) not in _WARNED:
            _WARNED.add((key, quantity))
            warnings.warn(message, ValidityWarning, stacklevel=2)
    return tuple(messages)
