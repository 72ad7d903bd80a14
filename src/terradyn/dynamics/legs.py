"""A compliant lander leg: spring-damper in series with a crushable stroke and the
soil, with the footpad on a ball joint.

Model
-----
A leg is a telescoping strut from its attachment point on the body along a
body-fixed unit axis ``a`` (pointing from the body to the pad), of free length
``L``.  It is rigid across its axis (the lateral soil force on the pad reaches
the body unchanged, as through the secondary struts of a real leg) and
compliant along it, through three elements in series:

1. a linear spring ``stiffness`` [N/m] in parallel with a linear damper
   ``damping`` [N s/m] (a Kelvin-Voigt element) of compression ``s`` [m];
2. an optional crushable stroke (honeycomb): rigid below ``crush_force`` [N],
   it shortens at exactly ``crush_force`` until ``stroke`` [m] is used up and
   never re-extends (crushed length ``u`` [m]);
3. the soil under a massless pad: by quasi-static RFT the medium is
   rigid-plastic along the leg: a pad whose leg pushes it with less than its
   yield force ``Y`` stays where it is; at ``Y`` it moves.  ``Y`` is the force
   of the :class:`~terradyn.evaluator.Evaluator` on the pad moving along the
   leg (penetration) or against it (extraction), its component along ``a``.

Elements in series carry one force ``f`` (compression positive).  With ``q``
the rate at which the attachment point approaches the pad along ``a`` (the
pad's velocity along the leg if the leg were rigid), the trial force with
everything held is ``f_trial = k s + d q``, and

* ``|f_trial| <= min(Y, crush force)``: all held, ``ds/dt = q``; the force
  transmitted is ``f = f_trial``;
* otherwise the weakest element yields at its force ``f = min(Y, crush
  force)`` (crush only in compression, only while stroke remains):
  ``ds/dt = (f - k s) / d`` and the yielding element takes the rest of the
  approach, ``q - ds/dt`` (stroke crushing or the pad sinking).

So the force transmitted is ``min(spring-damper force, crush force, soil
yield force)`` while stroke remains, and the switch between held and yielding
is continuous in the force.  A rigid leg (``stiffness=None``) has ``s = 0``:
the pad moves with the body and carries the full RFT force, unless the stroke
crushes first (the force limiter of :func:`terradyn.dynamics.touchdown`).
A compliant leg needs ``damping > 0`` (the massless pad makes the spring's
rate an algebraic consequence of the force balance).

The soil force on the pad is the evaluator's force at the probe velocity
(the body point's velocity across the leg plus the approach along it) scaled
by the mobilised fraction ``f / Y`` of its yield force, so that its
component along the leg is exactly ``-f``: a held pad carries a fraction of
its capacity in the direction of motion it resists (a rigid-plastic
medium's reaction below yield is indeterminate; this is one admissible
choice, and it does no work on a held pad).

Pad on a ball joint
-------------------
The pad is free to tilt: the soil moment about the joint is not transmitted.
It is taken level with the local surface (a flat-bottomed pad under load
settles on the ground); its frame is the world frame.  An optional
``rotational_stiffness`` ``k_r`` [N m/rad] is a joint spring between the pad
and the body: it puts the moment ``k_r theta`` on the body, ``theta`` the angle
between the body's vertical axis and the pad's normal (the world vertical),
and stores ``k_r theta^2 / 2``.

Energy
------
The power the body loses to a leg, ``f q`` along the leg plus the lateral
part, is split exactly into the spring's stored energy ``k s^2 / 2``, the
damper ``d (ds/dt)^2``, the crushing ``F_c du/dt`` and the soil (the force on
the pad times its own velocity); :func:`terradyn.dynamics.land` integrates
each of them (``Landing.energy``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from terradyn.checks import positive
from terradyn.geometry.elements import Elements
from terradyn.jit import compiled

__all__ = ["CRUSH_BAND", "CompliantLeg", "series_force"]

#: relative half-width [-] of the band about the crush force in which stroke and
#: soil share the yielding (:func:`series_force`)
CRUSH_BAND = 1e-3


def check_footpad(footpad):
    """Refuse a footpad that is not a single 3D body (the legs' rule)."""
    if not isinstance(footpad, Elements) or footpad.dimension != 3:
        raise TypeError(f"footpad: expected 3D terradyn.geometry.Elements, got {type(footpad)}")
    if footpad.batch_shape != ():
        raise ValueError(f"footpad: expected a single body, got {footpad.batch_shape}")


def check_stroke(leg):
    """Check and set, in place, the ``stroke`` [m] and ``crush_force`` [N] of a
    frozen leg value (a crushable leg needs a stroke)."""
    object.__setattr__(leg, "stroke", positive(leg.stroke, "stroke", unit="m", allow_zero=True))
    if leg.crush_force is not None:
        object.__setattr__(
            leg, "crush_force", positive(leg.crush_force, "crush_force", unit="N")
        )
        if leg.stroke == 0:
            raise ValueError("stroke: a crushable leg needs a stroke > 0 [m]")


@dataclass(frozen=True)
class CompliantLeg:
    """One compliant leg of a lander (module notes).

    Parameters
    ----------
    footpad : Elements
        The 3D pad in its own frame; the frame's origin is the ball joint at
        the end of the leg.
    stiffness : float or None
        Axial spring stiffness [N/m]; None for a rigid leg.
    damping : float
        Axial damping [N s/m] (> 0 for a compliant leg; ignored for a rigid
        one).
    crush_force : float or None
        Force at which the crushable stroke yields [N]; None for none.
    stroke : float
        Length of the crushable stroke [m].
    rotational_stiffness : float
        Stiffness of the pad's ball joint [N m/rad] (0: free tilt).

    Examples
    --------
    >>> import terradyn as td
    >>> leg = CompliantLeg(td.geometry.disk(diameter=0.3), stiffness=2e5, damping=8e3,
    ...                    crush_force=6e3, stroke=0.2)
    >>> leg.rigid
    False
    """

    footpad: Elements
    stiffness: float | None = None
    damping: float = 0.0
    crush_force: float | None = None
    stroke: float = 0.0
    rotational_stiffness: float = 0.0

    def __post_init__(self):
        check_footpad(self.footpad)
        if self.stiffness is not None:
            object.__setattr__(
                self, "stiffness", positive(self.stiffness, "stiffness", unit="N/m")
            )
            object.__setattr__(
                self, "damping", positive(self.damping, "damping", unit="N s/m")
            )
        else:
            object.__setattr__(
                self, "damping", positive(self.damping, "damping", unit="N s/m", allow_zero=True)
            )
        check_stroke(self)
        object.__setattr__(
            self,
            "rotational_stiffness",
            positive(
                self.rotational_stiffness, "rotational_stiffness", unit="N m/rad",
                allow_zero=True,
            ),
        )  # fmt: skip

    @property
    def rigid(self):
        """True for a leg without a spring."""
        return self.stiffness is None


@compiled
def series_force(stiffness, damping, crush_force, compression, crushed, stroke, approach,
                 penetration_yield, extraction_yield, rigid_force):  # fmt: skip
    """The series rule of the module notes for one leg (compiled,
    :mod:`terradyn.jit`: it runs in the integrator's compiled right-hand side,
    :mod:`terradyn.dynamics.lander_kernel`; from Python it takes floats).

    Parameters
    ----------
    stiffness, damping : float
        [N/m], [N s/m]; stiffness ``inf`` marks a rigid leg.
    crush_force : float
        [N] (``inf``: no crushable stroke).
    compression, crushed, stroke : float
        Spring compression ``s``, crushed length ``u`` and stroke length [m].
    approach : float
        Approach rate ``q`` of the attachment toward the pad along the leg [m/s].
    penetration_yield, extraction_yield : float
        Soil yield forces along the leg for the pad pushed in and pulled out
        [N], >= 0 (a compliant leg; only the one in the direction of the
        trial force ``k s + d q`` is read).
    rigid_force : float
        Soil force along the leg for the pad moving with the body [N],
        compression positive (a rigid leg).

    Returns
    -------
    force : float
        Force in the leg [N], compression positive.
    spring_rate, crush_rate, pad_rate : float
        ``ds/dt``, ``du/dt`` and the pad's own velocity along the leg [m/s]
        (their sum is ``q``).

    Examples
    --------
    A compliant leg pushed at 10 m/s onto soil that yields at 500 N, below its
    crush force: the soil yields at 500 N, the spring compresses at
    (500 - 100) / 100 = 4 m/s and the pad sinks at the other 6 m/s.

    >>> series_force(1e4, 100.0, 800.0, 0.01, 0.0, 0.1, 10.0, 500.0, 0.0, 0.0)
    (500.0, 4.0, 0.0, 6.0)
    """
    can_crush = crushed < stroke
    if stiffness == math.inf:  # rigid: the pad moves with the body, or the stroke crushes
        if can_crush and approach > 0.0 and rigid_force >= crush_force:
            return crush_force, 0.0, approach, 0.0
        return rigid_force, 0.0, 0.0, approach
    spring = stiffness * compression
    trial = spring + damping * approach
    if trial >= 0.0:
        # the weaker of stroke and soil yields; within CRUSH_BAND of each other they
        # share the yielding (the share of the stroke rising linearly from 0 to 1
        # across the band), so that force and rates stay continuous: a pad held at the
        # crush force keeps its depth only to the integrator's tolerance (and a pad
        # sliding on a slope changes it), and a hard switch would flip the yielding
        # element at every step
        share, limit = 0.0, penetration_yield
        if can_crush and crush_force != math.inf:
            share = min(1.0, max(0.0, (penetration_yield - crush_force * (1.0 - CRUSH_BAND))
                                 / (2.0 * CRUSH_BAND * crush_force)))  # fmt: skip
            limit = share * crush_force + (1.0 - share) * min(penetration_yield, crush_force)
        if trial <= limit:
            return trial, approach, 0.0, 0.0
        rate = (limit - spring) / damping
        rest = approach - rate
        return limit, rate, share * rest, (1.0 - share) * rest
    if -trial <= extraction_yield:
        return trial, approach, 0.0, 0.0
    rate = (-extraction_yield - spring) / damping
    return -extraction_yield, rate, 0.0, approach - rate
