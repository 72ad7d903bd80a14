"""Lazy matplotlib import shared by the plotting modules."""

from __future__ import annotations


def pyplot():
    """Return ``matplotlib.pyplot``, selecting Agg if no backend was chosen."""
    import matplotlib

    if "matplotlib.pyplot" not in __import__("sys").modules:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def bounding_box(figure):
    """``bbox_inches`` for saving ``figure``: None when a layout engine (the
    constrained layout of :mod:`terradyn.plotting.style`) already keeps every
    label inside it, so the file keeps the figure's size and is drawn once
    ("tight" draws it twice: 40 % of a six-panel figure's save, measured);
    ``"tight"`` for a figure without one."""
    return None if figure.get_layout_engine() is not None else "tight"


def save(figure, path, *, dpi=120):
    """Save a figure atomically as PNG and close it; returns the path."""
    from terradyn.io.atomic import atomic_path

    with atomic_path(path) as temporary:
        figure.savefig(temporary, dpi=dpi, format="png", bbox_inches=bounding_box(figure))
    pyplot().close(figure)
    return path
