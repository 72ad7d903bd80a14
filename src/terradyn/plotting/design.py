"""Figures of the footpad design study (matplotlib, imported lazily).

Every function draws into the given ``ax`` (or ``axes``), else into a new
figure in the terradyn style (:mod:`terradyn.plotting.style`), and returns a
:class:`~terradyn.plotting.style.Drawn`; :func:`save_figure` writes one
atomically.  Lengths on the axes are in cm, forces in N, stresses in kPa.
The functions take plain arrays and a family (for the drawings), never a
sweep table: plotting sits below the design layer.
"""

from __future__ import annotations

import numpy as np

from terradyn.plotting import style
from terradyn.plotting.core import plot_laws  # noqa: F401  (the study's "laws" figure job)

__all__ = [
    "plot_force_depth",
    "plot_force_vs_area",
    "plot_gallery",
    "plot_intrusion",
    "plot_material_comparison",
    "plot_shapes",
    "plot_stress_vs_area",
    "plot_winner_blend",
    "save_figure",
]

_CM = 100.0  # m -> cm
_COLOURS = style.COLOURS
_BEST, _WORST = "tab:green", "tab:red"


def _pyplot():
    """``matplotlib.pyplot`` (Agg unless a backend is chosen), imported ahead
    by the study's figure process (:mod:`terradyn.plotting._process`)."""
    from terradyn.plotting._backend import pyplot

    return pyplot()


def _warm_up():
    """What the study's figure process does before its first job: import
    pyplot (about 0.5 s, ``python -X importtime``).  The study hands its laws' figure the laws
    already evaluated (:func:`terradyn.plotting.core.law_grids`), so this
    process loads no compiled code: numba's import and cache cost about 1 s
    of CPU (measured), which the figure process had paid before."""
    _pyplot()


def save_figure(figure, path, *, dpi=110):
    """Write a figure (or a :class:`~terradyn.plotting.style.Drawn`) as PNG
    atomically and close it.  Returns the path."""
    from terradyn.io.atomic import atomic_path
    from terradyn.plotting._backend import bounding_box, pyplot

    figure = getattr(figure, "figure", figure)
    with atomic_path(path) as temporary:
        figure.savefig(temporary, format="png", dpi=dpi, bbox_inches=bounding_box(figure))
    pyplot().close(figure)
    return path


def _outline(family, index):
    vertices = family.outline_vertices(family.control_depths([index]))[0]
    return np.vstack([vertices, vertices[:1]]) * _CM


def _draw_shape(ax, family, index, *, colour="k", fill=True, offset=(0.0, 0.0), label=None, **line):
    v = _outline(family, index) + np.asarray(offset) * _CM
    if fill:
        ax.fill(v[:, 0], v[:, 1], color=colour, alpha=0.25, lw=0)
    (drawn,) = ax.plot(v[:, 0], v[:, 1], color=colour, lw=line.pop("lw", 1.2), label=label, **line)
    return drawn


def _scale_bar(ax, x, y, *, length_cm=1.0, colour="k"):
    """A ``length_cm`` bar with its length written under it (drawing units cm)."""
    (bar,) = ax.plot([x, x + length_cm], [y, y], color=colour, lw=1.5, solid_capstyle="butt")
    ax.text(x + length_cm / 2, y, f"{length_cm:g} cm", ha="center", va="top", fontsize="x-small")
    return bar


def _bare(ax):
    ax.set_xticks([])
    ax.set_yticks([])
    for side in ax.spines.values():
        side.set_visible(False)


def _mirror(family, index):
    """Index of the left-right mirror image of a member, or None (the family
    is not symmetric, or the shape is its own mirror image)."""
    columns = np.asarray(family.columns, dtype=float)
    if not np.allclose(np.sort(family.length - columns), columns, atol=1e-12):
        return None
    pinned = {(round(x, 12), round(d, 12)) for x, d in getattr(family, "pinned", ())}
    if pinned != {(round(family.length - x, 12), d) for x, d in pinned}:
        return None
    try:
        other = int(family.index_of(family.control_depths([index])[0][::-1]))
    except (ValueError, TypeError):
        return None
    return None if other == int(index) else other


