"""3D shadowing (terradyn.shadowing3d) against a plain-Python reference.

The reference below is a Moeller-Trumbore ray-triangle test written in plain
Python floats, looping over every (element, triangle) pair: an independent
formulation of the rule in the module docstring (same tolerances).  Both
entry points, the brute-force general rays and the grid-accelerated parallel
rays, must give exactly its screened set; and the two must agree with each
other bit for bit.  The key check ties 3D to 2D: an extruded profile moving
in the x-z plane has the screened side faces of :func:`terradyn.shadowing.screened`.
"""

import math

import numpy as np
import pytest

import terradyn as td
from terradyn.conventions import PARALLEL_TOLERANCE, is_leading
from terradyn.geometry import extrude, revolution_mesh, sphere
from terradyn.shadowing import screened
from terradyn.shadowing3d import body_size, screened_3d, screened_translation_3d

TOLERANCE = 1e-9  # barycentric and start tolerances of the rule


# --- the reference -----------------------------------------------------------------------------


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def reference_size(triangles):
    corners = []
    for a, b, c in triangles:
        normal = _cross(_sub(b, a), _sub(c, a))
        if _dot(normal, normal) > 0:
            corners.extend([a, b, c])
    if not corners:
        return 0.0
    return max(max(p[axis] for p in corners) - min(p[axis] for p in corners) for axis in range(3))


def ray_meets(origin, direction, triangle, eps_t):
    """Moeller-Trumbore: does ``origin + t direction`` (unit) meet the triangle at t > eps_t?"""
    a, b, c = triangle
    edge1, edge2 = _sub(b, a), _sub(c, a)
    normal = _cross(edge1, edge2)
    double_area = math.sqrt(_dot(normal, normal))
    if double_area == 0.0:
        return False  # padding
    pvec = _cross(direction, edge2)
    det = _dot(edge1, pvec)  # = -direction . normal
    if abs(det) <= PARALLEL_TOLERANCE * double_area:
        return False  # parallel: never meets
    tvec = _sub(origin, a)
    u = _dot(tvec, pvec) / det
    qvec = _cross(tvec, edge1)
    v = _dot(direction, qvec) / det
    t = _dot(edge2, qvec) / det
    w = 1.0 - u - v
    inside = all(-TOLERANCE <= x <= 1.0 + TOLERANCE for x in (u, v, w))
    return inside and t > eps_t


def reference(centres, triangles, owner, directions, leading):
    centres = np.asarray(centres, dtype=float).tolist()
    triangles = np.asarray(triangles, dtype=float).tolist()
    directions = np.broadcast_to(np.asarray(directions, dtype=float), (len(centres), 3)).tolist()
    eps_t = TOLERANCE * reference_size(triangles)
    out = []
    for i, (origin, direction) in enumerate(zip(centres, directions, strict=True)):
        norm = math.sqrt(_dot(direction, direction))
        if not leading[i] or norm == 0.0:
            out.append(False)
            continue
        direction = tuple(x / norm for x in direction)
        out.append(
            any(
                owner[k] != i and ray_meets(origin, direction, triangle, eps_t)
                for k, triangle in enumerate(triangles)
            )
        )
    return np.array(out, dtype=bool)


def check(centres, triangles, owner, direction, leading, *, closed):
    """Both entry points against the reference (and each other); returns the set."""
    expected = reference(centres, triangles, owner, direction, leading)
    general = screened_3d(centres, triangles, owner, direction, leading)
    fast = screened_translation_3d(centres, triangles, owner, direction, leading, closed=closed)
    np.testing.assert_array_equal(general, expected)
    np.testing.assert_array_equal(fast, expected)
    return expected


# --- meshes ------------------------------------------------------------------------------------


def triangles_of(vertices, faces):
    """A mesh as obstacle triangles: (m, 3, 3) corners and owner = face index."""
    vertices = np.asarray(vertices, dtype=float)
    faces = np.asarray(faces)
    return vertices[faces], np.arange(len(faces))


