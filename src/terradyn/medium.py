"""The medium as the force kernels need it, and the regime check of quasi-static RFT.

:func:`medium_parameters` turns a :class:`~terradyn.Material` (or a bare law)
into what the 3D kernels use: the 3D law (a 2D law through the Treers
projection, :func:`terradyn.laws.as_law3d`), the cohesive offset [Pa], the
inertial coefficient ``lambda rho`` [kg/m^3] and gravity [m/s^2].

A quasi-static run (``inertia=False``) at a Froude number ``Fr = v^2 / (g
L)`` above :data:`INERTIAL_FROUDE` (about 1.5: above it inertial drag
dominates impacts, Sunday et al. 2022) issues an :class:`InertiaWarning`
naming the number (:func:`warn_froude`); ``L`` is the body's size
(:meth:`terradyn.geometry.Elements.size`).
"""

from __future__ import annotations

import warnings

from terradyn.laws.projection import as_law3d
from terradyn.material import EARTH_GRAVITY

__all__ = [
    "INERTIAL_FROUDE",
    "InertiaWarning",
    "froude_number",
    "medium_parameters",
    "warn_froude",
]

#: Froude number above which inertia dominates impacts (Sunday et al. 2022) [-]
INERTIAL_FROUDE = 1.5


class InertiaWarning(UserWarning):
    """A quasi-static run in a regime where inertia dominates."""


def froude_number(speed, gravity, length):
    """``Fr = v^2 / (g L)`` [-].

    Examples
    --------
    >>> froude_number(2.0, 1.62, 0.3)   # 4 / 0.486
    8.23045267489712
    """
    return float(speed) ** 2 / (float(gravity) * float(length))


def medium_parameters(material, *, inertia):
    """``(law3d, cohesive offset [Pa], lambda rho [kg/m^3], gravity [m/s^2])`` of a
    material or a bare law.

    Raises
    ------
    ValueError
        When ``inertia`` is asked for and the material has no density or
        inertia coefficient (the message names the field).
    """
    law = as_law3d(material)
    cohesion = float(getattr(material, "cohesive_offset", 0.0) or 0.0)
    gravity = float(getattr(material, "gravity", EARTH_GRAVITY))
    inertial = 0.0
    if inertia:
        density = getattr(material, "density", None)
        coefficient = getattr(material, "inertia_coefficient", None)
        if density is None:
            raise ValueError(
                "density: the inertial term needs the material's bulk density [kg/m^3]; "
                "set Material(density=...) or run without inertia"
            )
        if coefficient is None:
            raise ValueError(
                "inertia_coefficient: the inertial term needs lambda [-]; "
                "set Material(inertia_coefficient=...) or run without inertia"
            )
        inertial = density * coefficient
    return law, cohesion, inertial, gravity


def warn_froude(speed, gravity, length, stacklevel=3):
    """Issue an :class:`InertiaWarning` when ``v^2 / (g L)`` exceeds
    :data:`INERTIAL_FROUDE` (nothing for ``length <= 0``)."""
    if length <= 0:
        return
    fr = froude_number(speed, gravity, length)
    if fr > INERTIAL_FROUDE:
        warnings.warn(
            f"quasi-static RFT at Froude number Fr = v^2/(g L) = {fr:.3g} > "
            f"{INERTIAL_FROUDE}: inertia dominates here (Sunday et al. 2022); "
            "consider inertia=True",
            InertiaWarning,
            stacklevel=stacklevel,
        )
