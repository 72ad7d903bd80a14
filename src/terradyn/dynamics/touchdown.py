"""Touchdown of a lander leg on granular ground, integrated until it stops.

Model
-----
The leg carries its share ``m`` of the lander's mass on a rigid footpad (any
3D :class:`~terradyn.geometry.Elements`) that keeps its orientation.  At
``t = 0`` the pad's lowest point touches the free surface (wherever the
origin of the pad's frame is; ``start=`` sets another start) and the leg
moves at ``velocity``.  Newton's law ``m a = F(x, v) - m g z`` with the RFT force
``F`` of the core's element rules, evaluated by one
:class:`terradyn.evaluator.Evaluator` built per touchdown (quasi-static, plus
the dynamic-RFT inertial term when asked) is integrated with
:func:`scipy.integrate.solve_ivp` (DOP853).  The run ends when the leg stops
sinking: the event ``v_z = -STOP_TOLERANCE |v|`` (crossing upward), which is
``v_z = 0`` to within twice the leading-face tolerance of
:mod:`terradyn.conventions`.  A pad still sliding sideways comes to rest
vertically at ``v_z = -WALL_TOLERANCE |v|`` (2e-6, the 3D leading-face
tolerance), where its bottom stops leading; the event fires just before, at
``-4e-6 |v|`` (without the band the integrator
would chatter on the leading threshold for ever).  Under quasi-static RFT the
force depends on the direction of motion only, so this stop is exact and the
medium then holds the pad (its resistance at the stop depth exceeds ``m g``).

Crushable stroke
----------------
Optionally the leg holds a crushable element of length ``stroke`` that
yields at ``crush_force``.  The pad is treated as massless: while the soil
force is below ``crush_force`` leg and pad move together; when it reaches
it, the pad is held at that depth and the mass decelerates at
``crush_force / m - g`` while the stroke shortens, until the mass stops or
the stroke is used up (then leg and pad move together again).  This
force-limiter model is for vertical touchdown (the velocity must be
vertical) and neglects the pad's further sinking while the stroke crushes.

Gravity
-------
The material is carried to the touchdown gravity with
:func:`terradyn.gravity.at_gravity` (frictional part times ``g /
g_measured``, cohesion unchanged).  A quasi-static run at a Froude number
``|v0|^2 / (g L)`` above 1.5 warns (:class:`~terradyn.medium.InertiaWarning`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from terradyn import validity
from terradyn.checks import SolverError, positive
from terradyn.conventions import WALL_TOLERANCE
from terradyn.dynamics.legs import check_footpad, check_stroke
from terradyn.evaluator import Evaluator
from terradyn.geometry.elements import Elements
from terradyn.geometry.placement import placement
from terradyn.geometry.plausibility import check_body_size, check_deceleration
from terradyn.gravity import at_gravity, surface_gravity
from terradyn.material import Material
from terradyn.medium import froude_number, medium_parameters, warn_froude
from terradyn.surface import as_surface

__all__ = ["LanderLeg", "Touchdown", "touchdown"]

_SAMPLES = 400  # history samples per integrated phase


@dataclass(frozen=True)
class LanderLeg:
    """One leg of a lander.

    Parameters
    ----------
    mass : float
        The leg's share of the lander's mass [kg].
    footpad : Elements
        The pad in its own frame (a single body).
    crush_force : float or None
        Force at which the crushable stroke yields [N]; None for a rigid leg.
    stroke : float
        Length of the crushable stroke [m].
    """

    mass: float
    footpad: Elements
    crush_force: float | None = None
    stroke: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "mass", positive(self.mass, "mass", unit="kg"))
        check_footpad(self.footpad)
        check_stroke(self)


@dataclass(frozen=True)
class Touchdown:
    """Result of :func:`touchdown`.

    Attributes
    ----------
    sinkage : float
        Final depth of the pad's lowest point [m].
    peak_force : float
        Largest magnitude of the force of the ground on the leg [N] (over
        the history samples, which include the stop).
    peak_deceleration : float
        Largest net upward acceleration of the leg mass ``F_z / m - g``
        [m/s^2].
    stop_time : float
        Time at which the leg stopped sinking [s].
    stopped : bool
        False when ``max_time`` was reached first.
    stroke_used : float
        Crushed length of the stroke [m].
    final_velocity : numpy.ndarray, shape (3,)
        Velocity at the stop [m/s] (horizontal sliding may remain).
    froude : float
        ``|v0|^2 / (g L)`` with ``L`` the pad size [-].
    gravity : float
        [m/s^2].
    inertia : bool
        Whether the inertial term was on.
    times : numpy.ndarray, shape (k,)
        [s].
    positions, velocities : numpy.ndarray, shape (k, 3)
        Pad frame origin [m] and leg velocity [m/s].
    depths : numpy.ndarray, shape (k,)
        Depth of the pad's lowest centroid [m].
    forces : numpy.ndarray, shape (k, 3)
        Force of the ground on the leg [N] (the crush force while crushing).
    sinkage_interval : tuple of float or None
        With ``uncertainty=N``: the 5 and 95 % quantiles of the sinkage over
        the member runs [m]; else None.
    sinkage_median : float or None
        Their median [m].
    """

    sinkage: float
    peak_force: float
    peak_deceleration: float
    stop_time: float
    stopped: bool
    stroke_used: float
    final_velocity: np.ndarray
    froude: float
    gravity: float
    inertia: bool
    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    depths: np.ndarray
    forces: np.ndarray
    sinkage_interval: tuple | None = None
    sinkage_median: float | None = None

    def __post_init__(self):
        for name in ("final_velocity", "times", "positions", "velocities", "depths", "forces"):
            value = np.array(getattr(self, name), dtype=float)
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    def to_pandas(self):
        """The history as a :class:`pandas.DataFrame`, one row per sample.

        Notes
        -----
        Its columns:

        time_s
            [s].
        x_m, y_m, z_m
            Pad frame origin [m].
        vx_m_per_s, vy_m_per_s, vz_m_per_s
            Leg velocity [m/s].
        depth_m
            Depth of the pad's lowest centroid [m].
        fx_N, fy_N, fz_N
            Force of the ground on the leg [N].

        ``DataFrame.attrs`` holds :meth:`summary`.
        """
        import pandas

        columns = {"time_s": self.times}
        for k, axis in enumerate("xyz"):
            columns[f"{axis}_m"] = self.positions[:, k]
        for k, axis in enumerate("xyz"):
            columns[f"v{axis}_m_per_s"] = self.velocities[:, k]
        columns["depth_m"] = self.depths
        for k, axis in enumerate("xyz"):
            columns[f"f{axis}_N"] = self.forces[:, k]
        frame = pandas.DataFrame(columns)
        frame.attrs.update(self.summary())
        return frame

    def summary(self):
        """The scalar results as a JSON-ready dict with unit-named keys."""
        bands = {}
        if self.sinkage_interval is not None:
            bands = {"sinkage_m_interval": [float(v) for v in self.sinkage_interval],
                     "sinkage_m_median": float(self.sinkage_median)}  # fmt: skip
        return {
            "sinkage_m": self.sinkage,
            **bands,
            "peak_force_N": self.peak_force,
            "peak_deceleration_m_s2": self.peak_deceleration,
            "stop_time_s": self.stop_time,
            "stopped": self.stopped,
            "stroke_used_m": self.stroke_used,
            "final_velocity_m_s": self.final_velocity.tolist(),
            "froude": self.froude,
            "gravity_m_s2": self.gravity,
            "inertia": self.inertia,
        }


class _Ground:
    """RFT force on the pad, for one state or many: one
    :class:`~terradyn.evaluator.Evaluator` built per touchdown (the pad keeps
    its orientation and does not spin).

    Horizontal velocity components below ``noise_floor`` [m/s] are rounding
    noise (a pad pushed straight down picks up ~1e-18 m/s sideways from
    1e-17 rounding in the law); they are set to zero, so that the direction
    of a leg coming to rest is not decided by noise.  The vertical component
    is kept: it changes sign at the stop event.
    """

    def __init__(self, pad, medium, *, surface, inertia, noise_floor):
        self.evaluator = Evaluator(pad, medium, surface=surface, inertia=inertia)
        self.noise_floor = noise_floor
        self._identity, self._still = np.eye(3), np.zeros(3)

    def clean(self, velocities):
        velocities = np.array(np.atleast_2d(velocities), dtype=float)
        horizontal = velocities[:, :2]
        velocities[:, :2] = np.where(np.abs(horizontal) > self.noise_floor, horizontal, 0.0)
        return velocities

    def history_forces(self, positions, velocities):
        """Forces along a history; a sample at rest takes the direction of
        the last moving sample (the limit of the force as the leg stops)."""
        velocities = self.clean(velocities)
        speed = np.linalg.norm(velocities, axis=1)
        moving = speed > self.noise_floor
        last = np.maximum.accumulate(np.where(moving, np.arange(len(speed)), 0))
        previous = velocities[last] / np.where(speed[last] > 0, speed[last], 1.0)[:, None]
        velocities = np.where(moving[:, None], velocities, previous * self.noise_floor)
        return self.forces(positions, velocities)

    def force(self, position, velocity):
        """The force at one state (3,) [N]: the integrator's right-hand side."""
        velocity = np.array(velocity, dtype=float)
        horizontal = velocity[:2]
        velocity[:2] = np.where(np.abs(horizontal) > self.noise_floor, horizontal, 0.0)
        return self.evaluator.evaluate(position, self._identity, velocity, self._still)[0]

    def forces(self, positions, velocities):
        positions = np.atleast_2d(positions)
        count = len(positions)
        velocities = np.broadcast_to(self.clean(velocities), positions.shape)
        return self.evaluator.evaluate_batch(
            positions, np.broadcast_to(self._identity, (count, 3, 3)), velocities,
            np.zeros((count, 3)),
        )[0]  # fmt: skip


