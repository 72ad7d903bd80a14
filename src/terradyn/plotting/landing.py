"""Figures of touchdown results (matplotlib, imported lazily; no pyplot, so
no display backend is needed)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_sinkage_comparison", "plot_touchdown", "save_figure"]


def _figure(size):
    from matplotlib.figure import Figure

    return Figure(figsize=size, layout="constrained")


def plot_touchdown(result, *, title=None):
    """Depth and force histories of one touchdown.

    Parameters
    ----------
    result : terradyn.dynamics.Touchdown
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
        Three panels: depth vs time, vertical force vs time, vertical force
        vs depth.
    """
    figure = _figure((10.0, 3.4))
    axes = figure.subplots(1, 3)
    depth_cm = np.asarray(result.depths) * 100
    force = np.asarray(result.forces)[:, 2]
    axes[0].plot(result.times, depth_cm)
    axes[0].set(xlabel="time [s]", ylabel="sinkage [cm]")
    axes[0].invert_yaxis()
    axes[1].plot(result.times, force)
    axes[1].set(xlabel="time [s]", ylabel="vertical ground force [N]")
    axes[2].plot(depth_cm, force)
    axes[2].set(xlabel="sinkage [cm]", ylabel="vertical ground force [N]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    figure.suptitle(
        title
        or f"touchdown at g = {result.gravity:g} m/s^2: sinkage {result.sinkage * 100:.2f} cm, "
        f"peak force {result.peak_force:.3g} N"
    )
    return figure


def plot_sinkage_comparison(rows):
    """Sinkage against gravity, one line per footpad and speed.

    Parameters
    ----------
    rows : sequence of dict
        With keys ``pad``, ``gravity_m_s2``, ``speed_m_s``, ``sinkage_m``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    figure = _figure((6.4, 4.4))
    ax = figure.subplots()
    keys = sorted({(row["pad"], row["speed_m_s"]) for row in rows})
    for pad, speed in keys:
        chosen = sorted(
            (r for r in rows if r["pad"] == pad and r["speed_m_s"] == speed),
            key=lambda r: r["gravity_m_s2"],
        )
        g = [r["gravity_m_s2"] for r in chosen]
        sinkage_cm = [r["sinkage_m"] * 100 for r in chosen]
        ax.plot(g, sinkage_cm, marker="o", label=f"{pad}, {speed:g} m/s")
    ax.set(xscale="log", xlabel="gravity [m/s^2]", ylabel="final sinkage [cm]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return figure


def save_figure(figure, path, *, dpi=150):
    """Save a figure atomically (format from the file suffix)."""
    from pathlib import Path

    from terradyn.io.atomic import atomic_path

    path = Path(path)
    with atomic_path(path) as temporary:
        figure.savefig(temporary, dpi=dpi, format=path.suffix.lstrip(".") or "png")
    return path
