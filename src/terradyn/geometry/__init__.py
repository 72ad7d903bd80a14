"""Bodies as plate elements: profiles, splines and primitives (2D)."""

from terradyn.geometry.elements import Elements, stack, tangents_of
from terradyn.geometry.primitives import arc, box, curved_plate, cylinder, plate, wedge
from terradyn.geometry.profiles import (
    outline,
    polyline,
    resample_points,
    signed_area,
    spline,
    validate_points,
)

__all__ = [
    "Elements",
    "arc",
    "box",
    "curved_plate",
    "cylinder",
    "outline",
    "plate",
    "polyline",
    "resample_points",
    "signed_area",
    "spline",
    "stack",
    "tangents_of",
    "validate_points",
    "wedge",
]
