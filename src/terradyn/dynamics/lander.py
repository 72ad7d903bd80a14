"""A free rigid lander on compliant legs (6 degrees of freedom), integrated until
it rests or tips over.

Model
-----
The body is rigid: ``mass`` [kg], ``inertia`` tensor about its centre of mass
in body axes [kg m^2]; its state is the centre of mass position and velocity
(world), the attitude (a unit quaternion, body -> world) and the angular
velocity (body axes).  Legs (:class:`~terradyn.dynamics.legs.CompliantLeg`,
3 or 4 for a lander, any number >= 1 here) are attached at body points
``attachments`` (relative to the centre of mass) along body-fixed unit
``axes`` with free ``lengths``; each pad is evaluated once per right-hand side
with the pre-built :class:`~terradyn.evaluator.Evaluator` (all legs sharing a
footpad in one ``evaluate_batch`` call) and the leg transmits the force of
the series rule of :mod:`terradyn.dynamics.legs` to the body at the pad
point (the soil moment about the ball joint is not transmitted; the joint
spring's is).  Newton-Euler's equations are integrated by
:func:`scipy.integrate.solve_ivp` (DOP853) together with each leg's spring
compression and crushed length and the energy taken by soil, dampers and
strokes.

Surface
-------
``surface`` is any surface value (:mod:`terradyn.surface`: ``depth`` and
``height_at``).  Each pad meets the medium level at the surface height
above its joint (the pad is on a ball joint and settles on the local
ground; its tilt across a slope is neglected for the soil force: the height
change across a 0.3 m pad on a 10 deg slope is 2.6 cm).

Events
------
* touchdown of each pad (its lowest point reaches the surface; recorded);
* stroke bottoming (a crushable stroke used up; recorded);
* tip-over (terminal): the centre of mass's vertical projection leaves the
  support polygon of the pads (it crosses its boundary) or the body's tilt
  exceeds ``tip_angle``;
* rest (terminal), the rest rule: under quasi-static RFT the medium is
  rigid-plastic (a pad whose load is below its yield force does not move:
  the evaluator's stress depends on the direction of motion only, and an
  element at rest carries 0, docs/threed.md "The rest rule"), so a lander
  is at rest when every point of the body moves slower than ``rest_speed``
  [m/s] and, with compliant legs, its acceleration is below
  ``rest_acceleration`` [m/s^2] (the legs' forces balance its weight).  A
  lander with a rigid leg is at rest the first time it stops (as
  :func:`~terradyn.dynamics.touchdown`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from terradyn import validity
from terradyn.checks import SolverError, positive
from terradyn.dynamics.lander_kernel import body_rates, leg_kinematics, support_margin, tilt_from
from terradyn.dynamics.legs import CompliantLeg
from terradyn.evaluator import Evaluator
from terradyn.geometry.plausibility import check_deceleration
from terradyn.gravity import at_gravity, surface_gravity
from terradyn.material import Material
from terradyn.medium import medium_parameters
from terradyn.surface import HeightField, PlaneSurface, as_surface, is_level, posed_corners

__all__ = ["Lander", "Landing", "land", "symmetric_lander"]

_SAMPLES = 200  # history samples
#: default tilt beyond which a lander has tipped over [rad] (45 deg)
TIP_ANGLE = math.radians(45.0)
_UP = np.array([0.0, 0.0, 1.0])


def _cross(a, b):
    """``a x b`` for (3,) or (n, 3) arrays (numpy.cross costs 20 us a call)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


@dataclass(frozen=True)
class Lander:
    """A rigid lander on legs.

    Parameters
    ----------
    mass : float
        [kg].
    inertia : array_like, shape (3, 3)
        Inertia tensor about the centre of mass, body axes [kg m^2]
        (symmetric positive definite).
    legs : sequence of CompliantLeg
    attachments : array_like, shape (n, 3)
        Attachment points relative to the centre of mass, body axes [m].
    axes : array_like, shape (n, 3)
        Directions from each attachment to its pad, body axes (normalised).
    lengths : array_like, shape (n,)
        Free length of each leg, attachment to ball joint [m].
    """

    mass: float
    inertia: np.ndarray
    legs: tuple
    attachments: np.ndarray
    axes: np.ndarray
    lengths: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "mass", positive(self.mass, "mass", unit="kg"))
        inertia = np.array(self.inertia, dtype=float)
        if inertia.shape != (3, 3) or not np.isfinite(inertia).all():
            raise ValueError(f"inertia: expected a finite 3 x 3 tensor [kg m^2], got {inertia}")
        if not np.allclose(inertia, inertia.T, rtol=1e-9, atol=0.0) or (
            np.linalg.eigvalsh(inertia).min() <= 0
        ):
            raise ValueError("inertia: expected a symmetric positive definite tensor [kg m^2]")
        legs = tuple(self.legs)
        if not legs or not all(isinstance(leg, CompliantLeg) for leg in legs):
            raise TypeError("legs: expected a non-empty sequence of CompliantLeg")
        n = len(legs)
        attachments = np.array(self.attachments, dtype=float)
        axes = np.array(self.axes, dtype=float)
        lengths = np.array(self.lengths, dtype=float).reshape(-1)
        for name, value, shape in (("attachments", attachments, (n, 3)),
                                   ("axes", axes, (n, 3)), ("lengths", lengths, (n,))):  # fmt: skip
            if value.shape != shape or not np.isfinite(value).all():
                raise ValueError(f"{name}: expected finite values of shape {shape}, got "
                                 f"{value.shape}")  # fmt: skip
        norms = np.linalg.norm(axes, axis=1)
        if (norms == 0).any():
            raise ValueError("axes: a leg axis of zero length")
        if (lengths <= 0).any():
            raise ValueError(f"lengths: expected positive leg lengths [m], got {lengths.tolist()}")
        for name, value in (("inertia", inertia), ("attachments", attachments),
                            ("axes", axes / norms[:, None]), ("lengths", lengths)):  # fmt: skip
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "legs", legs)

    @property
    def joints(self):
        """Ball-joint points of the unloaded legs relative to the centre of mass,
        body axes [m], shape (n, 3)."""
        return self.attachments + self.lengths[:, None] * self.axes

    def support_margin(self):
        """Distance [m] from the centre of mass's projection (along the body's
        vertical) to the edge of the polygon of the unloaded legs' joints;
        negative outside (for fewer than 3 legs: +inf)."""
        return _margin(self.joints[:, :2], np.zeros(2))


