"""Figures of the core: stress-law heatmaps, intruders and force-depth curves."""

from __future__ import annotations

import numpy as np

from terradyn.plotting._backend import pyplot

__all__ = ["draw_body", "force_figure", "law_heatmaps"]


def law_heatmaps(material, *, resolution=91, title=None):
    """Heatmaps of alpha_z and alpha_x over beta in [-90, 90] and gamma in
    [0, 90] deg, colour scale in N/cm^3 (as the powder study's heatmap figure).

    Parameters
    ----------
    material : Material or stress law
    resolution : int
        Grid points per axis.
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = pyplot()
    beta = np.linspace(-90.0, 90.0, resolution)
    gamma = np.linspace(0.0, 90.0, resolution)
    gg, bb = np.meshgrid(gamma, beta)
    alpha_x, alpha_z = material.alpha(np.radians(bb), np.radians(gg))
    figure, axes = plt.subplots(1, 2, figsize=(9, 4), constrained_layout=True)
    limit = max(np.abs(alpha_x).max(), np.abs(alpha_z).max()) / 1e6
    panels = ((axes[0], alpha_z, r"$\alpha_z$"), (axes[1], alpha_x, r"$\alpha_x$"))
    for axis, values, label in panels:
        image = axis.pcolormesh(
            gamma, beta, values / 1e6, cmap="RdBu_r", vmin=-limit, vmax=limit, shading="auto"
        )
        axis.set_xlabel(r"intrusion angle $\gamma$ [deg]")
        axis.set_ylabel(r"attack angle $\beta$ [deg]")
        axis.set_title(label)
        axis.set_xticks([0, 30, 60, 90])
        axis.set_yticks([-90, -45, 0, 45, 90])
    figure.colorbar(image, ax=axes, label=r"stress per unit depth [N/cm$^3$]")
    name = title or getattr(material, "name", "")
    if name:
        figure.suptitle(name)
    return figure


def draw_body(axis, body, *, offset=(0.0, 0.0), leading=None, screened=None, unit=0.01):
    """Draw a 2D body's elements, colouring leading and screened ones.

    Parameters
    ----------
    axis : matplotlib.axes.Axes
    body : Elements
    offset : (float, float)
        Translation applied before drawing [m].
    leading, screened : numpy.ndarray of bool, shape (n,), optional
    unit : float
        Drawing unit [m] (default cm).
    """
    from matplotlib.collections import LineCollection

    start, end = body.endpoints()
    segments = np.stack([start, end], axis=1) + np.asarray(offset)
    n = body.count
    leading = np.zeros(n, bool) if leading is None else np.asarray(leading)
    screened = np.zeros(n, bool) if screened is None else np.asarray(screened)
    colours = np.where(screened, "tab:orange", np.where(leading, "tab:red", "0.5"))
    axis.add_collection(LineCollection(segments / unit, colors=colours, linewidths=2.5))
    axis.autoscale()
    axis.set_aspect("equal")
    return axis


def force_figure(body, history, *, intrusion_angle, title=None, bands=None):
    """Force against depth beside the intruder at its final depth.

    The intruder is drawn with leading elements red, screened elements
    orange, trailing elements grey; the free surface is the dashed line.

    Parameters
    ----------
    body : Elements
    history : ForceHistory
        From :func:`terradyn.force_vs_depth`.
    intrusion_angle : float
        Intrusion angle [rad], for the arrow and label.
    title : str, optional
    bands : ForceBands, optional
        From :func:`terradyn.bands.force_bands`: the central intervals of
        ``Fz`` and ``Fx`` are shaded.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = pyplot()
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    depth_cm = history.depth / 0.01
    if bands is not None:
        share = f"{100 * bands.interval[0]:g}-{100 * bands.interval[1]:g}%"
        for column, name, color in ((1, "F_z", "tab:blue"), (0, "F_x", "tab:green")):
            right.fill_between(
                bands.depth / 0.01, bands.low[:, column], bands.high[:, column], color=color,
                alpha=0.2, linewidth=0, label=rf"${name}$ {share} of {bands.members} draws",
            )  # fmt: skip
    right.plot(depth_cm, history.force[:, 1], label=r"$F_z$", color="tab:blue")
    right.plot(depth_cm, history.force[:, 0], "--", label=r"$F_x$", color="tab:green")
    right.set_xlabel("depth of lowest point [cm]")
    right.set_ylabel("force [N]")
    right.axhline(0.0, color="0.8", linewidth=0.8)
    right.legend()
    final = float(history.depth[-1])
    offset = (0.0, -final - float(body.lowest_height()))
    draw_body(left, body, offset=offset, leading=history.leading, screened=history.screened)
    left.axhline(0.0, color="k", linestyle="--", linewidth=1)
    direction = np.array([np.cos(intrusion_angle), -np.sin(intrusion_angle)])
    centre = body.centres.mean(axis=0) + offset
    left.annotate(
        "",
        xy=(centre + 0.6 * 0.01 * direction * 3) / 0.01,
        xytext=centre / 0.01,
        arrowprops={"arrowstyle": "->", "color": "k"},
    )
    left.set_xlabel("x [cm]")
    left.set_ylabel("z [cm]")
    left.set_title(
        rf"$\gamma$ = {np.degrees(intrusion_angle):.0f} deg: leading red, screened orange"
    )
    if title:
        figure.suptitle(title)
    return figure
