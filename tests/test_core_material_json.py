"""Material JSON files: round trip of every preset, unit conversion by hand, and
every refusal naming its field (issue 2 item 2)."""

import json
import math

import pytest

import terradyn as td
from terradyn.io.material_json import (
    MaterialFileError,
    material_from_dict,
    material_to_dict,
    read_material,
    write_material,
)


@pytest.mark.parametrize("name", td.materials.names())
@pytest.mark.parametrize("units", ["N/cm^3", "N/m^3", "kN/m^3"])
def test_every_preset_round_trips(tmp_path, name, units):
    material = td.materials.get(name)
    path = write_material(material, tmp_path / f"{name}.json", units=units)
    loaded = td.materials.load(path)
    assert loaded.name == material.name
    assert loaded.citation == material.citation
    assert loaded.notes == material.notes
    assert loaded.gravity == material.gravity
    assert dict(loaded.provenance) == dict(material.provenance)
    original, back = material.law.to_mapping(), loaded.law.to_mapping()
    assert set(back) == set(original)
    for term, value in original.items():
        # one division and one multiplication by the unit's scale: 2 roundings at most
        assert back[term] == pytest.approx(value, rel=4e-16, abs=0)
    # no temporary files are left beside the target
    assert [p.name for p in tmp_path.iterdir()] == [f"{name}.json"]


def test_save_method_and_exact_si_round_trip(tmp_path):
    material = td.materials.get("poppy-cp")
    td.materials.save(material, tmp_path / "m.json")
    data = json.loads((tmp_path / "m.json").read_text())
    assert data["law"] == "fourier2d" and data["units"] == "N/cm^3"
    assert data["coefficients"]["A"]["0,0"] == pytest.approx(0.094, rel=1e-15)  # LIT2 table
    write_material(material, tmp_path / "si.json", units="N/m^3")
    loaded = read_material(tmp_path / "si.json")
    assert loaded.law.to_mapping() == material.law.to_mapping()  # scale 1: exact


def _document(**changes):
    data = {
        "format": "terradyn-material", "version": 1, "name": "test-medium", "law": "fourier2d",
        "units": "kN/m^3", "coefficients": {"A": {"0,0": 206.0, "1,0": 169.0}, "D": {"1,0": 88.0}},
        "citation": "hand-made", "notes": "",
    }  # fmt: skip
    data.update(changes)
    return data


def test_units_are_converted_on_reading():
    # 206 kN/m^3 = 2.06e5 N/m^3 = 0.206 N/cm^3; alpha_z(0, 90 deg) = (206 + 169) kN/m^3
    material = material_from_dict(_document())
    assert material.law.coefficient("A[0,0]") == pytest.approx(2.06e5, rel=1e-15)
    assert material.vertical_scale == pytest.approx(3.75e5, rel=1e-15)
    assert material.gravity == 9.81


def _write(tmp_path, data, *, raw=None):
    path = tmp_path / "bad.json"
    path.write_text(raw if raw is not None else json.dumps(data))
    return path


BAD_DOCUMENTS = [
    (
        _document(law="li3d"),
        r"field 'law': unknown law 'li3d'; expected one of \['fourier2d', 'rft3d'\]",
    ),
    ({k: v for k, v in _document().items() if k != "law"}, r"field 'law': unknown law None"),
    (_document(units="N/in^3"), r"field 'units': unknown unit 'N/in\^3'; expected one of"),
    ({k: v for k, v in _document().items() if k != "units"}, r"field 'units': unknown unit None"),
    (_document(name=""), r"field 'name': missing or not a non-empty string"),
    (
        {k: v for k, v in _document().items() if k != "coefficients"},
        r"field 'coefficients': missing or empty",
    ),
    (_document(coefficients={}), r"field 'coefficients': missing or empty"),
    (
        _document(coefficients={"A": [1.0]}),
        r"field 'coefficients.A': expected an object of 'm,n': value",
    ),
    (_document(coefficients={"A": {"0,0": None}}), r"field 'coefficients.A.0,0': missing value"),
    (
        _document(coefficients={"A": {"0,0": "0.2"}}),
        r"field 'coefficients.A.0,0': expected a number, got '0.2'",
    ),
    (
        _document(coefficients={"A": {"0,0": True}}),
        r"field 'coefficients.A.0,0': expected a number, got True",
    ),
    (
        _document(coefficients={"A": {"0,0": 1.0, "1,x": 2.0}}),
        r"field 'coefficients': term 'A\[1,x\]' is not of the form",
    ),
    (
        _document(coefficients={"E": {"0,0": 1.0}}),
        r"field 'coefficients': term 'E\[0,0\]' is not of the form",
    ),
    (_document(gravity_m_s2=0), r"field 'gravity_m_s2': expected a positive number, got 0"),
    (_document(gravity_m_s2="9.81"), r"field 'gravity_m_s2': expected a positive number"),
    (_document(provenance=[1, 2]), r"field 'provenance': expected an object"),
    ([1, 2, 3], r"expected a JSON object at the top level"),
]


