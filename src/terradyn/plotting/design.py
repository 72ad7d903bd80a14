"""Figures of the footpad design study (matplotlib, Agg backend, imported lazily).

Each function returns a :class:`matplotlib.figure.Figure`; :func:`save_figure`
writes one atomically.  Lengths on the axes are in cm, forces in N, stresses
in kPa.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "plot_force_depth",
    "plot_force_vs_area",
    "plot_gallery",
    "plot_intrusion",
    "plot_material_comparison",
    "plot_shapes",
    "plot_stress_vs_area",
    "save_figure",
]

_CM = 100.0  # m -> cm
_COLOURS = ("tab:orange", "tab:purple", "tab:blue", "tab:green", "tab:red", "tab:brown")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def save_figure(figure, path, *, dpi=110):
    """Write a figure as PNG atomically and close it.  Returns the path."""
    from terradyn.io.atomic import atomic_path

    with atomic_path(path) as temporary:
        figure.savefig(temporary, format="png", dpi=dpi, bbox_inches="tight")
    _pyplot().close(figure)
    return path


def _outline(family, index):
    vertices = family.outline_vertices(family.control_depths([index]))[0]
    return np.vstack([vertices, vertices[:1]]) * _CM


def _draw_shape(ax, family, index, *, colour="k", fill=True, offset=(0.0, 0.0), label=None):
    v = _outline(family, index) + np.asarray(offset) * _CM
    if fill:
        ax.fill(v[:, 0], v[:, 1], color=colour, alpha=0.25, lw=0)
    ax.plot(v[:, 0], v[:, 1], color=colour, lw=1.2, label=label)


def _mini(ax, family, index, colour, title):
    _draw_shape(ax, family, index, colour=colour)
    ax.set_aspect("equal")
    ax.set_xlim(-0.3, family.length * _CM + 0.3)
    ax.set_ylim(-family.depth * _CM - 0.3, 0.4)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=7)
    for side in ax.spines.values():
        side.set_linewidth(0.5)


def plot_shapes(family, indices, *, labels=None):
    """Sample shapes drawn on the family's grid, control points marked."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.5, 3.4))
    for x in [0.0, *family.columns, family.length]:
        ax.axvline(x * _CM, color="0.88", lw=0.6, zorder=0)
    for level in [0.0, *family.levels]:
        ax.axhline(-level * _CM, color="0.88", lw=0.6, zorder=0)
    for k, index in enumerate(indices):
        colour = _COLOURS[k % len(_COLOURS)]
        label = labels[k] if labels is not None else f"shape {index}"
        _draw_shape(ax, family, index, colour=colour, fill=False, label=label)
        knots = family.knots * _CM
        depths = family.full_control_depths(family.control_depths(index)) * _CM
        ax.plot(knots, -depths, "o", color=colour, ms=4)
    ax.set_aspect("equal")
    ax.set_xlabel("x [cm]")
    ax.set_ylabel("z [cm]")
    ax.set_title("Sample footpads (PCHIP through the control points)")
    ax.legend(fontsize=8, loc="lower right")
    return fig


def plot_intrusion(family, index, *, intrusion_angle, max_depth, steps=4):
    """One intrusion drawn: the shape at several depths along its path."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.5, 4.0))
    vertices = family.outline_vertices(family.control_depths([index]))[0]
    lowest = vertices[:, 1].min()
    direction = np.array([np.cos(intrusion_angle), -np.sin(intrusion_angle)])
    travel = max_depth / max(np.sin(intrusion_angle), 1e-9)
    far = vertices[:, 0].max() + travel * direction[0] + 0.01
    ax.fill_between(
        [-0.01 * _CM, far * _CM], [-(max_depth + 0.01) * _CM] * 2, 0, color="wheat", alpha=0.6, lw=0
    )
    ax.axhline(0.0, color="saddlebrown", lw=1)
    for k, depth in enumerate(np.linspace(0.0, max_depth, steps + 1)):
        shift = (depth / max(np.sin(intrusion_angle), 1e-9)) * direction - np.array([0.0, lowest])
        v = (np.vstack([vertices, vertices[:1]]) + shift) * _CM
        alpha = 0.3 + 0.7 * k / steps
        ax.plot(v[:, 0], v[:, 1], color="tab:blue", alpha=alpha, lw=1.2)
        ax.fill(v[:, 0], v[:, 1], color="tab:blue", alpha=0.08 * alpha)
    start = (vertices.mean(axis=0) - np.array([0.0, lowest])) * _CM
    ax.annotate(
        "",
        xy=start + travel * direction * _CM * 0.9,
        xytext=start,
        arrowprops={"arrowstyle": "->", "color": "k"},
    )
    ax.set_aspect("equal")
    ax.set_xlabel("x [cm]")
    ax.set_ylabel("z [cm]")
    ax.set_title(
        f"Shape {index} intruded at gamma = {np.degrees(intrusion_angle):g} deg, beta = 0 held, "
        f"to {max_depth * _CM:g} cm"
    )
    return fig


def plot_force_depth(curves, *, intrusion_angle):
    """Fz (solid) and Fx (dashed) against depth for a few shapes.

    Parameters
    ----------
    curves : dict
        label -> (depths [m], fx [N], fz [N]).
    intrusion_angle : float
        Intrusion angle [rad] (for the title).
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4.0))
    for k, (label, (depth, fx, fz)) in enumerate(curves.items()):
        colour = _COLOURS[k % len(_COLOURS)]
        ax.plot(np.asarray(depth) * _CM, fz, color=colour, label=f"{label}: Fz")
        ax.plot(np.asarray(depth) * _CM, fx, color=colour, ls="--", label=f"{label}: Fx")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlabel("depth of the lowest point [cm]")
    ax.set_ylabel("force [N]")
    ax.set_title(f"Force against depth, gamma = {np.degrees(intrusion_angle):g} deg")
    ax.legend(fontsize=7)
    return fig


