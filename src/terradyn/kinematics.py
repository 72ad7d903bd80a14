"""Rigid motions of 2D bodies in the x-z plane.

A body's frame is placed at ``position`` and turned counter-clockwise by
``angle`` (see :mod:`terradyn.conventions`).  The velocity of a body point at
``r`` from the frame origin (in the fixed frame) is ``v + omega x r`` =
``v + omega * (-r_z, r_x)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "Motion",
    "direction_from_intrusion_angle",
    "point_velocities",
    "translation",
    "unit_direction",
]


def direction_from_intrusion_angle(intrusion_angle):
    """Unit direction ``(cos gamma, -sin gamma)`` of a motion along +x.

    Examples
    --------
    >>> direction_from_intrusion_angle(np.pi / 2).round(12).tolist()
    [0.0, -1.0]
    """
    gamma = float(intrusion_angle)
    if not np.isfinite(gamma) or abs(gamma) > np.pi / 2 + 1e-12:
        raise ValueError(
            f"gamma: expected an intrusion angle in [-pi/2, pi/2] rad ([-90, 90] deg), got {gamma}"
        )
    direction = np.array([np.cos(gamma), -np.sin(gamma)])
    direction[np.abs(direction) < 1e-15] = 0.0
    return direction


def unit_direction(direction):
    """A direction (dx, dz) scaled to unit length.

    Raises
    ------
    ValueError
        If it is not two finite numbers, or is zero.
    """
    direction = np.asarray(direction, dtype=float)
    norm = float(np.hypot(*direction)) if direction.shape == (2,) else 0.0
    if not np.isfinite(norm) or norm == 0:
        raise ValueError(
            f"direction: expected a non-zero finite (dx, dz), got {direction.tolist()}"
        )
    return direction / norm


@dataclass(frozen=True)
class Motion:
    """Positions, orientations and velocities of a body frame per step.

    Parameters
    ----------
    positions : numpy.ndarray, shape (k, 2)
        Frame origin (x, z) [m].
    angles : numpy.ndarray, shape (k,)
        Counter-clockwise orientation [rad].
    velocities : numpy.ndarray, shape (k, 2)
        Velocity of the frame origin [m/s].
    angular_velocities : numpy.ndarray, shape (k,)
        Counter-clockwise angular velocity [rad/s].
    times : numpy.ndarray, shape (k,), optional
        [s]; NaN where the motion is quasi-static and untimed.
    """

    positions: np.ndarray
    angles: np.ndarray
    velocities: np.ndarray
    angular_velocities: np.ndarray
    times: np.ndarray | None = None

    def __post_init__(self):
        positions = np.array(self.positions, dtype=float)
        if positions.ndim != 2 or positions.shape[1] != 2:
            raise ValueError(f"positions: expected shape (k, 2), got {positions.shape}")
        k = len(positions)
        fields = {
            "positions": positions,
            "angles": np.broadcast_to(np.asarray(self.angles, dtype=float), (k,)).copy(),
            "velocities": np.broadcast_to(np.asarray(self.velocities, float), (k, 2)).copy(),
            "angular_velocities": np.broadcast_to(
                np.asarray(self.angular_velocities, dtype=float), (k,)
            ).copy(),
        }
        if self.times is not None:
            fields["times"] = np.broadcast_to(np.asarray(self.times, float), (k,)).copy()
        for name, value in fields.items():
            if not np.isfinite(value).all():
                steps = np.flatnonzero(~np.isfinite(value).reshape(k, -1).all(1))[:10]
                raise ValueError(f"{name}: non-finite values at steps {steps.tolist()}")
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    @property
    def steps(self):
        """Number of steps."""
        return len(self.positions)


def translation(*, direction, distances, start=(0.0, 0.0), angle=0.0, speed=1.0):
    """A straight-line motion at constant orientation.

    Parameters
    ----------
    direction : array_like, shape (2,)
        Direction of motion (x, z), any non-zero length.
    distances : array_like, shape (k,)
        Distances travelled from ``start`` at each step [m].
    start : array_like, shape (2,)
        Initial frame position [m].
    angle : float
        Fixed orientation [rad].
    speed : float
        Speed [m/s] (only scales velocities and times).
    """
    unit = unit_direction(direction)
    distances = np.asarray(distances, dtype=float)
    positions = np.asarray(start, dtype=float) + distances[:, None] * unit
    return Motion(positions, angle, unit * speed, 0.0, times=distances / speed)


def point_velocities(velocity, angular_velocity, offsets):
    """Velocities of body points ``v + omega x r`` [m/s].

    Parameters
    ----------
    velocity : array_like, shape (..., 2)
    angular_velocity : array_like, shape (...)
    offsets : array_like, shape (..., n, 2)
        Points relative to the frame origin, in the fixed frame [m].
    """
    offsets = np.asarray(offsets, dtype=float)
    omega = np.asarray(angular_velocity, dtype=float)[..., None, None]
    spin = np.stack([-offsets[..., 1], offsets[..., 0]], axis=-1) * omega
    return np.asarray(velocity, dtype=float)[..., None, :] + spin
