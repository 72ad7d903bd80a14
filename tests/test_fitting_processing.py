"""alpha_table: cells keyed like the rod pairing, one trial per cell and repeat."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import terradyn as td


@pytest.fixture(scope="module")
def small(demo_powder):
    protocol = td.experiments.StudyProtocol(
        attack_angles=[0.5], intrusion_angles=[math.pi / 2], repeats=2
    )
    return td.experiments.simulate_experiment(
        demo_powder, protocol=protocol, output_rate=50, seed=3
    )


def test_two_trials_with_the_same_cell_and_repeat_are_refused_naming_both(small):
    first, second = small.plates()
    twin = dataclasses.replace(second, repeat=first.repeat)
    data = td.experiments.ExperimentDataset((*small.rods(), first, twin), small.metadata)
    with pytest.raises(ValueError, match=r"'b28\.6479_g90_r1' and 'b28\.6479_g90_r2'.*repeat 1"):
        td.fitting.alpha_table(data)


def test_two_drags_with_the_same_depth_and_repeat_are_refused(demo_powder):
    protocol = td.experiments.StudyProtocol(attack_angles=[0.0], intrusion_angles=[0.0], repeats=1)
    data = td.experiments.simulate_experiment(demo_powder, protocol=protocol, output_rate=50)
    plate = data.plates()[0]
    copy = dataclasses.replace(plate, trial_id="copy")
    doubled = td.experiments.ExperimentDataset((*data.trials, copy), data.metadata)
    with pytest.raises(ValueError, match=r"'b0_g0_d3cm_r1' and 'copy'.*drag depth 3 cm"):
        td.fitting.alpha_table(doubled)


def test_angles_equal_to_1e_9_rad_are_one_cell_as_in_the_rod_pairing(small):
    first, second = small.plates()
    # the same degrees written twice may differ in the last bits; grid_key pairs the rod
    # with both, so both are repeats of one cell (not two cells of one repeat each)
    nudged = dataclasses.replace(second, attack_angle=second.attack_angle + 1e-12)
    data = td.experiments.ExperimentDataset((*small.rods(), first, nudged), small.metadata)
    table = td.fitting.alpha_table(data)
    assert len(table) == 1 and table.trial_count.tolist() == [2]
    assert table.attack_angle[0] == first.attack_angle
    plain = td.fitting.alpha_table(small)
    np.testing.assert_array_equal(table.repeats["alpha_z"], plain.repeats["alpha_z"])


def test_per_trial_standard_errors_are_stored_and_written(small, tmp_path):
    table = td.fitting.alpha_table(small)
    for j, trial in enumerate(sorted(small.plates(), key=lambda t: t.repeat)):
        depth, stress = td.fitting.plate_stress(small, trial)
        inside = (depth >= 0.03) & (depth <= 0.12)  # the default window
        line = td.fitting.fit_line(depth[inside], stress[inside] * [-1.0, 1.0])
        assert table.repeats["alpha_x_standard_error"][0, j] == line.slope_error[0]
        assert table.repeats["alpha_z_standard_error"][0, j] == line.slope_error[1]
        assert table.repeats["intercept_x_standard_error"][0, j] == line.intercept_error[0]
        assert table.repeats["intercept_z_standard_error"][0, j] == line.intercept_error[1]
        assert line.slope_error[1] > 0
    path = table.save(tmp_path / "alpha.csv")
    header = path.read_text().splitlines()[len(table.metadata) + 1].split(",")
    assert {"alpha_x_standard_error_repeats_N_cm3", "intercept_z_standard_error_repeats_Pa",
            "alpha_z_standard_error_N_cm3"} <= set(header)  # fmt: skip
    again = td.fitting.read_alpha_table(path)
    for name in ("alpha_z_standard_error", "intercept_x_standard_error"):
        np.testing.assert_allclose(again.repeats[name], table.repeats[name], rtol=1e-9)


def test_a_table_written_without_standard_errors_reads_back(tmp_path):
    path = tmp_path / "old.csv"
    path.write_text(
        "# terradyn alpha table, version 1\n"
        "beta_deg,gamma_deg,n_trials,alpha_x_repeats_N_cm3,alpha_z_repeats_N_cm3\n"
        "0,90,2,0;0,0.25;0.26\n"
    )
    table = td.fitting.read_alpha_table(path)
    assert "alpha_z_standard_error" not in table.repeats
    np.testing.assert_allclose(table.alpha_z, [0.255e6])