def _margin(points, centre):
    """Signed distance of ``centre`` (2,) inside the polygon of ``points`` (n, 2)
    taken in angular order about their mean; +inf for fewer than 3 points
    (:func:`~terradyn.dynamics.lander_kernel.support_margin`)."""
    return float(support_margin(np.ascontiguousarray(points, dtype=float), float(centre[0]),
                                float(centre[1])))  # fmt: skip


def symmetric_lander(*, legs=4, span, mass, footpad, leg=None, centre_height=None,
                     leg_length=None, splay=0.0, inertia=None):  # fmt: skip
    """A lander with ``legs`` equal legs evenly spaced on a circle.

    Parameters
    ----------
    legs : int
        Number of legs (3 or 4 for a lander; >= 1).
    span : float
        Diameter of the circle through the unloaded pads' joints [m].
    mass : float
        [kg].
    footpad : Elements
        The pad of every leg (used when ``leg`` is None).
    leg : CompliantLeg, optional
        The leg (its footpad is used); default a rigid leg with ``footpad``.
    centre_height : float, optional
        Height of the centre of mass above the joints [m]; default ``span / 4``.
    leg_length : float, optional
        Free length of each leg [m]; default ``centre_height``.
    splay : float
        Angle of each leg from the body's downward vertical, outward [rad].
    inertia : array_like, shape (3, 3), optional
        [kg m^2]; default that of a uniform solid cylinder of diameter
        ``span / 2`` and height ``2 centre_height``.

    Returns
    -------
    Lander
        Leg 0 on the body's +x axis, the others counter-clockwise.
    """
    count = int(legs)
    if count != legs or count < 1:
        raise ValueError(f"legs: expected a positive whole number, got {legs}")
    span = positive(span, "span", unit="m")
    mass = positive(mass, "mass", unit="kg")
    height = span / 4 if centre_height is None else positive(centre_height, "centre_height",
                                                             unit="m")  # fmt: skip
    length = height if leg_length is None else positive(leg_length, "leg_length", unit="m")
    if not 0 <= splay < np.pi / 2:
        raise ValueError(f"splay: expected an angle in [0, pi/2) [rad], got {splay}")
    leg = CompliantLeg(footpad) if leg is None else leg
    angles = 2 * np.pi * np.arange(count) / count
    radial = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(count)])
    axes = np.sin(splay) * radial + np.cos(splay) * np.array([0.0, 0.0, -1.0])
    joints = span / 2 * radial + np.array([0.0, 0.0, -height])
    attachments = joints - length * axes
    if inertia is None:
        radius, tall = span / 4, 2 * height
        side = mass * (3 * radius**2 + tall**2) / 12
        inertia = np.diag([side, side, mass * radius**2 / 2])
    return Lander(mass=mass, inertia=inertia, legs=(leg,) * count, attachments=attachments,
                  axes=axes, lengths=np.full(count, length))  # fmt: skip


