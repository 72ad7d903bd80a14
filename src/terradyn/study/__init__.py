"""The powder study: a footpad design search, its figures and its report
(above :mod:`terradyn.design` and :mod:`terradyn.plotting`, below the CLI)."""

from terradyn.study.runner import run_study

__all__ = ["run_study"]
