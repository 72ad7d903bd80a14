"""The :class:`Material`: a stress law with its name, provenance and notes.

The value carries no I/O: :func:`terradyn.materials.save` (or
:func:`terradyn.io.material_json.write_material`) writes it as JSON and
:func:`terradyn.materials.load` reads it back."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from types import MappingProxyType

import numpy as np

from terradyn.checks import positive
from terradyn.conventions import angles_from_cosines

__all__ = ["EARTH_GRAVITY", "Material"]

#: standard gravity at which the published laws were measured [m/s^2]
EARTH_GRAVITY = 9.81


@dataclass(frozen=True)
class Material:
    """A granular or powder medium described by a stress law.

    Parameters
    ----------
    name : str
        Short identifier, e.g. ``"li2013-generic"``.
    law : FourierLaw
        The stress law; its coefficients are in N/m^3.
    citation : str
        Where the coefficients come from.
    notes : str
        Anything a user should know (uncertainty, scaling, synthetic origin).
    gravity : float
        Gravitational acceleration the law was measured at [m/s^2].
    provenance : Mapping
        Free-form, JSON-serialisable record (fit quality, data hash, date).
    density : float or None
        Bulk density of the medium [kg/m^3], used by the inertial term of
        dynamic RFT; None when unknown.
    inertia_coefficient : float or None
        ``lambda`` [-] of the dynamic-RFT inertial stress
        ``lambda rho (v . n)^2`` (Agarwal et al. 2021); None when unknown.
    cohesive_offset : float
        Cohesive offset [Pa]: the stress intercept at zero depth of a
        horizontal plate pushed straight down.  It does not scale with
        gravity (see :mod:`terradyn.gravity`); 0 for a medium without one.

    Examples
    --------
    >>> import terradyn as td
    >>> m = td.materials.get("li2013-generic")
    >>> ax, az = m.alpha(0.0, np.pi / 2)
    >>> round(float(az) / 1e6, 6)        # N/cm^3
    1.0
    """

    name: str
    law: object
    citation: str = ""
    notes: str = ""
    gravity: float = EARTH_GRAVITY
    provenance: Mapping = field(default_factory=dict)
    density: float | None = None
    inertia_coefficient: float | None = None
    cohesive_offset: float = 0.0

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name: expected a non-empty string, got {self.name!r}")
        if not hasattr(self.law, "alpha"):
            raise TypeError(f"law: expected a stress law with .alpha(), got {type(self.law)}")
        gravity = float(self.gravity)
        if not np.isfinite(gravity) or gravity <= 0:
            raise ValueError(f"gravity: expected a positive finite value [m/s^2], got {gravity}")
        object.__setattr__(self, "gravity", gravity)
        for name in ("density", "inertia_coefficient"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, positive(value, name))
        object.__setattr__(
            self,
            "cohesive_offset",
            positive(self.cohesive_offset, "cohesive_offset", unit="Pa", allow_zero=True),
        )
        object.__setattr__(self, "provenance", MappingProxyType(dict(self.provenance)))

    def __reduce__(self):
        # the read-only provenance view cannot be pickled: rebuild from a plain dict, so
        # that materials travel to worker processes and Dask
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values["provenance"] = dict(self.provenance)
        return (_rebuild, (type(self), values))

    def alpha(self, attack_angle, intrusion_angle):
        """Stress per unit depth (alpha_x, alpha_z) [N/m^3] at beta, gamma [rad]."""
        return self.law.alpha(attack_angle, intrusion_angle)

    def alpha_from_cosines(self, cos_2beta, sin_2beta, cos_gamma, sin_gamma):
        """:meth:`alpha` from the cos and sin of ``2 beta`` and ``gamma`` [N/m^3]."""
        if hasattr(self.law, "alpha_from_cosines"):
            return self.law.alpha_from_cosines(cos_2beta, sin_2beta, cos_gamma, sin_gamma)
        return self.alpha(*angles_from_cosines(cos_2beta, sin_2beta, cos_gamma, sin_gamma))

    @property
    def vertical_scale(self):
        """``alpha_z`` of a horizontal plate pushed straight down [N/m^3]."""
        return float(self.alpha(0.0, np.pi / 2)[1])

    @property
    def cohesive_depth(self):
        """Depth whose frictional stress equals the cohesive offset [m]:
        ``cohesive_offset / alpha_z(0, 90 deg)``.  The core adds it to the depth of
        every submerged leading element, so the offset acts along each
        element's frictional stress (as in :mod:`terradyn.forces`)."""
        return self.cohesive_offset / self.vertical_scale if self.cohesive_offset else 0.0


def _rebuild(cls, values):
    return cls(**values)
