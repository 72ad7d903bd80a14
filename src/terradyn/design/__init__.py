"""Footpad design: shape families, batched sweeps, optimisation, the study report."""

from terradyn.design.families import FootpadFamily, default_family, enclosed_area
from terradyn.design.optimisation import OptimizationResult, evaluate, optimize
from terradyn.design.ranking import extremes, pareto_front, rows_at_angle
from terradyn.design.sweeps import (
    ChunkRecomputedWarning,
    SweepResult,
    SweepSpec,
    sweep,
    sweep_chunk,
)

__all__ = [
    "ChunkRecomputedWarning",
    "FootpadFamily",
    "OptimizationResult",
    "SweepResult",
    "SweepSpec",
    "default_family",
    "enclosed_area",
    "evaluate",
    "extremes",
    "optimize",
    "pareto_front",
    "rows_at_angle",
    "sweep",
    "sweep_chunk",
]
