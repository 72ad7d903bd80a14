"""Issue 11 item 1: a law with its uncertainty (LawEnsemble, Material.sample, JSON)."""

import json
import pickle

import numpy as np
import pytest

import terradyn as td
from terradyn.ensemble import LawEnsemble
from terradyn.io.material_json import MaterialFileError, material_from_dict, read_material

TERMS = ("A[0,0]", "A[1,0]", "B[0,1]", "C[0,1]")
CENTRE = np.array([0.2, 0.15, 0.35, 0.25]) * 1e6  # N/m^3
# a hand-made covariance (N/m^3)^2: standard deviations 2e4..4e4, correlations up to 0.5
SD = np.array([2e4, 3e4, 4e4, 2.5e4])
CORRELATION = np.array(
    [[1.0, 0.5, 0.0, -0.2], [0.5, 1.0, 0.3, 0.0], [0.0, 0.3, 1.0, 0.1], [-0.2, 0.0, 0.1, 1.0]]
)
COVARIANCE = CORRELATION * np.outer(SD, SD)


def _members(count=400, seed=3):
    rng = np.random.default_rng(seed)
    root = np.linalg.cholesky(COVARIANCE)
    coefficients = CENTRE + rng.standard_normal((count, len(TERMS))) @ root.T
    offsets = 500.0 + 50.0 * rng.standard_normal(count)
    return coefficients, offsets


def _material(ensemble, cohesive_offset=500.0):
    law = td.laws.FourierLaw(TERMS, CENTRE)
    return td.Material("ensemble-test", law, cohesive_offset=cohesive_offset, ensemble=ensemble)


def test_ensemble_is_frozen_and_read_only():
    coefficients, offsets = _members()
    ensemble = LawEnsemble(TERMS, coefficients, offsets, "bootstrap-trials", 3)
    with pytest.raises(ValueError):
        ensemble.coefficients[0, 0] = 1.0
    with pytest.raises(ValueError):
        ensemble.cohesive_offsets[0] = 1.0
    with pytest.raises(AttributeError):
        ensemble.method = "covariance"
    again = pickle.loads(pickle.dumps(ensemble))
    assert again == ensemble and not again.coefficients.flags.writeable


@pytest.mark.parametrize(
    ("arguments", "match"),
    [
        ((TERMS, np.zeros((3, 2))), r"coefficients: expected shape \(N >= 1, 4\)"),
        ((TERMS, np.full((2, 4), np.nan)), "coefficients: expected finite values"),
        ((TERMS, np.zeros((2, 4)), None, "jackknife"), "method: expected one of"),
        ((TERMS, np.zeros((2, 4)), np.zeros(3)), r"cohesive_offsets: expected shape \(2,\)"),
        ((TERMS, np.zeros((1, 4)), None, "covariance"), "covariance: required"),
        (
            (TERMS, np.zeros((1, 4)), None, "covariance", None, -np.eye(4)),
            "covariance: expected a positive semi-definite matrix",
        ),
        (
            (TERMS, np.zeros((2, 4)), None, "covariance", None, np.eye(4)),
            "coefficients: expected one row",
        ),
        ((("A[0,0]", "A[0,0]"), np.zeros((1, 2))), "terms: expected distinct term names"),
    ],
)
def test_bad_ensembles_are_refused_naming_the_argument(arguments, match):
    with pytest.raises((ValueError, TypeError), match=match):
        LawEnsemble(*arguments)


def test_material_checks_the_ensemble_against_its_law():
    with pytest.raises(ValueError, match=r"ensemble: its terms \['A\[0,0\]'\] are not"):
        _material(LawEnsemble(["A[0,0]"], [[1.0]]))
    with pytest.raises(TypeError, match=r"ensemble: expected a terradyn\.ensemble\.LawEnsemble"):
        _material(np.zeros((2, 4)))
    rft = td.laws.RFT3DLaw(1e6)
    with pytest.raises(ValueError, match="ensemble: a RFT3DLaw has no coefficient terms"):
        td.Material("sand", rft, ensemble=LawEnsemble(["A[0,0]"], [[1.0]]))
    # columns given in another order are put in the law's order
    coefficients, _ = _members(5)
    shuffled = LawEnsemble(TERMS[::-1], coefficients[:, ::-1])
    assert _material(shuffled).ensemble.terms == TERMS
    np.testing.assert_array_equal(_material(shuffled).ensemble.coefficients, coefficients)


def test_sample_without_an_ensemble_is_refused():
    with pytest.raises(ValueError, match="material 'li2013-generic': no ensemble to sample"):
        td.materials.get("li2013-generic").sample(3, seed=0)


