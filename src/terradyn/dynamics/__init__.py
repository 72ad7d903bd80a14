"""Time integrations of bodies meeting the medium (touchdown of lander legs)."""

from terradyn.dynamics.touchdown import LanderLeg, Touchdown, touchdown

__all__ = ["LanderLeg", "Touchdown", "touchdown"]
