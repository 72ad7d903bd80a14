"""Any 2D law applied in 3D by the projection of Treers, Cao and Stuart
(2021), IEEE RA-L 6(2), doi:10.1109/LRA.2021.3057052.

Per leading element: ``e2`` is the horizontal direction of the normal
(of the velocity if the normal is vertical, ``+x`` if both are), ``e1 =
e2 x z`` the direction of the plate's horizontal edge.  The unit velocity is
split into ``v1 = (v . e1) e1`` along the edge and ``v23 = v - v1`` in the
``e2``-``z`` plane.  The 2D law is evaluated at the angles of the normal and
of ``v23`` in that plane, which come from :func:`terradyn.conventions.intrusion_angles`
(fed 2D vectors ``(. e2, . z)``: terradyn keeps one angle map only), and::

    stress / depth = f23(|v23|) (alpha_z z - alpha_x e) - f1(|v1|) alpha_y sign(v . e1) e1

with Treers's fitted weights ``f1``, ``f23`` (0 at 0 and 1 at 1) and the
lateral coefficient ``alpha_y``.  Motion in the plane of a prism's profile
(``v1 = 0``) gives exactly the 2D law.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terradyn.conventions import VERTICAL_TOLERANCE, intrusion_angles, stress_direction_2d

__all__ = [
    "TREERS2021_LATERAL_RATIO",
    "ProjectedLaw",
    "as_law3d",
    "edge_weight",
    "plane_weight",
]

#: lateral coefficient alpha_y over the law's vertical scale for glass beads,
#: Treers et al. (2021) (0.2035 zeta) [-]
TREERS2021_LATERAL_RATIO = 0.2035


def edge_weight(speed_fraction):
    """Treers's ``f1``: weight of the lateral stress at ``|v1|`` [-].

    Examples
    --------
    >>> float(edge_weight(0.0)), round(float(edge_weight(1.0)), 12)
    (0.0, 1.0)
    """
    s = np.asarray(speed_fraction, dtype=float)
    return (
        0.440850096954369
        * (np.tanh(3.62263982880971 * s - 1.60910808139526) + np.tanh(1.60910808139526))
        / 0.832324700111401
    )


def plane_weight(speed_fraction):
    """Treers's ``f23``: weight of the in-plane 2D stress at ``|v23|`` [-].

    Examples
    --------
    >>> float(plane_weight(0.0)), round(float(plane_weight(1.0)), 12)
    (0.0, 1.0)
    """
    s = np.clip(np.asarray(speed_fraction, dtype=float), 0.0, 1.0)
    return (
        1.99392673405210
        * (np.arctanh(1.61146827229181 * s - 0.973746396532650) + np.arctanh(0.973746396532650))
        / 5.81083560370960
    )


@dataclass(frozen=True)
class ProjectedLaw:
    """A 2D stress law used in 3D through the Treers et al. (2021) projection.

    Parameters
    ----------
    law : object
        A 2D law or :class:`~terradyn.Material` with ``alpha(beta, gamma)``
        [N/m^3].
    lateral : float or None
        ``alpha_y`` [N/m^3]; None takes :data:`TREERS2021_LATERAL_RATIO`
        times the law's ``alpha_z(0, 90 deg)`` (the glass-bead ratio of
        Treers et al.; a medium-specific value is better when known).

    Examples
    --------
    >>> import terradyn as td
    >>> law = ProjectedLaw(td.materials.get("li2013-generic"))
    >>> (law.stress_per_depth([0.0, 0.0, -1.0], [0.0, 0.0, -1.0]).round(3) + 0.0).tolist()
    [0.0, 0.0, 1000000.0]
    """

    law: object
    lateral: float | None = None
    kind = "projected2d"

    def __post_init__(self):
        if not hasattr(self.law, "alpha"):
            raise TypeError(f"law: expected a 2D law with .alpha(), got {type(self.law)}")
        lateral = self.lateral
        if lateral is None:
            lateral = TREERS2021_LATERAL_RATIO * float(self.law.alpha(0.0, np.pi / 2)[1])
        lateral = float(lateral)
        if not np.isfinite(lateral) or lateral < 0:
            raise ValueError(f"lateral: expected a finite alpha_y >= 0 [N/m^3], got {lateral}")
        object.__setattr__(self, "lateral", lateral)

    def scaled(self, factor):
        """The same projection of the 2D law scaled by ``factor``."""
        inner = self.law.law if hasattr(self.law, "law") else self.law
        return ProjectedLaw(inner.scaled(factor), self.lateral * float(factor))

    def alpha(self, attack_angle, intrusion_angle):
        """The 2D law itself (motion in the plane of the profile)."""
        return self.law.alpha(attack_angle, intrusion_angle)

    def stress_per_depth(self, normals, directions):
        """Stress per unit depth on an element facing its motion.

        Trusts its inputs (unit normals, unit velocity directions; no leading
        test).

        Parameters
        ----------
        normals, directions : array_like, shape (..., 3)

        Returns
        -------
        numpy.ndarray, shape (..., 3)
            [N/m^3] in the fixed frame.
        """
        n, v = np.broadcast_arrays(
            np.asarray(normals, dtype=float), np.asarray(directions, dtype=float)
        )
        n_h = np.hypot(n[..., 0], n[..., 1])
        v_h = np.hypot(v[..., 0], v[..., 1])
        flat = n_h <= VERTICAL_TOLERANCE
        use_v = flat & (v_h > VERTICAL_TOLERANCE)
        ex = np.where(flat, np.where(use_v, v[..., 0] / np.where(use_v, v_h, 1.0), 1.0),
                      n[..., 0] / np.where(flat, 1.0, n_h))  # fmt: skip
        ey = np.where(flat, np.where(use_v, v[..., 1] / np.where(use_v, v_h, 1.0), 0.0),
                      n[..., 1] / np.where(flat, 1.0, n_h))  # fmt: skip
        # e1 = e2 x z = (e2y, -e2x, 0)
        v1 = v[..., 0] * ey - v[..., 1] * ex
        v2 = v[..., 0] * ex + v[..., 1] * ey
        n2 = n[..., 0] * ex + n[..., 1] * ey
        s23 = np.hypot(v2, v[..., 2])
        beta, gamma, sign = intrusion_angles(
            np.stack([n2, n[..., 2]], axis=-1), np.stack([v2, v[..., 2]], axis=-1)
        )
        alpha_x, alpha_z = self.law.alpha(beta, gamma)
        in_plane = stress_direction_2d(alpha_x, alpha_z, sign) * plane_weight(s23)[..., None]
        lateral = -edge_weight(np.abs(v1)) * self.lateral * np.sign(v1)
        return np.stack(
            [
                in_plane[..., 0] * ex + lateral * ey,
                in_plane[..., 0] * ey - lateral * ex,
                in_plane[..., 1],
            ],
            axis=-1,
        )


def as_law3d(law, *, lateral=None):
    """A 3D law from a 3D law, a 2D law or a :class:`~terradyn.Material`.

    A law that already works in 3D (``stress_per_depth``) is returned as is;
    a 2D law is wrapped in :class:`ProjectedLaw` (with ``lateral``).

    Raises
    ------
    TypeError
        For anything else.
    """
    if hasattr(law, "stress_per_depth"):
        return law
    inner = getattr(law, "law", None)  # a Material holds its law
    if hasattr(inner, "stress_per_depth"):
        return inner
    if hasattr(law, "alpha"):
        return ProjectedLaw(law, lateral)
    raise TypeError(f"law: expected a stress law or Material, got {type(law).__name__}")