#: the leg has stopped sinking when ``v_z >= -STOP_TOLERANCE |v|`` [-]: twice the
#: 3D leading-face tolerance of :mod:`terradyn.conventions`
STOP_TOLERANCE = 2.0 * WALL_TOLERANCE


def _integrate(ground, mass, gravity, state, t0, max_time, crush_force, rtol):
    """Leg and pad together until stop, crush onset or max_time."""

    def rhs(t, y):
        force = ground.force(y[:3], y[3:])
        return np.concatenate([y[3:], force / mass - np.array([0.0, 0.0, gravity])])

    def stop(t, y):
        # sinking has stopped once the downward speed is within twice the leading-face
        # tolerance of the speed (a pad still sliding sideways settles at once that
        # tolerance, where its bottom stops leading, and would chatter there for ever)
        return y[5] + STOP_TOLERANCE * np.sqrt(y[3] ** 2 + y[4] ** 2 + y[5] ** 2)

    stop.terminal, stop.direction = True, 1.0
    events = [stop]
    if crush_force is not None:

        def crush(t, y):
            return ground.force(y[:3], y[3:])[2] - crush_force

        crush.terminal, crush.direction = True, 1.0
        events.append(crush)
    solution = solve_ivp(
        rhs, (t0, t0 + max_time), state, method="DOP853", events=events,
        dense_output=True, rtol=rtol, atol=1e-12,
    )  # fmt: skip
    if solution.status == -1:
        raise SolverError(f"touchdown: integration failed ({solution.message})")
    end = solution.t[-1]
    times = np.union1d(np.linspace(t0, end, _SAMPLES), solution.t)
    states = solution.sol(times).T
    states[-1] = solution.y[:, -1]
    which = None
    for index, found in enumerate(solution.t_events):
        if len(found):
            which = ("stop", "crush")[index]
    return times, states, which


