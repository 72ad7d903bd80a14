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
it points up (``n_z > VERTICAL_TOLERANCE``); the stress is the same vector
either way it is written.  Evaluated literally on an upward normal
(``x2 < 0``), the cubic leaves that range: a horizontal plate pulled straight
up would be pushed *out* with ``alpha_z = +2.05``, while on its lower normal
it is held back with ``alpha_z = -0.079`` (Li's 2D law: ``-0.25``).  This is
terradyn's reading of the parametrisation, to be checked against the paper's
tool.  Exactly vertical faces keep their own (leading) normal.

The coefficients are those of the paper's MATLAB tool (full precision).  Two
widely copied transcriptions carry typos at ``c2[17]`` and ``c3[16]``
(MATLAB, 1-based; ``[1, 16]`` and ``[2, 15]`` here); the values here match
the tool, and the tests pin them (``terradyn`` reference notes, section 6).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from terradyn.checks import readonly
from terradyn.conventions import VERTICAL_TOLERANCE
from terradyn.jit import compiled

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

#: the cubic basis of 3D-RFT, in the order of the coefficient table
BASIS_ORDER = (
    "1", "x1", "x2", "x3", "x1^2", "x2^2", "x3^2", "x1x2", "x2x3", "x3x1",
    "x1^3", "x2^3", "x3^3", "x1x2^2", "x2x1^2", "x2x3^2", "x3x2^2", "x3x1^2", "x1x3^2", "x1x2x3",
)  # fmt: skip

#: c1, c2, c3 of Agarwal, Goldman and Kamrin (2023), as in the paper's MATLAB
#: tool; rows are f1, f2, f3, columns follow :data:`BASIS_ORDER` [-]
AGARWAL2023_COEFFICIENTS = np.array(
    [
        [0.0021231923, -0.023201509, -0.20890445, -0.4308302, -0.0025905721, 0.48871997,
         -0.0041537655, 0.072040475, -0.027502727, -0.0877248, 0.019919278, -0.4596064,
         0.40799421, -0.10107458, -0.065760956, 0.056643719, -0.0926948, 0.018916364,
         0.010333888, 0.15119857],
        [-0.067959406, -0.10941094, 0.047248483, -0.069135453, -0.058345111, -0.65879875,
         -0.11984567, -0.2573856, -0.26834002, 0.026915096, -0.0073611948, 0.6375791,
         0.089964959, 0.21068589, 0.047476499, 0.20406197, 0.18519256, 0.049343625,
         0.13526923, -0.33207216],
        [-0.026339162, -0.034363405, 0.45255857, 0.0083481212, 0.025525967, -1.3128956,
         -0.055316533, 0.067904449, -0.16403935, 0.022868662, 0.029265973, 0.95406359,
         -0.0013060591, -0.11027978, 0.014866579, -0.027300985, 0.10910885, -0.040972184,
         0.078804715, -0.27519119],
    ]
)  # fmt: skip
AGARWAL2023_COEFFICIENTS.setflags(write=False)

_CITATION = "Agarwal, Goldman and Kamrin (2023), PNAS 120 e2214017120"


def basis(x1, x2, x3):
    """The 20 cubic monomials of 3D-RFT in :data:`BASIS_ORDER`.

    Parameters
    ----------
    x1, x2, x3 : array_like
        ``sin gamma``, ``cos beta`` and ``n . v`` [-], broadcasting.

    Returns
    -------
    numpy.ndarray, shape (..., 20)
    """
    return np.moveaxis(_basis_rows(x1, x2, x3), 0, -1)


def _basis_rows(x1, x2, x3):
    """The basis as 20 contiguous rows, shape (20, ...), written in place."""
    x1, x2, x3 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (x1, x2, x3)))
    shape = x1.shape
    x1, x2, x3 = x1.reshape(-1), x2.reshape(-1), x3.reshape(-1)
    rows = np.empty((20, x1.size))
    rows[0] = 1.0
    rows[1], rows[2], rows[3] = x1, x2, x3
    mul = np.multiply
    for index, (a, b) in enumerate(
        [(1, 1), (2, 2), (3, 3), (1, 2), (2, 3), (3, 1)], start=4
    ):  # x1^2, x2^2, x3^2, x1x2, x2x3, x3x1
        mul(rows[a], rows[b], out=rows[index])
    for index, (a, b) in enumerate(
        [(4, 1), (5, 2), (6, 3), (5, 1), (4, 2), (6, 2), (5, 3), (4, 3), (6, 1), (7, 3)],
        start=10,
    ):  # x1^3, x2^3, x3^3, x1x2^2, x2x1^2, x2x3^2, x3x2^2, x3x1^2, x1x3^2, x1x2x3
        mul(rows[a], rows[b], out=rows[index])
    return rows.reshape(20, *shape)


