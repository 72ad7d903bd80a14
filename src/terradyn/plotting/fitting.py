"""Figures of the fitting chain: raw trials, stress lines, alpha maps, fits, comparisons.

Every function returns a matplotlib Figure (Agg backend unless one is
active); :func:`terradyn.plotting._backend.save` writes it atomically.
Units on the axes: cm, N, kPa and N/cm^3.
"""

from __future__ import annotations

import numpy as np

from terradyn.conventions import N_PER_CM3
from terradyn.plotting._backend import pyplot

__all__ = [
    "plot_alpha_maps",
    "plot_coefficients",
    "plot_law_comparison",
    "plot_residuals",
    "plot_scaled_coefficients",
    "plot_stress_lines",
    "plot_trial_forces",
    "plot_validation",
]


def plot_trial_forces(data, trial_id):
    """Raw Fx, Fz of one plate trial and of its rod-only run(s) against depth
    (travel for a horizontal drag)."""
    from terradyn.fitting.processing import _coordinate

    plt = pyplot()
    trial = data.trial(trial_id)
    figure, axes = plt.subplots(1, 2, figsize=(9, 3.6), sharex=True)
    label = "travel [cm]" if trial.is_drag else "plate centre depth [cm]"
    for index, (axis, name) in enumerate(zip(axes, ("Fx", "Fz"), strict=True)):
        axis.plot(_coordinate(trial) * 100, trial.force[:, index], lw=1, label="plate + rod")
        for rod in data.rods_for(trial):
            axis.plot(_coordinate(rod) * 100, rod.force[:, index], lw=1, label=rod.trial_id)
        axis.set_xlabel(label)
        axis.set_ylabel(f"{name} [N]")
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    figure.suptitle(f"trial {trial.trial_id}: raw forces with its rod-only run")
    figure.tight_layout()
    return figure


def _table_settings(table):
    """Depth window [m], steady fraction and rod subtraction recorded by alpha_table."""
    settings = {}
    text = str(table.metadata.get("depth_window_cm", ""))
    if ".." in text:
        low, high = text.split("..", 1)
        settings["depth_window"] = (float(low) / 100, float(high) / 100)
    if table.metadata.get("steady_fraction", ""):
        settings["steady_fraction"] = float(table.metadata["steady_fraction"])
    if table.metadata.get("rod_subtracted", "") in ("true", "false"):
        settings["subtract_rod"] = table.metadata["rod_subtracted"] == "true"
    return settings


def plot_stress_lines(
    data,
    table,
    *,
    attack_angle,
    intrusion_angle,
    depth_window=None,
    steady_fraction=None,
    subtract_rod=None,
):
    """Stress against depth of every repeat of one cell, with its fitted lines.

    Parameters
    ----------
    data : ExperimentDataset
    table : AlphaTable
        The table fitted from ``data``.
    attack_angle, intrusion_angle : float
        The cell shown (the nearest one) [rad].
    depth_window : (float, float), optional
        Depth window of the line fit [m], shaded.
    steady_fraction : float, optional
        Steady part of horizontal drags [-].
    subtract_rod : bool, optional
        Whether the rod-only runs are subtracted.

    Each of the last three defaults to what ``table.metadata`` records (the
    settings of :func:`terradyn.fitting.alpha_table`), else to the library
    defaults, so that the figure shows what was fitted.
    """
    from terradyn.fitting.processing import (
        DEFAULT_DEPTH_WINDOW,
        DEFAULT_STEADY_FRACTION,
        plate_stress,
    )

    plt = pyplot()
    recorded = _table_settings(table)
    if depth_window is None:
        depth_window = recorded.get("depth_window", DEFAULT_DEPTH_WINDOW)
    if steady_fraction is None:
        steady_fraction = recorded.get("steady_fraction", DEFAULT_STEADY_FRACTION)
    if subtract_rod is None:
        subtract_rod = recorded.get("subtract_rod", True)
    window = depth_window
    cell = int(
        np.argmin(
            np.hypot(table.attack_angle - attack_angle, table.intrusion_angle - intrusion_angle)
        )
    )
    beta, gamma = table.attack_angle[cell], table.intrusion_angle[cell]
    trials = [
        t
        for t in data.plates()
        if np.isclose(t.attack_angle, beta) and np.isclose(t.intrusion_angle, gamma)
    ]
    figure, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    signs = (-1.0, 1.0)
    for trial in trials:
        coordinate, stress = plate_stress(data, trial, subtract_rod=subtract_rod)
        if trial.is_drag:
            steady = coordinate >= coordinate[-1] * (1 - steady_fraction)
            for i, axis in enumerate(axes):
                value = signs[i] * stress[steady, i].mean()
                axis.plot(trial.drag_depth * 100, value / 1e3, "o", color="C0", ms=4)
            continue
        for i, axis in enumerate(axes):
            axis.plot(
                coordinate * 100, signs[i] * stress[:, i] / 1e3, lw=0.8, color="C0", alpha=0.6
            )
    depths = np.linspace(0, max(window[1], 0.1), 50)
    names = (("alpha_x", "intercept_x", "-sigma_x"), ("alpha_z", "intercept_z", "sigma_z"))
    for axis, (slope_name, intercept_name, label) in zip(axes, names, strict=True):
        for r in range(table.repeats[slope_name].shape[1]):
            slope = table.repeats[slope_name][cell, r]
            if np.isnan(slope):
                continue
            intercept = table.repeats.get(intercept_name, np.zeros_like(table.repeats[slope_name]))
            line = slope * depths + np.nan_to_num(intercept[cell, r])
            axis.plot(depths * 100, line / 1e3, "--", color="C1", lw=1)
        axis.axvspan(window[0] * 100, window[1] * 100, color="0.9", zorder=0)
        axis.set_xlabel("plate centre depth [cm]")
        axis.set_ylabel(f"{label} [kPa]")
        axis.grid(alpha=0.3)
    figure.suptitle(
        f"stress against depth, beta = {np.degrees(beta):.0f} deg, gamma = "
        f"{np.degrees(gamma):.0f} deg (dashed: fitted lines; grey: depth window)"
    )
    figure.tight_layout()
    return figure


