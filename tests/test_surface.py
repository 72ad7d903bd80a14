"""The free-surface value: the one source of depths."""

import numpy as np
import pytest

from terradyn.surface import FlatSurface, as_surface


def test_depth_is_vertical_distance_below_the_surface_2d_and_3d():
    surface = FlatSurface(height=0.02)
    assert surface.depth([0.3, -0.01]) == pytest.approx(0.03)
    assert surface.depth([[0.3, 7.0, -0.01], [0.0, 0.0, 0.05]]).tolist() == pytest.approx(
        [0.03, -0.03]
    )
    assert surface.height_at([[1.0, 2.0], [3.0, 4.0]]).tolist() == [0.02, 0.02]


def test_default_is_the_plane_z_equals_zero():
    assert as_surface(None) == FlatSurface(0.0)
    assert as_surface(0.5) == FlatSurface(0.5)
    plane = FlatSurface(1.0)
    assert as_surface(plane) is plane


def test_nan_gives_nan():
    assert np.isnan(FlatSurface().depth([0.0, np.nan]))


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_height_is_refused(bad):
    with pytest.raises(ValueError, match="height: expected a finite"):
        FlatSurface(bad)


def test_other_types_are_refused_naming_the_argument():
    with pytest.raises(TypeError, match="surface: expected a surface value"):
        as_surface("flat")