@dataclass(frozen=True)
class Landing:
    """Result of :func:`land` (arrays read-only; ``n`` legs, ``k`` samples).

    Attributes
    ----------
    sinkages : numpy.ndarray, shape (n,)
        Final depth of each pad's lowest point below the surface [m]
        (negative: in the air).
    peak_sinkages : numpy.ndarray, shape (n,)
        Largest depth of each pad [m].
    peak_forces : numpy.ndarray, shape (n,)
        Largest magnitude of the ground force on each pad [N].
    strokes_used : numpy.ndarray, shape (n,)
        Crushed length of each stroke [m].
    compressions : numpy.ndarray, shape (n,)
        Final spring compression of each leg [m].
    touchdown_times : numpy.ndarray, shape (n,)
        First contact of each pad [s] (NaN: never).
    bottomed : numpy.ndarray, shape (n,)
        Whether each stroke was used up.
    final_attitude : numpy.ndarray, shape (3, 3)
        Rotation body -> world at the end.
    final_tilt : float
        Angle of the body's vertical axis from the world vertical [rad].
    tipped : bool
    tip_reason : str or None
        ``"support polygon"`` or ``"attitude"``.
    at_rest : bool
    time_to_rest : float
        [s] (NaN when the lander did not come to rest).
    end_time : float
        [s].
    peak_deceleration : float
        Largest upward acceleration of the body from the ground, ``sum F_z / m
        - g`` [m/s^2].
    energy : dict
        ``initial`` (kinetic + potential at t = 0, potential of gravity from
        the initial height), ``kinetic``, ``potential`` (gravity, springs,
        joint springs) at the end and the work into ``soil``, ``dampers``,
        ``strokes`` [J], and ``residual`` (initial minus all the others).
    gravity : float
        [m/s^2].
    times : numpy.ndarray, shape (k,)
    positions, velocities : numpy.ndarray, shape (k, 3)
        Centre of mass [m], [m/s].
    attitudes : numpy.ndarray, shape (k, 3, 3)
    angular_velocities : numpy.ndarray, shape (k, 3)
        Body axes [rad/s].
    leg_forces : numpy.ndarray, shape (k, n, 3)
        Ground force on each pad [N] (world).
    leg_axial_forces : numpy.ndarray, shape (k, n)
        Force in each leg, compression positive [N].
    leg_depths : numpy.ndarray, shape (k, n)
        Depth of each pad's lowest point [m].
    leg_strokes : numpy.ndarray, shape (k, n)
        Crushed length [m].
    pad_positions : numpy.ndarray, shape (k, n, 3)
        Ball joints [m].
    extra : dict
        On a heightfield: ``crater_depths`` (n,), the soil surface lowered
        under each pad's final joint [m] (initial minus final soil height,
        bilinear), and ``volume_change``, the bed's final minus initial
        node-sum volume [m^3] (0 to rounding).
    surface : HeightField or None
        On a heightfield: the final bed (a copy; the caller's is unchanged).
    """

    sinkages: np.ndarray
    peak_sinkages: np.ndarray
    peak_forces: np.ndarray
    strokes_used: np.ndarray
    compressions: np.ndarray
    touchdown_times: np.ndarray
    bottomed: np.ndarray
    final_attitude: np.ndarray
    final_tilt: float
    tipped: bool
    tip_reason: str | None
    at_rest: bool
    time_to_rest: float
    end_time: float
    peak_deceleration: float
    energy: dict
    gravity: float
    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    attitudes: np.ndarray
    angular_velocities: np.ndarray
    leg_forces: np.ndarray
    leg_axial_forces: np.ndarray
    leg_depths: np.ndarray
    leg_strokes: np.ndarray
    pad_positions: np.ndarray
    extra: dict = field(default_factory=dict)
    surface: object = None

    def __post_init__(self):
        for name in ("sinkages", "peak_sinkages", "peak_forces", "strokes_used", "compressions",
                     "touchdown_times", "bottomed", "final_attitude", "times", "positions",
                     "velocities", "attitudes", "angular_velocities", "leg_forces",
                     "leg_axial_forces", "leg_depths", "leg_strokes", "pad_positions"):  # fmt: skip
            value = np.array(getattr(self, name))
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    @property
    def tilts(self):
        """Tilt of the body's vertical axis along the history [rad], shape (k,)."""
        return np.arccos(np.clip(self.attitudes[:, 2, 2], -1.0, 1.0))

    def summary(self):
        """The scalar and per-leg results as a JSON-ready dict with unit-named keys."""

        def finite(values):
            return [None if not np.isfinite(v) else float(v) for v in np.ravel(values)]

        roll, pitch, yaw = _euler(self.final_attitude)
        return {
            "sinkage_m": finite(self.sinkages),
            "peak_sinkage_m": finite(self.peak_sinkages),
            "peak_force_N": finite(self.peak_forces),
            "stroke_used_m": finite(self.strokes_used),
            "compression_m": finite(self.compressions),
            "touchdown_time_s": finite(self.touchdown_times),
            "bottomed": [bool(b) for b in self.bottomed],
            "final_tilt_deg": float(np.degrees(self.final_tilt)),
            "final_attitude_deg": {
                "roll": float(np.degrees(roll)),
                "pitch": float(np.degrees(pitch)),
                "yaw": float(np.degrees(yaw)),
            },
            "tipped": bool(self.tipped),
            "tip_reason": self.tip_reason,
            "at_rest": bool(self.at_rest),
            "time_to_rest_s": None if not np.isfinite(self.time_to_rest) else self.time_to_rest,
            "end_time_s": self.end_time,
            "peak_deceleration_m_s2": self.peak_deceleration,
            "energy_J": {key: float(value) for key, value in self.energy.items()},
            "gravity_m_s2": self.gravity,
            **({} if "crater_depths" not in self.extra else {
                "crater_depth_m": finite(self.extra["crater_depths"]),
                "bed_volume_change_m3": float(self.extra["volume_change"]),
            }),
        }


def _euler(matrix):
    """Roll, pitch, yaw [rad] (x-y-z extrinsic) of a rotation matrix."""
    pitch = -np.arcsin(np.clip(matrix[2, 0], -1.0, 1.0))
    roll = np.arctan2(matrix[2, 1], matrix[2, 2])
    yaw = np.arctan2(matrix[1, 0], matrix[0, 0])
    return roll, pitch, yaw


def _matrix(quaternion):
    w, x, y, z = quaternion / np.sqrt(quaternion @ quaternion)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])  # fmt: skip


def _quaternion(matrix):
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(matrix).as_quat()
    return np.array([w, x, y, z])


def _attitude(attitude):
    if attitude is None:
        return np.eye(3)
    if hasattr(attitude, "as_matrix"):
        attitude = attitude.as_matrix()
    matrix = np.array(attitude, dtype=float)
    if matrix.shape != (3, 3) or not np.isfinite(matrix).all():
        raise ValueError(f"attitude: expected a 3 x 3 rotation matrix, got shape {matrix.shape}")
    if not np.allclose(matrix @ matrix.T, np.eye(3), atol=1e-9) or np.linalg.det(matrix) < 0:
        raise ValueError("attitude: expected a rotation matrix (orthonormal, det = +1)")
    return matrix


