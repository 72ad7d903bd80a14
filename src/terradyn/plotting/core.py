"""Figures of the core: stress-law heatmaps, intruders and force-depth curves."""

from __future__ import annotations

import numpy as np

from terradyn.conventions import N_PER_CM3
from terradyn.plotting import style

__all__ = ["MODES", "draw_body", "force_figure", "law_grids", "law_heatmaps", "plot_laws"]

#: how law heatmaps are scaled: "alpha" in N/cm^3, "shape" divided by each
#: law's alpha_z(beta = 0, gamma = 90 deg) (dimensionless, so media of any
#: strength can be compared by their shape, as the powder study does)
MODES = ("alpha", "shape")


def _vertical(material):
    scale = float(np.asarray(material.alpha(0.0, np.pi / 2)[1]))
    if not np.isfinite(scale) or scale <= 0:
        raise ValueError(f"material: alpha_z(0, 90 deg) is {scale}; mode='shape' divides by it")
    return scale


def law_grids(materials, *, mode="alpha", resolution=91):
    """What :func:`plot_laws` draws, evaluated: beta [deg] (resolution,), gamma
    [deg] (resolution,) and per material ``(alpha_z, alpha_x)`` on (beta,
    gamma), in N/cm^3 or divided by alpha_z(0, 90 deg) (``mode``).

    For a figure drawn elsewhere (``plot_laws(..., values=law_grids(...))``):
    the process that evaluates the laws is the one with their compiled code
    loaded (the study's figure process then needs no numba).
    """
    if mode not in MODES:
        raise ValueError(f"mode: expected one of {list(MODES)}, got {mode!r}")
    if isinstance(resolution, bool) or int(resolution) != resolution or int(resolution) < 2:
        raise ValueError(f"resolution: expected an integer >= 2, got {resolution!r}")
    beta = np.linspace(-90.0, 90.0, int(resolution))
    gamma = np.linspace(0.0, 90.0, int(resolution))
    out = []
    for material in materials:
        alpha_x, alpha_z = material.alpha(np.radians(beta)[:, None], np.radians(gamma)[None, :])
        scale = N_PER_CM3 if mode == "alpha" else _vertical(material)
        out.append((np.asarray(alpha_z) / scale, np.asarray(alpha_x) / scale))
    return beta, gamma, out


def _mode_unit(mode):
    if mode == "alpha":
        return style.label("stress per unit depth", "N/cm^3")
    return style.label(r"$\alpha$ / $\alpha_z(0, 90°)$", "-")


@style.styled("page", axes_argument="axes")
def plot_laws(
    materials,
    *,
    mode="alpha",
    difference=False,
    resolution=91,
    names=None,
    limits=None,
    axes=None,
    kind="page",
    values=None,
):
    """Heatmaps of alpha_z (left) and alpha_x (right) of one or more laws, one
    row per law, on one colour scale, gamma on x and beta on y (the powder
    study's Figs. 3-4).

    Parameters
    ----------
    materials : sequence of Material or stress law
    mode : {"alpha", "shape"}
        ``"alpha"``: stress per unit depth [N/cm^3]; ``"shape"``: each law
        divided by its own alpha_z(0, 90 deg) [-], so that media of different
        strength compare by shape.
    difference : bool
        With two laws, a third row: first minus second (its own symmetric
        colour scale).
    resolution : int
        Grid points per axis.
    names : sequence of str, optional
        Row labels; default the materials' ``name``.
    limits : (float, float), optional
        Colour limits of the laws' rows; default symmetric over all of them.
    axes : array of matplotlib.axes.Axes, shape (rows, 2), optional
        Where to draw; default a new figure.
    kind : {"column", "page", "slide"}
        Figure size and fonts when a new figure is made.
    values : tuple, optional
        The laws already evaluated, ``law_grids(materials, mode=mode,
        resolution=resolution)``; default evaluated here.

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: ``"<name>: alpha_z"`` and ``"<name>: alpha_x"`` meshes,
        ``"colorbar"`` (and ``"difference: ..."``, ``"difference colorbar"``).
    """
    materials = list(materials)
    if not materials:
        raise ValueError("materials: expected at least one")
    if difference and len(materials) != 2:
        raise ValueError(f"difference: needs two materials, got {len(materials)}")
    names = (
        [getattr(m, "name", "") or f"law {i + 1}" for i, m in enumerate(materials)]
        if (names is None)
        else list(names)
    )
    if values is None:
        beta, gamma, grids = law_grids(materials, mode=mode, resolution=resolution)
    else:
        beta, gamma, grids = values
        shape = (int(resolution), int(resolution))
        if len(grids) != len(materials) or any(
            np.shape(v) != shape for pair in grids for v in pair
        ):
            raise ValueError(
                f"values: expected law_grids of the {len(materials)} materials at resolution "
                f"{resolution}"
            )
    rows = len(materials) + (1 if difference else 0)
    grid = style.axes_for(axes, kind=kind, nrows=rows, ncols=2)
    if limits is None:
        limits = style.shared_limits(*(v for pair in grids for v in pair))
    artists = {}
    for row, (name, (alpha_z, alpha_x)) in enumerate(zip(names, grids, strict=True)):
        for col, (symbol, values) in enumerate(
            ((r"$\alpha_z$", alpha_z), (r"$\alpha_x$", alpha_x))
        ):
            key = f"{name}: {symbol.strip('$').replace(chr(92), '')}"
            artists[key] = style.angle_heatmap(
                grid[row, col], gamma, beta, values, limits=limits, title=f"{symbol}, {name}"
            )
    first_mesh = next(iter(artists.values()))
    artists["colorbar"] = style.colorbar(
        first_mesh, ax=grid[: len(materials)], text=_mode_unit(mode)
    )
    if difference:
        diffs = [a - b for a, b in zip(grids[0], grids[1], strict=True)]
        span = style.shared_limits(*diffs)
        for col, (symbol, values) in enumerate(
            zip((r"$\alpha_z$", r"$\alpha_x$"), diffs, strict=True)
        ):
            key = f"difference: {symbol.strip('$').replace(chr(92), '')}"
            artists[key] = style.angle_heatmap(
                grid[-1, col], gamma, beta, values, limits=span,
                title=f"{symbol}, {names[0]} - {names[1]}",
            )  # fmt: skip
        artists["difference colorbar"] = style.colorbar(
            artists[key], ax=grid[-1], text=_mode_unit(mode).replace("[", "difference [", 1)
            if mode == "alpha" else "difference " + _mode_unit(mode)
        )  # fmt: skip
    for axis in grid[:-1].ravel():
        axis.set_xlabel("")
    for axis in grid[:, 1]:
        axis.set_ylabel("")
    return style.Drawn(grid, artists)