def test_bootstrap_samples_are_members_drawn_with_replacement_and_seeded():
    coefficients, offsets = _members(count=10)
    material = _material(LawEnsemble(TERMS, coefficients, offsets, "bootstrap-trials", 3))
    drawn = material.sample(50, seed=7)
    assert len(drawn) == 50 and all(isinstance(m, td.Material) for m in drawn)
    assert all(m.ensemble is None and m.name == material.name for m in drawn)
    rows = {tuple(m.law.values) for m in drawn}
    members = {tuple(row) for row in coefficients}
    assert rows <= members and len(rows) > 1  # resampled members, more than one of them
    for m in drawn:  # a member keeps its own offset
        index = [tuple(r) for r in coefficients].index(tuple(m.law.values))
        assert m.cohesive_offset == offsets[index]
    again = material.sample(50, seed=7)
    assert [tuple(m.law.values) for m in again] == [tuple(m.law.values) for m in drawn]
    other = material.sample(50, seed=8)
    assert [tuple(m.law.values) for m in other] != [tuple(m.law.values) for m in drawn]


def test_negative_replicate_offsets_become_zero():
    coefficients, _ = _members(count=2)
    ensemble = LawEnsemble(TERMS, coefficients, [-20.0, 30.0], "bootstrap-residuals", 0)
    offsets = {m.cohesive_offset for m in _material(ensemble).sample(40, seed=1)}
    assert offsets == {0.0, 30.0}


# Sampling statistics.  2000 draws; tolerances from the sampling error of 2000 draws:
# the standard error of a mean is sd / sqrt(2000) = 0.022 sd, of a variance about
# sqrt(2 / 2000) = 3.2 % and of a correlation about 0.022; the bounds below are 4 to 5
# of those standard errors (seeded, so the test is deterministic).
DRAWS = 2000


def _check_statistics(drawn, mean, covariance):
    sd = np.sqrt(np.diag(covariance))
    np.testing.assert_array_less(np.abs(drawn.mean(axis=0) - mean), 0.1 * sd)
    sample = np.cov(drawn, rowvar=False)
    np.testing.assert_allclose(np.diag(sample), np.diag(covariance), rtol=0.15)
    correlation = sample / np.outer(np.sqrt(np.diag(sample)), np.sqrt(np.diag(sample)))
    target = covariance / np.outer(sd, sd)
    np.testing.assert_allclose(correlation, target, atol=0.1)


def test_covariance_draws_match_the_stored_covariance():
    ensemble = LawEnsemble(TERMS, CENTRE[None], None, "covariance", None, COVARIANCE)
    material = _material(ensemble)
    drawn = np.array([m.law.values for m in material.sample(DRAWS, seed=11)])
    _check_statistics(drawn, CENTRE, COVARIANCE)
    assert all(m.cohesive_offset == 500.0 for m in material.sample(5, seed=0))
    np.testing.assert_array_equal(ensemble.covariance_matrix(), COVARIANCE)


def test_member_draws_match_the_members_mean_and_covariance():
    coefficients, offsets = _members(count=300)
    ensemble = LawEnsemble(TERMS, coefficients, offsets, "bootstrap-trials", 3)
    drawn = np.array([m.law.values for m in _material(ensemble).sample(DRAWS, seed=5)])
    _check_statistics(drawn, ensemble.mean(), ensemble.covariance_matrix())
    np.testing.assert_allclose(ensemble.covariance_matrix(), np.cov(coefficients.T), rtol=1e-12)


def test_at_gravity_scales_the_ensemble_not_the_offsets():
    coefficients, offsets = _members(count=6)
    material = _material(LawEnsemble(TERMS, coefficients, offsets, "bootstrap-trials", 3))
    moon = td.gravity.at_gravity(material, "moon")
    np.testing.assert_allclose(moon.ensemble.coefficients, coefficients * 1.62 / 9.81, rtol=1e-15)
    np.testing.assert_array_equal(moon.ensemble.cohesive_offsets, offsets)
    covariance = LawEnsemble(TERMS, CENTRE[None], None, "covariance", None, COVARIANCE)
    scaled = td.gravity.at_gravity(_material(covariance), 2 * 9.81).ensemble
    np.testing.assert_allclose(scaled.covariance, 4 * COVARIANCE, rtol=1e-15)


# --- material JSON, schema version 2 ------------------------------------------------------


@pytest.mark.parametrize("units", ["N/cm^3", "N/m^3", "kN/m^3"])
@pytest.mark.parametrize("kind", ["members", "covariance"])
def test_ensemble_round_trips_through_json(tmp_path, units, kind):
    coefficients, offsets = _members(count=25)
    if kind == "members":
        ensemble = LawEnsemble(TERMS, coefficients, offsets, "bootstrap-residuals", 42)
    else:
        ensemble = LawEnsemble(TERMS, CENTRE[None], None, "covariance", None, COVARIANCE)
    material = _material(ensemble)
    path = td.io.material_json.write_material(material, tmp_path / "law.json", units=units)
    loaded = td.materials.load(path)
    back = loaded.ensemble
    assert back.terms == ensemble.terms and back.method == ensemble.method
    assert back.seed == ensemble.seed
    np.testing.assert_allclose(back.coefficients, ensemble.coefficients, rtol=1e-12, atol=0)
    if kind == "members":
        np.testing.assert_allclose(back.cohesive_offsets, offsets, rtol=1e-12, atol=0)
        assert back.covariance is None
    else:
        np.testing.assert_allclose(back.covariance, COVARIANCE, rtol=1e-12, atol=0)
        assert back.cohesive_offsets is None
    data = json.loads(path.read_text())
    assert data["schema_version"] == 2
    assert data["ensemble"]["terms"] == list(TERMS)  # the names once
    # compact: one line per member, in the file's unit
    text = path.read_text()
    assert len(text.splitlines()) < 80
    scale = td.io.material_json.STRESS_GRADIENT_UNITS[units]
    first = data["ensemble"]["coefficients"][0]
    np.testing.assert_allclose(np.array(first) * scale, ensemble.coefficients[0], rtol=1e-12)
    assert "NaN" not in text and "Infinity" not in text