def _oriented(triangle, normal):
    """``triangle`` wound so that (b - a) x (c - a) points along ``normal``."""
    a, b, c = triangle
    return np.array([a, c, b] if np.dot(np.cross(b - a, c - a), normal) < 0 else [a, b, c])


def _ear_clipping(polygon):
    """Triangles (index triples) of a simple counter-clockwise polygon (x, z)."""
    remaining = list(range(len(polygon)))
    out = []

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    while len(remaining) > 3:
        for position in range(len(remaining)):
            i = remaining[position - 1]
            j = remaining[position]
            k = remaining[(position + 1) % len(remaining)]
            a, b, c = polygon[i], polygon[j], polygon[k]
            if cross(a, b, c) <= 0:
                continue  # reflex (or flat) corner: not an ear
            others = [polygon[m] for m in remaining if m not in (i, j, k)]
            if any(
                cross(a, b, p) >= 0 and cross(b, c, p) >= 0 and cross(c, a, p) >= 0 for p in others
            ):
                continue
            out.append((i, j, k))
            remaining.pop(position)
            break
        else:
            raise AssertionError("no ear found: polygon not simple")
    out.append(tuple(remaining))
    return out


def extruded_triangles(profile, prism, n_width):
    """The faces of ``extrude(profile, n_width=n_width)`` as triangles: each side strip
    split in two (wound along its normal), each cap cut by ear clipping."""
    start, end = (np.asarray(point) for point in profile.endpoints())
    keep = np.asarray(profile.lengths) > 0
    start, end = start[keep], end[keep]
    width = profile.width
    edges = np.linspace(-width / 2, width / 2, n_width + 1)
    triangles, owner = [], []
    for j in range(len(start)):
        for s in range(n_width):
            index = j * n_width + s
            low, high = edges[s], edges[s + 1]
            p0 = np.array([start[j, 0], low, start[j, 1]])
            p1 = np.array([end[j, 0], low, end[j, 1]])
            p2 = np.array([end[j, 0], high, end[j, 1]])
            p3 = np.array([start[j, 0], high, start[j, 1]])
            normal = prism.normals[index]
            for triangle in ([p0, p1, p2], [p0, p2, p3]):
                triangles.append(_oriented(triangle, normal))
                owner.append(index)
    if prism.count > len(start) * n_width:  # the two caps (-y, then +y), cut here
        polygon = [tuple(point) for point in start]
        for side, y in ((-1.0, -width / 2), (1.0, width / 2)):
            # extrude cuts each cap into triangle elements of its own: this reference cut
            # may differ, so its triangles go to the first element of their cap (caps are
            # parallel to the motions tested here: they never lead, never screen)
            index = int(np.flatnonzero(prism.normals[:, 1] == side)[0])
            for i, j, k in _ear_clipping(polygon):
                corners = [np.array([polygon[m][0], y, polygon[m][1]]) for m in (i, j, k)]
                triangles.append(_oriented(corners, prism.normals[index]))
                owner.append(index)
    return np.array(triangles), np.array(owner)


def _sphere_mesh(radius, n_around, n_rings):
    # the profile of terradyn.geometry.sphere
    polar = np.linspace(0.0, np.pi, n_rings + 1)
    r = radius * np.sin(polar)
    r[0] = r[-1] = 0.0
    z = radius * (1 - np.cos(polar))
    return revolution_mesh(r, z, n_around=n_around)


def _face_normals(triangles):
    normal = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    return normal / np.linalg.norm(normal, axis=1)[:, None]


def _leading_faces(triangles, direction):
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    return _face_normals(triangles) @ d > PARALLEL_TOLERANCE


def _directions(count, seed):
    rng = np.random.default_rng(seed)
    random = rng.normal(size=(count, 3))
    axes = np.vstack([np.eye(3), -np.eye(3), [[1, 1, 0], [1, -1, 1]]])
    return np.vstack([axes, random / np.linalg.norm(random, axis=1)[:, None]])


