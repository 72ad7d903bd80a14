"""Virtual plate experiments: forces against hand calculations, files round trip."""

from __future__ import annotations

import math

import numpy as np
import pytest

import terradyn as td

AREA = 0.025 * 0.038  # the study's plate [m^2]


def protocol(beta_deg, gamma_deg, **options):
    return td.experiments.StudyProtocol(
        attack_angles=np.radians(beta_deg), intrusion_angles=np.radians(gamma_deg), **options
    )


def quiet(**options):
    settings = {"noise": 0.0, "repeat_scatter": 0.0, "rod_drag": 0.0,
                "surface_layer": 0.0, "bottom_layer": 0.0}  # fmt: skip
    settings.update(options)
    return settings


def test_plate_force_is_alpha_area_depth_for_the_li_law(li2013_generic):
    # Li et al. 2013 generic law, zeta = 1 N/cm^3: alpha_z(0, 90 deg) = 1 N/cm^3
    # (literature.md s. 2); at centre depth 8 cm, Fz = 1e6 N/m^3 * 9.5e-4 m^2 * 0.08 m = 76 N
    law = li2013_generic
    data = td.experiments.simulate_experiment(
        law, protocol=protocol([0], [90], repeats=1), output_rate=100, **quiet()
    )
    trial = data.plates()[0]
    depth = trial.depths()
    i = int(np.argmin(np.abs(depth - 0.08)))
    assert trial.force[i, 1] == pytest.approx(1e6 * AREA * depth[i], rel=1e-9)
    assert trial.force[i, 1] == pytest.approx(76.0, abs=0.2)
    assert trial.force[i, 0] == pytest.approx(0.0, abs=1e-9)


def test_check_values_of_the_li_law_through_the_whole_chain(li2013_generic):
    # literature.md s. 2: beta 30, gamma 45 deg -> alpha_x 0.2940, alpha_z 0.7342 (zeta = 1)
    law = li2013_generic
    data = td.experiments.simulate_experiment(
        law, protocol=protocol([30], [45], repeats=1), output_rate=100, **quiet()
    )
    table = td.fitting.alpha_table(data)
    assert table.alpha_x[0] / 1e6 == pytest.approx(0.2940, abs=1e-4)
    assert table.alpha_z[0] / 1e6 == pytest.approx(0.7342, abs=1e-4)


def test_rod_and_cohesion_add_their_hand_calculated_forces(demo_powder):
    law = demo_powder
    rod_drag, cohesive_offset = 50.0, 200.0  # N/m, Pa
    data = td.experiments.simulate_experiment(
        law, protocol=protocol([0], [60], repeats=1), output_rate=100,
        **quiet(rod_drag=rod_drag, cohesive_offset=cohesive_offset),
    )  # fmt: skip
    rod = data.rods()[0]
    depth = rod.depths()
    i = int(np.argmin(np.abs(depth - 0.06)))
    # rod: -rod_drag * depth * (cos 60, -sin 60)
    assert rod.force[i, 0] == pytest.approx(-rod_drag * depth[i] * 0.5, rel=1e-9)
    assert rod.force[i, 1] == pytest.approx(rod_drag * depth[i] * math.sin(math.radians(60)))
    plate = data.plates()[0]
    # the core's model (Material.cohesive_offset): extra depth c / alpha_z(0, 90 deg),
    # here 200 Pa / 0.25 N/cm^3 = 200 / 2.5e5 m = 0.8 mm, on the whole (flat) plate
    ax, az = law.alpha(0.0, math.radians(60))
    extra = cohesive_offset / 2.5e5
    expected_z = az * AREA * (depth[i] + extra)
    assert plate.force[i, 1] - rod.force[i, 1] == pytest.approx(expected_z, rel=1e-9)
    expected_x = -ax * AREA * (depth[i] + extra)
    assert plate.force[i, 0] - rod.force[i, 0] == pytest.approx(expected_x, rel=1e-9)


def test_cohesive_offset_is_the_materials_cohesion_in_the_core():
    # the same forces as force_vs_depth with Material(cohesive_offset=c), and the material's own
    # cohesive_offset is used when no offset is given
    import dataclasses

    law = dataclasses.replace(td.materials.get("demo-powder"), cohesive_offset=300.0)
    p = protocol([30], [45], repeats=1)
    own = td.experiments.simulate_experiment(law, protocol=p, output_rate=100, **quiet())
    given = td.experiments.simulate_experiment(
        td.materials.get("demo-powder"), protocol=p, output_rate=100,
        **quiet(cohesive_offset=300.0),
    )  # fmt: skip
    np.testing.assert_array_equal(own.plates()[0].force, given.plates()[0].force)
    assert own.metadata["cohesive_offset_Pa"] == "300"
    # intercept of the cell = alpha(beta, gamma) * c / alpha_z(0, 90 deg)
    table = td.fitting.alpha_table(own)
    ax, az = law.alpha(math.radians(30), math.radians(45))
    assert table.intercept_z[0] == pytest.approx(az * 300.0 / 2.5e5, rel=1e-4)
    assert table.intercept_x[0] == pytest.approx(ax * 300.0 / 2.5e5, rel=1e-4)


def test_write_and_read_back_keep_the_data(tmp_path, demo_powder):
    data = td.experiments.simulate_experiment(
        demo_powder, protocol=protocol([0, 45], [0, 90]), output_rate=20
    )
    folder = td.experiments.write(data, tmp_path / "plates")
    again = td.experiments.read(folder)
    assert again.synthetic and "not a measurement" in again.metadata["note"]
    first_lines = {(folder / t.file).read_text().splitlines()[0] for t in data.trials}
    assert first_lines == {
        "# synthetic: true (virtual experiment made by terradyn; not a measurement)"
    }
    assert [t.trial_id for t in again.trials] == [t.trial_id for t in data.trials]
    for before, after in zip(data.trials, again.trials, strict=True):
        np.testing.assert_allclose(after.time, before.time, rtol=1e-8)
        np.testing.assert_allclose(after.force, before.force, rtol=1e-5, atol=1e-6)
        assert after.key == before.key and after.start_depth == pytest.approx(before.start_depth)
    with pytest.raises(FileExistsError, match="not empty"):
        td.experiments.write(data, folder)


def test_options_are_checked(demo_powder):
    law = demo_powder
    with pytest.raises(ValueError, match="output_rate"):
        td.experiments.simulate_experiment(law, output_rate=300)
    with pytest.raises(ValueError, match="noise"):
        td.experiments.simulate_experiment(law, noise=-1)
    with pytest.raises(ValueError, match="intrusion_angles"):
        protocol([0], [120])


def test_shipped_demo_is_synthetic_small_and_fits():
    folder = td.experiments.DEMO_PLATES
    size = sum(p.stat().st_size for p in folder.iterdir())
    assert size < 3e6
    readme = (folder / "README.txt").read_text()
    assert "SYNTHETIC" in readme and "NOT measurements" in readme
    data = td.experiments.read(folder)
    assert data.synthetic and len(data.plates()) == 108  # 54 intrusions + 54 drags
    # made with a cohesive_offset of 150 Pa (README.txt): fitted back within 3 standard errors
    assert data.metadata["cohesive_offset_Pa"] == "150"
    assert "extra depth" in data.metadata["cohesive_offset_model"]
    fit = td.fitting.fit_law(td.fitting.alpha_table(data), bootstrap=0)
    assert abs(fit.cohesive_offset - 150.0) < 3 * fit.cohesive_offset_error
    assert 0 < fit.cohesive_offset_error < 50.0
