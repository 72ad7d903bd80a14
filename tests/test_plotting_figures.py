"""Every figure function draws into the axes it is given, returns its artists
and labels its axes with units (issue 14); the style's helpers format units
and numbers as the figures need."""

from __future__ import annotations

import inspect
import math
import re

import numpy as np
import pytest

import terradyn as td

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

from matplotlib.figure import Figure  # noqa: E402
from matplotlib.mathtext import MathTextParser  # noqa: E402

from terradyn.plotting import core, design, fitting, gait, landing, style, wheel  # noqa: E402

#: the modules whose every figure function is rendered here
MODULES = (core, design, fitting, wheel, gait, landing)
#: their public functions that are no figure function (no axes to draw into)
NOT_FIGURES = ("save_figure", "draw_body", "animate_landing", "law_grids")

#: a label with a unit: "quantity [unit]", the unit in mathtext (no "^2" left)
UNIT = re.compile(r"\S \[[^\]]+\]$")

MATHTEXT = MathTextParser("path")

FAMILY = td.design.FootpadFamily(columns=(0.015, 0.03, 0.045), levels=(0.005, 0.015, 0.03))


def axes(nrows=1, ncols=1):
    """Small axes of a figure made here (not by pyplot)."""
    figure = Figure(figsize=(1.2 * ncols + 1, 1.0 * nrows + 0.5), dpi=30)
    grid = figure.subplots(nrows, ncols, squeeze=False)
    return grid if grid.size > 1 else grid[0, 0]


@pytest.fixture(scope="module")
def fitted(demo_grid_dataset):
    table = td.fitting.alpha_table(demo_grid_dataset)
    return demo_grid_dataset, table, td.fitting.fit_law(table, "li2013", bootstrap=0)


@pytest.fixture(scope="module")
def study_columns():
    return synthetic_columns()


def synthetic_columns():
    """Synthetic sweep columns (3 angles x the 27 shapes; mirror images tie)."""
    shapes = np.arange(FAMILY.size)
    depths = FAMILY.control_depths(shapes)
    area = 1e-4 * (6 + 10 * depths.sum(axis=1))
    fz = 2 + 100 * np.abs(depths - depths[:, ::-1]).sum(axis=1) + 50 * depths.sum(axis=1)
    columns = {
        "shape": np.tile(shapes, 3),
        "area_m2": np.tile(area, 3),
        "fz_N": np.concatenate([fz, 1.3 * fz, 1.7 * fz]),
    }
    columns["stress_Pa"] = columns["fz_N"] / columns["area_m2"]
    rows = {g: np.arange(FAMILY.size) + i * FAMILY.size for i, g in enumerate((20, 45, 90))}
    fronts = {g: r[:2] for g, r in rows.items()}
    return columns, rows, fronts


