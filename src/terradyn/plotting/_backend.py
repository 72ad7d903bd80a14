"""Lazy matplotlib import shared by the plotting modules."""

from __future__ import annotations


def pyplot():
    """Return ``matplotlib.pyplot``, selecting Agg if no backend was chosen."""
    import matplotlib

    if "matplotlib.pyplot" not in __import__("sys").modules:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(figure, path, *, dpi=120):
    """Save a figure atomically as PNG and close it; returns the path."""
    from terradyn.io.atomic import atomic_path

    with atomic_path(path) as temporary:
        figure.savefig(temporary, dpi=dpi, format="png", bbox_inches="tight")
    pyplot().close(figure)
    return path
