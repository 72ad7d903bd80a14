"""Named materials with their sources, and loading of material files.

Every preset below is transcribed from the literature (see
``docs/model.md``, section "Materials").  Values are given in N/cm^3 in the
sources and converted to N/m^3 here.

The cornstarch coefficients of the powder study (Kerimoglu et al.) are not
published in machine-readable form; terradyn does not ship them and nothing
here stands in for them.
"""

from __future__ import annotations

import math
from pathlib import Path

from terradyn.checks import check_choice
from terradyn.conventions import N_PER_CM3
from terradyn.io.material_json import read_material, write_material
from terradyn.laws.fourier import FourierLaw
from terradyn.material import EARTH_GRAVITY, Material
from terradyn.validity import ValidityRange

__all__ = [
    "AGARWAL2023_RANGE",
    "DEMO_POWDER",
    "DEMO_POWDER_RANGE",
    "LI2013_GENERIC",
    "describe",
    "get",
    "load",
    "names",
    "resolve",
    "save",
]

#: dimensionless first-order coefficients of the generic law, Li, Zhang and
#: Goldman (2013) Science 339:1408 (sum of the A/B terms is 1)
LI2013_GENERIC = {
    "A[0,0]": 0.206, "A[1,0]": 0.169, "B[1,1]": 0.212, "B[0,1]": 0.358, "B[-1,1]": 0.055,
    "C[1,1]": -0.124, "C[0,1]": 0.253, "C[-1,1]": 0.007, "D[1,0]": 0.088,
}  # fmt: skip

_LI2013 = "Li, Zhang and Goldman (2013), Science 339:1408, doi:10.1126/science.1229163"

#: said of every range the reference (reference/literature.md) does not give
_NOT_PUBLISHED = (
    "beta, gamma, depth and speed ranges of the plate experiments: not published in the "
    "sources terradyn transcribes (reference/literature.md gives the law, not the ranges "
    "it was measured on), so they are not checked"
)
_EARTH_LAB = "gravity: laboratory experiments on Earth, 9.81 m/s^2"


def _published_range(medium, source):
    """The validity range of a Li-2013-type preset: only the gravity of its laboratory."""
    return ValidityRange(
        gravity=(EARTH_GRAVITY, EARTH_GRAVITY),
        medium=medium,
        notes=f"{source}: {_NOT_PUBLISHED}; {_EARTH_LAB}",
    )


#: the protocol of the powder study (Kerimoglu et al., reference/literature.md s. 1) that
#: the synthetic demo powder imitates: beta in (-90, 90) deg, gamma in (0, 90] deg plus the
#: horizontal drags (gamma = 0), the robot arm at 1 cm/s, on Earth
DEMO_POWDER_RANGE = ValidityRange(
    attack_angle=(-math.pi / 2, math.pi / 2),
    intrusion_angle=(0.0, math.pi / 2),
    speed=(0.01, 0.01),
    gravity=(EARTH_GRAVITY, EARTH_GRAVITY),
    medium="SYNTHETIC demo powder, imitating the plate experiments in dry cornstarch of "
    "Kerimoglu et al. (not a measured medium)",
    notes="the protocol of Kerimoglu et al. (arXiv 2412.05801): beta in (-90, 90) deg, gamma "
    "in (0, 90] deg and horizontal drags at gamma = 0, constant speed 1 cm/s, on Earth; "
    "depth: not published for the intrusions (drags at 3, 6 and 9 cm; 17 cm of medium), "
    "not checked",
)

_POPPY_LP = {
    "A[0,0]": 0.051, "A[1,0]": 0.047, "B[1,1]": 0.053, "B[0,1]": 0.083, "B[-1,1]": 0.020,
    "C[1,1]": -0.026, "C[0,1]": 0.057, "C[-1,1]": 0.000, "D[1,0]": 0.025,
}  # fmt: skip
_POPPY_CP = {
    "A[0,0]": 0.094, "A[1,0]": 0.092, "B[1,1]": 0.092, "B[0,1]": 0.151, "B[-1,1]": 0.035,
    "C[1,1]": -0.039, "C[0,1]": 0.086, "C[-1,1]": 0.018, "D[1,0]": 0.046,
}  # fmt: skip


def _generic(zeta):
    zeta = float(zeta)
    if not zeta > 0 or zeta != zeta or zeta == float("inf"):
        raise ValueError(f"zeta: expected a positive finite scale [N/cm^3], got {zeta}")
    return FourierLaw.from_mapping(LI2013_GENERIC, scale=zeta * N_PER_CM3)


def _li2013_generic(zeta=1.0):
    return Material(
        name="li2013-generic",
        law=_generic(zeta),
        citation=_LI2013,
        notes=f"generic first-order law scaled by zeta = {float(zeta):g} N/cm^3",
        provenance={"zeta_N_cm3": float(zeta)},
        validity=_published_range("granular media (generic law times zeta)", "Li et al. 2013"),
    )


def _poppy(coefficients, name, packing):
    return Material(
        name=name,
        law=FourierLaw.from_mapping(coefficients, scale=N_PER_CM3),
        citation=f"{_LI2013} (as carried by public RFT code citing it)",
        notes=(
            f"poppy seeds, {packing} packed; nine-term fit; values as cited by public code, "
            "not checked against the paper's supplement"
        ),
        validity=_published_range(f"poppy seeds, {packing} packed", "Li et al. 2013"),
    )


def _glass_beads(zeta=0.33):
    return Material(
        name="glass-beads",
        law=_generic(zeta),
        citation="Treers, Cao and Stuart (2021), IEEE RA-L 6(2), doi:10.1109/LRA.2021.3057052",
        notes=f"Li 2013 generic law scaled by zeta = {float(zeta):g} N/cm^3",
        provenance={"zeta_N_cm3": float(zeta)},
        validity=_published_range("glass beads", "Treers et al. 2021"),
    )