def _vector(value, name, unit):
    value = np.zeros(3) if value is None else np.array(value, dtype=float)
    if value.shape != (3,) or not np.isfinite(value).all():
        raise ValueError(f"{name}: expected three finite numbers {unit}, got {np.ravel(value)}")
    return value


class _Model:
    """The right-hand side and everything derived from a state (module notes).

    The leg kinematics and the leg and body dynamics are compiled
    (:mod:`terradyn.dynamics.lander_kernel`); between them the pads go to the
    evaluator in one call per footpad.  Every array a right-hand side
    writes is allocated here, once.
    """

    def __init__(self, lander, medium, *, gravity, surface, inertia, probe_speed):
        self.lander, self.gravity, self.surface = lander, gravity, surface
        legs = lander.legs
        n = self.n = len(legs)
        self.mass = float(lander.mass)
        self.inertia = np.ascontiguousarray(lander.inertia, dtype=float)
        self.inverse_inertia = np.linalg.inv(self.inertia)
        self.attachments = np.ascontiguousarray(lander.attachments, dtype=float)
        self.axes = np.ascontiguousarray(lander.axes, dtype=float)
        self.lengths = np.ascontiguousarray(lander.lengths, dtype=float)
        self.stiffness = np.array([math.inf if leg.rigid else leg.stiffness for leg in legs])
        self.damping = np.array([float(leg.damping) for leg in legs])
        self.crush_force = np.array(
            [math.inf if leg.crush_force is None else leg.crush_force for leg in legs]
        )
        self.stroke = np.array([float(leg.stroke) for leg in legs])
        self.rotational = float(sum(leg.rotational_stiffness for leg in legs))
        self.compliant = np.array([not leg.rigid for leg in legs])
        self.lowest = np.array([float(leg.footpad.lowest_height()) for leg in legs])
        groups = {}
        for index, leg in enumerate(legs):
            groups.setdefault(id(leg.footpad), (leg.footpad, []))[1].append(index)
        # a level surface: one evaluator per footpad with a surface height per pad;
        # otherwise the evaluator holds the surface and each pad lies on its local
        # normal (the ball joint), a constant orientation on a plane
        self.level = is_level(surface)
        self.constant_normal = self.level or isinstance(surface, PlaneSurface)
        normal = np.array([0.0, 0.0, 1.0]) if self.level else surface.normal(np.zeros((1, 2)))[0]
        self.normal = np.ascontiguousarray(normal, dtype=float)
        # a level surface has one height everywhere (one per pad is passed); the
        # evaluators of the other surfaces read the height above each element
        level_height = float(np.ravel(surface.height_at(np.zeros((1, 2))))[0])
        self.groups = []
        for pad, indices in groups.values():
            count = len(indices)
            evaluator = Evaluator(pad, medium, inertia=inertia,
                                  surface=None if self.level else surface)  # fmt: skip
            heights = np.full(count if self.level else 1,
                              level_height if self.level else evaluator.surface_height)  # fmt: skip
            self.groups.append((
                evaluator, np.array(indices),
                np.ascontiguousarray(np.broadcast_to(_lying(normal), (count, 3, 3))),
                np.zeros((count, 3)), heights, np.empty((count, 3)), np.empty((count, 3)),
            ))  # fmt: skip
        self.single = len(self.groups) == 1
        self.probe_speed = float(probe_speed)
        self.span = float(np.max(np.linalg.norm(lander.joints, axis=1)))
        self._matrix, self._omega = np.empty((3, 3)), np.empty(3)
        self._relative, self._pads = np.empty((n, 3)), np.empty((n, 3))
        self._axes, self._velocities = np.empty((n, 3)), np.empty((n, 3))
        self._probes, self._approaches, self._signs = np.empty((n, 3)), np.empty(n), np.empty(n)
        self._forces, self._grounds, self._axials = np.empty((n, 3)), np.empty((n, 3)), np.empty(n)

    def normals(self, horizontal):
        """Unit upward normals of the surface at horizontal points (m, 2)."""
        if isinstance(self.surface, HeightField):
            return _field_normals(self.surface, horizontal)
        return np.asarray(self.surface.normal(horizontal), dtype=float).reshape(-1, 3)

    def heights(self, pads):
        return np.asarray(self.surface.height_at(pads[:, :2]), dtype=float).reshape(-1)

    def kinematics(self, y):
        """:func:`~terradyn.dynamics.lander_kernel.leg_kinematics` of a state into
        the model's arrays (overwritten by the next call)."""
        leg_kinematics(
            y, self.lengths, self.axes, self.attachments, self.stiffness, self.damping,
            self.probe_speed, self._matrix, self._omega, self._relative, self._pads, self._axes,
            self._velocities, self._probes, self._approaches, self._signs,
        )  # fmt: skip

    def pads(self, y):
        """Pad joints (n, 3) [m] (a new array)."""
        self.kinematics(y)
        return self._pads.copy()

    def depths(self, y):
        pads = self.pads(y)
        return self.heights(pads) - (pads[:, 2] + self.lowest)

    def step(self, y, *, record=False):
        """The derivative of a state (a new array); with ``record`` also (ground
        forces (n, 3), axial forces (n,), pads (n, 3), attitude (3, 3))."""
        y = np.ascontiguousarray(y, dtype=float)
        self.kinematics(y)
        pads, probes, forces = self._pads, self._probes, self._forces
        if not self.constant_normal:  # a heightfield: each pad on its local normal
            lying = _lying_batch(self.normals(pads[:, :2]))
        if self.single:
            evaluator, _, orientations, still, heights, _, moments = self.groups[0]
            if not self.constant_normal:
                orientations = lying
            evaluator.evaluate_batch_unchecked(pads, orientations, probes, still, heights,
                                               forces, moments)  # fmt: skip
        else:
            for evaluator, indices, orientations, still, heights, part, moments in self.groups:
                if not self.constant_normal:
                    orientations = np.ascontiguousarray(lying[indices])
                evaluator.evaluate_batch_unchecked(
                    np.ascontiguousarray(pads[indices]), orientations,
                    np.ascontiguousarray(probes[indices]), still, heights, part, moments,
                )  # fmt: skip
                forces[indices] = part
        derivative = np.empty(16 + 2 * self.n)
        body_rates(
            y, forces, self._relative, self._axes, self._velocities, self._approaches,
            self._signs, self._matrix, self.stiffness, self.damping, self.crush_force,
            self.stroke, self.mass, self.gravity, self.inertia, self.inverse_inertia,
            self.rotational, self.normal, derivative, self._grounds, self._axials,
        )  # fmt: skip
        if not record:
            return derivative
        return (derivative, self._grounds.copy(), self._axials.copy(), pads.copy(),
                self._matrix.copy())  # fmt: skip

    def rhs(self, t, y):
        derivative = self.step(y)
        if not math.isfinite(derivative.sum()):  # solve_ivp would shrink its step for ever
            raise SolverError(f"land: the state became non-finite at t = {t:.6g} s")
        return derivative

    def energy(self, y):
        """Kinetic and potential energy of a state [J]."""
        omega_body = y[10:13]
        kinetic = 0.5 * self.mass * y[3:6] @ y[3:6] + 0.5 * omega_body @ self.inertia @ omega_body
        s = y[13:13 + self.n]
        stiffness = np.where(self.compliant, self.stiffness, 0.0)
        springs = 0.5 * float(np.sum(stiffness * s**2))
        matrix = _matrix(y[6:10])
        tilt, _ = _tilt(matrix[0, 2], matrix[1, 2], matrix[2, 2], self.normal)
        joints = 0.5 * self.rotational * tilt**2
        return kinetic, self.mass * self.gravity * y[2] + springs + joints