def _version_one_document():
    # written by hand as a terradyn of schema version 1 wrote them (no schema_version)
    return {
        "format": "terradyn-material", "version": 1, "name": "hand-v1", "law": "fourier2d",
        "units": "N/cm^3", "coefficients": {"A": {"0,0": 0.2, "1,0": 0.1}, "C": {"0,1": 0.3}},
        "citation": "by hand", "notes": "", "gravity_m_s2": 9.81, "provenance": {},
        "cohesive_offset_Pa": 120.0,
    }  # fmt: skip


def test_a_version_one_file_still_loads(tmp_path):
    path = tmp_path / "v1.json"
    path.write_text(json.dumps(_version_one_document(), indent=2))
    material = read_material(path)
    assert material.name == "hand-v1" and material.cohesive_offset == 120.0
    assert material.ensemble is None and material.validity is None
    assert material.law.coefficient("C[0,1]") == pytest.approx(0.3e6, rel=1e-15)


def test_the_repository_material_files_still_load():
    # every material JSON kept in the repository (examples, fixtures) reads with this version
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    found = [p for p in root.rglob("*.json") if ".venv" not in p.parts and ".git" not in p.parts]
    materials = [p for p in found if '"terradyn-material"' in p.read_text(errors="ignore")]
    for path in materials:
        assert read_material(path).name


@pytest.mark.parametrize("version", [3, 0, "2", True, None])
def test_a_wrong_schema_version_is_refused_naming_it(version):
    data = dict(_version_one_document(), schema_version=version)
    del data["version"]
    with pytest.raises(MaterialFileError, match=r"field 'schema_version': this terradyn reads "
                       r"schema versions \[1, 2\], got "):  # fmt: skip
        material_from_dict(data, source="law.json")


def test_version_two_fields_in_a_version_one_file_are_refused():
    data = dict(_version_one_document(), validity={"medium": "sand"})
    with pytest.raises(MaterialFileError, match=r"field\(s\) \['validity'\]: need schema_version"):
        material_from_dict(data, source="law.json")


def _version_two_document(**ensemble):
    data = dict(_version_one_document(), schema_version=2)
    del data["version"]
    data["ensemble"] = {
        "method": "bootstrap-trials", "seed": 0, "terms": ["A[0,0]", "A[1,0]", "C[0,1]"],
        "coefficients": [[0.2, 0.1, 0.3], [0.21, 0.09, 0.31]], "cohesive_offsets_Pa": None,
        "covariance": None,
    }  # fmt: skip
    data["ensemble"].update(ensemble)
    return data


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"coefficients": [[0.2, 0.1], [0.2, 0.1, 0.3]]}, r"field 'ensemble.coefficients': "),
        ({"coefficients": [[0.2, None, 0.3]]}, r"field 'ensemble.coefficients': expected"),
        ({"method": "jackknife"}, r"field 'ensemble.method': unknown method 'jackknife'"),
        ({"terms": ["A[0,0]", "A[1,0]", "D[1,0]"]}, r"ensemble: its terms .* are not the law"),
        ({"seed": 1.5}, r"field 'ensemble.seed': expected an integer or null"),
        ({"spread": 1}, r"field 'ensemble': unknown field\(s\) \['spread'\]"),
        ({"cohesive_offsets_Pa": [1.0]}, r"field 'ensemble': cohesive_offsets: expected shape"),
    ],
)
def test_bad_ensembles_in_files_are_refused_naming_the_field(change, match):
    assert material_from_dict(_version_two_document(), source="law.json").ensemble.size == 2
    with pytest.raises(MaterialFileError, match=match):
        material_from_dict(_version_two_document(**change), source="law.json")


def test_nan_is_never_written(tmp_path):
    # the values refuse NaN, and the writer refuses it too
    with pytest.raises(ValueError, match="coefficients: expected finite values"):
        LawEnsemble(TERMS, np.full((1, 4), np.nan))
    text = td.io.material_json.material_to_text(_material(LawEnsemble(TERMS, _members(3)[0])))
    assert "NaN" not in text