@pytest.mark.parametrize(("data", "match"), BAD_DOCUMENTS)
def test_bad_material_files_are_refused_naming_file_and_field(tmp_path, data, match):
    path = _write(tmp_path, data)
    before = path.read_bytes()
    with pytest.raises(MaterialFileError, match=match) as info:
        td.materials.load(path)
    assert str(path) in str(info.value)
    assert isinstance(info.value, ValueError)  # the CLI turns it into one line, exit 2
    assert path.read_bytes() == before  # inputs never modified


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity"])
def test_non_finite_coefficient_is_refused(tmp_path, literal):
    # Python's json accepts these non-standard literals; the reader must not
    raw = json.dumps(_document()).replace("206.0", literal)
    path = _write(tmp_path, None, raw=raw)
    with pytest.raises(MaterialFileError, match=r"field 'coefficients.A.0,0': not finite"):
        td.materials.load(path)


def test_invalid_json_and_missing_file(tmp_path):
    path = _write(tmp_path, None, raw='{"name": "x", ')
    with pytest.raises(MaterialFileError, match=r"bad.json: not valid JSON \(.* at line 1\)"):
        td.materials.load(path)
    with pytest.raises(FileNotFoundError, match=r"material file .*nowhere.json does not exist"):
        td.materials.load(tmp_path / "nowhere.json")


def test_failed_write_leaves_the_old_file(tmp_path):
    path = tmp_path / "keep.json"
    td.materials.save(td.materials.get("glass-beads"), path)
    before = path.read_bytes()
    with pytest.raises(ValueError, match=r"units: unknown unit 'furlongs'"):
        write_material(td.materials.get("poppy-lp"), path, units="furlongs")
    with pytest.raises(ValueError, match=r"units: unknown unit"):
        material_to_dict(td.materials.get("poppy-lp"), units="furlongs")
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["keep.json"]
    # a material with a non-finite coefficient cannot be written (allow_nan=False)
    law = td.laws.FourierLaw.from_mapping({"A[0,0]": math.nan})
    with pytest.raises(ValueError):
        write_material(td.Material(name="nan", law=law), path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["keep.json"]


@pytest.mark.parametrize(
    ("data", "match"),
    [
        (_document(gravity_ms2=3.71), r"unknown field\(s\) \['gravity_ms2'\]; expected only"),
        (
            _document(format="other-tool"),
            r"field 'format': expected 'terradyn-material', got 'other-tool'",
        ),
        (_document(version=2), r"field 'version': this terradyn reads version 1, got 2"),
    ],
)
def test_unknown_fields_and_versions_are_refused(tmp_path, data, match):
    # nothing silently dropped: a misspelt gravity key must not fall back to 9.81 m/s^2
    with pytest.raises(MaterialFileError, match=match):
        td.materials.load(_write(tmp_path, data))


def test_format_and_version_are_optional():
    data = {k: v for k, v in _document().items() if k not in ("format", "version")}
    assert material_from_dict(data).name == "test-medium"


def test_materials_pickle_for_worker_processes():
    # Materials go to process pools and Dask workers by pickle (issue 4 sweeps)
    import pickle

    for name in td.materials.names():
        material = td.materials.get(name)
        copy = pickle.loads(pickle.dumps(material))
        assert copy.name == material.name
        assert dict(copy.provenance) == dict(material.provenance)
        assert copy.law.values.tolist() == material.law.values.tolist()


def test_atomic_writes_get_ordinary_permissions(tmp_path):
    import os
    import stat

    from terradyn.io.atomic import write_text_atomic

    path = write_text_atomic(tmp_path / "note.txt", "hello\n")
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~mask


def test_the_cohesive_offset_is_written_under_its_name_and_old_files_still_load(tmp_path):
    # files written before the rename say "cohesion_Pa": read as the cohesive offset
    material = td.Material(
        name="cohesive", law=td.materials.get("li2013-generic").law, cohesive_offset=150.0
    )
    data = material_to_dict(material)
    assert data["cohesive_offset_Pa"] == 150.0 and "cohesion_Pa" not in data
    old = {key: value for key, value in data.items() if key != "cohesive_offset_Pa"}
    old["cohesion_Pa"] = 150.0
    path = tmp_path / "old.json"
    path.write_text(json.dumps(old), encoding="utf-8")
    assert read_material(path).cohesive_offset == 150.0
    with pytest.raises(MaterialFileError, match="field 'cohesion_Pa'"):
        material_from_dict(dict(old, cohesion_Pa=-1.0))
    with pytest.raises(MaterialFileError, match="'cohesion_Pa' and 'cohesive_offset_Pa'"):
        material_from_dict(dict(data, cohesion_Pa=150.0))