def _tilt(x, y, z, reference=(0.0, 0.0, 1.0)):
    """Angle [rad] of the body's vertical axis (world components x, y, z) from a
    unit ``reference`` direction (default the world vertical), and the unit
    axis about which a positive moment turns it back."""
    angle, ax, ay, az = tilt_from(float(x), float(y), float(z), float(reference[0]),
                                  float(reference[1]), float(reference[2]))  # fmt: skip
    return angle, (ax, ay, az)


def _lying(normal):
    """Rotation (3, 3) taking the pad's +z to the unit ``normal`` (the least rotation)."""
    return _lying_batch(np.asarray(normal, dtype=float)[None])[0]


def _lying_batch(normals):
    """:func:`_lying` for normals (m, 3)."""
    nx, ny, nz = normals[:, 0], normals[:, 1], normals[:, 2]
    k = 1.0 / (1.0 + nz)  # Rodrigues' formula for z -> n (nz > 0 on a surface)
    out = np.empty((len(normals), 3, 3))
    out[:, 0, 0], out[:, 0, 1], out[:, 0, 2] = 1 - k * nx * nx, -k * nx * ny, nx
    out[:, 1, 0], out[:, 1, 1], out[:, 1, 2] = -k * nx * ny, 1 - k * ny * ny, ny
    out[:, 2, 0], out[:, 2, 1], out[:, 2, 2] = -nx, -ny, nz
    return out


def _field_normals(field, horizontal):
    """:meth:`HeightField.normal` at points (m, 2) with one ``height_at`` call
    (the same central differences over half a spacing, the same numbers)."""
    hx, hy = 0.5 * field.spacing[0], 0.5 * field.spacing[1]
    m = len(horizontal)
    points = np.empty((4 * m, 2))
    points[:] = np.tile(horizontal, (4, 1))
    points[:m, 0] += hx
    points[m:2 * m, 0] -= hx
    points[2 * m:3 * m, 1] += hy
    points[3 * m:, 1] -= hy
    h = np.asarray(field.height_at(points), dtype=float)
    gx = (h[:m] - h[m:2 * m]) / (2 * hx)
    gy = (h[2 * m:3 * m] - h[3 * m:]) / (2 * hy)
    normal = np.empty((m, 3))
    normal[:, 0], normal[:, 1], normal[:, 2] = -gx, -gy, 1.0
    return normal / np.linalg.norm(normal, axis=-1, keepdims=True)