def _shape_names(family, shapes, values, chosen, rows):
    """``#i`` per chosen row, ``#i = mirror of #j`` when the mirror image of
    shape i is among ``rows`` (one angle's) with the same value (so that a
    tie of mirror images is said, not hidden)."""
    where = {int(shapes[r]): r for r in rows}
    names = []
    for r in chosen:
        index = int(shapes[r])
        name = f"#{index}"
        other = _mirror(family, index)
        if other is not None and other in where:
            twin = values[where[other]]
            if np.isclose(twin, values[r], rtol=1e-9, atol=0.0):
                name += f" = mirror of #{other}"
        names.append(name)
    return names


def _strip(ax, family, indices, names, colour, *, scale=True, slots=None, count=None,
           fontsize="x-small"):  # fmt: skip
    """Shapes drawn side by side in one axis at one scale, named, with a 1 cm bar.

    ``colour`` is one colour or one per shape; ``slots`` (default 0, 1, ...)
    places shape ``j`` in slot ``slots[j]`` of ``count`` (default
    ``max(slots) + 1``): strips drawn one under another with the same count
    keep their columns aligned and their scale when some slots are empty.
    """
    gap = 0.25 * family.length * _CM
    step = family.length * _CM + gap
    slots = range(len(indices)) if slots is None else slots
    colours = [colour] * len(indices) if isinstance(colour, str) else list(colour)
    lines = []
    for slot, index, name, tint in zip(slots, indices, names, colours, strict=True):
        lines.append(_draw_shape(ax, family, index, colour=tint, offset=(slot * step / _CM, 0.0)))
        ax.text(
            slot * step + family.length * _CM / 2, 0.25, name.replace(" = ", "\n= "),
            ha="center", va="bottom", fontsize=fontsize,
        )  # fmt: skip
    bottom = -family.depth * _CM
    if scale:
        lines.append(_scale_bar(ax, 0.0, bottom - 0.35))
    ax.set_aspect("equal")
    count = max(slots, default=-1) + 1 if count is None else count
    ax.set_xlim(-0.3, max(count, 1) * step - gap + 0.3)
    ax.set_ylim(bottom - 1.0, 1.2)
    _bare(ax)
    return lines


@style.styled("page", axes_argument="axes")
def plot_shapes(family, indices, *, labels=None, axes=None, kind="page"):
    """Sample shapes, one panel each (so that none hides another), drawn on
    the family's grid with their control points marked.

    Parameters
    ----------
    family : FootpadFamily
    indices : sequence of int
        Members drawn.
    labels : sequence of str, optional
        Panel titles; default ``shape <index>``.
    axes : sequence of matplotlib.axes.Axes, one per shape, optional
    kind : {"column", "page", "slide"}

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: ``"shape <index>"`` (the outline) per shape.
    """
    indices = [int(i) for i in indices]
    grid = style.axes_for(
        axes, kind=kind, nrows=1, ncols=len(indices), height=2.2, sharex=True, sharey=True
    )[0]
    artists = {}
    for k, (ax, index) in enumerate(zip(grid, indices, strict=True)):
        colour = _COLOURS[k % len(_COLOURS)]
        for x in [0.0, *family.columns, family.length]:
            ax.axvline(x * _CM, color="0.88", lw=0.6, zorder=0)
        for level in [0.0, *family.levels]:
            ax.axhline(-level * _CM, color="0.88", lw=0.6, zorder=0)
        artists[f"shape {index}"] = _draw_shape(ax, family, index, colour=colour)
        knots = family.knots * _CM
        depths = family.full_control_depths(family.control_depths(index)) * _CM
        ax.plot(knots, -depths, "o", color=colour, ms=3.5)
        ax.set_aspect("equal")
        ax.set_title(labels[k] if labels is not None else f"shape {index}")
        ax.set_xlabel(style.label("x", "cm"))
        ax.set_ylabel(style.label("z", "cm") if k == 0 else "")
    if axes is None:
        grid[0].figure.suptitle("Sample footpads (PCHIP through the control points)")
    return style.Drawn(grid, artists)


