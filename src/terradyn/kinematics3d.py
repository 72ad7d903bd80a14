"""Rigid motions of 3D bodies.

A body's frame is placed at ``position`` and turned by ``orientation`` (a
:class:`scipy.spatial.transform.Rotation` taking body-frame vectors to the
fixed frame).  The velocity of a body point at ``r`` from the frame origin
(fixed-frame components) is ``v + omega x r``, with the angular velocity
``omega`` in the fixed frame [rad/s].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = ["Motion3D", "point_velocities_3d", "translation_3d"]


def _steps_array(value, name, k, width):
    shape = (k, width) if width else (k,)
    try:
        array = np.broadcast_to(np.asarray(value, dtype=float), shape).copy()
    except ValueError:
        raise ValueError(f"{name}: expected shape {shape}, got {np.shape(value)}") from None
    if not np.isfinite(array).all():
        bad = np.flatnonzero(~np.isfinite(array).reshape(k, -1).all(axis=1))[:10]
        raise ValueError(f"{name}: non-finite values at steps {bad.tolist()}")
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class Motion3D:
    """Positions, orientations and velocities of a body frame per step.

    Parameters
    ----------
    positions : numpy.ndarray, shape (k, 3)
        Frame origin [m].
    orientations : scipy.spatial.transform.Rotation
        ``k`` rotations (or one, used at every step).
    velocities : numpy.ndarray, shape (k, 3)
        Velocity of the frame origin [m/s].
    angular_velocities : numpy.ndarray, shape (k, 3)
        In the fixed frame [rad/s].
    times : numpy.ndarray, shape (k,), optional
        [s].
    """

    positions: np.ndarray
    orientations: Rotation
    velocities: np.ndarray
    angular_velocities: np.ndarray
    times: np.ndarray | None = None

    def __post_init__(self):
        positions = np.asarray(self.positions, dtype=float)
        if positions.ndim != 2 or positions.shape[1] != 3:
            raise ValueError(f"positions: expected shape (k, 3) [m], got {positions.shape}")
        k = len(positions)
        object.__setattr__(self, "positions", _steps_array(positions, "positions", k, 3))
        if not isinstance(self.orientations, Rotation):
            raise TypeError(
                "orientations: expected a scipy.spatial.transform.Rotation, "
                f"got {type(self.orientations).__name__}"
            )
        orientations = self.orientations
        if orientations.single or len(orientations) == 1:
            quaternion = orientations.as_quat().reshape(-1, 4)
            orientations = Rotation.from_quat(np.tile(quaternion, (k, 1)))
        if len(orientations) != k:
            raise ValueError(f"orientations: expected {k} rotations, got {len(orientations)}")
        object.__setattr__(self, "orientations", orientations)
        object.__setattr__(self, "velocities", _steps_array(self.velocities, "velocities", k, 3))
        object.__setattr__(
            self,
            "angular_velocities",
            _steps_array(self.angular_velocities, "angular_velocities", k, 3),
        )
        if self.times is not None:
            object.__setattr__(self, "times", _steps_array(self.times, "times", k, 0))

    @property
    def steps(self):
        """Number of steps."""
        return len(self.positions)

    def rotated(self, rotation):
        """The same motion seen after turning the fixed frame by ``rotation``
        (positions, orientations and velocities all turned)."""
        return Motion3D(
            rotation.apply(np.array(self.positions)),
            rotation * self.orientations,
            rotation.apply(np.array(self.velocities)),
            rotation.apply(np.array(self.angular_velocities)),
            self.times,
        )


def translation_3d(*, direction, distances, start=(0.0, 0.0, 0.0), orientation=None, speed=1.0):
    """A straight-line motion at constant orientation.

    Parameters
    ----------
    direction : array_like, shape (3,)
        Direction of motion, any non-zero length.
    distances : array_like, shape (k,)
        Distance travelled from ``start`` at each step [m].
    start : array_like, shape (3,)
        Initial frame position [m].
    orientation : scipy.spatial.transform.Rotation, optional
        Fixed orientation (default identity).
    speed : float
        [m/s].

    Returns
    -------
    Motion3D

    Examples
    --------
    >>> m = translation_3d(direction=[0, 0, -2], distances=[0.0, 0.1])
    >>> m.positions.tolist()
    [[0.0, 0.0, 0.0], [0.0, 0.0, -0.1]]
    """
    direction = np.asarray(direction, dtype=float)
    norm = float(np.linalg.norm(direction)) if direction.shape == (3,) else 0.0
    if not np.isfinite(norm) or norm == 0:
        raise ValueError(f"direction: expected a non-zero finite (dx, dy, dz), got {direction!r}")
    speed = float(speed)
    if not np.isfinite(speed) or speed <= 0:
        raise ValueError(f"speed: expected a positive finite speed [m/s], got {speed}")
    unit = direction / norm
    distances = np.asarray(distances, dtype=float).reshape(-1)
    positions = np.asarray(start, dtype=float) + distances[:, None] * unit
    orientation = Rotation.identity() if orientation is None else orientation
    return Motion3D(positions, orientation, unit * speed, np.zeros(3), times=distances / speed)


def point_velocities_3d(velocity, angular_velocity, offsets):
    """Velocities ``v + omega x r`` of body points [m/s].

    Parameters
    ----------
    velocity : array_like, shape (..., 3)
    angular_velocity : array_like, shape (..., 3)
        [rad/s].
    offsets : array_like, shape (..., n, 3)
        Points relative to the frame origin, fixed-frame components [m].

    Returns
    -------
    numpy.ndarray, shape (..., n, 3)
    """
    omega = np.asarray(angular_velocity, dtype=float)[..., None, :]
    return np.asarray(velocity, dtype=float)[..., None, :] + np.cross(omega, offsets)