@compiled
def rft3d_stress(nx, ny, nz, vx, vy, vz, coefficients, surface_friction):
    """``xi_n alpha`` [N/m^3] of one element (compiled; the only implementation
    of the law in the fixed frame, :meth:`RFT3DLaw.stress_per_depth`).

    Parameters
    ----------
    nx, ny, nz : float
        Unit normal of the face that meets the medium [-].
    vx, vy, vz : float
        Unit velocity direction [-].
    coefficients : numpy.ndarray, shape (3, 20)
        ``xi_n c`` [N/m^3] (:attr:`RFT3DLaw.scaled_coefficients`).
    surface_friction : float
        ``mu_surf`` of the friction cap; negative for no cap.

    Returns
    -------
    sx, sy, sz : float
    """
    if nz > VERTICAL_TOLERANCE:  # the plate's lower normal (module notes)
        nx, ny, nz = -nx, -ny, -nz
    x1, x2 = -vz, -nz
    x3 = nx * vx + ny * vy + nz * vz
    a, b, c = x1 * x1, x2 * x2, x3 * x3  # x1^2, x2^2, x3^2
    basis = (
        1.0, x1, x2, x3, a, b, c, x1 * x2, x2 * x3, x3 * x1,
        a * x1, b * x2, c * x3, b * x1, a * x2, c * x2, b * x3, a * x3, c * x1, x1 * x2 * x3,
    )  # fmt: skip  (BASIS_ORDER)
    f1 = 0.0
    f2 = 0.0
    f3 = 0.0
    for j in range(20):
        f1 += coefficients[0, j] * basis[j]
        f2 += coefficients[1, j] * basis[j]
        f3 += coefficients[2, j] * basis[j]
    sx = f1 * nx + f2 * vx
    sy = f1 * ny + f2 * vy
    sz = f1 * nz + f2 * vz - f3
    if surface_friction >= 0.0:  # friction_cap, per element
        along = sx * nx + sy * ny + sz * nz
        px, py, pz = along * nx, along * ny, along * nz
        tx, ty, tz = sx - px, sy - py, sz - pz
        size = math.sqrt(tx * tx + ty * ty + tz * tz)
        limit = surface_friction * abs(along)
        if size > limit:
            factor = limit / size
            tx, ty, tz = tx * factor, ty * factor, tz * factor
        sx, sy, sz = px + tx, py + ty, pz + tz
    return sx, sy, sz


@compiled
def _stress_loop(nx, ny, nz, vx, vy, vz, coefficients, surface_friction, out):
    for i in range(out.shape[1]):
        out[0, i], out[1, i], out[2, i] = rft3d_stress(
            nx[i], ny[i], nz[i], vx[i], vy[i], vz[i], coefficients, surface_friction
        )