def plot_force_vs_area(
    columns, family, *, rows, fronts, k=3, force="fz_N", ylabel="Fz at 5 cm [N]"
):
    """Force against contact area per angle; extremes marked and drawn, Pareto front.

    Parameters
    ----------
    columns : mapping
        Columns of the sweep table as arrays: ``"shape"``, ``"area_m2"`` and ``force``.
    family : FootpadFamily
        The family the shape indices refer to (for the drawings).
    rows : mapping
        Intrusion angle [deg] -> indices of that angle's rows, in plotting order.
    fronts : mapping
        Intrusion angle [deg] -> indices of the rows on the Pareto front.
    """
    plt = _pyplot()
    count = len(rows)
    fig = plt.figure(figsize=(4.2 * count, 6.2))
    grid = fig.add_gridspec(3, count * k, height_ratios=[1, 4, 1], hspace=0.5)
    area, values = np.asarray(columns["area_m2"]) * 1e4, np.asarray(columns[force])
    shapes = np.asarray(columns["shape"])
    for g_index, (gamma_deg, rows_at) in enumerate(rows.items()):
        rows_at = np.asarray(rows_at)
        ax = fig.add_subplot(grid[1, g_index * k : (g_index + 1) * k])
        ax.scatter(
            area[rows_at],
            values[rows_at],
            s=3,
            color=_COLOURS[g_index % 6],
            alpha=0.35,
            lw=0,
            rasterized=True,
        )
        front = np.asarray(fronts[gamma_deg])
        ax.plot(area[front], values[front], color="k", lw=0.8, label="Pareto front")
        order = rows_at[np.argsort(values[rows_at])]
        finite = order[np.isfinite(values[order])]
        top, bottom = finite[::-1][:k], finite[:k]
        ax.scatter(
            area[top], values[top], s=40, facecolor="none", edgecolor="k", lw=1.2, label=f"top {k}"
        )
        ax.scatter(
            area[bottom],
            values[bottom],
            s=40,
            facecolor="none",
            edgecolor="k",
            lw=1.0,
            ls="--",
            label=f"bottom {k}",
        )
        ax.set_xlabel("contact area [cm^2]")
        if g_index == 0:
            ax.set_ylabel(ylabel)
        ax.set_title(f"gamma = {gamma_deg:g} deg", fontsize=9)
        ax.legend(fontsize=6, loc="best")
        for j in range(k):
            if j < len(top):
                mini = fig.add_subplot(grid[0, g_index * k + j])
                _mini(mini, family, int(shapes[top[j]]), "tab:green", f"#{int(shapes[top[j]])}")
            if j < len(bottom):
                mini = fig.add_subplot(grid[2, g_index * k + j])
                index = int(shapes[bottom[j]])
                _mini(mini, family, index, "tab:red", f"#{index}")
    fig.suptitle("Most (top row, green) and least (bottom row, red) force per angle", fontsize=10)
    return fig