def calls(fitted, study_columns):
    """figure function -> (call with the given axes, the axes made for it)."""
    law, other = td.materials.get("li2013-generic"), td.materials.get("poppy-lp")
    plate = td.geometry.plate(length=0.025, width=0.038, attack_angle=0.2)
    history = td.force_vs_depth(plate, law, intrusion_angle=1.0, depths=[0.0, 0.01, 0.02])
    data, table, fit = fitted
    from terradyn.fitting.validation import validate_forces

    validation = validate_forces(
        plate, law, depth=history.depth, force=history.force, intrusion_angle=1.0
    )
    columns, rows, fronts = study_columns
    one = {20: rows[20]}  # one angle: fewer axes to make (axes are the slow part)
    curve = (np.array([0.0, 0.05]), np.array([0.0, -1.0]), np.array([0.0, 3.0]))
    panel = {
        "ratio": np.linspace(0.2, 0.6, 5), "force": np.linspace(1e-6, 2e-6, 5),
        "classes": ["tub", "tub", "wedge", "wedge", "wedge"], "changes": [0.4],
        "names": ("a", "b"), "ratios": (0.2, 0.6),
    }  # fmt: skip
    phase = np.linspace(0.0, 2 * np.pi, 6, endpoint=False)
    cycle_force = np.column_stack([np.sin(phase), 2 + np.cos(phase)])  # [N] 2D
    landings = [
        {"pad": "disk", "gravity_m_s2": g, "speed_m_s": 0.5, "sinkage_m": 0.01 / g}
        for g in (1.62, 3.71, 9.81)
    ]
    return {
        "law_heatmaps": lambda a: core.law_heatmaps(law, resolution=5, axes=a),
        "plot_laws": lambda a: core.plot_laws([law, other], mode="shape", difference=True,
                                              resolution=5, axes=a),
        "force_figure": lambda a: core.force_figure(plate, history, intrusion_angle=1.0, axes=a),
        "plot_trial_forces": lambda a: fitting.plot_trial_forces(data, "b0_g90_r1", axes=a),
        "plot_stress_lines": lambda a: fitting.plot_stress_lines(
            data, table, intrusion_angle=math.pi / 2, attack_angles=[0.0], axes=a
        ),
        "plot_alpha_maps": lambda a: fitting.plot_alpha_maps(table, fit.material, axes=a),
        "plot_residuals": lambda a: fitting.plot_residuals(fit, axes=a),
        "plot_coefficients": lambda a: fitting.plot_coefficients(fit, ax=a),
        "plot_law_comparison": lambda a: fitting.plot_law_comparison(
            law, other, mode="shape", resolution=5, axes=a
        ),
        "plot_scaled_coefficients": lambda a: fitting.plot_scaled_coefficients(
            [law, other], ax=a
        ),
        "plot_validation": lambda a: fitting.plot_validation(validation, ax=a),
        "plot_shapes": lambda a: design.plot_shapes(FAMILY, [0, 13, 14], axes=a),
        "plot_intrusion": lambda a: design.plot_intrusion(
            FAMILY, 13, intrusion_angle=1.0, max_depth=0.05, ax=a
        ),
        "plot_force_depth": lambda a: design.plot_force_depth(
            {"shape 0": curve}, intrusion_angle=1.0, ax=a
        ),
        "plot_force_vs_area": lambda a: design.plot_force_vs_area(
            columns, FAMILY, rows=one, fronts=fronts, k=2, axes=a
        ),
        "plot_stress_vs_area": lambda a: design.plot_stress_vs_area(columns, rows=rows, k=2, ax=a),
        "plot_gallery": lambda a: design.plot_gallery(columns, FAMILY, rows=one, k=1, axes=a),
        "plot_material_comparison": lambda a: design.plot_material_comparison(
            {20: (columns["fz_N"][:27], columns["fz_N"][27:54])}, names=("a", "b"), axes=a
        ),
        "plot_winner_blend": lambda a: design.plot_winner_blend({45: panel}, axes=a),
        "plot_slip_sweep": lambda a: wheel.plot_slip_sweep(
            [0.0, 0.5, 0.0, 0.5], [1.0, 3.0, 0.5, 2.0], [0.01, 0.02, 0.01, 0.02],
            slip_angle_deg=[0, 0, 20, 20], axes=a,
        ),
        "plot_cycle_force": lambda a: gait.plot_cycle_force(phase, cycle_force, ax=a),
        "plot_cycle_moment": lambda a: gait.plot_cycle_moment(phase, cycle_force[:, 0], ax=a),
        "plot_cycle_power": lambda a: gait.plot_cycle_power(phase, cycle_force[:, 1], ax=a),
        "cycle_figure": lambda a: gait.cycle_figure(
            phase, cycle_force, cycle_force[:, 0], cycle_force[:, 1], axes=a
        ),
        "plot_touchdown": lambda a: landing.plot_touchdown(touchdown(), axes=a),
        "plot_sinkage_comparison": lambda a: landing.plot_sinkage_comparison(landings, ax=a),
        "plot_landing": lambda a: landing.plot_landing(landed(), axes=a),
        "plot_dispersions": lambda a: landing.plot_dispersions(dispersed(), axes=a),
    }, {
        "law_heatmaps": axes(1, 2), "plot_laws": axes(3, 2), "force_figure": axes(1, 2),
        "plot_trial_forces": axes(1, 2), "plot_stress_lines": axes(2, 1),
        "plot_alpha_maps": axes(2, 2), "plot_residuals": axes(1, 2),
        "plot_coefficients": axes(), "plot_law_comparison": axes(3, 2),
        "plot_scaled_coefficients": axes(), "plot_validation": axes(),
        "plot_shapes": axes(1, 3), "plot_intrusion": axes(), "plot_force_depth": axes(),
        "plot_force_vs_area": axes(3, 1), "plot_stress_vs_area": axes(),
        "plot_gallery": axes(2, 1), "plot_material_comparison": axes(),
        "plot_winner_blend": axes(), "plot_slip_sweep": axes(1, 2),
        "plot_cycle_force": axes(), "plot_cycle_moment": axes(), "plot_cycle_power": axes(),
        "cycle_figure": axes(1, 3), "plot_touchdown": axes(1, 3),
        "plot_sinkage_comparison": axes(), "plot_landing": axes(2, 2),
        "plot_dispersions": axes(1, 2),
    }  # fmt: skip


