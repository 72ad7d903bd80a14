"""Footpad design: shape families, batched sweeps, optimisation, the study report."""

from terradyn.design.extremes import extremes, gamma_rows, pareto_front
from terradyn.design.families import FootpadFamily, default_family, enclosed_area
from terradyn.design.optimize import OptimizationResult, evaluate, optimize
from terradyn.design.sweep import SweepResult, SweepSpec, sweep, sweep_chunk

__all__ = [
    "FootpadFamily",
    "OptimizationResult",
    "SweepResult",
    "SweepSpec",
    "default_family",
    "enclosed_area",
    "evaluate",
    "extremes",
    "gamma_rows",
    "optimize",
    "pareto_front",
    "sweep",
    "sweep_chunk",
]
