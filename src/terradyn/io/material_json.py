"""Material JSON files.

Format (schema version 2)::

    {
      "format": "terradyn-material", "schema_version": 2,
      "name": "li2013-generic",
      "law": "fourier2d",
      "units": "N/cm^3",
      "coefficients": {"A": {"0,0": 0.206, "1,0": 0.169}, "B": {"1,1": 0.212}, ...},
      "citation": "...", "notes": "...",
      "gravity_m_s2": 9.81,
      "provenance": {...}
    }

Optional fields (absent in older files, which still load):
``"density_kg_m3"`` (bulk density), ``"inertia_coefficient"`` (lambda of
dynamic RFT), ``"cohesive_offset_Pa"`` (the plate-law intercept, default 0;
files written before it was renamed say ``"cohesion_Pa"``, which is still
read, never written), ``"repose_angle_deg"`` (angle of repose in degrees,
``0 < value < 90``; any schema version, absent when unknown).  A 3D-RFT
material has ``"law": "rft3d"`` and ``coefficients`` ``{"xi": {"n": xi_n},
"friction": {"surface": mu_surf}, "c1": {"0": ..., "19": ...}, "c2": ...,
"c3": ...}`` with ``xi_n`` in ``units`` and ``c1..c3`` dimensionless.

``coefficients`` maps a component (A, B, C, D) to ``"m,n": value``.  Units of
the coefficients are one of :data:`STRESS_GRADIENT_UNITS`.

Schema versions: a file without ``"schema_version"`` is version 1 (it may say
``"version": 1``, the older spelling); version 2 adds two optional fields, and
any other version is refused, naming it.

* ``"ensemble"`` (:class:`terradyn.ensemble.LawEnsemble`), compact: the term
  names once, the members as a list of lists in the file's ``units``::

      "ensemble": {"method": "bootstrap-trials", "seed": 0,
                   "terms": ["A[0,0]", ...],
                   "coefficients": [[0.206, ...], ...],
                   "cohesive_offsets_Pa": [812.0, ...],
                   "covariance": null}

  (``method: "covariance"``: one row of ``coefficients``, the centre, and
  ``covariance`` in ``units`` squared; ``cohesive_offsets_Pa`` absent or null).
* ``"validity"`` (:class:`terradyn.validity.ValidityRange`), ranges as
  ``[low, high]`` or null: ``attack_angle_deg``, ``intrusion_angle_deg``,
  ``depth_m``, ``speed_m_s``, ``gravity_m_s2``; ``medium`` and ``notes`` text.

No NaN is ever written (``allow_nan=False``; the values refuse NaN).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from terradyn.checks import check_choice
from terradyn.ensemble import ENSEMBLE_METHODS, LawEnsemble
from terradyn.io.atomic import write_text_atomic
from terradyn.io.text import loads_strict, read_text_strict
from terradyn.laws import LAW_KINDS
from terradyn.material import EARTH_GRAVITY, Material
from terradyn.validity import ValidityRange

__all__ = [
    "SCHEMA_VERSION",
    "STRESS_GRADIENT_UNITS",
    "material_from_dict",
    "material_to_dict",
    "material_to_text",
    "read_material",
    "write_material",
]

#: the schema version this terradyn writes (it reads 1 and 2)
SCHEMA_VERSION = 2
#: schema versions this terradyn reads
READ_VERSIONS = (1, 2)

#: accepted units of stress per unit depth, with their value in N/m^3
STRESS_GRADIENT_UNITS = {"N/m^3": 1.0, "kN/m^3": 1.0e3, "N/cm^3": 1.0e6, "N/mm^3": 1.0e9}


#: optional fields of a material file: (key, Material attribute, must be > 0)
_OPTIONAL_FIELDS = (
    ("density_kg_m3", "density", True),
    ("inertia_coefficient", "inertia_coefficient", True),
    ("cohesive_offset_Pa", "cohesive_offset", False),
)

#: keys of older files, read as the current key: {old key: current key}
_LEGACY_KEYS = {"cohesion_Pa": "cohesive_offset_Pa"}


class MaterialFileError(ValueError):
    """A material file that cannot be read; the message names file and field."""


def _fail(source, message):
    raise MaterialFileError(f"{source}: {message}")


#: the top-level fields of a material file (``format`` and ``version`` optional)
FIELDS = (
    "format", "schema_version", "version", "name", "law", "units", "coefficients",
    "citation", "notes", "gravity_m_s2", "provenance",
    *(key for key, _, _ in _OPTIONAL_FIELDS),
    *_LEGACY_KEYS,
    "ensemble", "validity", "repose_angle_deg",
)  # fmt: skip

#: fields that need schema version 2
_VERSION_2_FIELDS = ("ensemble", "validity")
#: the ranges of the "validity" field: (file key, ValidityRange attribute, to SI)
_VALIDITY_RANGES = (
    ("attack_angle_deg", "attack_angle", math.pi / 180),
    ("intrusion_angle_deg", "intrusion_angle", math.pi / 180),
    ("depth_m", "depth", 1.0),
    ("speed_m_s", "speed", 1.0),
    ("gravity_m_s2", "gravity", 1.0),
)
_VALIDITY_FIELDS = (*(key for key, _, _ in _VALIDITY_RANGES), "medium", "notes")
_ENSEMBLE_FIELDS = (
    "method", "seed", "terms", "coefficients", "cohesive_offsets_Pa", "covariance",
)  # fmt: skip


def _is_number(value):
    return not isinstance(value, bool) and isinstance(value, int | float) and math.isfinite(value)


def _number_array(source, where, value, ndim):
    """A finite float array of ``ndim`` dimensions from nested JSON lists."""

    def fail():
        shape = "a list of numbers" if ndim == 1 else "a list of equal-length lists of numbers"
        _fail(source, f"{where}: expected {shape} (finite), got {str(value)[:60]}")

    if not isinstance(value, list) or not value:
        fail()
    rows = value if ndim == 2 else [value]
    width = None
    for row in rows:
        if not isinstance(row, list) or not all(_is_number(v) for v in row):
            fail()
        if width is not None and len(row) != width:
            fail()
        width = len(row)
    return np.array(value, dtype=float)


def _ensemble_from_dict(source, data, scale):
    where = "field 'ensemble'"
    if not isinstance(data, dict):
        _fail(source, f"{where}: expected an object")
    unknown = [key for key in data if key not in _ENSEMBLE_FIELDS]
    if unknown:
        _fail(source, f"{where}: unknown field(s) {unknown}; expected {list(_ENSEMBLE_FIELDS)}")
    method = data.get("method")
    check_choice(
        method, ENSEMBLE_METHODS, "field 'ensemble.method'", what="method", where=source,
        error=MaterialFileError,
    )  # fmt: skip
    seed = data.get("seed")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int)):
        _fail(source, f"field 'ensemble.seed': expected an integer or null, got {seed!r}")
    terms = data.get("terms")
    if not isinstance(terms, list) or not terms or not all(isinstance(t, str) for t in terms):
        _fail(source, "field 'ensemble.terms': expected a list of term names")
    coefficients = _number_array(
        source, "field 'ensemble.coefficients'", data.get("coefficients"), 2
    )
    offsets = data.get("cohesive_offsets_Pa")
    if offsets is not None:
        offsets = _number_array(source, "field 'ensemble.cohesive_offsets_Pa'", offsets, 1)
    covariance = data.get("covariance")
    if covariance is not None:
        covariance = _number_array(source, "field 'ensemble.covariance'", covariance, 2) * scale**2
    try:
        return LawEnsemble(terms, coefficients * scale, offsets, method, seed, covariance)
    except (TypeError, ValueError) as error:
        _fail(source, f"{where}: {error}")


def _validity_from_dict(source, data):
    where = "field 'validity'"
    if not isinstance(data, dict):
        _fail(source, f"{where}: expected an object")
    unknown = [key for key in data if key not in _VALIDITY_FIELDS]
    if unknown:
        _fail(source, f"{where}: unknown field(s) {unknown}; expected {list(_VALIDITY_FIELDS)}")
    values = {}
    for key, attribute, scale in _VALIDITY_RANGES:
        pair = data.get(key)
        if pair is None:
            continue
        if not (isinstance(pair, list) and len(pair) == 2 and all(_is_number(v) for v in pair)):
            _fail(source, f"field 'validity.{key}': expected [low, high] or null, got {pair!r}")
        values[attribute] = (pair[0] * scale, pair[1] * scale)
    for key in ("medium", "notes"):
        text = data.get(key, "")
        if not isinstance(text, str):
            _fail(source, f"field 'validity.{key}': expected a string, got {text!r}")
        values[key] = text
    try:
        return ValidityRange(**values)
    except (TypeError, ValueError) as error:
        _fail(source, f"{where}: {error}")


def _validity_to_dict(validity):
    data = {}
    for key, attribute, scale in _VALIDITY_RANGES:
        pair = getattr(validity, attribute)
        data[key] = None if pair is None else [pair[0] / scale, pair[1] / scale]
    data["medium"] = validity.medium
    data["notes"] = validity.notes
    return data


def _ensemble_to_dict(ensemble, scale):
    return {
        "method": ensemble.method,
        "seed": ensemble.seed,
        "terms": list(ensemble.terms),
        "coefficients": (ensemble.coefficients / scale).tolist(),
        "cohesive_offsets_Pa": None
        if ensemble.cohesive_offsets is None
        else ensemble.cohesive_offsets.tolist(),
        "covariance": None
        if ensemble.covariance is None
        else (ensemble.covariance / scale**2).tolist(),
    }


def _unit_scale(law_kind, component, units):
    """The factor of a coefficient to N/m^3 (3D-RFT: only ``xi`` carries a unit)."""
    if law_kind == "rft3d" and component != "xi":
        return 1.0
    return STRESS_GRADIENT_UNITS[units]


def _check_table_size(coefficients, source):
    """Refuse harmonics whose coefficient table exceeds the memory budget."""
    from terradyn.laws.fourier_terms import check_table_size, parse_term

    names = [f"{c}[{key}]" for c, entries in coefficients.items() for key in entries]
    try:
        parsed = [parse_term(name) for name in names]
    except ValueError:
        return  # the law itself names the bad term
    check_table_size(parsed, name=f"{source}: field 'coefficients'")


def material_from_dict(data, *, source="material"):
    """Build a :class:`Material` from the JSON structure, checking every field.

    Unknown top-level fields are refused (a misspelt ``gravity_m_s2`` must not
    fall back to the default silently); free-form data belongs in ``provenance``.
    """
    if not isinstance(data, dict):
        _fail(source, "expected a JSON object at the top level")
    unknown = [key for key in data if key not in FIELDS]
    if unknown:
        _fail(
            source,
            f"unknown field(s) {unknown}; expected only {list(FIELDS)} "
            "(put free-form data under 'provenance')",
        )
    for old, new in _LEGACY_KEYS.items():
        if old in data and new in data:
            _fail(source, f"fields '{old}' and '{new}': expected one of them (the same field)")
    if data.get("format", "terradyn-material") != "terradyn-material":
        _fail(source, f"field 'format': expected 'terradyn-material', got {data['format']!r}")
    if data.get("version", 1) != 1:
        _fail(source, f"field 'version': this terradyn reads version 1, got {data['version']!r}")
    schema = data.get("schema_version", 1)
    if isinstance(schema, bool) or schema not in READ_VERSIONS:
        _fail(
            source,
            f"field 'schema_version': this terradyn reads schema versions "
            f"{list(READ_VERSIONS)}, got {schema!r}",
        )
    if schema < 2:
        newer = [key for key in _VERSION_2_FIELDS if key in data]
        if newer:
            _fail(
                source,
                f"field(s) {newer}: need schema_version 2, the file is version {schema}",
            )
    law_kind = data.get("law")
    check_choice(
        law_kind, sorted(LAW_KINDS), "field 'law'", what="law", where=source,
        error=MaterialFileError,
    )  # fmt: skip
    units = data.get("units")
    check_choice(
        units, STRESS_GRADIENT_UNITS, "field 'units'", what="unit", where=source,
        error=MaterialFileError,
    )  # fmt: skip
    name = data.get("name")
    if not isinstance(name, str) or not name:
        _fail(source, "field 'name': missing or not a non-empty string")
    coefficients = data.get("coefficients")
    if not isinstance(coefficients, dict) or not coefficients:
        _fail(source, "field 'coefficients': missing or empty")
    for component, entries in coefficients.items():
        if not isinstance(entries, dict):
            _fail(source, f"field 'coefficients.{component}': expected an object of 'm,n': value")
        for key, value in entries.items():
            where = f"field 'coefficients.{component}.{key}'"
            if value is None:
                _fail(source, f"{where}: missing value")
            if isinstance(value, bool) or not isinstance(value, int | float):
                _fail(source, f"{where}: expected a number, got {value!r}")
            if not math.isfinite(value):
                _fail(source, f"{where}: not finite ({value!r})")
            scaled = value * _unit_scale(law_kind, component, units)
            if not math.isfinite(scaled):
                _fail(
                    source,
                    f"{where}: {value!r} {units} is not finite in N/m^3 ({scaled}); "
                    "expected a finite coefficient",
                )
    if law_kind == "fourier2d":
        _check_table_size(coefficients, source)
    gravity = data.get("gravity_m_s2", EARTH_GRAVITY)
    if (
        isinstance(gravity, bool)
        or not isinstance(gravity, int | float)
        or not (math.isfinite(gravity) and gravity > 0)
    ):
        _fail(source, f"field 'gravity_m_s2': expected a positive number, got {gravity!r}")
    try:
        law = LAW_KINDS[law_kind].from_dict(coefficients, unit_scale=STRESS_GRADIENT_UNITS[units])
    except ValueError as error:
        _fail(source, f"field 'coefficients': {error}")
    provenance = data.get("provenance", {})
    if not isinstance(provenance, dict):
        _fail(source, "field 'provenance': expected an object")
    optional = {}
    legacy = {new: old for old, new in _LEGACY_KEYS.items()}
    for key, attribute, positive in _OPTIONAL_FIELDS:
        if key not in data:
            key = legacy.get(key)
        if key not in data:
            continue
        value = data[key]
        ok = not isinstance(value, bool) and isinstance(value, int | float)
        ok = ok and math.isfinite(value) and (value > 0 if positive else value >= 0)
        if not ok:
            expected = "a positive number" if positive else "a number >= 0"
            _fail(source, f"field '{key}': expected {expected}, got {value!r}")
        optional[attribute] = float(value)
    if data.get("ensemble") is not None:
        optional["ensemble"] = _ensemble_from_dict(
            source, data["ensemble"], STRESS_GRADIENT_UNITS[units]
        )
    if data.get("validity") is not None:
        optional["validity"] = _validity_from_dict(source, data["validity"])
    if data.get("repose_angle_deg") is not None:
        value = data["repose_angle_deg"]
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or not (math.isfinite(value) and 0 < value < 90)
        ):
            _fail(source, f"field 'repose_angle_deg': expected degrees in (0, 90), got {value!r}")
        optional["repose_angle"] = math.radians(value)
    try:
        return Material(
            name=name,
            law=law,
            citation=str(data.get("citation", "")),
            notes=str(data.get("notes", "")),
            gravity=float(gravity),
            provenance=provenance,
            **optional,
        )
    except (TypeError, ValueError) as error:
        _fail(source, str(error))


def material_to_dict(material, *, units="N/cm^3"):
    """The JSON structure of a material, coefficients in ``units``."""
    check_choice(units, STRESS_GRADIENT_UNITS, "units", what="unit")
    data = {
        "format": "terradyn-material",
        "schema_version": SCHEMA_VERSION,
        "name": material.name,
        "law": material.law.kind,
        "units": units,
        "coefficients": material.law.to_dict(unit_scale=STRESS_GRADIENT_UNITS[units]),
        "citation": material.citation,
        "notes": material.notes,
        "gravity_m_s2": material.gravity,
        "provenance": dict(material.provenance),
    }
    for key, attribute, _ in _OPTIONAL_FIELDS:
        value = getattr(material, attribute, None)
        if value is not None and not (attribute == "cohesive_offset" and value == 0):
            data[key] = value
    ensemble = getattr(material, "ensemble", None)
    if ensemble is not None:
        data["ensemble"] = _ensemble_to_dict(ensemble, STRESS_GRADIENT_UNITS[units])
    validity = getattr(material, "validity", None)
    if validity is not None:
        data["validity"] = _validity_to_dict(validity)
    repose = getattr(material, "repose_angle", None)
    if repose is not None:
        data["repose_angle_deg"] = math.degrees(repose)
    return data


def read_material(path):
    """Read a material JSON file.

    The file is UTF-8 (a byte-order mark is accepted); a key given twice in
    one object, a coefficient that is not finite in N/m^3 and harmonics whose
    table exceeds the memory budget (:mod:`terradyn.memory`) are refused.

    Raises
    ------
    MaterialFileError
        Naming the file and the offending field.
    FileNotFoundError
        If the file does not exist.
    """
    path = Path(path)
    try:
        text = read_text_strict(path, error=MaterialFileError)
    except FileNotFoundError:
        raise FileNotFoundError(f"material file {path} does not exist") from None
    except IsADirectoryError:
        raise MaterialFileError(f"{path}: is a folder; expected a material JSON file") from None
    data = loads_strict(text, source=str(path), error=MaterialFileError, constants=True)
    return material_from_dict(data, source=str(path))


def write_material(material, path, *, units="N/cm^3"):
    """Write a material as JSON, atomically.  Returns the path."""
    return write_text_atomic(path, material_to_text(material, units=units))


def material_to_text(material, *, units="N/cm^3"):
    """The JSON text of a material: indented, the ensemble's rows one per line."""
    data = material_to_dict(material, units=units)
    rows = {}
    ensemble = data.get("ensemble")
    if ensemble is not None:
        for key in ("coefficients", "covariance"):
            if ensemble[key] is not None:
                tokens = []
                for row in ensemble[key]:
                    token = f"@row{len(rows)}@"
                    rows[token] = json.dumps(row, allow_nan=False)
                    tokens.append(token)
                ensemble[key] = tokens
        if ensemble["cohesive_offsets_Pa"] is not None:
            token = f"@row{len(rows)}@"
            rows[token] = json.dumps(ensemble["cohesive_offsets_Pa"], allow_nan=False)
            ensemble["cohesive_offsets_Pa"] = token
    text = json.dumps(data, indent=2, allow_nan=False)
    for token, row in rows.items():
        text = text.replace(f'"{token}"', row, 1)
    return text + "\n"