@style.styled("page")
def plot_intrusion(family, index, *, intrusion_angle, max_depth, steps=4, ax=None, kind="page"):
    """One intrusion drawn: the shape at several depths along its path.

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: ``"outlines"`` (one line per depth drawn), ``"medium"``.
    """
    ax = style.axes_for(ax, kind=kind, height=3.4).flat[0]
    vertices = family.outline_vertices(family.control_depths([index]))[0]
    lowest = vertices[:, 1].min()
    direction = np.array([np.cos(intrusion_angle), -np.sin(intrusion_angle)])
    travel = max_depth / max(np.sin(intrusion_angle), 1e-9)
    far = vertices[:, 0].max() + travel * direction[0] + 0.01
    medium = ax.fill_between(
        [-0.01 * _CM, far * _CM], [-(max_depth + 0.01) * _CM] * 2, 0, color="wheat", alpha=0.6, lw=0
    )
    ax.axhline(0.0, color="saddlebrown", lw=1)
    outlines = []
    for k, depth in enumerate(np.linspace(0.0, max_depth, steps + 1)):
        shift = (depth / max(np.sin(intrusion_angle), 1e-9)) * direction - np.array([0.0, lowest])
        v = (np.vstack([vertices, vertices[:1]]) + shift) * _CM
        alpha = 0.3 + 0.7 * k / steps
        outlines += ax.plot(v[:, 0], v[:, 1], color="tab:blue", alpha=alpha, lw=1.2)
        ax.fill(v[:, 0], v[:, 1], color="tab:blue", alpha=0.08 * alpha)
    start = (vertices.mean(axis=0) - np.array([0.0, lowest])) * _CM
    ax.annotate(
        "",
        xy=start + travel * direction * _CM * 0.9,
        xytext=start,
        arrowprops={"arrowstyle": "->", "color": "k"},
    )
    ax.set_aspect("equal")
    ax.set_xlabel(style.label("x", "cm"))
    ax.set_ylabel(style.label("z", "cm"))
    ax.set_title(
        rf"Shape {index} intruded at $\gamma$ = {np.degrees(intrusion_angle):g}°, "
        rf"$\beta$ = 0 held, to {max_depth * _CM:g} cm"
    )
    return style.Drawn(ax, {"outlines": outlines, "medium": medium})


@style.styled("column")
def plot_force_depth(curves, *, intrusion_angle, ax=None, kind="column", bands=None):
    """Fz (solid) and Fx (dashed) against depth for a few shapes.

    Parameters
    ----------
    curves : dict
        label -> (depths [m], fx [N], fz [N]).
    intrusion_angle : float
        Intrusion angle [rad] (for the title).
    ax : matplotlib.axes.Axes, optional
    kind : {"column", "page", "slide"}
    bands : dict, optional
        label -> :class:`~terradyn.history.ForceBands` (``force_vs_depth(...,
        uncertainty=N).bands``): the central interval of Fz and Fx shaded
        in the curve's colour.

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: ``"<label>: Fz"`` and ``"<label>: Fx"`` lines (and
        ``"<label>: Fz band"``, ``"<label>: Fx band"`` with ``bands``).
    """
    ax = style.axes_for(ax, kind=kind, height=3.2).flat[0]
    artists = {}
    for k, (label, (depth, fx, fz)) in enumerate(curves.items()):
        colour = _COLOURS[k % len(_COLOURS)]
        (artists[f"{label}: Fz"],) = ax.plot(
            np.asarray(depth) * _CM, fz, color=colour, label=f"{label}: $F_z$"
        )
        (artists[f"{label}: Fx"],) = ax.plot(
            np.asarray(depth) * _CM, fx, color=colour, ls="--", label=f"{label}: $F_x$"
        )
    for k, label in enumerate(curves):  # the bands, under the lines
        band = (bands or {}).get(label)
        if band is None:
            continue
        low, high = (f"{100 * q:g}" for q in band.interval)
        for column, name in ((1, "Fz"), (0, "Fx")):
            artists[f"{label}: {name} band"] = ax.fill_between(
                np.asarray(band.depth) * _CM, band.low[:, column], band.high[:, column],
                color=_COLOURS[k % len(_COLOURS)], alpha=0.18, linewidth=0, zorder=0,
                label=f"{low}-{high}% of {band.members} laws" if k == 0 and column else None,
            )  # fmt: skip
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlabel(style.label("depth of the lowest point", "cm"))
    ax.set_ylabel(style.label("force", "N"))
    style.force_axis(ax)
    ax.set_title(rf"Force against depth, $\gamma$ = {np.degrees(intrusion_angle):g}°")
    ax.legend(fontsize="x-small")
    return style.Drawn(ax, artists)