def land(lander, material, *, velocity, attitude=None, angular_velocity=None, position=None,
         clearance=0.0, gravity=None, surface=None, inertia=False, max_time=20.0,
         rest_speed=5e-3, rest_acceleration=None, tip_angle=TIP_ANGLE, rtol=1e-6,
         probe_speed=None, method="RK45", samples=_SAMPLES, step_history=True, step=None,
         deform=True):  # fmt: skip
    """Integrate a lander's landing until it rests, tips over or ``max_time``.

    Parameters
    ----------
    lander : Lander
    material : Material
        Carried to ``gravity`` (:func:`terradyn.gravity.at_gravity`).
    velocity : array_like, shape (3,)
        Centre of mass velocity at the start [m/s].
    attitude : array_like, shape (3, 3), optional
        Rotation body -> world at the start (or a ``scipy`` Rotation); default
        level.
    angular_velocity : array_like, shape (3,), optional
        Body axes [rad/s]; default 0.
    position : array_like, shape (2,), optional
        Horizontal position of the centre of mass [m]; default (0, 0).
    clearance : float
        Height of the lowest pad point above the surface at the start [m]
        (default 0: the first pad touches).
    gravity : str or float, optional
        Name or value [m/s^2]; default the material's.
    surface : surface value or float, optional
        Default the plane ``z = 0`` (module notes).
    inertia : bool
        Dynamic-RFT inertial term (evaluated at the rigid-leg pad speed).
    max_time : float
        [s].
    rest_speed : float
        The rest rule's speed [m/s] (module notes).
    rest_acceleration : float, optional
        [m/s^2]; default ``0.01 g``.
    tip_angle : float
        Tilt beyond which the lander has tipped over [rad].
    rtol : float
        Relative tolerance of the integrator.
    method : str
        The :func:`scipy.integrate.solve_ivp` method (an explicit one: the
        right-hand side is continuous but not smooth where a leg switches
        between held and yielding; RK45 takes fewest evaluations, DOP853
        with a small ``rtol`` reproduces :func:`touchdown` to 1e-9).
    samples : int
        History samples (evenly spaced, plus the integrator's steps); the peaks
        (``peak_forces``, ``peak_sinkages``, ``peak_deceleration``) are taken
        over them.
    step_history : bool
        Add the integrator's accepted steps to the history samples.
    probe_speed : float, optional
        Speed along the leg at which a held pad's yield force is probed
        [m/s] (only its direction matters under quasi-static RFT); default
        ``rest_speed``.
    step : float, optional
        Fixed step [s] of the heightfield mode (classical Runge-Kutta, RK4;
        docs/landing.md "Landing on a heightfield"); default 1e-3 s on a
        :class:`~terradyn.surface.HeightField`.  Given on another surface,
        the same fixed-step integrator is used there (``method`` and
        ``rtol`` are then unused).
    deform : bool
        On a heightfield, update the bed after each accepted step (the
        pads crater it and pile up berms); False keeps it rigid.

    Returns
    -------
    Landing

    Examples
    --------
    >>> import terradyn as td
    >>> pad = td.geometry.disk(diameter=0.4, n_around=16)
    >>> leg = td.dynamics.CompliantLeg(pad, stiffness=1e5, damping=6e3)
    >>> lander = td.dynamics.symmetric_lander(legs=4, span=3.0, mass=800.0, footpad=pad,
    ...                                       leg=leg)
    >>> result = td.dynamics.land(lander, td.materials.get("li2013-generic"),
    ...                           velocity=[0, 0, -1.0], gravity="moon")
    >>> result.at_rest, result.tipped, bool(abs(result.sinkages.std()) < 1e-9)
    (True, False, True)
    """
    if not isinstance(lander, Lander):
        raise TypeError(f"lander: expected terradyn.dynamics.Lander, got {type(lander).__name__}")
    if not isinstance(material, Material):
        raise TypeError(f"material: expected terradyn.Material, got {type(material).__name__}")
    velocity = _vector(velocity, "velocity", "[m/s]")
    omega_body = _vector(angular_velocity, "angular_velocity", "[rad/s]")
    matrix = _attitude(attitude)
    horizontal = np.zeros(2) if position is None else np.array(position, dtype=float)
    if horizontal.shape != (2,) or not np.isfinite(horizontal).all():
        raise ValueError(f"position: expected two finite numbers [m], got {horizontal}")
    clearance = positive(clearance, "clearance", unit="m", allow_zero=True)
    max_time = positive(max_time, "max_time", unit="s")
    rest_speed = positive(rest_speed, "rest_speed", unit="m/s")
    g = material.gravity if gravity is None else surface_gravity(gravity)
    rest_acceleration = 1e-2 * g if rest_acceleration is None else positive(
        rest_acceleration, "rest_acceleration", unit="m/s^2")  # fmt: skip
    tip_angle = positive(tip_angle, "tip_angle", unit="rad")
    probe_speed = rest_speed if probe_speed is None else positive(probe_speed, "probe_speed",
                                                                  unit="m/s")  # fmt: skip
    medium = at_gravity(material, g)
    medium_parameters(medium, inertia=inertia)
    heightfield = isinstance(surface, HeightField)
    if heightfield:
        surface = surface.copy()  # never the caller's bed
        initial_bed = surface.copy()
    surface = as_surface(surface)
    if step is not None or heightfield:
        step = 1e-3 if step is None else positive(step, "step", unit="s")
    model = _Model(lander, medium, gravity=g, surface=surface, inertia=inertia,
                   probe_speed=probe_speed)  # fmt: skip
    n = model.n
    # start: the lowest pad point `clearance` above the surface
    relative = lander.joints @ matrix.T
    pads = np.column_stack([horizontal + relative[:, :2], relative[:, 2]])
    lift = float(np.max(model.heights(pads) - (pads[:, 2] + model.lowest))) + clearance
    y0 = np.concatenate([[*horizontal, lift], velocity, _quaternion(matrix), omega_body,
                         np.zeros(2 * n + 3)])  # fmt: skip
    kinetic0, potential0 = model.energy(y0)
    all_compliant = bool(model.compliant.all())

    cache = {}

    def derived(t, y):
        """Attitude, world angular velocity, pads and depths of a state (the
        events share one computation per state)."""
        key = y.tobytes()
        if cache.get("key") != key:
            model.kinematics(y)
            matrix, omega, pads = model._matrix.copy(), model._omega.copy(), model._pads.copy()
            cache.update(key=key, matrix=matrix, omega=omega, pads=pads,
                         depths=model.heights(pads) - (pads[:, 2] + model.lowest))  # fmt: skip
        return cache

    events, names = [], []

    def contact(index):
        def event(t, y):
            return derived(t, y)["depths"][index]

        event.terminal, event.direction = False, 1.0
        return event

    for index in range(n):
        events.append(contact(index))
        names.append(("touchdown", index))

    def bottom(index):
        def event(t, y):
            return y[13 + n + index] - lander.legs[index].stroke

        event.terminal, event.direction = False, 1.0
        return event

    for index, leg in enumerate(lander.legs):
        if leg.crush_force is not None:
            events.append(bottom(index))
            names.append(("bottom", index))

    def tilt_event(t, y):
        matrix = derived(t, y)["matrix"]
        return _tilt(matrix[0, 2], matrix[1, 2], matrix[2, 2])[0] - tip_angle

    tilt_event.terminal, tilt_event.direction = True, 1.0
    events.append(tilt_event)
    names.append(("tip", "attitude"))

    if n >= 3:

        def polygon_event(t, y):
            return _margin(derived(t, y)["pads"][:, :2], y[:2])

        polygon_event.terminal, polygon_event.direction = True, -1.0
        events.append(polygon_event)
        names.append(("tip", "support polygon"))

    def rest_event(t, y):
        ox, oy, oz = derived(t, y)["omega"]
        speed = math.sqrt(y[3:6] @ y[3:6]) + math.sqrt(ox * ox + oy * oy + oz * oz) * model.span
        if not all_compliant or speed > rest_speed:  # max(speed, acceleration) > 1 anyway
            return speed / rest_speed - 1.0
        rate = model.step(y)
        acceleration = math.sqrt(rate[3:6] @ rate[3:6]) + math.sqrt(
            rate[10:13] @ rate[10:13]) * model.span  # fmt: skip
        return max(speed / rest_speed, acceleration / rest_acceleration) - 1.0

    rest_event.terminal, rest_event.direction = True, -1.0
    events.append(rest_event)
    names.append(("rest", None))

    if step is not None:
        bed = surface if heightfield and deform else None
        solution, history = _fixed_step(model, y0, step=step, max_time=max_time, events=events,
                                        bed=bed)  # fmt: skip
    else:
        solution = solve_ivp(model.rhs, (0.0, max_time), y0, method=method, events=events,
                             dense_output=True, rtol=rtol, atol=1e-10)  # fmt: skip
        history = None
    if solution.status == -1:
        raise SolverError(f"land: integration failed ({solution.message})")
    end = float(solution.t[-1])
    touchdown_times = np.full(n, np.nan)
    bottomed = np.zeros(n, dtype=bool)
    tipped, reason, at_rest = False, None, False
    for (kind, which), found in zip(names, solution.t_events, strict=True):
        if not len(found):
            continue
        if kind == "touchdown":
            touchdown_times[which] = found[0]
        elif kind == "bottom":
            bottomed[which] = True
        elif kind == "tip" and found[-1] >= end - 1e-12 and solution.status == 1:
            tipped, reason = True, which
        elif kind == "rest" and found[-1] >= end - 1e-12 and solution.status == 1:
            at_rest = True
    first = model.depths(y0)
    touchdown_times[first >= 0] = 0.0
    if history is not None:  # every accepted step, recorded on the bed of its time
        times, states, ground, axial, pads, attitudes, depths = history
    else:
        times = np.linspace(0.0, end, max(int(samples), 2))
        if step_history:
            times = np.union1d(times, solution.t)
        states = solution.sol(times).T
        states[-1] = solution.y[:, -1]
        k = len(times)
        ground = np.empty((k, n, 3))
        axial = np.empty((k, n))
        pads = np.empty((k, n, 3))
        attitudes = np.empty((k, 3, 3))
        for row, y in enumerate(states):
            _, ground[row], axial[row], pads[row], attitudes[row] = model.step(y, record=True)
        depths = model.heights(pads.reshape(-1, 3)).reshape(k, n) - (pads[:, :, 2]
                                                                     + model.lowest)  # fmt: skip
    extra = {}
    if heightfield:
        lowered = HeightField(initial_bed.heights - surface.heights, spacing=surface.spacing,
                              origin=surface.origin)  # fmt: skip
        extra = {"crater_depths": np.asarray(lowered.height_at(pads[-1][:, :2]), dtype=float),
                 "volume_change": surface.volume() - initial_bed.volume()}  # fmt: skip
    final = states[-1]
    kinetic, potential = model.energy(final)
    soil, damper, crush = final[13 + 2 * n:]
    initial = kinetic0 + potential0
    energy = {"initial": initial, "kinetic": kinetic, "potential": potential, "soil": soil,
              "dampers": damper, "strokes": crush,
              "residual": initial - kinetic - potential - soil - damper - crush}  # fmt: skip
    net_up = ground[:, :, 2].sum(axis=1) / lander.mass - g
    peak_deceleration = float(net_up.max())
    check_deceleration(peak_deceleration, stacklevel=2)
    speed = float(np.linalg.norm(velocity))
    validity.check(material, speed=speed, depth=float(np.max(depths[-1])))
    strokes = np.minimum(states[:, 13 + n:13 + 2 * n], np.array(model.stroke))
    return Landing(
        sinkages=depths[-1],
        peak_sinkages=depths.max(axis=0),
        peak_forces=np.linalg.norm(ground, axis=2).max(axis=0),
        strokes_used=strokes[-1],
        compressions=final[13:13 + n],
        touchdown_times=touchdown_times,
        bottomed=bottomed,
        final_attitude=attitudes[-1],
        final_tilt=_tilt(*attitudes[-1][:, 2])[0],
        tipped=tipped,
        tip_reason=reason,
        at_rest=at_rest,
        time_to_rest=end if at_rest else float("nan"),
        end_time=end,
        peak_deceleration=peak_deceleration,
        energy=energy,
        gravity=g,
        times=times,
        positions=states[:, :3],
        velocities=states[:, 3:6],
        attitudes=attitudes,
        angular_velocities=states[:, 10:13],
        leg_forces=ground,
        leg_axial_forces=axial,
        leg_depths=depths,
        leg_strokes=strokes,
        pad_positions=pads,
        extra=extra,
        surface=surface if heightfield else None,
    )


