"""One simulate for 2D and 3D: the binned translation path equals the stepped path,
surface values, opt-in 3D shadowing, errors that name the argument, NaN in -> NaN out."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import terradyn as td
from terradyn import _stepping3d, stepping
from terradyn.kinematics import Motion, translation, translation_direction
from terradyn.laws import RFT3DLaw
from terradyn.surface import FlatSurface

LI = td.materials.get("li2013-generic")
COHESIVE = dataclasses.replace(td.materials.get("poppy-cp"), cohesive_offset=150.0)
RFT = td.Material("rft3d-test", RFT3DLaw(6e5, surface_friction=0.3), cohesive_offset=80.0,
                  density=1500.0, inertia_coefficient=0.9)  # fmt: skip


def _close(got, want):
    scale = max(1e-300, np.abs(want).max())
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * scale)


def _stepped_2d(body, material, motion, *, shadowing, surface, point):
    surface = td.surface.as_surface(surface)
    rotations = stepping._rotations(motion)
    depth = surface.depth(stepping._lowest_points(body, rotations, motion.positions))
    return stepping._steps_2d(body, material, motion, rotations, depth, surface=surface,
                              shadowing=shadowing, point=point, return_stresses=True)  # fmt: skip


@pytest.mark.parametrize("material", [LI, COHESIVE], ids=["generic", "cohesive"])
@pytest.mark.parametrize("shadowing", [True, False])
def test_2d_translation_takes_the_binned_path_and_equals_stepping(material, shadowing):
    body = td.geometry.outline(
        [[0, 0], [5, 0], [5, 3], [4, 3], [4, 1], [1, 1], [1, 3], [0, 3]], width=0.02,
        n_elements=60,
    ).transformed(angle=0.0, translation=(0.0, 0.0))  # a U: shadowing matters  # fmt: skip
    body = td.geometry.Elements(body.centres * 0.01, body.normals, body.areas * 0.01,
                                width=body.width)  # fmt: skip
    motion = translation(direction=[0.4, -1.0], distances=np.linspace(-0.01, 0.06, 15),
                         start=[0.0, 0.003], angle=0.3, speed=0.2)  # fmt: skip
    assert translation_direction(motion) is not None
    point = np.array([0.01, 0.02])
    got = td.simulate(body, material, motion, shadowing=shadowing, surface=0.004,
                      moment_point=point, return_stresses=True)  # fmt: skip
    want = _stepped_2d(body, material, motion, shadowing=shadowing, surface=0.004, point=point)
    assert np.abs(want.force).max() > 0 and (want.depth < 0).any()
    for name in ("force", "moment", "stresses"):
        _close(getattr(got, name), getattr(want, name))
    _close(got.depth, want.depth)
    np.testing.assert_allclose(got.area, want.area, rtol=1e-12)
    np.testing.assert_array_equal(got.leading, want.leading)
    np.testing.assert_array_equal(got.screened, want.screened)
    assert got.leading.shape == (motion.steps, body.count)
    if shadowing:
        assert want.screened.any()


@pytest.mark.parametrize("material", [RFT, COHESIVE], ids=["rft3d", "projected"])
@pytest.mark.parametrize("inertia", [False, True])
def test_3d_translation_takes_the_binned_path_and_equals_stepping(material, inertia):
    if inertia and material is COHESIVE:
        material = dataclasses.replace(material, density=1300.0, inertia_coefficient=0.7)
    body = td.geometry.cone(radius=0.03, height=0.04, n_around=12, n_height=3)
    tilt = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_matrix()
    motion = translation(direction=[0.3, 0.1, -1.0], distances=np.linspace(-0.01, 0.05, 13),
                         start=[0.0, 0.0, 0.002], orientation=tilt, speed=0.05)  # fmt: skip
    direction = translation_direction(motion)
    point = np.array([0.01, -0.005, 0.02])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        got = td.simulate(body, material, motion, surface=FlatSurface(0.003), inertia=inertia,
                          moment_point=point)  # fmt: skip
        force, moment, area, leading, screened, _ = _stepping3d.simulate_steps_3d(
            body, material, motion, surface=FlatSurface(0.003), shadowing=False,
            inertia=inertia, moment_point=point, return_stresses=False, direction=direction,
        )  # fmt: skip
    assert np.abs(force).max() > 0
    _close(got.force, force)
    _close(got.moment, moment)
    np.testing.assert_allclose(got.area, area, rtol=1e-12)
    np.testing.assert_array_equal(got.leading, leading)
    assert not got.screened.any() and not screened.any()


def test_3d_depth_is_the_surface_depth_of_the_lowest_corner():
    body = td.geometry.cone(radius=0.03, height=0.04, n_around=12, n_height=3, apex="down")
    motion = translation(direction=[0, 0, -1], distances=[0.0, 0.02], speed=0.01)
    history = td.simulate(body, RFT3DLaw(6e5), motion, surface=0.01)
    np.testing.assert_allclose(history.depth, 0.01 - body.lowest_height() + [0.0, 0.02])


def test_3d_shadowing_screens_a_plate_behind_a_plate():
    # two horizontal square plates (open shells), one above the other, sinking or turning
    square = td.geometry.from_triangles(
        [[0, 0, 0], [0.02, 0, 0], [0.02, 0.02, 0], [0, 0.02, 0]], [[0, 1, 2], [0, 2, 3]],
        closed=False,
    )  # fmt: skip
    upper = square.transformed(translation=(0.0, 0.0, 0.01))
    body = td.geometry.concatenate([square, upper], closed=False)
    down = translation(direction=[0, 0, -1], distances=[0.03], speed=0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        bare = td.simulate(body, RFT3DLaw(6e5), down, shadowing=False)
        shaded = td.simulate(body, RFT3DLaw(6e5), down, shadowing=True)
        default = td.simulate(body, RFT3DLaw(6e5), down)  # a translation: screened by default
    assert not bare.screened.any()
    np.testing.assert_array_equal(default.screened, shaded.screened)
    np.testing.assert_array_equal(shaded.screened[0], [False, False, True, True])
    # the upper plate (depth 0.02 m, the lower one 0.03 m) carries nothing: 3/5 of the force
    _close(shaded.force, bare.force * 0.03 / 0.05)
    # the same through the general-ray test: a slow spin about the vertical axis
    spin = Motion(down.positions, np.eye(3), down.velocities, [[0.0, 0.0, 1e-6]])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        turning = td.simulate(body, RFT3DLaw(6e5), spin, shadowing=True)
        turning_default = td.simulate(body, RFT3DLaw(6e5), spin)  # a general motion: not screened
    np.testing.assert_array_equal(turning.screened, shaded.screened)
    assert not turning_default.screened.any()
    # the spin adds ~2e-6 N sideways
    np.testing.assert_allclose(turning.force, shaded.force, rtol=1e-4, atol=1e-5)


def test_errors_name_the_argument():
    pad = td.geometry.disk(diameter=0.1)
    down = translation(direction=[0, 0, -1], distances=[0.01], speed=0.01)
    plate = td.geometry.plate(length=0.02, width=0.02)
    down_2d = translation(direction=[0, -1], distances=[0.01])
    with pytest.raises(ValueError, match=r"^motion: expected a 3D motion for a 3D body"):
        td.simulate(pad, RFT, down_2d)
    with pytest.raises(ValueError, match=r"^inertia: the 2D core"):
        td.simulate(plate, LI, down_2d, inertia=True)
    with pytest.raises(TypeError, match=r"^material: expected a Material or 2D stress law"):
        td.simulate(plate, RFT3DLaw(1e6).stress_per_depth, down_2d)
    with pytest.raises(ValueError, match=r"^moment_point: expected 3 finite numbers"):
        td.simulate(pad, RFT, down, moment_point=[0.0, 0.0])
    with pytest.raises(ValueError, match=r"^body: expected a single body"):
        td.simulate(td.geometry.stack([plate, plate]), LI, down_2d)
    with pytest.raises(TypeError, match=r"^surface: expected a surface value"):
        td.simulate(pad, RFT, down, surface="flat")
    with pytest.raises(ValueError, match=r"^surface: expected a finite height"):
        td.simulate(pad, RFT, down, surface=np.nan)
    bare = td.geometry.Elements(pad.centres, pad.normals, pad.areas)
    with pytest.raises(ValueError, match=r"^shadowing: a 3D body needs its corners"):
        td.simulate(bare, RFT, down, shadowing=True)  # a translation (the binned path)
    spin = Motion(down.positions, np.eye(3), down.velocities, [[0.0, 0.0, 1.0]])
    with pytest.raises(ValueError, match=r"^shadowing: a 3D body needs its corners"):
        td.simulate(bare, RFT, spin, shadowing=True)  # a general motion (the stepped path)


def test_nan_never_enters_silently():
    # the values refuse NaN, naming the field; a NaN pose given straight to the kernel
    # (the evaluator's batch, which simulate's 3D steps use) comes out NaN
    with pytest.raises(ValueError, match=r"^positions: non-finite values at steps \[1\]"):
        Motion([[0.0, 0.0, 0.0], [0.0, 0.0, np.nan]], np.eye(3), [0.0, 0.0, -1.0], [0.0, 0.0, 0.0])
    pad = td.geometry.disk(diameter=0.1, n_around=16)
    for material in (RFT, COHESIVE):
        evaluator = td.evaluator.Evaluator(pad, material)
        force, moment, *_ = evaluator._steps(
            np.array([np.eye(3), np.eye(3)]), np.array([[0, 0, -0.01], [0, 0, np.nan]]),
            np.array([[0, 0, -0.1], [0, 0, -0.1]]), np.zeros((2, 3)),
        )  # fmt: skip
        assert np.isfinite(force[0]).all() and np.abs(force[0]).max() > 0
        assert np.isnan(force[1]).all() and np.isnan(moment[1]).all()
