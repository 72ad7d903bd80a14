"""The report's stress figure shows the settings the fit used."""

from __future__ import annotations

import math

import numpy as np
import pytest

import terradyn as td
from terradyn.cli.main import main


@pytest.fixture(scope="module")
def drags(demo_powder):
    protocol = td.experiments.StudyProtocol(
        attack_angles=[0.0], intrusion_angles=[0.0, math.pi / 2], repeats=1
    )
    return td.experiments.simulate_experiment(
        demo_powder, protocol=protocol, output_rate=50, rod_drag=200.0
    )


def span_cm(axis):
    patch = axis.patches[0]
    x = patch.get_path().transformed(patch.get_patch_transform()).vertices[:, 0]
    return float(x.min()), float(x.max())


def test_drag_points_use_the_given_steady_fraction_and_rod_setting(drags):
    from terradyn.plotting.fitting import plot_stress_lines

    table = td.fitting.alpha_table(drags, steady_fraction=0.3, subtract_rod=False)
    figure = plot_stress_lines(
        drags, table, attack_angle=0.0, intrusion_angle=0.0,
        depth_window=(0.04, 0.10), steady_fraction=0.3, subtract_rod=False,
    ).figure  # fmt: skip
    points = [line for line in figure.axes[1].lines if line.get_marker() == "o"]
    expected = []
    for trial in drags.plates():
        if trial.is_drag:
            travel, stress = td.fitting.plate_stress(drags, trial, subtract_rod=False)
            last = travel >= 0.7 * travel[-1]  # the last 30 % of the travel
            expected.append(stress[last, 1].mean() / 1e3)  # kPa
    np.testing.assert_allclose([p.get_ydata()[0] for p in points], expected, rtol=1e-12)
    assert span_cm(figure.axes[0]) == pytest.approx((4.0, 10.0))


def test_settings_default_to_what_the_table_records(drags):
    from terradyn.plotting.fitting import plot_stress_lines

    table = td.fitting.alpha_table(drags, depth_window=(0.04, 0.10))
    figure = plot_stress_lines(drags, table, attack_angle=0.0, intrusion_angle=math.pi / 2).figure
    assert span_cm(figure.axes[0]) == pytest.approx((4.0, 10.0))


def test_fit_cli_defaults_are_the_library_constants():
    from terradyn.cli.main import build_parser

    args = build_parser().parse_args(["fit", "data", "-o", "law.json"])
    low, high = td.fitting.DEFAULT_DEPTH_WINDOW
    assert args.depth_min_cm == pytest.approx(low * 100) and args.depth_max_cm == pytest.approx(
        high * 100
    )
    assert args.steady_fraction == td.fitting.DEFAULT_STEADY_FRACTION


def test_fit_cli_passes_its_settings_to_the_figure(tmp_path, monkeypatch, demo_grid_dataset):
    from terradyn.plotting import fitting as figures

    folder = td.experiments.write(demo_grid_dataset, tmp_path / "plates")
    seen = {}
    real = figures.plot_stress_lines

    def spy(*args, **options):
        seen.update(options)
        return real(*args, **options)

    monkeypatch.setattr(figures, "plot_stress_lines", spy)
    from terradyn.plotting import _backend

    def closed(figure, path, **options):  # the figures are built, not rendered: this test
        _backend.pyplot().close(figure)  # is about what reaches them (rendering: the
        return path  # fit-report tests of test_fitting_cli.py and test_fitting_trust.py)

    monkeypatch.setattr(_backend, "save", closed)
    code = main(
        [
            "fit",
            str(folder),
            "-o",
            str(tmp_path / "law.json"),
            "--report",
            str(tmp_path / "report"),
            "--terms",
            "li2013",
            "--bootstrap",
            "0",
            "--depth-min-cm",
            "4",
            "--depth-max-cm",
            "10",
            "--steady-fraction",
            "0.3",
        ]
    )
    assert code == 0
    assert seen["depth_window"] == pytest.approx((0.04, 0.10))
    assert seen["steady_fraction"] == 0.3 and seen["subtract_rod"] is True