class _Solution:
    """What :func:`land` reads of a ``solve_ivp`` result, from the fixed-step loop."""

    def __init__(self, times, states, t_events, status):
        self.t, self.y, self.t_events, self.status = times, states.T, t_events, status
        self.message = ""


def _fixed_step(model, y0, *, step, max_time, events, bed):
    """Classical Runge-Kutta (RK4) with a fixed ``step`` [s], the events checked
    between steps (docs/landing.md "Landing on a heightfield").

    An event whose function changes sign across a step in its direction (from
    < 0 to >= 0 for ``direction`` +1, from > 0 to <= 0 for -1) is located by
    linear interpolation of its values at the two ends; a terminal one ends
    the landing with a last RK4 step of that length from the step's start.
    With ``bed`` (a HeightField), :meth:`~terradyn.surface.HeightField.update`
    is called once after every accepted step with all the pads at that
    state, so every stage of a step sees the same bed.

    Returns
    -------
    (_Solution, history)
        ``history``: times (k,), states (k, m), ground forces (k, n, 3),
        axial forces (k, n), pads (k, n, 3), attitudes (k, 3, 3), depths
        (k, n), each row recorded on the bed as it was at that time.
    """
    lander, n = model.lander, model.n
    footpads = [leg.footpad for leg in lander.legs]
    reach = np.array([float(np.max(np.linalg.norm(pad.corners.reshape(-1, 3), axis=1)))
                      if getattr(pad, "corners", None) is not None else np.inf
                      for pad in footpads])  # fmt: skip

    def update(y):
        pads = model.pads(y)
        if (not bed.occupied.any()
                and np.all(pads[:, 2] - reach > bed.heights.max() + bed.release_gap)):
            return  # no pad can reach the soil: update() would change nothing
        lying = _lying_batch(model.normals(pads[:, :2]))
        bed.update(*(posed_corners(footpads[i], pads[i], lying[i]) for i in range(n)))

    def derivative(y, record=False):
        result = model.step(y, record=record)
        rate = result[0] if record else result
        if not math.isfinite(rate.sum()):
            raise SolverError(f"land: the state became non-finite at t = {t:.6g} s")
        return result

    def rk4(y, h, k1):
        k2 = derivative(y + 0.5 * h * k1)
        k3 = derivative(y + 0.5 * h * k2)
        k4 = derivative(y + h * k3)
        return y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

    def values(t, y):
        return np.array([event(t, y) for event in events])

    direction = np.array([event.direction for event in events])
    terminal = np.array([bool(event.terminal) for event in events])
    t, y = 0.0, np.array(y0, dtype=float)
    g = values(t, y)
    found = [[] for _ in events]
    times, states, records = [t], [y], []
    status = 0
    count = max(math.ceil(max_time / step - 1e-9), 1)
    for index in range(count):
        h = min(step, max_time - t) if index < count - 1 else max_time - t
        first = derivative(y, record=True)
        records.append((*first[1:], model.heights(first[3]) - (first[3][:, 2] + model.lowest)))
        k1 = first[0]
        following = rk4(y, h, k1)
        g1 = values(t + h, following)
        up = (g < 0.0) & (g1 >= 0.0)
        down = (g > 0.0) & (g1 <= 0.0)
        crossed = np.where(direction > 0, up, np.where(direction < 0, down, up | down))
        fraction = np.where(crossed, g / np.where(g == g1, 1.0, g - g1), np.inf)
        stops = np.where(crossed & terminal, fraction, np.inf)
        if np.isfinite(stops).any():
            which = int(np.argmin(stops))
            cut = float(stops[which])
            for e in np.nonzero(crossed & (fraction <= cut))[0]:
                found[e].append(t + float(fraction[e]) * h)
            following = rk4(y, cut * h, k1) if cut > 0.0 else y
            t += cut * h
            status = 1
        else:
            for e in np.nonzero(crossed)[0]:
                found[e].append(t + float(fraction[e]) * h)
            t += h
        y = following
        g = g1
        if bed is not None:
            update(y)
        times.append(t)
        states.append(y)
        if status == 1:
            break
    last = derivative(y, record=True)
    records.append((*last[1:], model.heights(last[3]) - (last[3][:, 2] + model.lowest)))
    columns = zip(*records, strict=True)
    ground, axial, pads, attitudes, depths = (np.array(column) for column in columns)
    times, states = np.array(times), np.array(states)
    solution = _Solution(times, states, [np.array(f) for f in found], status)
    return solution, (times, states, ground, axial, pads, attitudes, depths)