def _ends(rows_at, values, k):
    order = rows_at[np.argsort(values[rows_at], kind="stable")]
    finite = order[np.isfinite(values[order])]
    return finite[::-1][:k], finite[:k]


def _mark_extremes(ax, x, y, top, bottom, colour, names_top, names_bottom):
    """Top (filled triangle up) and bottom (open triangle down) rows drawn
    over the cloud, each named (coincident points show every name)."""
    marks = [
        ax.scatter(x[top], y[top], s=42, marker="^", facecolor=colour, edgecolor="k", lw=0.8,
                   zorder=4),
        ax.scatter(x[bottom], y[bottom], s=42, marker="v", facecolor="white", edgecolor="k",
                   lw=1.0, zorder=4),
    ]  # fmt: skip
    for rows, names in ((top, names_top), (bottom, names_bottom)):
        groups = {}
        for r, name in zip(rows, names, strict=True):
            groups.setdefault((round(float(x[r]), 9), round(float(y[r]), 9)), []).append(
                name.split(" ")[0]
            )
        for (px, py), shown in groups.items():
            ax.annotate(
                ", ".join(shown), (px, py), xytext=(4, 2), textcoords="offset points",
                fontsize="xx-small", zorder=5,
            )  # fmt: skip
    return marks


@style.styled("page", axes_argument="axes")
def plot_force_vs_area(
    columns,
    family,
    *,
    rows,
    fronts,
    k=3,
    force="fz_N",
    ylabel=r"$F_z$ at 5 cm [N]",
    axes=None,
    kind="page",
):
    """Force against contact area per angle; extremes marked, named and drawn
    (mirror images that tie are named as such), Pareto front.

    Parameters
    ----------
    columns : mapping
        Columns of the sweep table as arrays: ``"shape"``, ``"area_m2"`` and ``force``
        (with ``<force>_p05`` and ``<force>_p95``, from a sweep with
        ``uncertainty``, the extremes get their 5-95% intervals as error bars).
    family : FootpadFamily
        The family the shape indices refer to (for the drawings).
    rows : mapping
        Intrusion angle [deg] -> indices of that angle's rows, in plotting order.
    fronts : mapping
        Intrusion angle [deg] -> indices of the rows on the Pareto front.
    k : int
        Extremes at each end.
    force : str
        The column plotted.
    ylabel : str
        Its axis label (with its unit).
    axes : array of matplotlib.axes.Axes, shape (3, angles), optional
        Per angle: the strip of the top shapes, the scatter, the strip of the
        bottom shapes.
    kind : {"column", "page", "slide"}

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: per angle ``"<gamma>: points"``, ``"<gamma>: front"``,
        ``"<gamma>: top"``, ``"<gamma>: bottom"`` (shape outlines, with the
        1 cm scale bar last).
    """
    count = len(rows)
    grid = style.axes_for(
        axes, kind=kind, nrows=3, ncols=count, height=5.6,
        gridspec_kw={"height_ratios": [1, 3.2, 1]},
    )  # fmt: skip
    area, values = np.asarray(columns["area_m2"]) * 1e4, np.asarray(columns[force])
    shapes = np.asarray(columns["shape"])
    artists = {}
    for g_index, (gamma_deg, rows_at) in enumerate(rows.items()):
        rows_at = np.asarray(rows_at)
        ax = grid[1, g_index]
        colour = _COLOURS[g_index % len(_COLOURS)]
        artists[f"{gamma_deg:g}: points"] = ax.scatter(
            area[rows_at], values[rows_at], s=3, color=colour, alpha=0.35, lw=0, rasterized=True
        )
        front = np.asarray(fronts[gamma_deg])
        (artists[f"{gamma_deg:g}: front"],) = ax.plot(
            area[front], values[front], color="k", lw=0.8, label="Pareto front"
        )
        top, bottom = _ends(rows_at, values, k)
        names_top = _shape_names(family, shapes, values, top, rows_at)
        names_bottom = _shape_names(family, shapes, values, bottom, rows_at)
        marks = _mark_extremes(ax, area, values, top, bottom, _BEST, names_top, names_bottom)
        if f"{force}_p05" in columns:  # a sweep with uncertainty: the extremes' intervals
            ends = np.concatenate([top, bottom])
            low = np.asarray(columns[f"{force}_p05"])[ends]
            high = np.asarray(columns[f"{force}_p95"])[ends]
            artists[f"{gamma_deg:g}: intervals"] = ax.errorbar(
                area[ends], values[ends], yerr=[values[ends] - low, high - values[ends]],
                fmt="none", ecolor="k", elinewidth=0.8, capsize=2, zorder=3,
                label="5-95% of the ensemble",
            )  # fmt: skip
        marks[0].set_label(f"top {k}")
        marks[1].set_label(f"bottom {k}")
        ax.set_xlabel(style.label("contact area", "cm^2"))
        ax.set_ylabel(ylabel if g_index == 0 else "")
        style.force_axis(ax)
        ax.set_title(rf"$\gamma$ = {gamma_deg:g}°")
        ax.legend(loc="best", fontsize="x-small")
        artists[f"{gamma_deg:g}: top"] = _strip(
            grid[0, g_index], family, [int(shapes[r]) for r in top], names_top, _BEST
        )
        artists[f"{gamma_deg:g}: bottom"] = _strip(
            grid[2, g_index], family, [int(shapes[r]) for r in bottom], names_bottom, _WORST
        )
    if axes is None:
        grid[0, 0].figure.suptitle(
            f"Most (top strip, green) and least (bottom strip, red) force per angle; top {k} "
            "marked \u25b2, bottom \u25bd"
        )
    return style.Drawn(grid, artists)