def touchdown(gravity=3.71, sideways=100.0):
    """A synthetic touchdown history (no integration: the figure is under test)."""
    from terradyn.dynamics.touchdown import Touchdown

    t = np.linspace(0.0, 0.1, 5)
    forces = np.column_stack([-sideways * t, 0 * t, 1.8732e4 * t])
    return Touchdown(
        sinkage=0.0373, peak_force=1873.2, peak_deceleration=10.0, stop_time=0.1, stopped=True,
        stroke_used=0.0, final_velocity=np.zeros(3), froude=0.1, gravity=gravity, inertia=True,
        times=t, positions=np.zeros((5, 3)), velocities=np.zeros((5, 3)),
        depths=np.linspace(0.0, 0.0373, 5), forces=forces,
    )  # fmt: skip


def landed():
    """A synthetic four-leg landing (the attributes plot_landing draws)."""
    from types import SimpleNamespace

    k, legs = 5, 4
    return SimpleNamespace(
        times=np.linspace(0.0, 1.0, k), attitudes=np.tile(np.eye(3), (k, 1, 1)),
        leg_forces=np.ones((k, legs, 3)), leg_axial_forces=np.ones((k, legs)),
        leg_depths=np.full((k, legs), 0.01), tipped=False, at_rest=True, gravity=1.62,
        end_time=1.0, sinkages=np.full(legs, 0.01),
    )  # fmt: skip


def dispersed():
    """Synthetic Monte Carlo landings (the attributes plot_dispersions draws)."""
    from types import SimpleNamespace

    sinkages = np.linspace(0.01, 0.02, 20).reshape(10, 2)
    return SimpleNamespace(
        sinkages=sinkages, count=10, sinkage_quantiles=lambda: (0.011, 0.015, 0.019),
        tipped=np.arange(10) == 3, slopes=np.radians(np.linspace(0, 10, 10)),
        final_tilts=np.radians(np.linspace(0, 12, 10)), tip_interval=(0.0025, 0.45),
        tip_probability=0.1,
    )  # fmt: skip


def figure_functions():
    """Every public figure function of :data:`MODULES` (not the helpers)."""
    names = set()
    for module in MODULES:
        for name in module.__all__:
            function = getattr(module, name)
            if not inspect.isfunction(function):
                continue
            parameters = inspect.signature(function).parameters
            if "ax" in parameters or "axes" in parameters:
                names.add(name)
    return names