def _grid_image(axis, beta, gamma, values, title, *, limit=None, cmap="viridis", span=None):
    image = axis.pcolormesh(
        np.degrees(beta),
        np.degrees(gamma),
        values / N_PER_CM3,
        shading="nearest",
        cmap=cmap,
        vmin=(None if span is None else span[0]) if limit is None else -limit,
        vmax=(None if span is None else span[1]) if limit is None else limit,
    )
    axis.set_title(title, fontsize=9)
    axis.set_xlabel("beta [deg]")
    axis.set_ylabel("gamma [deg]")
    axis.figure.colorbar(image, ax=axis, label="N/cm^3")


def _cells_image(table, values):
    betas = np.unique(table.attack_angle)
    gammas = np.unique(table.intrusion_angle)
    image = np.full((gammas.size, betas.size), np.nan)
    image[
        np.searchsorted(gammas, table.intrusion_angle), np.searchsorted(betas, table.attack_angle)
    ] = values
    return betas, gammas, image


def plot_alpha_maps(table, material):
    """alpha_x and alpha_z of the data (cells) and of the fitted law (map)."""
    from terradyn.fitting.compare import law_maps

    plt = pyplot()
    maps = law_maps(material)
    figure, axes = plt.subplots(2, 2, figsize=(10, 7))
    for row, name in enumerate(("alpha_x", "alpha_z")):
        betas, gammas, image = _cells_image(table, getattr(table, name))
        both = np.concatenate([image.ravel(), getattr(maps, name).ravel()]) / N_PER_CM3
        span = (float(np.nanmin(both)), float(np.nanmax(both)))
        _grid_image(axes[row, 0], betas, gammas, image, f"{name}: data (cell means)", span=span)
        _grid_image(
            axes[row, 1],
            maps.attack_angle,
            maps.intrusion_angle,
            getattr(maps, name),
            f"{name}: fit ({material.name})",
            span=span,
        )
    figure.tight_layout()
    return figure


def plot_residuals(fit):
    """Residual (data minus fit) of alpha_x and alpha_z per cell."""
    plt = pyplot()
    figure, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    limit = float(np.nanmax(np.abs(fit.residuals))) / N_PER_CM3 or 1.0
    for index, name in enumerate(("alpha_x", "alpha_z")):
        betas, gammas, image = _cells_image(fit.table, fit.residuals[:, index])
        _grid_image(
            axes[index], betas, gammas, image, f"{name}: data - fit", limit=limit, cmap="RdBu_r"
        )
    figure.tight_layout()
    return figure