def touchdown(
    leg,
    material,
    *,
    velocity,
    gravity=None,
    inertia=False,
    surface=None,
    start=None,
    max_time=100.0,
    rtol=1e-10,
    uncertainty=None,
    seed=0,
):
    """Integrate a lander leg's touchdown until it stops sinking.

    Parameters
    ----------
    leg : LanderLeg
    material : Material
        Its law (2D laws through the Treers projection), cohesion, density
        and inertia coefficient; carried to ``gravity``.
    velocity : array_like, shape (3,)
        Velocity at touchdown [m/s]; ``v_z <= 0``.
    gravity : str or float, optional
        Name (``"moon"``, ...) or value [m/s^2]; default the material's.
    inertia : bool
        Add the dynamic-RFT inertial stress.
    surface : FlatSurface or float, optional
        The free surface (:mod:`terradyn.surface`) or its height [m]
        (default the plane ``z = 0``).
    start : array_like, shape (3,), optional
        Position of the pad's frame origin at ``t = 0`` [m].  Default: the
        pad's lowest point on the surface
        (:func:`terradyn.geometry.placement`), whatever the origin of its
        frame (a mesh keeps its file's coordinates).  A pad started above the
        surface falls freely until it touches.
    max_time : float
        Give up after this long [s] (``stopped`` is then False).
    rtol : float
        Relative tolerance of the integrator.
    uncertainty : int, optional
        Also land on ``uncertainty`` laws drawn from the material's ensemble
        (:meth:`terradyn.Material.sample`, ``seed``) and report the 5-95 %
        sinkage interval and median (``sinkage_interval``,
        ``sinkage_median``): one run per member (the integration is not
        linear in the law).
    seed : int
        Seed of the draw.

    Returns
    -------
    Touchdown

    Raises
    ------
    ValueError
        ``uncertainty`` with a material without an ensemble.

    Warns
    -----
    InertiaWarning
        Quasi-static run at a Froude number above 1.5.
    PlausibilityWarning
        A pad larger than 5 m or smaller than 1 mm (a wrong length unit), or
        a peak deceleration above 50 g (:mod:`terradyn.geometry.plausibility`).

    Examples
    --------
    A 0.3 m disk carrying 100 kg lands at 0.5 m/s on the Moon (generic law):

    >>> import terradyn as td
    >>> leg = td.dynamics.LanderLeg(mass=100.0, footpad=td.geometry.disk(diameter=0.3))
    >>> result = td.dynamics.touchdown(leg, td.materials.get("li2013-generic"),
    ...                                velocity=[0, 0, -0.5], gravity="moon")
    >>> round(result.sinkage * 100, 2)   # [cm]; z* = [m g + sqrt((m g)^2 + k m v0^2)] / k
    6.23
    """
    if not isinstance(leg, LanderLeg):
        raise TypeError(f"leg: expected terradyn.dynamics.LanderLeg, got {type(leg).__name__}")
    if not isinstance(material, Material):
        raise TypeError(f"material: expected terradyn.Material, got {type(material).__name__}")
    options = dict(velocity=velocity, gravity=gravity, inertia=inertia, surface=surface,
                   start=start, max_time=max_time, rtol=rtol)  # fmt: skip
    if uncertainty is None:
        return _touchdown(leg, material, **options)
    count = int(uncertainty)
    if count != uncertainty or count < 2:
        raise ValueError(f"uncertainty: expected a number of laws >= 2, got {uncertainty!r}")
    if material.ensemble is None:
        raise ValueError(
            f"uncertainty: material {material.name!r} has no ensemble to draw laws from "
            "(fit it with a bootstrap), or leave out uncertainty"
        )
    import dataclasses
    import warnings

    nominal = _touchdown(leg, material, **options)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the nominal run has warned
        sinkages = [_touchdown(leg, member, **options).sinkage
                    for member in material.sample(count, seed=seed)]  # fmt: skip
    low, median, high = np.quantile(sinkages, [0.05, 0.5, 0.95])
    return dataclasses.replace(nominal, sinkage_interval=(float(low), float(high)),
                               sinkage_median=float(median))  # fmt: skip