def test_every_figure_function_takes_ax_or_axes():
    for module in MODULES:
        for name in module.__all__:
            function = getattr(module, name)
            if not inspect.isfunction(function) or name in NOT_FIGURES:
                continue
            parameters = inspect.signature(function).parameters
            assert "ax" in parameters or "axes" in parameters, name
            option = parameters.get("ax") or parameters.get("axes")
            assert option.kind is inspect.Parameter.KEYWORD_ONLY and option.default is None, name


def test_every_figure_draws_into_the_given_axes_with_units_on_its_labels(fitted, study_columns):
    from terradyn.plotting._backend import pyplot

    plt = pyplot()
    made, given = calls(fitted, study_columns)
    assert set(made) == figure_functions()  # none left out
    before = plt.get_fignums()
    for name, call in made.items():
        target = given[name]
        drawn = call(target)
        assert isinstance(drawn, style.Drawn), name
        first = np.ravel(np.asarray(target, dtype=object))[0]
        assert drawn.figure is first.figure, name  # drew into ours, made none
        assert drawn.artists, name
        labels = [
            text
            for axis in drawn.figure.axes
            for text in (axis.get_xlabel(), axis.get_ylabel())
            if text
        ]
        assert labels, name
        for text in labels:
            if name == "plot_gallery":  # rows are named by angle and measure, no axes
                continue
            if text == "term":  # the coefficient names on a bar chart's x axis
                continue
            assert UNIT.search(text), (name, text)
            assert "^" not in text.replace("$^{", ""), (name, text)  # cm$^{2}$, never cm^2
        for axis in drawn.figure.axes:  # every label and title parses as mathtext
            for text in (axis.get_xlabel(), axis.get_ylabel(), axis.get_title()):
                if "$" in text:
                    MATHTEXT.parse(text)
    assert plt.get_fignums() == before


def test_heatmaps_put_gamma_on_x_and_beta_on_y_on_one_scale(fitted):
    law = td.materials.get("li2013-generic")
    drawn = core.plot_laws([law, td.materials.get("poppy-lp")], resolution=7, axes=axes(2, 2))
    meshes = [a for k, a in drawn.artists.items() if "alpha" in k]
    assert {m.get_clim() for m in meshes} == {meshes[0].get_clim()}  # one scale
    low, high = meshes[0].get_clim()
    assert low == -high  # diverging, symmetric about zero
    for axis in drawn.axes.ravel():
        assert axis.get_xlim() == (0.0, 90.0) and axis.get_ylim() == (-90.0, 90.0)
    _, table, fit = fitted
    maps = fitting.plot_alpha_maps(table, fit.material, axes=axes(2, 2))
    for axis in maps.axes.ravel():  # the fit's map: no longer transposed, no longer to 105 deg
        assert axis.get_xlim() == (0.0, 90.0) and axis.get_ylim() == (-90.0, 90.0)
    # shape mode: alpha_z(0, 90 deg) of each law is 1 (the centre row, right edge)
    shaped = core.law_heatmaps(law, resolution=7, mode="shape", axes=axes(1, 2))
    values = shaped.artists["alpha_z"].get_array().reshape(7, 7)
    assert values[3, -1] == pytest.approx(1.0)


def test_shape_mode_compares_media_of_any_strength():
    law = td.materials.get("li2013-generic")
    stronger = td.Material("three times", law.law.scaled(3.0))
    drawn = core.plot_laws([law, stronger], mode="shape", difference=True, resolution=5,
                           axes=axes(3, 2))  # fmt: skip
    difference = drawn.artists["difference: alpha_z"].get_array()
    assert np.max(np.abs(difference)) == pytest.approx(0.0, abs=1e-12)  # same shape


