"""Stress laws: the map from an element's angles to its stress per unit depth."""

from terradyn.laws.fourier import (
    FULL_TERMS,
    LI2013_TERMS,
    FourierLaw,
    design_matrix,
    format_term,
    parse_term,
    term_set,
)
from terradyn.laws.projection import ProjectedLaw, as_law3d
from terradyn.laws.rft3d import RFT3DLaw

#: law kinds that a Material JSON file may name, and the class that reads each
LAW_KINDS = {"fourier2d": FourierLaw, "rft3d": RFT3DLaw}

__all__ = [
    "FULL_TERMS",
    "LAW_KINDS",
    "LI2013_TERMS",
    "FourierLaw",
    "ProjectedLaw",
    "RFT3DLaw",
    "as_law3d",
    "design_matrix",
    "format_term",
    "parse_term",
    "term_set",
]