@style.styled("page", axes_argument="axes")
def law_heatmaps(material, *, resolution=91, title=None, mode="alpha", axes=None, kind="page"):
    """Heatmaps of alpha_z and alpha_x of one law over beta in [-90, 90] and
    gamma in [0, 90] deg (gamma on x, beta on y; colour scale symmetric about
    zero, in N/cm^3 or, with ``mode="shape"``, divided by alpha_z(0, 90 deg)).

    Parameters
    ----------
    material : Material or stress law
    resolution : int
        Grid points per axis.
    title : str, optional
        Figure title; default the material's name.
    mode : {"alpha", "shape"}
    axes : array of two matplotlib.axes.Axes, optional
    kind : {"column", "page", "slide"}

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: ``"alpha_z"``, ``"alpha_x"`` (QuadMesh) and ``"colorbar"``.
    """
    name = title or getattr(material, "name", "") or ""
    drawn = plot_laws(
        [material], mode=mode, resolution=resolution, names=[name], axes=axes, kind=kind
    )
    meshes = list(drawn.artists.values())
    drawn.artists.clear()
    drawn.artists.update(alpha_z=meshes[0], alpha_x=meshes[1], colorbar=meshes[2])
    for axis, symbol in zip(drawn.axes.ravel(), (r"$\alpha_z$", r"$\alpha_x$"), strict=True):
        axis.set_title(symbol)
    if name and axes is None:
        drawn.figure.suptitle(name)
    return drawn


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

    Returns
    -------
    matplotlib.collections.LineCollection
    """
    from matplotlib.collections import LineCollection

    start, end = body.endpoints()
    segments = np.stack([start, end], axis=1) + np.asarray(offset)
    n = body.count
    leading = np.zeros(n, bool) if leading is None else np.asarray(leading)
    screened = np.zeros(n, bool) if screened is None else np.asarray(screened)
    colours = np.where(screened, "tab:orange", np.where(leading, "tab:red", "0.5"))
    lines = LineCollection(segments / unit, colors=colours, linewidths=2.5)
    axis.add_collection(lines)
    axis.autoscale()
    axis.set_aspect("equal")
    return lines


@style.styled("page", axes_argument="axes")
def force_figure(body, history, *, intrusion_angle, title=None, bands=None, axes=None, kind="page"):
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
    axes : two matplotlib.axes.Axes, optional
        The intruder's panel and the force panel; default a new figure.
    kind : {"column", "page", "slide"}

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: ``"body"``, ``"fz"``, ``"fx"`` (and ``"bands"``).
    """
    left, right = style.axes_for(axes, kind=kind, nrows=1, ncols=2).ravel()
    artists = {}
    depth_cm = history.depth / 0.01
    if bands is not None:
        share = f"{100 * bands.interval[0]:g}-{100 * bands.interval[1]:g}%"
        artists["bands"] = [
            right.fill_between(
                bands.depth / 0.01, bands.low[:, column], bands.high[:, column], color=color,
                alpha=0.2, linewidth=0, label=rf"${name}$ {share} of {bands.members} draws",
            )
            for column, name, color in ((1, "F_z", "tab:blue"), (0, "F_x", "tab:green"))
        ]  # fmt: skip
    (artists["fz"],) = right.plot(depth_cm, history.force[:, 1], label=r"$F_z$", color="tab:blue")
    (artists["fx"],) = right.plot(
        depth_cm, history.force[:, 0], "--", label=r"$F_x$", color="tab:green"
    )
    right.set_xlabel(style.label("depth of the lowest point", "cm"))
    right.set_ylabel(style.label("force", "N"))
    style.force_axis(right)
    right.axhline(0.0, color="0.8", linewidth=0.8)
    right.legend()
    final = float(history.depth[-1])
    offset = (0.0, -final - float(body.lowest_height()))
    artists["body"] = draw_body(
        left, body, offset=offset, leading=history.leading, screened=history.screened
    )
    left.axhline(0.0, color="k", linestyle="--", linewidth=1)
    direction = np.array([np.cos(intrusion_angle), -np.sin(intrusion_angle)])
    centre = body.centres.mean(axis=0) + offset
    left.annotate(
        "",
        xy=(centre + 0.6 * 0.01 * direction * 3) / 0.01,
        xytext=centre / 0.01,
        arrowprops={"arrowstyle": "->", "color": "k"},
    )
    left.set_xlabel(style.label("x", "cm"))
    left.set_ylabel(style.label("z", "cm"))
    left.set_title(rf"$\gamma$ = {np.degrees(intrusion_angle):.0f}°: leading red, screened orange")
    if title and axes is None:
        left.figure.suptitle(title)
    return style.Drawn(np.array([left, right], dtype=object), artists)
