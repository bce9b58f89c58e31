"""SOL 144 static aeroelastic trim of the validation decks against the Nastran .f06 results."""

import json

import pytest

from aerotailor.cli import main


def _reference(folder, name: str) -> dict:
    return json.loads((folder / name).read_text())


def test_ha200ad_against_nastran(validation_dir, tmp_path, capsys) -> None:
    """HA200AD (NX Nastran 2013, SOL 200 SAERO = SOL 144; 30° forward-swept wing on beams, canard, fin,
    half model, Mach 0.9, q = 1200 psf). Subcase 1, symmetric pull-out at URDD3 = −6 g: ANGLEA and ELEV
    within 2 % of the f06 (+0.64 %, −0.66 % seen). Subcase 3, antisymmetric roll with AILERON = 0.1745 rad
    (its own SPC set; the images of the half model carry the opposite loads, the fin in the plane is its own
    image; roll and yaw balance about the whole aircraft's CG in the plane): SIDES, ROLL, RUDDER within 2 %
    (+1.05 %, +0.06 %, −0.06 %). The rigid derivatives to 1e-5 and the elastic unrestrained ones within 2 %
    (longitudinal: CZ and CMY of ANGLEA, PITCH, ELEV, AILERON and the intercept, 0.2-1.3 % seen; lateral: CY,
    CMX and CMZ of SIDES, YAW, ROLL, AILERON, RUDDER, 0.03-0.4 %). Found on the way: pyNastran gives no
    torsion constant for PBEAML BOX (the wings were torsion mechanisms) and Nastran's beam spline turns the
    boxes with the beam section (no −x θ' in the streamwise slope)."""
    folder = validation_dir / "sol144_ha200ad_aerobeam_fsw"
    assert main(["solve", str(folder / "aerobeam.bdf"), "--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "results.json").read_text())
    assert data["trim"]["n_failed"] == 0
    for subcase, values in _reference(folder, "reference.json")["checks"][0]["trim"].items():
        for label, value in values.items():
            assert data["trim"]["subcases"][subcase][label] == pytest.approx(value, rel=0.02), (subcase, label)
    tables = _reference(folder, "expected.json")["results"]["stability_derivatives"]
    checks = {1: (("ANGLEA", "PITCH", "ELEV", "AILERON", "INTERCEPT"), ("CZ", "CMY")),
              3: (("SIDES", "YAW", "ROLL", "AILERON", "RUDDER"), ("CY", "CMX", "CMZ"))}
    for table in tables:
        variables, coefficients = checks[table["subcase"]]
        nastran = {(r["trim_variable"], r["coefficient"]): r["values"] for r in table["rows"]}
        ours = data["trim"]["details"][str(table["subcase"])]["derivatives"]
        for variable in variables:
            name = "REF. COEFF." if variable == "INTERCEPT" else variable
            for coefficient in coefficients:
                rigid, _, _, elastic = nastran[(name, coefficient)][:4]
                assert ours[variable]["rigid"][coefficient] == pytest.approx(rigid, rel=1e-5)
                assert ours[variable]["elastic"][coefficient] == pytest.approx(elastic, rel=0.02)
    assert "subcase 1 (Mach 0.9, q 1200): ANGLEA = 0.0243" in capsys.readouterr().out


def test_deck_that_cannot_be_trimmed_is_named(validation_dir, tmp_path, capsys) -> None:
    """FREEDLM (full aircraft): 12 shells whose MCID x axis is normal to them (no material angle) and SPLINE4
    cards with the finite plate spline (METH = FPS), neither supported: every subcase fails with the reason
    recorded in results.json, and the command ends with one line naming it, exit status 1; the modes of its
    structure alone stop at the MCID, named."""
    deck = validation_dir / "sol144_freedlm_full_aircraft" / "freedlm_msc.bdf"
    assert main(["solve", str(deck), "--out", str(tmp_path)]) == 1
    error = capsys.readouterr().err
    # the splines are read before the structure is assembled: the SPLINE4 is the reason named
    assert "no subcase could be trimmed" in error and "SPLINE4 2: METH = FPS is not supported" in error
    assert json.loads((tmp_path / "results.json").read_text())["trim"]["n_failed"] == 2
    assert main(["modes", "--bdf", str(deck), "--out", str(tmp_path / "modes")]) == 1  # the structure alone
    assert "the x axis of its MCID system is normal to the element (12 such elements)" in capsys.readouterr().err


def test_bwb_rigid_aerodynamics_against_nastran(validation_dir, tmp_path) -> None:
    """BWB (Simcenter Nastran; half model, 11 CAERO1, Mach 0.789, the TFLAP surface): the rigid unsplined
    derivatives (the boxes' own forces) CZ and CMY of ANGLEA, PITCH and TFLAP to 1e-5 of the f06 (seen
    1e-6): lattice, Mach, symmetry, pitch rate and control surface as Nastran's; the trim's ANGLEA within
    2 % (−1.2 % seen). Not asserted, the open part of the issue: the splined rigid ones (ours 0.5 % below the
    unsplined, the box 210032 that no spline covers; Nastran's 2.3 %), the elastic ones and the trim's TFLAP
    (−0.23 against −0.454). The flap hangs on two RBE2s at single sandwich-shell nodes: its flexibility is
    the nodal rotation of those shells, set by the honeycomb core's transverse shear (the equilibrium
    shear stiffness moved TFLAP from −0.20 to −0.23 and the elastic TFLAP CZ from 0.526 to 0.427, Nastran
    0.357) and by the element; MYSTRAN's flap on the same SOL 101 is 1.35 times as flexible as ours (it
    reads a blank MAT8 G1Z as zero; with that reading TFLAP is still −0.27)."""
    folder = validation_dir / "sol144_bwb_composite_pullup"
    assert main(["solve", str(folder / "bwb_saero_trim.bdf"), "--out", str(tmp_path)]) == 0
    trim = json.loads((tmp_path / "results.json").read_text())["trim"]
    reference = _reference(folder, "reference.json")["checks"][0]["trim"]["1"]
    assert trim["subcases"]["1"]["ANGLEA"] == pytest.approx(reference["ANGLEA"], rel=0.02)
    ours = trim["details"]["1"]["derivatives"]
    table = _reference(folder, "expected.json")["results"]["stability_derivatives"][0]
    nastran = {(r["trim_variable"], r["coefficient"]): r["values"][0] for r in table["rows"]}
    for variable in ("ANGLEA", "PITCH", "TFLAP"):
        for coefficient in ("CZ", "CMY"):
            assert ours[variable]["rigid_unsplined"][coefficient] == pytest.approx(nastran[(variable, coefficient)],
                                                                                   rel=1e-5), (variable, coefficient)