@style.styled("page")
def plot_stress_vs_area(columns, *, rows, k=3, ax=None, kind="page"):
    """Stress (Fz / area) against contact area, all angles, extremes marked
    over the cloud (top filled triangles, bottom open triangles).

    ``columns`` holds ``"area_m2"`` and ``"stress_Pa"`` as arrays (and
    ``"shape"`` to name the extremes); ``rows`` maps each intrusion angle
    [deg] to the indices of its rows.

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: per angle ``"<gamma>: points"``, ``"<gamma>: top"``,
        ``"<gamma>: bottom"``.
    """
    ax = style.axes_for(ax, kind=kind, height=3.6).flat[0]
    area = np.asarray(columns["area_m2"]) * 1e4
    stress = np.asarray(columns["stress_Pa"]) / 1e3
    shapes = np.asarray(columns["shape"]) if "shape" in columns else np.arange(area.size)
    artists = {}
    for g_index, (gamma_deg, rows_at) in enumerate(rows.items()):
        rows_at = np.asarray(rows_at)
        colour = _COLOURS[g_index % len(_COLOURS)]
        artists[f"{gamma_deg:g}: points"] = ax.scatter(
            area[rows_at], stress[rows_at], s=3, color=colour, alpha=0.35, lw=0,
            rasterized=True, label=rf"$\gamma$ = {gamma_deg:g}°",
        )  # fmt: skip
        top, bottom = _ends(rows_at, stress, k)
        marks = _mark_extremes(
            ax, area, stress, top, bottom, colour,
            [f"#{int(shapes[r])}" for r in top], [f"#{int(shapes[r])}" for r in bottom],
        )  # fmt: skip
        for mark in marks:
            mark.set_edgecolor(colour)
        marks[1].set_linewidth(1.4)
        artists[f"{gamma_deg:g}: top"], artists[f"{gamma_deg:g}: bottom"] = marks
    ax.set_xlabel(style.label("contact area", "cm^2"))
    ax.set_ylabel(style.label(r"stress $F_z$ / area at 5 cm", "kPa"))
    ax.set_title(f"Stress against area (top {k} \u25b2, bottom {k} \u25bd)")
    ax.legend(markerscale=3)
    return style.Drawn(ax, artists)


