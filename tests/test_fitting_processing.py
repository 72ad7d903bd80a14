"""alpha_table: cells keyed like the rod pairing, one trial per cell and repeat."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import terradyn as td


@pytest.fixture(scope="module")
def small():
    protocol = td.experiments.StudyProtocol(
        attack_angles=[0.5], intrusion_angles=[math.pi / 2], repeats=2
    )
    return td.experiments.simulate_experiment(
        td.materials.get("demo-powder"), protocol=protocol, output_rate=50, seed=3
    )


def test_two_trials_with_the_same_cell_and_repeat_are_refused_naming_both(small):
    first, second = small.plates()
    twin = dataclasses.replace(second, repeat=first.repeat)
    data = td.experiments.ExperimentDataset((*small.rods(), first, twin), small.metadata)
    with pytest.raises(ValueError, match=r"'b28\.6479_g90_r1' and 'b28\.6479_g90_r2'.*repeat 1"):
        td.fitting.alpha_table(data)


def test_two_drags_with_the_same_depth_and_repeat_are_refused():
    protocol = td.experiments.StudyProtocol(attack_angles=[0.0], intrusion_angles=[0.0], repeats=1)
    data = td.experiments.simulate_experiment(
        td.materials.get("demo-powder"), protocol=protocol, output_rate=50
    )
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
