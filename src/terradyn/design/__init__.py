"""Footpad design: shape families, batched sweeps, optimisation, the study report."""

from terradyn.design.families import FootpadFamily, default_family

__all__ = ["FootpadFamily", "default_family"]