def _touchdown(leg, material, *, velocity, gravity, inertia, surface, start, max_time, rtol):
    velocity = np.asarray(velocity, dtype=float)
    if velocity.shape != (3,) or not np.isfinite(velocity).all():
        raise ValueError(f"velocity: expected three finite numbers [m/s], got {velocity.tolist()}")
    if velocity[2] > 0:
        raise ValueError(f"velocity: expected v_z <= 0 (toward the ground), got {velocity[2]}")
    if leg.crush_force is not None and np.hypot(velocity[0], velocity[1]) > 0:
        raise ValueError(
            "velocity: the crushable-stroke model is for vertical touchdown; "
            f"got a horizontal part {velocity[:2].tolist()} m/s"
        )
    max_time = positive(max_time, "max_time", unit="s")
    g = material.gravity if gravity is None else surface_gravity(gravity)
    medium = at_gravity(material, g)
    medium_parameters(medium, inertia=inertia)  # a missing density or lambda: named error
    surface = as_surface(surface)
    pad = leg.footpad
    check_body_size(pad, name="footpad", stacklevel=3)
    size = float(pad.size())
    speed = float(np.linalg.norm(velocity))
    froude = froude_number(speed, g, size) if size > 0 else float("inf")
    if not inertia:
        warn_froude(speed, g, size, stacklevel=3)
    reference_speed = max(speed, np.sqrt(g * size))
    ground = _Ground(
        pad, medium, surface=surface, inertia=inertia, noise_floor=1e-9 * reference_speed
    )
    lowest = np.array([0.0, 0.0, float(pad.lowest_height())])
    if start is None:  # the pad's lowest point on the surface
        start = placement(pad, surface)
    else:
        start = np.asarray(start, dtype=float)
        if start.shape != (3,) or not np.isfinite(start).all():
            raise ValueError(
                f"start: expected three finite coordinates [m], got {np.ravel(start).tolist()}"
            )
    state = np.concatenate([start, velocity])
    pieces_t, pieces_state, pieces_force = [], [], []
    t, stroke_used, crush_force, stopped = 0.0, 0.0, leg.crush_force, False
    while True:
        times, states, event = _integrate(
            ground, leg.mass, g, state, t, max_time - t, crush_force, rtol
        )
        pieces_t.append(times)
        pieces_state.append(states)
        pieces_force.append(ground.history_forces(states[:, :3], states[:, 3:]))
        t, state = times[-1], states[-1].copy()
        if event == "stop":
            stopped = True
            break
        if event is None:
            break
        # crushing: the pad is held; the mass decelerates at crush_force / m - g
        deceleration = crush_force / leg.mass - g
        approach = -state[5]  # downward speed of the mass, > 0
        remaining = leg.stroke - stroke_used
        halts = deceleration > 0 and approach**2 / (2 * deceleration) <= remaining
        if halts:
            duration = approach / deceleration
            crushed = approach**2 / (2 * deceleration)
        else:  # the stroke is used up first: approach tau - a tau^2 / 2 = remaining
            root = np.sqrt(approach**2 - 2 * deceleration * remaining)
            duration = (
                remaining / approach if deceleration == 0 else (approach - root) / deceleration
            )
            crushed = remaining
        if t + duration > max_time:
            break
        tau = np.linspace(0.0, duration, _SAMPLES // 4)
        crush_states = np.repeat(state[None, :], len(tau), axis=0)
        crush_states[:, 5] = -(approach - deceleration * tau)
        pieces_t.append(t + tau)
        pieces_state.append(crush_states)
        pieces_force.append(np.tile([0.0, 0.0, crush_force], (len(tau), 1)))
        stroke_used += crushed
        t, state = t + duration, crush_states[-1].copy()
        if halts:
            state[5] = 0.0
            pieces_state[-1][-1, 5] = 0.0
            stopped = True
            break
        crush_force = None  # stroke used up: rigid from here on
    times = np.concatenate(pieces_t)
    states = np.concatenate(pieces_state)
    forces = np.concatenate(pieces_force)
    depths = surface.depth(states[:, :3] + lowest)
    net_up = forces[:, 2] / leg.mass - g
    check_deceleration(float(net_up.max()), stacklevel=3)
    # the measured range of the law (gravity is flagged by at_gravity, Froude above)
    validity.check(
        material,
        speed=speed,
        depth=float(depths[-1]),
        intrusion_angle=float(np.arctan2(-velocity[2], np.hypot(*velocity[:2]))),
    )
    return Touchdown(
        sinkage=float(depths[-1]),
        peak_force=float(np.linalg.norm(forces, axis=1).max()),
        peak_deceleration=float(net_up.max()),
        stop_time=float(times[-1]),
        stopped=stopped,
        stroke_used=float(stroke_used),
        final_velocity=states[-1, 3:],
        froude=froude,
        gravity=g,
        inertia=bool(inertia),
        times=times,
        positions=states[:, :3],
        velocities=states[:, 3:],
        depths=depths,
        forces=forces,
    )
