"""Footpad design: shape families, batched sweeps, optimisation, the study report."""

from terradyn.design.families import FootpadFamily, default_family
from terradyn.design.sweep import SweepResult, SweepSpec, sweep, sweep_chunk

__all__ = ["FootpadFamily", "SweepResult", "SweepSpec", "default_family", "sweep", "sweep_chunk"]
