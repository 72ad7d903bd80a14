"""Gravity: named surface gravities and a material carried to another g.

In continuum-derived RFT the frictional stress scale is proportional to
``rho g``; settling experiments between 0.4 g and 1.2 g (Altshuler et al.
2014, GRL) found settling depth independent of g and settling time scaling
as ``g^-1/2``, which RFT with ``alpha`` proportional to g reproduces.  A
cohesive offset does not scale with g.  A :class:`~terradyn.Material`
records the gravity its law was measured at (``Material.gravity``).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from terradyn.validity import check

__all__ = ["SURFACE_GRAVITY", "at_gravity", "surface_gravity"]

#: surface gravity of bodies a lander may meet [m/s^2]
SURFACE_GRAVITY = {
    "earth": 9.81,
    "mars": 3.71,
    "moon": 1.62,
    "titan": 1.35,
    "europa": 1.31,
    "enceladus": 0.113,
}


def surface_gravity(name_or_value):
    """A gravity [m/s^2] by name (case-insensitive) or as a positive number.

    Raises
    ------
    ValueError
        For an unknown name (the message lists the valid ones) or a value
        that is not positive and finite.

    Examples
    --------
    >>> surface_gravity("Moon"), surface_gravity(2.5)
    (1.62, 2.5)
    """
    if isinstance(name_or_value, str):
        key = name_or_value.strip().lower()
        if key in SURFACE_GRAVITY:
            return SURFACE_GRAVITY[key]
        try:
            value = float(key)
        except ValueError:
            raise ValueError(
                f"gravity: unknown body {name_or_value!r}; expected one of "
                f"{list(SURFACE_GRAVITY)} or a value in m/s^2"
            ) from None
    elif isinstance(name_or_value, bool):
        raise TypeError(f"gravity: expected a name or a number, got {name_or_value!r}")
    else:
        value = float(name_or_value)
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"gravity: expected a positive finite value [m/s^2], got {value}")
    return value


def at_gravity(material, gravity):
    """The material at another gravity: its law times ``g / g_measured``.

    Parameters
    ----------
    material : Material
        Its law must have ``scaled(factor)``.
    gravity : str or float
        Name (see :data:`SURFACE_GRAVITY`) or value [m/s^2].

    Returns
    -------
    Material
        Same name, cohesive offset, density and inertia coefficient; law scaled
        (and its ensemble, so that draws scale with it); ``gravity`` set; the
        validity range carried unchanged (its gravity stays the measured one, so
        :func:`terradyn.validity.check` with ``gravity=material.gravity`` flags
        the result); the scaling recorded in ``notes`` and ``provenance``.

    Warns
    -----
    terradyn.validity.ValidityWarning
        Once per material, when ``gravity`` differs from the gravity of the
        material's validity range.

    Examples
    --------
    >>> import terradyn as td
    >>> moon = at_gravity(td.materials.get("li2013-generic"), "moon")
    >>> round(moon.vertical_scale / 1e6, 6), moon.gravity     # 1.62 / 9.81 N/cm^3
    (0.165138, 1.62)
    """
    g = surface_gravity(gravity)
    if not hasattr(material, "law") or not hasattr(material.law, "scaled"):
        raise TypeError(f"material: expected a Material with a scalable law, got {material!r}")
    factor = g / material.gravity
    check(material, gravity=g)
    if factor == 1.0:
        return material
    provenance = dict(material.provenance)
    provenance["gravity_scaled_from_m_s2"] = material.gravity
    ensemble = getattr(material, "ensemble", None)
    return dataclasses.replace(
        material,
        law=material.law.scaled(factor),
        ensemble=None if ensemble is None else ensemble.scaled(factor),
        gravity=g,
        notes=(material.notes + "; " if material.notes else "")
        + f"frictional stress scaled by g: {material.gravity:g} -> {g:g} m/s^2",
        provenance=provenance,
    )
