"""3D-RFT: the stress law of Agarwal, Goldman and Kamrin (2023), PNAS 120
e2214017120.

Per element, with ``z`` up, ``r`` the horizontal direction of the velocity
(of the normal if the velocity is vertical) and ``theta = z x r``, the unit
normal and velocity direction are::

    n = (cos psi sin beta, sin psi sin beta, -cos beta),  v = (cos gamma, 0, -sin gamma)

in ``(r, theta, z)``.  With the invariants ``x1 = sin gamma``,
``x2 = cos beta``, ``x3 = n . v`` and the cubic basis ``T`` (20 monomials, in
the order of :data:`BASIS_ORDER`), ``f_k = c_k . T`` and::

    alpha_r = f1 sin beta cos psi + f2 cos gamma
    alpha_theta = f1 sin beta sin psi
    alpha_z = -f1 cos beta - f2 sin gamma - f3

which is, in any frame, ``alpha = f1 n + f2 v - f3 z``: the law needs no
local frame at all, and a rotation of body and motion about z rotates the
stress.  The stress on a leading submerged element is ``xi_n alpha depth``
with the medium scale ``xi_n = rho_c g (894 mu^3 - 386 mu^2 + 89 mu)``
[N/m^3].  An optional surface-friction cap limits the part of ``alpha``
tangent to the element to ``mu_surf`` times its normal part.

Faces that lead while pointing up (one documented rule)
-------------------------------------------------------
With ``n = (cos psi sin beta, sin psi sin beta, -cos beta)`` and ``beta`` in
[0, pi/2], every plate orientation is described once, by the normal of its
lower side; the motion (``gamma`` in [-pi/2, pi/2]) tells which side leads,
as in Li's 2D law.  terradyn therefore evaluates the cubic with the
element's normal when it points down or sideways and with its reverse when
it points up (``n_z > WALL_TOLERANCE``, float32 normal noise); the stress is the same vector
either way it is written.  Evaluated literally on an upward normal
(``x2 < 0``), the cubic leaves that range: a horizontal plate pulled straight
up would be pushed *out* with ``alpha_z = +2.05``, while on its lower normal
it is held back with ``alpha_z = -0.079`` (Li's 2D law: ``-0.25``).  This is
terradyn's reading of the parametrisation, to be checked against the paper's
tool.  Walls (``|n_z| <= WALL_TOLERANCE``) keep their own (leading) normal, so
that float32 noise in a mesh's normals cannot pick the side.

This module holds the value :class:`RFT3DLaw`.  The coefficients and the
medium scale are in :mod:`terradyn.laws.rft3d_coefficients`, the compiled
fixed-frame kernel in :mod:`terradyn.laws.rft3d_kernel`, and the angle-based
reference forms (:func:`basis`, :func:`local_alpha`, :func:`friction_cap`) in
:mod:`terradyn.laws.rft3d_reference`; all are re-exported here, so that
``from terradyn.laws.rft3d import rft3d_stress, AGARWAL2023_COEFFICIENTS, ...``
keeps working.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from terradyn.checks import readonly
from terradyn.laws.rft3d_coefficients import (
    AGARWAL2023_COEFFICIENTS,
    BASIS_ORDER,
    CITATION,
    medium_scale,
)
from terradyn.laws.rft3d_kernel import rft3d_stress, rft3d_stress_arrays
from terradyn.laws.rft3d_reference import basis, friction_cap, local_alpha

__all__ = [
    "AGARWAL2023_COEFFICIENTS",
    "BASIS_ORDER",
    "RFT3DLaw",
    "basis",
    "friction_cap",
    "local_alpha",
    "medium_scale",
    "rft3d_stress",
]


@dataclass(frozen=True)
class RFT3DLaw:
    """The 3D-RFT law of Agarwal, Goldman and Kamrin (2023).

    Parameters
    ----------
    scale : float
        ``xi_n`` [N/m^3] (see :func:`medium_scale`).
    surface_friction : float or None
        ``mu_surf`` [-] of the friction cap; None for no cap.
    coefficients : numpy.ndarray, shape (3, 20)
        Default :data:`AGARWAL2023_COEFFICIENTS`.

    Examples
    --------
    >>> law = RFT3DLaw(1.0e6)
    >>> (law.stress_per_depth([0.0, 0.0, -1.0], [0.0, 0.0, -1.0]).round(1) + 0.0).tolist()
    [0.0, 0.0, 875760.8]
    >>> ax, az = law.alpha(0.0, np.pi / 2)        # as a 2D law in the x-z plane
    >>> round(float(az), 1)
    875760.8
    """

    scale: float
    surface_friction: float | None = None
    coefficients: np.ndarray = field(default_factory=lambda: AGARWAL2023_COEFFICIENTS, repr=False)
    kind = "rft3d"
    citation = CITATION

    def __post_init__(self):
        scale = float(self.scale)
        if not np.isfinite(scale) or scale <= 0:
            raise ValueError(f"scale: expected a positive finite xi_n [N/m^3], got {scale}")
        friction = self.surface_friction
        if friction is not None:
            friction = float(friction)
            if not np.isfinite(friction) or friction < 0:
                raise ValueError(
                    f"surface_friction: expected a finite value >= 0 or None, got {friction}"
                )
        coefficients = readonly(self.coefficients)
        if coefficients.shape != (3, 20) or not np.isfinite(coefficients).all():
            raise ValueError(
                f"coefficients: expected 3 x 20 finite values, got shape {coefficients.shape}"
            )
        object.__setattr__(self, "scale", scale)
        object.__setattr__(self, "surface_friction", friction)
        object.__setattr__(self, "coefficients", coefficients)

    def __reduce__(self):
        # rebuilt through __init__ (read-only coefficients, no cached table)
        return (type(self), (self.scale, self.surface_friction, np.array(self.coefficients)))

    @classmethod
    def from_medium(cls, *, bulk_density, internal_friction, gravity=9.81, surface_friction=None):
        """The law of a medium from its bulk density [kg/m^3] and internal
        friction [-] at ``gravity`` [m/s^2] (see :func:`medium_scale`).

        A :class:`~terradyn.Material` holding this law should record the same
        gravity (``Material(..., gravity=gravity)``), so that
        :func:`terradyn.gravity.at_gravity` scales it correctly."""
        scale = medium_scale(
            bulk_density=bulk_density, internal_friction=internal_friction, gravity=gravity
        )
        return cls(scale, surface_friction)

    def scaled(self, factor):
        """The same law with ``xi_n`` times ``factor``."""
        return RFT3DLaw(self.scale * float(factor), self.surface_friction, self.coefficients)

    def stress_per_depth(self, normals, directions):
        """Stress per unit depth on an element facing its motion.

        Trusts its inputs: unit normals, unit velocity directions; no leading
        test (see :func:`terradyn.forces.element_stresses`).  An upward
        normal is replaced by its reverse (module notes).

        Parameters
        ----------
        normals : array_like, shape (..., 3)
            Unit normals (the face that meets the medium) [-].
        directions : array_like, shape (..., 3)
            Unit velocity directions [-].

        Returns
        -------
        numpy.ndarray, shape (..., 3)
            ``xi_n alpha`` in the fixed frame [N/m^3].
        """
        n, v = np.broadcast_arrays(
            np.asarray(normals, dtype=float), np.asarray(directions, dtype=float)
        )
        parts = (n[..., 0], n[..., 1], n[..., 2], v[..., 0], v[..., 1], v[..., 2])
        return np.stack(self.stress_components(*parts), axis=-1)

    def stress_components(self, nx, ny, nz, vx, vy, vz):
        """:meth:`stress_per_depth` on component arrays (broadcasting); returns
        ``(sx, sy, sz)``, each of the broadcast shape.  The arithmetic is
        :func:`rft3d_stress`, compiled."""
        friction = -1.0 if self.surface_friction is None else self.surface_friction
        return rft3d_stress_arrays(self.scaled_coefficients, friction, nx, ny, nz, vx, vy, vz)

    @cached_property
    def scaled_coefficients(self):
        """``xi_n c`` [N/m^3], shape (3, 20): the table of :func:`rft3d_stress`."""
        scaled = np.ascontiguousarray(self.coefficients * self.scale)
        scaled.setflags(write=False)
        return scaled

    def alpha(self, attack_angle, intrusion_angle):
        """The law restricted to the x-z plane, as a 2D law in Li's angles.

        Parameters
        ----------
        attack_angle, intrusion_angle : array_like
            Li's ``beta`` and ``gamma`` [rad] (see :mod:`terradyn.conventions`).

        Returns
        -------
        alpha_x, alpha_z : numpy.ndarray
            [N/m^3] on the face of the plate that faces the motion.
        """
        beta, gamma = np.broadcast_arrays(
            np.asarray(attack_angle, dtype=float), np.asarray(intrusion_angle, dtype=float)
        )
        v = np.stack([np.cos(gamma), np.zeros_like(gamma), -np.sin(gamma)], axis=-1)
        n = np.stack([np.sin(beta), np.zeros_like(beta), -np.cos(beta)], axis=-1)
        facing = np.where(np.sum(n * v, axis=-1) >= 0, 1.0, -1.0)
        stress = self.stress_per_depth(n * facing[..., None], v)
        return -stress[..., 0], stress[..., 2]

    def to_dict(self, *, unit_scale=1.0):
        """JSON-ready parameters: ``xi`` (in the file's unit), the friction cap
        and the coefficient rows ``c1``..``c3`` (dimensionless)."""
        data = {"xi": {"n": self.scale / unit_scale}}
        if self.surface_friction is not None:
            data["friction"] = {"surface": self.surface_friction}
        for k, row in enumerate(self.coefficients, start=1):
            data[f"c{k}"] = {str(i): float(value) for i, value in enumerate(row)}
        return data

    @classmethod
    def from_dict(cls, data: Mapping, *, unit_scale=1.0):
        """Inverse of :meth:`to_dict`; ``xi`` times ``unit_scale`` [N/m^3]."""
        known = {"xi", "friction", "c1", "c2", "c3"}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(f"unknown entries {unknown}; expected {sorted(known)}")
        if "n" not in data.get("xi", {}):
            raise ValueError("'xi.n' (the medium scale) is missing")
        rows = []
        for k in (1, 2, 3):
            row = data.get(f"c{k}")
            if row is None:
                rows.append(AGARWAL2023_COEFFICIENTS[k - 1])
                continue
            if sorted(row, key=int) != [str(i) for i in range(20)]:
                raise ValueError(f"'c{k}': expected the 20 entries '0'..'19'")
            rows.append([row[str(i)] for i in range(20)])
        friction = data.get("friction", {}).get("surface")
        return cls(float(data["xi"]["n"]) * unit_scale, friction, np.array(rows, dtype=float))
