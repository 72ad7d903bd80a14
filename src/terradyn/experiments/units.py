"""Units that experiment files may name in their column headers.

A column header is ``<quantity>_<unit>``, for example ``time_s``, ``fx_N``,
``depth_cm`` or ``speed_cm_s``; the tables below give each unit's value in SI.
"""

from __future__ import annotations

__all__ = ["ANGLE_UNITS", "FORCE_UNITS", "LENGTH_UNITS", "SPEED_UNITS", "TIME_UNITS", "split_unit"]

#: time units [s]
TIME_UNITS = {"s": 1.0, "ms": 1.0e-3}
#: force units [N]
FORCE_UNITS = {"N": 1.0, "mN": 1.0e-3, "kN": 1.0e3}
#: length units [m]
LENGTH_UNITS = {"m": 1.0, "cm": 1.0e-2, "mm": 1.0e-3}
#: speed units [m/s]
SPEED_UNITS = {"m_s": 1.0, "cm_s": 1.0e-2, "mm_s": 1.0e-3}
#: angle units (manifests name angles in degrees only) [rad per unit]
ANGLE_UNITS = {"deg": 0.017453292519943295}


def split_unit(header, quantity):
    """The unit part of ``header`` if it names ``quantity``, else None.

    Examples
    --------
    >>> split_unit("speed_cm_s", "speed")
    'cm_s'
    >>> split_unit("fz_N", "fx") is None
    True
    """
    prefix = f"{quantity}_"
    if header.startswith(prefix) and len(header) > len(prefix):
        return header[len(prefix) :]
    return None
