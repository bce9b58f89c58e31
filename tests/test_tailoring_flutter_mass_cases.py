"""The controls-fixed flutter of the tailoring model's other mass cases (TailoringGroup's ``stability_cases``: the
reference's lattice terms on the symmetric design modes of the case's mass matrix, M_ref + ΔM on the reference's
zone bases and K): on the coarse G18 the maximum mass case's flutter KS equals that of a tailoring model built for
the maximum mass case from its own deck, and its totals by ply thicknesses and angles equal central differences of
the whole model."""

import numpy as np
import openmdao.api as om
import pytest
from finite_differences import assert_ply_totals

from aerotailor.aeroelastic.flight import FlightCondition

SPEEDS_KMH = [150.0, 250.0, 350.0, 450.0]
K_VALUES = (0.02, 0.1, 0.3, 0.7)
KS, KS_MAXIMUM = "g.flutter.ks", "g.flutter_maximum.ks"


def _group(data, terms, cases=()) -> om.Problem:
    from aerotailor.components.tailoring_group import TailoringGroup

    problem = om.Problem(reports=False)
    problem.model.add_subsystem("g", TailoringGroup(data=data, stability=terms, stability_cases=cases))
    problem.setup(mode="rev")
    problem.run_model()
    return problem


@pytest.fixture(scope="module")
def problem(tmp_path_factory):
    """One level point, 6 symmetric elastic modes, 4 k and 4 speeds; the eigen solver's residual 1e-14 (at 1e-13
    the KS moves by ~1e-10 from design to design, which the differences' steps turn into 2e-4 of the block:
    test_stability_components, validation §9); the maximum mass case added."""
    from aerotailor.glider.tailoring import add_mass_case, build_stability_terms, build_tailoring_data

    out = tmp_path_factory.mktemp("cases")
    flight = FlightCondition.from_kmh(150.0, 1.0)
    data = build_tailoring_data(None, "coarse", out, [flight], n_modes=6, tolerance=1e-14)
    add_mass_case(data, "maximum", [FlightCondition.from_kmh(150.0, 1.0, "maximum")], out / "maximum")
    terms = build_stability_terms(data, speeds_kmh=SPEEDS_KMH, ks=K_VALUES)
    return _group(data, terms, ("maximum",)), out


def test_the_maximum_cases_flutter_is_its_own_models(problem) -> None:
    """flutter_maximum.ks, its modes' ω² and its PK dampings against those of the tailoring model built for the
    maximum mass case (its deck's M, the same mesh and lattice): the same to 1e-8; the ω² not the reference
    case's (75 kg more: each lower, by 0.02-12 %)."""
    from aerotailor.glider.tailoring import build_stability_terms, build_tailoring_data

    p, out = problem
    heavy = build_tailoring_data(None, "coarse", out / "own", [FlightCondition.from_kmh(150.0, 1.0, "maximum")],
                                 n_modes=6, tolerance=1e-14, case="maximum")
    own = _group(heavy, build_stability_terms(heavy, speeds_kmh=SPEEDS_KMH, ks=K_VALUES))
    assert p.get_val(KS_MAXIMUM)[0] == pytest.approx(own.get_val(KS)[0], rel=1e-8)
    case, mine = p.model.g.stability_maximum.problem, own.model.g.stability.problem
    omega2 = case.get_val("modes_maximum.omega2")
    np.testing.assert_allclose(omega2, mine.get_val("modes.omega2"), rtol=1e-8)
    np.testing.assert_allclose(case.get_val("flutter_maximum.damping"), mine.get_val("flutter.damping"),
                               rtol=1e-8, atol=1e-10)
    reference = p.model.g.stability.problem.get_val("modes.omega2")
    assert np.all(omega2 < reference) and np.max(1.0 - omega2 / reference) > 0.05  # heavier: each ω² lower


def test_unknown_stability_case_is_named(problem) -> None:
    p, _ = problem
    group = p.model.g
    with pytest.raises(ValueError, match="stability_cases.*'heavy'"):
        _group(group.options["data"], group.options["stability"], ("heavy",))


def test_the_maximum_cases_totals_against_finite_differences(problem) -> None:
    """d flutter_maximum.ks / d (zone 0's ply thickness 1; zone 2's ply angle 0) in reverse mode (the
    sub-problem's adjoint) against central differences of the whole model (thicknesses: relative steps 1e-3, 2e-3;
    angles 0.5°, 1°, 2° with Richardson; tests/finite_differences.py), to 1e-5 of the block's largest entry plus
    twice the differences' error estimate."""
    p, _ = problem
    assert_ply_totals(p, KS_MAXIMUM, {"g.zone0.ply_thickness": (1,), "g.zone2.ply_angle": (0,)})
