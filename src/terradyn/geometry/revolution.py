"""A 2D profile revolved about a vertical axis into an axisymmetric body.

The part of the profile on the ``+x`` side of the axis ``x = axis_x`` is the
generating curve (segments crossing the axis are clipped there, the rest is
dropped): for a closed outline symmetric about the axis, that is its right
half, and the result is the closed body of revolution.  Each 2D element
sweeps a conical band that is cut into ``n_around`` panels; a panel's area is
exact (``length * mean radius * d_phi``) and its centre is the band's
area centroid, so a fully submerged panel carries the exact integral of a
stress linear in depth.  A panel's corners are its four corners on the two
rings of its band (``p = 4``).
"""

from __future__ import annotations

import numpy as np

from terradyn.geometry.elements import Elements

__all__ = ["revolve"]


def revolve(profile, *, n_around=48, axis_x=0.0):
    """An axisymmetric body: the profile's ``x >= axis_x`` part turned about
    the vertical line ``x = axis_x`` (which becomes the z axis).

    Parameters
    ----------
    profile : terradyn.geometry.Elements
        A single 2D body in the x-z plane.
    n_around : int, optional
        Panels around the axis.
    axis_x : float, optional
        Position of the axis in the profile's frame [m].

    Returns
    -------
    Elements
        3D; closed when the profile is a closed outline.

    Raises
    ------
    ValueError
        If no part of the profile lies on the ``+x`` side of the axis.

    Examples
    --------
    A square of side 1 beside the axis turns into a cylinder of radius 1:

    >>> import numpy as np, terradyn as td
    >>> square = td.geometry.outline([[0, 0], [1, 0], [1, 1], [0, 1]], width=1.0)
    >>> body = revolve(square, n_around=360)
    >>> round(float(body.areas.sum()) / np.pi, 6)      # pi + pi + 2 pi, over pi
    4.0
    """
    if not isinstance(profile, Elements) or profile.dimension != 2:
        raise TypeError(f"profile: expected 2D terradyn.geometry.Elements, got {_kind(profile)}")
    if profile.batch_shape != ():
        raise ValueError(f"profile: expected a single body, got batch {profile.batch_shape}")
    if isinstance(n_around, bool) or int(n_around) != n_around or int(n_around) < 3:
        raise ValueError(f"n_around: expected an integer >= 3, got {n_around!r}")
    n_around = int(n_around)
    axis_x = float(axis_x)
    start, end = profile.endpoints()
    keep = profile.areas > 0
    start, end, normals2 = start[keep], end[keep], profile.normals[keep]
    r1, r2 = start[:, 0] - axis_x, end[:, 0] - axis_x
    z1, z2 = start[:, 1], end[:, 1]
    # clip each segment to r >= 0 (t in [t_low, t_high] along start -> end)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_axis = np.where(r1 != r2, r1 / (r1 - r2), np.nan)
    t_low = np.where((r1 < 0) & (r2 > 0), t_axis, 0.0)
    t_high = np.where((r1 > 0) & (r2 < 0), t_axis, 1.0)
    inside = (np.maximum(r1, r2) > 0) & (t_high > t_low)
    if not inside.any():
        raise ValueError(f"profile: no part of it lies on the +x side of the axis x = {axis_x} m")
    t_low, t_high = t_low[inside], t_high[inside]
    r1, r2, z1, z2 = r1[inside], r2[inside], z1[inside], z2[inside]
    normals2 = normals2[inside]
    ra, rb = r1 + t_low * (r2 - r1), r1 + t_high * (r2 - r1)
    za, zb = z1 + t_low * (z2 - z1), z1 + t_high * (z2 - z1)
    ra, rb = np.maximum(ra, 0.0), np.maximum(rb, 0.0)
    length = np.hypot(rb - ra, zb - za)
    mean_r = (ra + rb) / 2
    band = (length > 0) & (mean_r > 0)
    ra, rb, za, zb, length, mean_r = (a[band] for a in (ra, rb, za, zb, length, mean_r))
    normals2 = normals2[band]
    d_phi = 2 * np.pi / n_around
    t_c = (ra + 2 * rb) / (3 * (ra + rb))  # area centroid along the generator
    r_c = ra + t_c * (rb - ra)
    z_c = za + t_c * (zb - za)
    phi = (np.arange(n_around) + 0.5) * d_phi
    chord = np.sin(d_phi / 2) / (d_phi / 2)  # azimuthal centroid factor of a panel
    count = len(length)
    cos, sin = np.cos(phi), np.sin(phi)
    centres = np.stack(
        [
            (r_c * chord)[:, None] * cos,
            (r_c * chord)[:, None] * sin,
            np.broadcast_to(z_c[:, None], (count, n_around)),
        ],
        axis=-1,
    ).reshape(-1, 3)
    normals = np.stack(
        [
            normals2[:, 0:1] * cos,
            normals2[:, 0:1] * sin,
            np.broadcast_to(normals2[:, 1:2], (count, n_around)),
        ],
        axis=-1,
    ).reshape(-1, 3)
    areas = np.repeat(length * mean_r * d_phi, n_around)
    corner_phi = np.arange(n_around + 1) * d_phi
    cos_c, sin_c = np.cos(corner_phi), np.sin(corner_phi)

    def ring(radius, height, turn):  # (count, n_around, 3) points at azimuth index + turn
        part = slice(turn, n_around + turn)
        return np.stack(
            [
                radius[:, None] * cos_c[part],
                radius[:, None] * sin_c[part],
                np.broadcast_to(height[:, None], (count, n_around)),
            ],
            axis=-1,
        )

    corners = np.stack(
        [ring(ra, za, 0), ring(ra, za, 1), ring(rb, zb, 1), ring(rb, zb, 0)], axis=2
    ).reshape(-1, 4, 3)
    return Elements(centres, normals, areas, closed=profile.closed, corners=corners)


def _kind(value):
    if isinstance(value, Elements):
        return f"{value.dimension}D Elements"
    return type(value).__name__