@style.styled("page", axes_argument="axes")
def plot_gallery(columns, family, *, rows, k=3, axes=None, kind="page"):
    """Best and worst shapes by force and by stress at every angle.

    One row per angle and measure (force, stress); in each row the ``k``
    best (green) then the ``k`` worst (red), all at one scale (the 1 cm
    bar), each named with its shape and value.  A row is one axes with the
    shapes side by side (36 axes of one shape each cost most of the drawing
    time: matplotlib lays out every axes, drawn or not).

    ``columns`` holds ``"shape"``, ``"fz_N"`` and ``"stress_Pa"`` as arrays;
    ``rows`` maps each intrusion angle [deg] to the indices of its rows.

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``axes`` of shape (2 x angles, 1); ``artists``: ``"<gamma> <measure>"``
        (the outlines of that row, with the 1 cm scale bar last).
    """
    gammas_deg = list(rows)
    measures = (("fz_N", "force", "N", 1.0), ("stress_Pa", "stress", "kPa", 1e3))
    grid = style.axes_for(
        axes, kind=kind, nrows=2 * len(gammas_deg), ncols=1, height=1.15 * 2 * len(gammas_deg),
    )  # fmt: skip
    shapes = np.asarray(columns["shape"])
    artists = {}
    for g_index, gamma_deg in enumerate(gammas_deg):
        rows_at = np.asarray(rows[gamma_deg])
        for m_index, (name, measure, unit, scale) in enumerate(measures):
            ax = grid[2 * g_index + m_index, 0]
            values = np.asarray(columns[name])
            best, worst = _ends(rows_at, values, k)
            chosen = [*best, *worst]
            artists[f"{gamma_deg:g} {measure}"] = _strip(
                ax, family, [int(shapes[r]) for r in chosen],
                [f"#{int(shapes[r])}: {style.format_value(values[r] / scale, unit)}"
                 for r in chosen],
                [_BEST] * len(best) + [_WORST] * len(worst),
                slots=[*range(len(best)), *(k + j for j in range(len(worst)))], count=2 * k,
                fontsize="small",
            )  # fmt: skip
            ax.set_ylabel(f"{gamma_deg:g}°, {measure}", fontsize="small")
    if axes is None:
        grid[0, 0].figure.suptitle(
            f"Gallery: the {k} best (green) and {k} worst (red) shapes per angle, by force "
            "and by stress"
        )
    return style.Drawn(grid, artists)