# --- random meshes -----------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(6))
def test_random_triangle_soups_match_the_reference(seed):
    # open soups: every triangle an obstacle; a few elements own two triangles, some
    # triangles are zero-area padding; per-element random directions for the general path
    rng = np.random.default_rng(seed)
    m = 40
    triangles = rng.uniform(-1.0, 1.0, size=(m, 3, 3))
    triangles[rng.choice(m, 4, replace=False)] = rng.uniform(-1, 1, size=3)  # padding
    owner = np.arange(m)
    owner[1::7] = owner[0::7][: len(owner[1::7])]  # some elements own two triangles
    centres = triangles.mean(axis=1)
    leading = rng.random(m) < 0.8
    directions = rng.normal(size=(m, 3))
    general = screened_3d(centres, triangles, owner, directions, leading)
    expected = reference(centres, triangles, owner, directions, leading)
    np.testing.assert_array_equal(general, expected)
    assert 0 < expected.sum() < leading.sum()  # the case is not trivial
    for direction in _directions(4, seed):
        check(centres, triangles, owner, direction, leading, closed=False)


@pytest.mark.parametrize("seed", range(4))
def test_random_closed_star_shaped_bodies_match_the_reference(seed):
    # a sphere mesh with each vertex moved radially: still closed and wound outward (the
    # orientation seen from the centre is kept), but concave; the closed fast path uses
    # only the entering faces as obstacles and must still give the full answer
    rng = np.random.default_rng(100 + seed)
    vertices, faces = _sphere_mesh(1.0, 12, 7)
    centre = np.array([0.0, 0.0, 1.0])
    vertices = centre + (vertices - centre) * rng.uniform(0.4, 1.6, size=(len(vertices), 1))
    triangles, owner = triangles_of(vertices, faces)
    centres = triangles.mean(axis=1)
    total = 0
    for direction in _directions(6, seed):
        leading = _leading_faces(triangles, direction)
        total += check(centres, triangles, owner, direction, leading, closed=True).sum()
    assert total > 0


# --- bodies with known answers -----------------------------------------------------------------

U_POINTS = [[0, 0], [3, 0], [3, 2], [2, 2], [2, 1], [1, 1], [1, 2], [0, 2]]  # arms up, slot 1 wide


def _u_prism(n_width=3):
    profile = td.geometry.outline(np.array(U_POINTS) * 0.01, width=0.02, n_elements=40)
    prism = extrude(profile, n_width=n_width, caps=True)
    triangles, owner = extruded_triangles(profile, prism, n_width)
    return prism, triangles, owner


def test_u_body_moving_sideways_screens_the_trailing_arm_inner_face():
    prism, triangles, owner = _u_prism()
    x, z = prism.centres[:, 0], prism.centres[:, 2]
    slot = (z > 0.01) & (z < 0.02)
    for sign, trailing_inner in ((1.0, 0.01), (-1.0, 0.02)):
        direction = np.array([sign, 0.0, 0.0])
        leading = prism.normals @ direction > PARALLEL_TOLERANCE
        got = check(prism.centres, triangles, owner, direction, leading, closed=True)
        inner = np.isclose(x, trailing_inner) & slot & np.isclose(prism.normals[:, 0], sign)
        assert inner.sum() >= 3
        np.testing.assert_array_equal(got, inner)


def test_u_body_oblique_directions_match_the_reference():
    # with a y component the caps lead or enter too
    prism, triangles, owner = _u_prism(n_width=2)
    total = 0
    for direction in _directions(5, 7):
        leading = prism.normals @ direction > PARALLEL_TOLERANCE * np.linalg.norm(direction)
        total += check(prism.centres, triangles, owner, direction, leading, closed=True).sum()
    assert total > 0