def plot_stress_vs_area(columns, *, rows, k=3):
    """Stress (Fz / area) against contact area, all angles, extremes marked.

    ``columns`` holds ``"area_m2"`` and ``"stress_Pa"`` as arrays; ``rows`` maps
    each intrusion angle [deg] to the indices of its rows.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    area = np.asarray(columns["area_m2"]) * 1e4
    stress = np.asarray(columns["stress_Pa"]) / 1e3
    for g_index, (gamma_deg, rows_at) in enumerate(rows.items()):
        rows_at = np.asarray(rows_at)
        colour = _COLOURS[g_index % 6]
        ax.scatter(
            area[rows_at],
            stress[rows_at],
            s=3,
            color=colour,
            alpha=0.35,
            lw=0,
            rasterized=True,
            label=f"gamma = {gamma_deg:g} deg",
        )
        order = rows_at[np.argsort(stress[rows_at])]
        order = order[np.isfinite(stress[order])]
        for chosen, style in ((order[::-1][:k], "-"), (order[:k], "--")):
            ax.scatter(
                area[chosen],
                stress[chosen],
                s=40,
                facecolor="none",
                edgecolor=colour,
                lw=1.2,
                ls=style,
            )
    ax.set_xlabel("contact area [cm^2]")
    ax.set_ylabel("stress Fz / area at 5 cm [kPa]")
    ax.set_title(f"Stress against area (circles: top {k} solid, bottom {k} dashed)")
    ax.legend(fontsize=7, markerscale=3)
    return fig


def plot_gallery(columns, family, *, rows, k=3):
    """Best and worst shapes by force and by stress at every angle.

    ``columns`` holds ``"shape"``, ``"fz_N"`` and ``"stress_Pa"`` as arrays;
    ``rows`` maps each intrusion angle [deg] to the indices of its rows.
    """
    gammas_deg = list(rows)
    plt = _pyplot()
    kinds = (
        ("fz_N", True, "most force"),
        ("fz_N", False, "least force"),
        ("stress_Pa", True, "most stress"),
        ("stress_Pa", False, "least stress"),
    )
    fig, axes = plt.subplots(
        len(kinds), len(gammas_deg) * k, figsize=(1.6 * len(gammas_deg) * k, 1.25 * len(kinds))
    )
    axes = np.atleast_2d(axes)
    shapes = np.asarray(columns["shape"])
    for r, (name, best, label) in enumerate(kinds):
        values = np.asarray(columns[name])
        for g_index, gamma_deg in enumerate(gammas_deg):
            rows_at = np.asarray(rows[gamma_deg])
            order = rows_at[np.argsort(values[rows_at])]
            order = order[np.isfinite(values[order])]
            chosen = order[::-1][:k] if best else order[:k]
            for j in range(k):
                ax = axes[r, g_index * k + j]
                if j >= len(chosen):
                    ax.axis("off")
                    continue
                index = int(shapes[chosen[j]])
                colour = "tab:green" if best else "tab:red"
                unit = "N" if name == "fz_N" else "kPa"
                value = values[chosen[j]] / (1 if name == "fz_N" else 1e3)
                _mini(ax, family, index, colour, f"{gamma_deg:g}deg #{index}\n{value:.3g} {unit}")
            axes[r, g_index * k].set_ylabel(label, fontsize=7)
    fig.suptitle("Gallery: best (green) and worst (red) shapes per angle", fontsize=10)
    fig.tight_layout()
    return fig


def plot_material_comparison(pairs, *, names):
    """Fz of every shape under one law against another, per angle.

    ``pairs`` maps each intrusion angle [deg] to ``(fz_first, fz_second)`` [N],
    the same shapes in the same order under the two laws ``names``.
    """
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(pairs), figsize=(3.6 * len(pairs), 3.4))
    axes = np.atleast_1d(axes)
    for g_index, (gamma_deg, (a, b)) in enumerate(pairs.items()):
        ax = axes[g_index]
        ax.scatter(
            np.asarray(b),
            np.asarray(a),
            s=3,
            color=_COLOURS[g_index % 6],
            alpha=0.4,
            lw=0,
            rasterized=True,
        )
        ax.set_xlabel(f"Fz, {names[1]} [N]")
        if g_index == 0:
            ax.set_ylabel(f"Fz, {names[0]} [N]")
        ax.set_title(f"gamma = {gamma_deg:g} deg", fontsize=9)
    fig.suptitle("Same shapes, two laws", fontsize=10)
    fig.tight_layout()
    return fig


_CLASS_COLOURS = {
    "thin flat": "#1f77b4",
    "tub": "#ff7f0e",
    "wedge": "#d62728",
    "bowl": "#2ca02c",
    "wavy": "#9467bd",
}


def plot_winner_blend(panels):
    """The winning shape's class along a blend of two laws, one panel per angle.

    ``panels`` maps each intrusion angle [deg] to a dict of plain arrays:
    ``ratio`` (the wall ratio alpha_z(90, 90) / alpha_z(0, 90) along the
    blend) [-], ``force`` (the winner's normalised Fz) [m^3], ``classes`` (the
    winner's class at each sample), ``changes`` (ratios where the class
    changes), ``names`` and ``ratios`` (the two laws and their ratios).
    """
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.4), squeeze=False)
    for ax, (gamma_deg, panel) in zip(axes[0], panels.items(), strict=True):
        ratio, force = np.asarray(panel["ratio"]), np.asarray(panel["force"])
        kinds = np.asarray(panel["classes"])
        for kind in dict.fromkeys(kinds.tolist()):
            chosen = kinds == kind
            ax.plot(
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
                f"r = {change:.3f}", (change, ax.get_ylim()[1]), fontsize=7, ha="left", va="top"
            )
        for name, value in zip(panel["names"], panel["ratios"], strict=True):
            ax.axvline(value, color="0.6", lw=0.6)
            ax.annotate(
                name,
                (value, ax.get_ylim()[0]),
                fontsize=7,
                rotation=90,
                ha="right",
                va="bottom",
                color="0.4",
            )
        ax.set_xlabel("alpha_z(90, 90) / alpha_z(0, 90) of the blended law")
        ax.set_ylabel("winner's Fz / alpha_z(0, 90) [cm^3]")
        ax.set_title(f"gamma = {gamma_deg:g} deg", fontsize=9)
        ax.legend(fontsize=7)
    fig.suptitle("Winning shape along a blend of two laws", fontsize=10)
    fig.tight_layout()
    return fig
