"""A model changed in Python reaches the run: the ModelSpec object passed as
model= is what runs (not the file re-read), it is written into the results
folder as model.toml (a variant of its file), and the same changes given as
set=/remove= or as the programs' --set/--remove give the same numbers."""

import json

import numpy as np
import pytest

import kneesim
from conftest import MODELS

KNEE = MODELS / "knee" / "knee.toml"
ARGS = dict(tests=["ap"], angles=[30.0], steps=2)


def _anterior_mm(result):
    return result.summary["ap"][0]["anterior"]["displacement_mm"]


def test_a_ligament_changed_on_the_model_object_changes_the_run(tmp_path):
    base = kneesim.run_laxity(out=tmp_path / "base", **ARGS)
    spec = kneesim.load_model(KNEE)
    k = spec.ligament("aACL")["stiffness"]
    spec.set_ligament("aACL", "stiffness", 0.25 * k)
    spec.set_ligament("pACL", "stiffness", 0.25 * spec.ligament("pACL")["stiffness"])
    softer = kneesim.run_laxity(model=spec, out=tmp_path / "soft", **ARGS)
    # A quarter of the ACL's stiffness: the anterior drawer grows (the ACL is
    # its primary restraint at 30 deg; Markolf 1976: cutting it 2-3x).
    assert _anterior_mm(softer) > 1.2 * _anterior_mm(base)
    # The run names a file that rebuilds what ran: its model.toml.
    written = tmp_path / "soft" / "model.toml"
    assert written.is_file()
    assert json.loads((tmp_path / "soft" / "summary.json").read_text())["model"] == str(written)
    again = kneesim.load_model(written)
    assert again.ligament("aACL")["stiffness"] == pytest.approx(0.25 * k, rel=1e-15)
    # The same change as set= gives the same numbers to rounding.
    by_text = kneesim.run_laxity(set=["aACL.stiffness*=0.25", "pACL.stiffness*=0.25"], out=tmp_path / "text",
                                 **ARGS)
    np.testing.assert_allclose(by_text.table("laxity_ap").data, softer.table("laxity_ap").data, rtol=1e-9,
                               atol=1e-12)


def test_a_removed_bundle_on_the_model_object_is_removed_in_the_run(tmp_path):
    spec = kneesim.load_model(KNEE)
    spec.remove_ligament("aACL")
    spec.remove_ligament("pACL")
    acld = kneesim.run_laxity(model=spec, out=tmp_path / "acld", **ARGS)
    intact = kneesim.run_laxity(out=tmp_path / "intact", **ARGS)
    assert _anterior_mm(acld) > 2 * _anterior_mm(intact)  # Markolf 1976: ACL section 2-3x anterior laxity
    assert "aACL" not in kneesim.load_model(tmp_path / "acld" / "model.toml").ligament_names


def test_write_gives_a_model_file_that_reads_back_the_same(tmp_path):
    spec = kneesim.load_model(KNEE, set=["LCL.reference_strain+=0.01"], remove=["aCM"])
    spec.set_ligament("iMCL", "damping", 3.5)
    path = tmp_path / "changed.toml"
    spec.write(str(path))
    text = path.read_text()
    assert "base = " in text and 'remove_ligaments = ["aCM"]' in text
    back = kneesim.load_model(path)
    assert back.ligament_names == spec.ligament_names
    for b in spec.ligament_names:
        assert back.ligament(b) == spec.ligament(b)
    original = kneesim.load_model(KNEE)
    assert back.ligament("LCL")["reference_strain"] == pytest.approx(
        original.ligament("LCL")["reference_strain"] + 0.01, rel=1e-15)
    assert "ModelSpec" in repr(spec) and "ligament bundles" in repr(spec)


def test_a_model_argument_of_the_wrong_type_is_refused():
    with pytest.raises(kneesim.InputError, match="model"):
        kneesim.run_laxity(model=42, **ARGS)


def test_every_run_takes_the_model_object(tmp_path):
    limb = kneesim.load_model(MODELS / "lower_limb" / "lower_limb.toml")
    limb.remove_ligament("aCM")
    cmc = kneesim.run_knee_flexion(model=limb, duration=0.05, out=tmp_path / "cmc")
    assert "aCM" not in " ".join(cmc.table("ligament_forces").columns)
    assert json.loads((tmp_path / "cmc" / "summary.json").read_text())["model"] == str(tmp_path / "cmc" / "model.toml")
    gait = kneesim.run_gait(knee="intact", model=limb, duration=0.05, out=tmp_path / "gait")
    assert "aCM" not in " ".join(gait.table("ligament_forces").columns)
    loading = kneesim.run_loading(model=limb, condition="elastic", duration=0.05, out=tmp_path / "loading")
    assert "aCM" not in " ".join(loading.table("elastic/ligament_forces").columns)