def test_a_convex_sphere_screens_nothing_in_any_direction():
    vertices, faces = _sphere_mesh(0.05, 16, 8)
    triangles, owner = triangles_of(vertices, faces)
    body = sphere(radius=0.05, n_around=16, n_rings=8)
    np.testing.assert_allclose(body.centres, triangles.mean(axis=1), atol=1e-15)
    for direction in _directions(8, 3):
        leading = body.normals @ direction > PARALLEL_TOLERANCE
        assert leading.any()
        assert not check(body.centres, triangles, owner, direction, leading, closed=True).any()
    # one random direction per element (a tumbling sphere): still nothing
    rng = np.random.default_rng(5)
    directions = rng.normal(size=(len(owner), 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    leading = np.einsum("ij,ij->i", body.normals, directions) > PARALLEL_TOLERANCE
    assert not screened_3d(body.centres, triangles, owner, directions, leading).any()


def _folded_sheet(n=4, gap=0.5):
    """An open two-sided shell: a unit square at z = 0 folded back over itself at x = 1
    to z = gap (a vertical strip joins the two); one element per quad, two triangles each."""
    triangles, owner, centres = [], [], []

    def quad(p0, p1, p2, p3):
        index = len(centres)
        triangles.extend([[p0, p1, p2], [p0, p2, p3]])
        owner.extend([index, index])
        centres.append(np.mean([p0, p1, p2, p3], axis=0))

    s = np.linspace(0.0, 1.0, n + 1)
    h = np.linspace(0.0, gap, n + 1)
    corners = ((0, 0), (1, 0), (1, 1), (0, 1))
    for z in (0.0, gap):
        for i in range(n):
            for j in range(n):
                quad(*([s[i + a], s[j + b], z] for a, b in corners))
    for i in range(n):
        for j in range(n):
            quad(*([1.0, s[j + b], h[i + a]] for a, b in corners))
    return np.array(centres), np.array(triangles, dtype=float), np.array(owner)


def test_a_folded_sheet_screens_the_hidden_layer():
    centres, triangles, owner = _folded_sheet()
    lower, upper = np.arange(16), np.arange(16, 32)
    leading = np.ones(len(centres), dtype=bool)  # two-sided: every moving element leads
    down = check(centres, triangles, owner, [0.0, 0.0, -1.0], leading, closed=False)
    assert down[upper].all() and not down[lower].any()
    up = check(centres, triangles, owner, [0.0, 0.0, 1.0], leading, closed=False)
    assert up[lower].all() and not up[upper].any()
    # toward the fold: both sheets run along their own plane into the fold's edges, which
    # count as hits; away from it nothing is in front of anything
    toward = check(centres, triangles, owner, [1.0, 0.0, 0.0], leading, closed=False)
    assert toward[np.concatenate([lower, upper])].all()
    assert not check(centres, triangles, owner, [-1.0, 0.0, 0.0], leading, closed=False).any()
    for direction in _directions(6, 11):
        check(centres, triangles, owner, direction, leading, closed=False)


# --- 3D against 2D -----------------------------------------------------------------------------


def _profiles():
    rng = np.random.default_rng(2)
    angles = np.sort(rng.uniform(0, 2 * np.pi, 14))
    radii = rng.uniform(0.3, 1.0, 14)
    star = np.stack([radii * np.cos(angles), radii * np.sin(angles)], axis=-1) * 0.02
    hook = np.array([[0, 0], [2, 0], [2, 1.5], [0.5, 1.5], [0.5, 0.7]]) * 0.01
    return {
        "u": td.geometry.outline(np.array(U_POINTS) * 0.01, width=0.02, n_elements=40),
        "star": td.geometry.outline(star, width=0.01),
        "hook": td.geometry.polyline(hook, width=0.01, n_elements=30),
    }


@pytest.mark.parametrize("name", ["u", "star", "hook"])
def test_an_extruded_profile_moving_in_the_x_z_plane_matches_2d(name):
    profile = _profiles()[name]
    n_width = 2
    prism = extrude(profile, n_width=n_width, caps=True)
    triangles, owner = extruded_triangles(profile, prism, n_width)
    sides = profile.count * n_width
    angles = np.radians([0, 90, 180, 270, 30, 135, -60, -100, 200, 12.5])
    anyone = 0
    for angle in angles:
        d2 = np.array([np.cos(angle), np.sin(angle)])
        d3 = np.array([d2[0], 0.0, d2[1]])
        lead2 = is_leading(profile.normals, d2, closed=profile.closed)
        lead2 = np.broadcast_to(lead2, (profile.count,))
        expected = screened(profile.centres, profile.normals, profile.lengths, d2) & lead2
        if prism.closed:
            leading = prism.normals @ d3 > PARALLEL_TOLERANCE
        else:
            leading = np.ones(prism.count, dtype=bool)
        np.testing.assert_array_equal(leading[:sides], np.repeat(lead2, n_width))
        general = screened_3d(prism.centres, triangles, owner, d3, leading)
        fast = screened_translation_3d(
            prism.centres, triangles, owner, d3, leading, closed=prism.closed
        )
        np.testing.assert_array_equal(general[:sides], np.repeat(expected, n_width))
        assert not general[sides:].any()  # caps are parallel to the motion
        np.testing.assert_array_equal(fast, general)
        anyone += expected.sum()
    assert anyone > 0


# --- the rule's edge cases ---------------------------------------------------------------------

ORIGIN = np.array([[0.0, 0.0, 0.0]])
UP = np.array([0.0, 0.0, 1.0])
YES = np.array([True])


def _single(triangle, *, direction=UP, owner=1):
    triangles = np.array([triangle], dtype=float)
    result = check(ORIGIN, triangles, np.array([owner]), direction, YES, closed=False)
    return bool(result[0])


def test_a_ray_through_a_vertex_or_an_edge_is_a_hit():
    assert _single([[0, 0, 1], [1, 0, 1], [0, 1, 1]])  # vertex
    assert _single([[1, 0, 1], [0, 1, 1], [0, 0, 1]])  # the same, other corner order
    assert _single([[-1, 0, 1], [1, 0, 1], [0, 1, 1]])  # edge
    assert _single([[-1, 0, 1], [1, 0, 2], [0, 1, 1.5]])  # tilted, edge
    assert not _single([[1e-6, 0, 1], [1, 0, 1], [1e-6, 1, 1]])  # just beside
    assert not _single([[-1, -1e-6, 1], [1, -1e-6, 1], [0, -1, 1]])


def test_parallel_faces_never_meet_and_nearly_parallel_ones_do():
    assert not _single([[-1, -1, 0], [1, -1, 1], [1, 1, 1]], direction=[1.0, 0.0, 0.5])  # in plane
    assert not _single([[0, -1, -1], [0, 1, -1], [0, 0, 2]], direction=UP)  # contains the ray
    # the plane z = tilt (x - 1) crosses the ray (along +x from the origin) at x = 1
    for tilt, meets in ((1e-10, False), (1e-3, True)):  # |d . n| ~ tilt vs PARALLEL_TOLERANCE
        plane = [[-1, -1, -2 * tilt], [3, -1, 2 * tilt], [0, 5, -tilt]]
        assert _single(plane, direction=[1.0, 0, 0]) is meets


def test_start_tolerance_own_faces_and_padding():
    through_origin = [[-1, -1, 0], [1, -1, 0], [0, 1, 0]]  # t = 0
    assert not _single(through_origin)
    assert not _single([[-1, -1, -1], [1, -1, -1], [0, 1, -1]])  # behind
    ahead = [[-1, -1, 1], [1, -1, 1], [0, 1, 1]]
    assert _single(ahead)
    assert not _single(ahead, owner=0)  # the element's own triangle
    assert not _single([[0, 0, 1]] * 3)  # zero-area padding
    # just beyond eps_t = 1e-9 * size: size is 2 here, so t = 3e-9 hits and 1e-9 does not
    assert body_size(np.array([ahead], float)) == 2.0
    assert _single([[-1, -1, 3e-9], [1, -1, 3e-9], [0, 1, 3e-9]])
    assert not _single([[-1, -1, 1e-9], [1, -1, 1e-9], [0, 1, 1e-9]])


def test_only_leading_moving_elements_cast_rays():
    centres, triangles, owner = _folded_sheet()
    leading = np.zeros(len(centres), dtype=bool)
    leading[16:] = True
    got = check(centres, triangles, owner, [0.0, 0.0, -1.0], leading, closed=False)
    assert got[16:32].all() and not got[:16].any()
    directions = np.tile([0.0, 0.0, -1.0], (len(centres), 1))
    directions[16] = 0.0  # at rest
    assert not screened_3d(centres, triangles, owner, directions, leading)[16]
    assert not screened_translation_3d(centres, triangles, owner, [0.0, 0, 0], leading).any()
    # the direction's length does not matter
    np.testing.assert_array_equal(
        screened_translation_3d(centres, triangles, owner, [0, 0, -7.0], leading, closed=False),
        got,
    )


def test_empty_inputs():
    none = np.zeros((0, 3, 3))
    owner = np.zeros(0, dtype=int)
    assert screened_3d(ORIGIN, none, owner, UP, YES).tolist() == [False]
    assert screened_translation_3d(ORIGIN, none, owner, UP, YES).tolist() == [False]
    empty = np.zeros((0, 3))
    assert screened_3d(empty, none, owner, UP, np.zeros(0, bool)).shape == (0,)
    assert screened_translation_3d(empty, none, owner, UP, np.zeros(0, bool)).shape == (0,)


def test_bad_arguments_are_named():
    triangles = np.zeros((2, 3, 3))
    owner = np.array([0, 1])
    with pytest.raises(ValueError, match="centres"):
        screened_3d(np.zeros((2, 2)), triangles, owner, UP, np.ones(2, bool))
    with pytest.raises(ValueError, match="triangles"):
        screened_3d(np.zeros((2, 3)), np.zeros((2, 3)), owner, UP, np.ones(2, bool))
    with pytest.raises(ValueError, match="owner"):
        screened_3d(np.zeros((2, 3)), triangles, owner[:1], UP, np.ones(2, bool))
    with pytest.raises(TypeError, match="owner"):
        screened_3d(np.zeros((2, 3)), triangles, owner * 1.0, UP, np.ones(2, bool))
    with pytest.raises(ValueError, match="leading"):
        screened_3d(np.zeros((2, 3)), triangles, owner, UP, np.ones(3, bool))
    with pytest.raises(TypeError, match="leading"):
        screened_3d(np.zeros((2, 3)), triangles, owner, UP, np.ones(2))
    with pytest.raises(ValueError, match="directions"):
        screened_3d(np.zeros((2, 3)), triangles, owner, np.zeros((3, 3)), np.ones(2, bool))
    with pytest.raises(ValueError, match="direction"):
        screened_translation_3d(np.zeros((2, 3)), triangles, owner, np.zeros(2), np.ones(2, bool))


def test_a_large_sphere_with_a_dent_matches_brute_force():
    # the grid path on a few thousand faces, against the compiled brute force (the
    # reference is too slow here): a sphere pushed in on one side screens part of the dent
    vertices, faces = _sphere_mesh(1.0, 48, 33)
    centre = np.array([0.0, 0.0, 1.0])
    radial = vertices - centre
    dent = np.exp(-((radial[:, 0] - 1.0) ** 2 + radial[:, 1] ** 2 + radial[:, 2] ** 2) / 0.3)
    vertices = centre + radial * (1 - 0.7 * dent)[:, None]
    triangles, owner = triangles_of(vertices, faces)
    centres = triangles.mean(axis=1)
    count = 0
    for direction in _directions(4, 21):
        leading = _leading_faces(triangles, direction)
        fast = screened_translation_3d(centres, triangles, owner, direction, leading)
        np.testing.assert_array_equal(
            fast, screened_3d(centres, triangles, owner, direction, leading)
        )
        count += fast.sum()
    assert count > 0