def local_alpha(attack_angle, intrusion_angle, rotation_angle, *, coefficients=None):
    """Dimensionless 3D-RFT stress in the local frame ``(r, theta, z)``.

    Parameters
    ----------
    attack_angle : array_like
        ``beta`` [rad]: angle of the normal from ``-z`` (0: facing down).
    intrusion_angle : array_like
        ``gamma`` [rad]: angle of the velocity below the horizontal.
    rotation_angle : array_like
        ``psi`` [rad]: azimuth of the normal from ``r``.
    coefficients : array_like, shape (3, 20), optional
        Default :data:`AGARWAL2023_COEFFICIENTS`.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ``(alpha_r, alpha_theta, alpha_z)`` [-].

    Examples
    --------
    A horizontal plate pushed straight down (Agarwal et al. 2023):

    >>> local_alpha(0.0, np.pi / 2, 0.0).round(4).tolist()
    [0.0, 0.0, 0.8758]
    """
    c = AGARWAL2023_COEFFICIENTS if coefficients is None else np.asarray(coefficients, float)
    beta, gamma, psi = np.broadcast_arrays(
        *(np.asarray(a, dtype=float) for a in (attack_angle, intrusion_angle, rotation_angle))
    )
    sb, cb, sg, cg = np.sin(beta), np.cos(beta), np.sin(gamma), np.cos(gamma)
    x3 = np.cos(psi) * cg * sb + sg * cb
    f1, f2, f3 = np.moveaxis(basis(sg, cb, x3) @ c.T, -1, 0)
    alpha_r = f1 * sb * np.cos(psi) + f2 * cg
    alpha_theta = f1 * sb * np.sin(psi)
    alpha_z = -f1 * cb - f2 * sg - f3
    alpha = np.stack([alpha_r, alpha_theta, alpha_z], axis=-1)
    return np.where(np.abs(alpha) < 1e-15, 0.0, alpha)


def medium_scale(*, bulk_density, internal_friction, gravity=9.81):
    """The 3D-RFT medium scale ``xi_n = rho_c g (894 mu^3 - 386 mu^2 + 89 mu)``.

    Parameters
    ----------
    bulk_density : float
        ``rho_c`` [kg/m^3].
    internal_friction : float
        ``mu`` [-]; the relation was fitted over about 0.3 to 0.9.
    gravity : float
        [m/s^2].

    Returns
    -------
    float
        [N/m^3].

    Examples
    --------
    >>> medium_scale(bulk_density=1500.0, internal_friction=0.5)   # 14715 * 59.75
    879221.25
    """
    values = {"bulk_density": bulk_density, "internal_friction": internal_friction,
              "gravity": gravity}  # fmt: skip
    for name, value in values.items():
        if isinstance(value, bool) or not np.isfinite(float(value)) or float(value) <= 0:
            raise ValueError(f"{name}: expected a positive finite number, got {value!r}")
    mu = float(internal_friction)
    return float(bulk_density) * float(gravity) * (894 * mu**3 - 386 * mu**2 + 89 * mu)


def friction_cap(alpha, normals, surface_friction):
    """Limit the tangential part of ``alpha`` to ``mu_surf |alpha . n|``.

    Parameters
    ----------
    alpha : numpy.ndarray, shape (..., 3)
    normals : numpy.ndarray, shape (..., 3)
        Unit normals.
    surface_friction : float
        ``mu_surf`` [-].

    Returns
    -------
    numpy.ndarray, shape (..., 3)
    """
    along = np.sum(alpha * normals, axis=-1, keepdims=True)
    normal_part = along * normals
    tangential = alpha - normal_part
    size = np.linalg.norm(tangential, axis=-1, keepdims=True)
    limit = surface_friction * np.abs(along)
    factor = np.where(size > limit, limit / np.where(size > 0, size, 1.0), 1.0)
    return normal_part + tangential * factor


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
    citation = _CITATION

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
        arrays = np.broadcast_arrays(
            *(np.asarray(x, dtype=float) for x in (nx, ny, nz, vx, vy, vz))
        )
        shape = arrays[0].shape
        flat = [np.ascontiguousarray(x.reshape(-1)) for x in arrays]
        out = np.empty((3, flat[0].size))
        friction = -1.0 if self.surface_friction is None else self.surface_friction
        _stress_loop(*flat, self.scaled_coefficients, friction, out)
        return tuple(row.reshape(shape) for row in out)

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
