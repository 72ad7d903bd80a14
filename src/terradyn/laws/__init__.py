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

#: law kinds that a Material JSON file may name, and the class that reads each
LAW_KINDS = {"fourier2d": FourierLaw}

__all__ = [
    "FULL_TERMS",
    "LAW_KINDS",
    "LI2013_TERMS",
    "FourierLaw",
    "design_matrix",
    "format_term",
    "parse_term",
    "term_set",
]