def plot_coefficients(fit):
    """Fitted coefficients with standard errors (bars) and bootstrap intervals."""
    plt = pyplot()
    terms = list(fit.terms)
    values = np.array([fit.coefficients[t] for t in terms]) / N_PER_CM3
    errors = np.array([fit.standard_errors[t] for t in terms]) / N_PER_CM3
    low = np.array([fit.confidence_intervals[t][0] for t in terms]) / N_PER_CM3
    high = np.array([fit.confidence_intervals[t][1] for t in terms]) / N_PER_CM3
    figure, axis = plt.subplots(figsize=(max(6, 0.5 * len(terms)), 3.8))
    position = np.arange(len(terms))
    axis.bar(
        position,
        values,
        yerr=np.nan_to_num(errors),
        capsize=3,
        color="C0",
        label="coefficient +- standard error",
    )
    if np.isfinite(low).any():
        axis.vlines(
            position + 0.25, low, high, color="C3", label=f"{fit.confidence:.0%} bootstrap interval"
        )
    axis.set_xticks(position, terms, rotation=60, fontsize=8)
    axis.set_ylabel("N/cm^3")
    axis.axhline(0, color="k", lw=0.5)
    axis.legend(fontsize=8)
    axis.set_title(
        f"{fit.material.name}: R^2 = {fit.r_squared:.4f}, RMSE = {fit.rmse / N_PER_CM3:.4f} N/cm^3",
        fontsize=9,
    )
    figure.tight_layout()
    return figure


def plot_law_comparison(first, second):
    """Heatmaps of two laws and of their difference (first - second)."""
    from terradyn.fitting.compare import law_maps

    plt = pyplot()
    a, b = law_maps(first), law_maps(second)
    difference = a - b
    figure, axes = plt.subplots(2, 3, figsize=(14, 7))
    for row, name in enumerate(("alpha_x", "alpha_z")):
        _grid_image(
            axes[row, 0],
            a.attack_angle,
            a.intrusion_angle,
            getattr(a, name),
            f"{name}: {first.name}",
        )
        _grid_image(
            axes[row, 1],
            b.attack_angle,
            b.intrusion_angle,
            getattr(b, name),
            f"{name}: {second.name}",
        )
        values = getattr(difference, name)
        limit = float(np.max(np.abs(values))) / N_PER_CM3 or 1.0
        _grid_image(
            axes[row, 2],
            a.attack_angle,
            a.intrusion_angle,
            values,
            f"{name}: difference",
            limit=limit,
            cmap="RdBu_r",
        )
    figure.tight_layout()
    return figure


def plot_scaled_coefficients(materials):
    """Bar chart of scaled Fourier coefficients (each / alpha_z(0, 90 deg)) of several media."""
    from terradyn.fitting.compare import scaled_coefficients

    plt = pyplot()
    materials = list(materials)
    scaled = [scaled_coefficients(m) for m in materials]
    terms = [t for t in scaled[0] if any(abs(s[t]) > 0 for s in scaled)]
    figure, axis = plt.subplots(figsize=(max(6, 0.6 * len(terms)), 3.8))
    width = 0.8 / len(materials)
    position = np.arange(len(terms))
    for index, (material, values) in enumerate(zip(materials, scaled, strict=True)):
        axis.bar(position + index * width, [values[t] for t in terms], width, label=material.name)
    axis.set_xticks(position + 0.4 - width / 2, terms, rotation=60, fontsize=8)
    axis.set_ylabel("coefficient / alpha_z(0, 90 deg) [-]")
    axis.axhline(0, color="k", lw=0.5)
    axis.legend(fontsize=8)
    figure.tight_layout()
    return figure


def plot_validation(validation, *, title=""):
    """Measured (solid) against predicted (dashed) Fx and Fz against depth."""
    plt = pyplot()
    figure, axis = plt.subplots(figsize=(6, 4))
    depth = validation.depth * 100
    for index, name in enumerate(("Fx", "Fz")):
        colour = f"C{index}"
        axis.plot(depth, validation.measured[:, index], "-", color=colour, label=f"{name} measured")
        axis.plot(
            depth, validation.predicted[:, index], "--", color=colour, label=f"{name} predicted"
        )
    axis.set_xlabel("depth of lowest point [cm]")
    axis.set_ylabel("force [N]")
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8)
    axis.set_title(title, fontsize=9)
    figure.tight_layout()
    return figure