def test_unit_labels_and_numbers():
    assert style.unit("cm^2") == "cm$^{2}$" and style.unit("N/cm^3") == "N/cm$^{3}$"
    assert style.unit("N m^-3") == "N m$^{-3}$" and style.unit("deg") == "°"
    assert style.label("contact area", "cm^2") == "contact area [cm$^{2}$]"
    assert style.format_value(1873.2, "N") == "1.87 kN"  # never 1.87e+03 N
    assert style.format_value(999.7, "N") == "1 kN"
    assert style.format_value(-1.14e-16, "N", scale=1.0) == "0 N"
    assert style.format_value(0.0123, "m") == "12.3 mm"
    assert style.format_value(2.5e7, "cm^2") == r"2.5$\times10^{7}$ cm$^{2}$"
    with pytest.raises(ValueError, match="kind: expected one of"):
        style.rc_params("poster")


def test_log_axis_labels_decades_in_mathtext_not_2x10_0():
    axis = axes()
    axis.plot([1, 1000], [1, 2])
    style.log_axis(axis, "x")
    formatter = axis.xaxis.get_major_formatter()
    assert type(formatter).__name__ == "LogFormatterMathtext"
    assert type(axis.xaxis.get_minor_formatter()).__name__ == "NullFormatter"


def test_force_vs_area_names_mirror_images_that_tie(study_columns):
    columns, rows, fronts = study_columns
    # shape 1 (levels 0, 0, 1) and shape 9 (1, 0, 0) are mirror images with equal force
    assert design._mirror(FAMILY, 1) == 9 and design._mirror(FAMILY, 13) is None
    names = design._shape_names(FAMILY, columns["shape"], columns["fz_N"], [1, 9, 0], rows[20])
    assert names == ["#1 = mirror of #9", "#9 = mirror of #1", "#0"]
    drawn = design.plot_force_vs_area(
        columns, FAMILY, rows={20: rows[20]}, fronts=fronts, k=2, axes=axes(3, 1)
    )
    strip = drawn.artists["20: top"]
    assert strip[-1].get_xdata().tolist() == [0.0, 1.0]  # the 1 cm scale bar [cm]


def test_a_new_figure_is_made_in_the_style_and_closes():
    from terradyn.plotting._backend import pyplot

    drawn = core.law_heatmaps(td.materials.get("li2013-generic"), resolution=5, kind="column")
    try:
        assert tuple(drawn.figure.get_size_inches()) == pytest.approx(style.SIZES["column"])
        assert drawn.ax.xaxis.label.get_size() == style.FONT_SIZES["column"]
        assert "Drawn(2 axes" in repr(drawn)
    finally:
        pyplot().close(drawn.figure)


def test_land_figures_name_gravities_format_forces_and_show_the_sideways_force():
    oblique = landing.plot_touchdown(touchdown(), axes=axes(1, 3))
    assert {"fx_time", "fx_depth"} <= set(oblique.artists)  # the horizontal force is drawn
    assert "fx_time" not in landing.plot_touchdown(touchdown(sideways=0.0), axes=axes(1, 3)).artists
    from terradyn.plotting._backend import pyplot

    drawn = landing.plot_touchdown(touchdown())  # its own figure: the title
    try:
        title = drawn.figure.get_suptitle()
        assert title.startswith("touchdown on Mars (g = 3.71 m/s$^{2}$)"), title
        assert "1.87 kN" in title and "e+03" not in title  # never 1.87e+03 N
        assert "sinkage 37.3 mm" in title
    finally:
        pyplot().close(drawn.figure)
    rows = [{"pad": "disk", "gravity_m_s2": g, "speed_m_s": 0.5, "sinkage_m": 0.01}
            for g in (1.62, 3.71, 9.81, 5.0)]  # fmt: skip
    compared = landing.plot_sinkage_comparison(rows, ax=axes())
    ticks = [t.get_text() for t in compared.ax.get_xticklabels()]
    assert ticks == ["Moon\n1.62", "Mars\n3.71", "5", "Earth\n9.81"]  # gravities named
    assert compared.ax.get_xscale() == "log"
    assert list(compared.artists) == ["disk, 0.5 m/s"]