#: the synthetic "demo powder" law, dimensionless (times 0.25 N/cm^3).  INVENTED
#: for demonstrations and tests: it mimics the qualitative findings of the
#: powder study (relatively more horizontal resistance, flatter in beta than
#: granular laws) and is NOT cornstarch or any measured medium.  It keeps the
#: mirror symmetry alpha_x(b, 90 deg) = -alpha_x(-b, 90 deg) of literature.md
#: section 2 (no C[1,0] term), so a symmetric body pushed straight down feels no
#: sideways force.
DEMO_POWDER = {
    "A[0,0]": 0.30, "A[1,0]": 0.10, "B[1,1]": 0.18, "B[0,1]": 0.38, "B[-1,1]": 0.04,
    "A[0,1]": 0.03,
    "C[1,1]": -0.08, "C[0,1]": 0.42, "C[-1,1]": 0.01, "D[1,0]": 0.12,
}  # fmt: skip
DEMO_POWDER_ZETA = 0.25  # N/cm^3


def _demo_powder():
    return Material(
        name="demo-powder",
        law=FourierLaw.from_mapping(DEMO_POWDER, scale=DEMO_POWDER_ZETA * N_PER_CM3),
        citation="synthetic (terradyn); not a published or measured law",
        notes=(
            "SYNTHETIC demo powder: invented coefficients that mimic the qualitative findings "
            "of Kerimoglu et al. (more horizontal resistance than granular media); "
            "not cornstarch, not a measurement"
        ),
        provenance={"synthetic": True, "zeta_N_cm3": DEMO_POWDER_ZETA},
        validity=DEMO_POWDER_RANGE,
    )


#: the validity of 3D-RFT laws (Agarwal, Goldman and Kamrin 2023; ``RFT3DLaw.from_medium``):
#: the reference gives only the internal-friction range its medium scale was fitted over
AGARWAL2023_RANGE = ValidityRange(
    medium="granular media of internal friction coefficient about 0.3..0.9 (the range the "
    "medium scale xi_n was fitted over)",
    notes="Agarwal, Goldman and Kamrin (2023), PNAS 120 e2214017120: beta, gamma, psi, depth, "
    "speed and gravity ranges of its validation: not published in the sources terradyn "
    "transcribes (reference/literature.md s. 3), so they are not checked; xi_n scales with "
    "rho g by construction",
)

_PRESETS = {
    "li2013-generic": (_li2013_generic, "Li 2013 generic law, zeta N/cm^3 (default 1)"),
    "poppy-lp": (lambda: _poppy(_POPPY_LP, "poppy-lp", "loosely"), "poppy seeds, loosely packed"),
    "poppy-cp": (lambda: _poppy(_POPPY_CP, "poppy-cp", "closely"), "poppy seeds, closely packed"),
    "glass-beads": (_glass_beads, "glass beads, 0.33 x generic (Treers et al. 2021)"),
    "demo-powder": (_demo_powder, "SYNTHETIC demo powder (not cornstarch), 0.25 N/cm^3 scale"),
}


def names():
    """Names of the built-in materials."""
    return tuple(_PRESETS)


def describe():
    """``[(name, summary, citation), ...]`` for every preset."""
    return [(name, summary, get(name).citation) for name, (_, summary) in _PRESETS.items()]


def get(name, *, zeta=None):
    """A built-in material by name.

    Parameters
    ----------
    name : str
        One of :func:`names`.
    zeta : float, optional
        Scale [N/cm^3] for the laws that are the generic law times zeta
        (``li2013-generic``, ``glass-beads``).

    Raises
    ------
    ValueError
        For an unknown name (the message lists the valid ones) or a zeta given
        for a material that has none.

    Examples
    --------
    >>> m = get("li2013-generic", zeta=0.33)
    >>> round(m.vertical_scale / 1e6, 6)
    0.33
    """
    check_choice(name, _PRESETS, "material", what="name")
    factory = _PRESETS[name][0]
    if zeta is None:
        return factory()
    if name not in ("li2013-generic", "glass-beads"):
        raise ValueError(f"zeta: material {name!r} is a full fit and takes no zeta")
    return factory(zeta)


def resolve(material, *, argument="material"):
    """A :class:`Material` from a preset name, a material JSON path, or itself.

    Parameters
    ----------
    material : Material, str or path-like
        A material, one of :func:`names`, or the path of a material file.
    argument : str
        Name of the argument or option, for error messages.

    Raises
    ------
    ValueError
        If a string is neither a preset nor an existing file (the message
        lists the presets).
    FileNotFoundError
        For a ``.json`` path that does not exist.

    Examples
    --------
    >>> resolve("poppy-cp").name
    'poppy-cp'
    """
    if isinstance(material, Material):
        return material
    text = str(material)
    if text in _PRESETS:
        return get(text)
    path = Path(text)
    if path.is_file():
        return load(path)
    if path.suffix.lower() == ".json":
        raise FileNotFoundError(f"{argument}: material file {text} does not exist")
    raise ValueError(f"{argument}: {text!r} is neither a JSON file nor one of {list(_PRESETS)}")


def load(path):
    """Read a material JSON file (see :mod:`terradyn.io.material_json`)."""
    return read_material(path)


def save(material, path):
    """Write a material as JSON, atomically (see :mod:`terradyn.io.material_json`).

    Parameters
    ----------
    material : Material
    path : str or path-like

    Returns
    -------
    pathlib.Path
        The path written.
    """
    return write_material(material, path)