@style.styled("page", axes_argument="axes")
def plot_material_comparison(pairs, *, names, axes=None, kind="page"):
    """Fz of every shape under one law against another, per angle, with the
    1:1 line and the least-squares proportional line.

    ``pairs`` maps each intrusion angle [deg] to ``(fz_first, fz_second)`` [N],
    the same shapes in the same order under the two laws ``names``.

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: per angle ``"<gamma>: points"``, ``"<gamma>: 1:1"``,
        ``"<gamma>: proportional"``.
    """
    grid = style.axes_for(axes, kind=kind, nrows=1, ncols=len(pairs), height=2.9)[0]
    artists = {}
    for g_index, (gamma_deg, (a, b)) in enumerate(pairs.items()):
        ax = grid[g_index]
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        artists[f"{gamma_deg:g}: points"] = ax.scatter(
            b, a, s=5, color=_COLOURS[g_index % len(_COLOURS)], alpha=0.5, lw=0, rasterized=True
        )
        ok = np.isfinite(a) & np.isfinite(b)
        high = float(max(np.max(a[ok], initial=0.0), np.max(b[ok], initial=0.0))) or 1.0
        low = float(min(np.min(a[ok], initial=0.0), np.min(b[ok], initial=0.0)))
        span = np.array([low, high])
        (artists[f"{gamma_deg:g}: 1:1"],) = ax.plot(
            span, span, "--", color="0.4", lw=0.8, label="1:1"
        )
        denominator = float(np.dot(b[ok], b[ok]))
        if denominator > 0:
            slope = float(np.dot(a[ok], b[ok])) / denominator
            (artists[f"{gamma_deg:g}: proportional"],) = ax.plot(
                span, slope * span, color="k", lw=0.8, label=f"{slope:.3g} x"
            )
        ax.set_xlim(*span)
        ax.set_ylim(*span)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel(style.label(f"$F_z$, {names[1]}", "N"))
        ax.set_ylabel(style.label(f"$F_z$, {names[0]}", "N") if g_index == 0 else "")
        ax.set_title(rf"$\gamma$ = {gamma_deg:g}°")
        ax.legend(loc="upper left", fontsize="x-small")
    if axes is None:
        grid[0].figure.suptitle("Same shapes, two laws")
    return style.Drawn(grid, artists)


_CLASS_COLOURS = {
    "thin flat": "#1f77b4",
    "tub": "#ff7f0e",
    "wedge": "#d62728",
    "bowl": "#2ca02c",
    "wavy": "#9467bd",
}


@style.styled("page", axes_argument="axes")
def plot_winner_blend(panels, *, axes=None, kind="page"):
    """The winning shape's class along a blend of two laws, one panel per angle.

    ``panels`` maps each intrusion angle [deg] to a dict of plain arrays:
    ``ratio`` (the wall ratio alpha_z(90, 90) / alpha_z(0, 90) along the
    blend) [-], ``force`` (the winner's normalised Fz) [m^3], ``classes`` (the
    winner's class at each sample), ``changes`` (ratios where the class
    changes), ``names`` and ``ratios`` (the two laws and their ratios).

    Returns
    -------
    terradyn.plotting.style.Drawn
        ``artists``: per angle ``"<gamma>: <class>"`` (the winner's points).
    """
    grid = style.axes_for(axes, kind=kind, nrows=1, ncols=len(panels), height=3.0)
    artists = {}
    for ax, (gamma_deg, panel) in zip(grid[0], panels.items(), strict=True):
        ratio, force = np.asarray(panel["ratio"]), np.asarray(panel["force"])
        kinds = np.asarray(panel["classes"])
        for kind in dict.fromkeys(kinds.tolist()):
            chosen = kinds == kind
            (artists[f"{gamma_deg:g}: {kind}"],) = ax.plot(
                ratio[chosen],
                force[chosen] * 1e6,
                ".",
                ms=3,
                color=_CLASS_COLOURS.get(kind, "k"),
                label=f"winner: {kind}",
            )
        for change in panel["changes"]:
            ax.axvline(change, color="k", ls="--", lw=0.8)
            ax.annotate(
                f"r = {change:.3f}",
                (change, ax.get_ylim()[1]),
                fontsize="x-small",
                ha="left",
                va="top",
            )
        for name, value in zip(panel["names"], panel["ratios"], strict=True):
            ax.axvline(value, color="0.6", lw=0.6)
            ax.annotate(
                name,
                (value, ax.get_ylim()[0]),
                fontsize="x-small",
                rotation=90,
                ha="right",
                va="bottom",
                color="0.4",
            )
        ax.set_xlabel(style.label(r"$\alpha_z(90°, 90°)$ / $\alpha_z(0, 90°)$ of the blend", "-"))
        ax.set_ylabel(style.label(r"winner's $F_z$ / $\alpha_z(0, 90°)$", "cm^3"))
        ax.set_title(rf"$\gamma$ = {gamma_deg:g}°")
        ax.legend(fontsize="x-small")
    if axes is None:
        grid[0, 0].figure.suptitle("Winning shape along a blend of two laws")
    return style.Drawn(grid[0], artists)
