"""Figures of gait cycles: force, moment and power over the phase of a leg, in
the figure style of :mod:`terradyn.plotting.style`.

The functions take arrays (a :class:`terradyn.dynamics.gait.GaitCycle`'s
``phase``, ``force``, ``moment``, ``power``), draw on ``ax`` (``axes`` for
:func:`cycle_figure`) when given, else on a new figure, and return a
:class:`~terradyn.plotting.style.Drawn`.  The cycles are sampled at evenly
spaced phases, so the means in the titles are the means over the cycle."""

from __future__ import annotations

import numpy as np

from terradyn.plotting import style

__all__ = ["cycle_figure", "plot_cycle_force", "plot_cycle_moment", "plot_cycle_power"]

PHASE_TICKS_DEG = (0, 90, 180, 270, 360)


def _degrees(phase):
    return np.degrees(np.asarray(phase, dtype=float))


def _phase_axis(ax, x):
    ax.set_xlabel(style.label("phase", "deg"))
    if x.size and x.min() >= 0 and x.max() <= 360 and x.max() - x.min() > 90:
        ax.set_xticks(PHASE_TICKS_DEG)
    ax.grid(True, alpha=0.3)


def _check(phase, values, name):
    if len(values) != len(phase):
        raise ValueError(f"{name}: expected one row per phase ({len(phase)}), got {len(values)}")


def _mean_panel(ax, x, values, *, colour, quantity, unit, title, key):
    """One signed quantity against the phase, a zero line, its mean as the
    default title; the Drawn with the line under ``key``."""
    (line,) = ax.plot(x, values, color=colour)
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    _phase_axis(ax, x)
    ax.set_ylabel(style.label(quantity, unit))
    style.force_axis(ax)
    if title is None:
        scale = float(np.max(np.abs(values))) if values.size else 1.0
        title = f"mean {style.format_value(values.mean(), unit, scale=scale)}"
    ax.set_title(title)
    return style.Drawn(ax, {key: line})


@style.styled("column")
def plot_cycle_force(phase, force, *, title=None, ax=None, kind="column"):
    """Thrust (Fx), lateral (Fy, 3D) and lift (Fz) against the phase.

    Parameters
    ----------
    phase : array_like, shape (k,)
        [rad].
    force : array_like, shape (k, 2) or (k, 3)
        Force of the medium on the leg [N].
    title : str, optional
        Axes title; default the mean thrust and lift over the cycle.
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.
    kind : {"column", "page", "slide"}
        Size and fonts of a new figure.

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: ``"fx"``, (``"fy"``,) ``"fz"`` (lines).
    """
    ax = style.axes_for(ax, kind=kind).flat[0]
    force = np.asarray(force, dtype=float)
    x = _degrees(phase)
    _check(x, force, "force")
    names = ["x", "z"] if force.shape[-1] == 2 else ["x", "y", "z"]
    texts = {"x": r"thrust $F_x$", "y": r"lateral $F_y$", "z": r"lift $F_z$"}
    artists = {
        f"f{name}": ax.plot(x, force[:, i], label=texts[name])[0] for i, name in enumerate(names)
    }
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    _phase_axis(ax, x)
    ax.set_ylabel(style.label("force on the leg", "N"))
    style.force_axis(ax)
    ax.legend()
    mean = force.mean(axis=0)
    scale = float(np.max(np.abs(force))) if force.size else 1.0
    ax.set_title(
        title
        if title is not None
        else f"mean thrust {style.format_value(mean[0], 'N', scale=scale)}, "
        f"lift {style.format_value(mean[-1], 'N', scale=scale)}"
    )
    return style.Drawn(ax, artists)


@style.styled("column")
def plot_cycle_moment(phase, moment, *, title=None, ax=None, kind="column"):
    """Moment about the hip against the phase (2D: counter-clockwise; 3D: the
    y component, counter-clockwise in the x-z plane as in 2D).

    Parameters
    ----------
    phase : array_like, shape (k,)
        [rad].
    moment : array_like, shape (k,) or (k, 3)
        Moment of the medium on the leg about the hip [N m].
    title : str, optional
        Axes title; default the mean moment over the cycle.
    ax : matplotlib.axes.Axes, optional
    kind : {"column", "page", "slide"}

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: ``"moment"`` (a line).
    """
    ax = style.axes_for(ax, kind=kind).flat[0]
    moment = np.asarray(moment, dtype=float)
    x = _degrees(phase)
    _check(x, moment, "moment")
    values = moment if moment.ndim == 1 else -moment[:, 1]
    return _mean_panel(ax, x, values, colour=style.COLOURS[3], quantity="moment about the hip",
                       unit="N m", title=title, key="moment")  # fmt: skip


@style.styled("column")
def plot_cycle_power(phase, power, *, title=None, ax=None, kind="column"):
    """Power delivered by the leg to the medium against the phase.

    Parameters
    ----------
    phase : array_like, shape (k,)
        [rad].
    power : array_like, shape (k,)
        [W].
    title : str, optional
        Axes title; default the mean power over the cycle.
    ax : matplotlib.axes.Axes, optional
    kind : {"column", "page", "slide"}

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: ``"power"`` (a line).
    """
    ax = style.axes_for(ax, kind=kind).flat[0]
    power = np.asarray(power, dtype=float)
    x = _degrees(phase)
    _check(x, power, "power")
    return _mean_panel(ax, x, power, colour=style.COLOURS[4], quantity="power into the medium",
                       unit="W", title=title, key="power")  # fmt: skip


@style.styled("page", axes_argument="axes")
def cycle_figure(phase, force, moment, power, *, title=None, axes=None, kind="page"):
    """Force, moment about the hip and power over one cycle, three panels.

    Parameters
    ----------
    phase, force, moment, power : array_like
        As :func:`plot_cycle_force`, :func:`plot_cycle_moment`,
        :func:`plot_cycle_power`.
    title : str, optional
        Figure title (only on a new figure).
    axes : sequence of three matplotlib Axes, optional
        Where to draw (force, moment, power); default a new figure.
    kind : {"column", "page", "slide"}

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: those of the three panels (``"fx"``, ..., ``"moment"``,
        ``"power"``).
    """
    grid = style.axes_for(axes, kind=kind, nrows=1, ncols=3).ravel()
    artists = {}
    artists.update(plot_cycle_force(phase, force, ax=grid[0]).artists)
    artists.update(plot_cycle_moment(phase, moment, ax=grid[1]).artists)
    artists.update(plot_cycle_power(phase, power, ax=grid[2]).artists)
    if title and axes is None:
        grid[0].figure.suptitle(title)
    return style.Drawn(grid, artists)
