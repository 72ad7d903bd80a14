"""A 3D body along a rigid motion -> force and moment history.

:func:`simulate_3d` evaluates every element at every step, vectorised over
(steps, elements) in chunks that bound memory; :func:`body_force` is the
single-state evaluation used by time integrators
(:mod:`terradyn.dynamics.touchdown`).

A quasi-static run (``inertia=False``) at a Froude number ``Fr = v^2 / (g
L)`` above :data:`INERTIAL_FROUDE` (about 1.5: above it inertial drag
dominates impacts, Sunday et al. 2022) issues an :class:`InertiaWarning`
naming the number; ``L`` is the body's size (:meth:`Elements3D.size`).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from terradyn.forces3d import element_stresses_3d, resultants_3d
from terradyn.geometry3d.elements import Elements3D
from terradyn.kinematics3d import Motion3D, point_velocities_3d
from terradyn.laws.projection import as_law3d
from terradyn.material import EARTH_GRAVITY

__all__ = [
    "INERTIAL_FROUDE",
    "ForceHistory3D",
    "InertiaWarning",
    "body_force",
    "froude_number",
    "medium_parameters",
    "simulate_3d",
]

#: Froude number above which inertia dominates impacts (Sunday et al. 2022) [-]
INERTIAL_FROUDE = 1.5

#: element-steps evaluated per chunk in :func:`simulate_3d`
CHUNK_ELEMENTS = 1 << 18


class InertiaWarning(UserWarning):
    """A quasi-static run in a regime where inertia dominates."""


@dataclass(frozen=True)
class ForceHistory3D:
    """Forces on a 3D body along its motion.

    Attributes
    ----------
    depth : numpy.ndarray, shape (k,)
        Depth of the lowest element centroid below the surface [m]
        (negative above it).
    force : numpy.ndarray, shape (k, 3)
        [N] in the fixed frame.
    moment : numpy.ndarray, shape (k, 3)
        About the moment point [N m].
    area : numpy.ndarray, shape (k,)
        Submerged area (centroid below the surface) [m^2].
    leading : numpy.ndarray of bool, shape (k, n)
    stresses : numpy.ndarray, shape (k, n, 3) or None
        Per-element stresses [Pa], when asked for.
    """

    depth: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    area: np.ndarray
    leading: np.ndarray
    stresses: np.ndarray | None = None

    def __post_init__(self):
        for name in ("depth", "force", "moment", "area", "leading", "stresses"):
            value = getattr(self, name)
            if value is not None:
                value = np.array(value)
                value.setflags(write=False)
                object.__setattr__(self, name, value)


def froude_number(speed, gravity, length):
    """``Fr = v^2 / (g L)`` [-].

    Examples
    --------
    >>> froude_number(2.0, 1.62, 0.3)   # 4 / 0.486
    8.23045267489712
    """
    return float(speed) ** 2 / (float(gravity) * float(length))


def medium_parameters(material, *, inertia):
    """``(law3d, cohesion [Pa], lambda rho [kg/m^3], gravity [m/s^2])`` of a
    material or a bare law.

    Raises
    ------
    ValueError
        When ``inertia`` is asked for and the material has no density or
        inertia coefficient (the message names the field).
    """
    law = as_law3d(material)
    cohesion = float(getattr(material, "cohesion", 0.0) or 0.0)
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


def _warn_froude(speed, gravity, length, stacklevel=3):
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


def body_force(
    body, law, position, velocity, *, orientation=None, angular_velocity=(0.0, 0.0, 0.0),
    surface_height=0.0, cohesion=0.0, inertia=0.0, moment_point=None,
):  # fmt: skip
    """Force and moment on a body in one state; trusts its inputs.

    Parameters
    ----------
    body : Elements3D
        A single body in its own frame.
    law : 3D stress law
    position, velocity : array_like, shape (3,)
        Frame origin [m] and its velocity [m/s].
    orientation : scipy.spatial.transform.Rotation, optional
    angular_velocity : array_like, shape (3,)
        [rad/s], fixed frame.
    surface_height : float
        [m].
    cohesion : float
        [Pa].
    inertia : float
        ``lambda rho`` [kg/m^3].
    moment_point : array_like, shape (3,), optional
        Fixed-frame point [m]; default the frame origin.

    Returns
    -------
    force, moment : numpy.ndarray, shape (3,)
    """
    offsets, normals = body.centres, body.normals
    if orientation is not None:
        matrix = orientation.as_matrix()
        offsets, normals = offsets @ matrix.T, normals @ matrix.T
    position = np.asarray(position, dtype=float)
    velocities = point_velocities_3d(velocity, angular_velocity, offsets)
    centres = offsets + position
    stresses, _ = element_stresses_3d(
        normals, velocities, surface_height - centres[:, 2], law,
        closed=body.closed, cohesion=cohesion, inertia=inertia,
    )  # fmt: skip
    point = position if moment_point is None else np.asarray(moment_point, dtype=float)
    return resultants_3d(stresses, body.areas, centres, point)


def simulate_3d(
    body,
    law,
    motion,
    *,
    surface_height=0.0,
    inertia=False,
    moment_point=None,
    return_stresses=False,
):
    """Forces on a 3D body along a rigid motion.

    Parameters
    ----------
    body : Elements3D
        A single body in its own frame.
    law : Material, 3D law or 2D law
        A 2D law is used through the Treers et al. (2021) projection
        (:func:`terradyn.laws.as_law3d`).  A :class:`~terradyn.Material`
        also supplies cohesion, density and inertia coefficient.
    motion : Motion3D
    surface_height : float
        Height of the free surface [m].
    inertia : bool
        Add the dynamic-RFT inertial stress (needs the material's density
        and inertia coefficient).
    moment_point : array_like, shape (3,), optional
        Body-frame point the moment is taken about [m] (default the frame
        origin); it moves with the body.
    return_stresses : bool
        Keep per-element stresses, shape (k, n, 3).

    Returns
    -------
    ForceHistory3D

    Warns
    -----
    InertiaWarning
        Quasi-static run at a Froude number above :data:`INERTIAL_FROUDE`.

    Examples
    --------
    >>> import numpy as np, terradyn as td
    >>> from terradyn.laws import RFT3DLaw
    >>> pad = td.geometry3d.disk(diameter=0.1, n_around=32)
    >>> motion = td.kinematics3d.translation_3d(direction=[0, 0, -1], distances=[0.05],
    ...                                         speed=0.01)
    >>> h = td.simulate3d.simulate_3d(pad, RFT3DLaw(1e6), motion)
    >>> area = 16 * np.sin(2 * np.pi / 32) * 0.05**2         # bottom polygon [m^2]
    >>> round(float(h.force[0, 2] / (0.875760758e6 * area * 0.05)), 9)
    1.0
    """
    if not isinstance(body, Elements3D):
        raise TypeError(f"body: expected terradyn.geometry3d.Elements3D, got {type(body).__name__}")
    if body.batch_shape != ():
        raise ValueError(f"body: expected a single body, got a batch of shape {body.batch_shape}")
    if not isinstance(motion, Motion3D):
        raise TypeError(f"motion: expected terradyn.kinematics3d.Motion3D, got {type(motion)}")
    law3d, cohesion, inertial, gravity = medium_parameters(law, inertia=inertia)
    if not inertia:
        reach = np.linalg.norm(body.centres, axis=-1).max()
        speed = np.linalg.norm(motion.velocities, axis=-1) + reach * np.linalg.norm(
            motion.angular_velocities, axis=-1
        )
        _warn_froude(speed.max(), gravity, float(body.size()))
    point = np.zeros(3) if moment_point is None else np.asarray(moment_point, dtype=float)
    k, n = motion.steps, body.count
    force, moment = np.empty((k, 3)), np.empty((k, 3))
    area, lowest = np.empty(k), np.empty(k)
    leading = np.empty((k, n), dtype=bool)
    stresses_out = np.empty((k, n, 3)) if return_stresses else None
    matrices = motion.orientations.as_matrix()  # (k, 3, 3)
    rows = max(1, CHUNK_ELEMENTS // max(1, n))
    valid = body.areas > 0
    for first in range(0, k, rows):
        part = slice(first, min(k, first + rows))
        rotation = matrices[part]
        offsets = np.einsum("kij,nj->kni", rotation, body.centres)
        normals = np.einsum("kij,nj->kni", rotation, body.normals)
        centres = offsets + motion.positions[part, None, :]
        velocities = point_velocities_3d(
            motion.velocities[part], motion.angular_velocities[part], offsets
        )
        depths = surface_height - centres[..., 2]
        stresses, leading[part] = element_stresses_3d(
            normals, velocities, depths, law3d,
            closed=body.closed, cohesion=cohesion, inertia=inertial,
        )  # fmt: skip
        lever_point = np.einsum("kij,j->ki", rotation, point)
        force[part], moment[part] = resultants_3d(stresses, body.areas, offsets, lever_point)
        area[part] = np.sum(body.areas * (depths > 0), axis=-1)
        lowest[part] = np.min(np.where(valid, centres[..., 2], np.inf), axis=-1)
        if return_stresses:
            stresses_out[part] = stresses
    return ForceHistory3D(surface_height - lowest, force, moment, area, leading, stresses_out)
