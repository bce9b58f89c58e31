"""The controls-free constraints of the tailoring model (TailoringGroup's ``free``: the glider on its control
circuits, its design modes on the whole structure): on the coarse G18's three wing-skin zones, the flutter KS of
the PK dampings to 1.2 V_D and the aileron's roll-rate ratio at V_D against ``aerotailor check``'s own
controls-free analyses of the same glider (its PK on its modal basis, :mod:`aerotailor.glider.stability`; its
roll, :func:`~aerotailor.glider.effectiveness.aileron_effectiveness`), and their totals by ply thicknesses and
angles against central differences of the whole model."""

import numpy as np
import pytest
from finite_differences import reference_derivative

from aerotailor.aeroelastic.flight import KMH, SEA_LEVEL_DENSITY, FlightCondition
from aerotailor.errors import InputError

KS = "g.flutter_free.ks"
KS_MAXIMUM = "g.flutter_free_maximum.ks"
DAMPING = "flutter_free.damping"  # of the sub-problem g.stability_free (TailoringGroup._reverse_chain)
RATIO = "g.effectiveness_free.roll_rate_ratio"
V_D_KMH = 311.0
N_MODES = 30  # tailoring_setup.FREE_MODES
KS_WEIGHT = 1000.0  # tailoring_setup.FLUTTER_KS_WEIGHT
SPEEDS_KMH = np.append(np.arange(100.0, 1.2 * V_D_KMH, 20.0), 1.2 * V_D_KMH)  # the sizing study's PK speeds


@pytest.fixture(scope="module")
def problem(tmp_path_factory):
    """The group on one level point with the controls-free terms alone (the reference mass case, and the maximum
    case's flutter); the eigen solver's residual 1e-13 (as
    test_stability_components' differences: at the tailoring's 1e-10 the mode shapes' noise shows in them)."""
    import openmdao.api as om

    from aerotailor.components.tailoring_group import TailoringGroup
    from aerotailor.glider.tailoring import build_free_terms, build_tailoring_data

    out = tmp_path_factory.mktemp("free")
    data = build_tailoring_data(None, "coarse", out, [FlightCondition.from_kmh(150.0, 1.0)], tolerance=1e-13)
    free = build_free_terms(data, out / "free", SPEEDS_KMH, N_MODES, ks_weight=KS_WEIGHT, roll_speed_kmh=V_D_KMH,
                            mass_cases=("maximum",))
    p = om.Problem(reports=False)
    p.model.add_subsystem("g", TailoringGroup(data=data, free=free))
    p.setup(mode="rev")
    p.run_model()
    return p, data, free


@pytest.mark.slow  # the two gliders, 30 and 40 modes of the whole structure, the doublet lattice: about 2 minutes
def test_flutter_and_roll_are_the_checks(problem, tmp_path) -> None:
    """The check's controls-free PK (:func:`~aerotailor.glider.stability.build_basis` on the same glider, 40
    modes, its Q_hh at the model's Mach number): on its first 30 modes the KS of every root's damping at the
    model's speeds equals the model's to 1e-7 (the same modes: only the eigen solves' tolerances differ); on its
    40 (the check's count) the flutter speed, 151.7 km/h, lies between the model's speeds 140 and 160 km/h, where
    the model's largest damping turns positive. The roll-rate ratio at V_D equals
    :func:`~aerotailor.glider.effectiveness.aileron_effectiveness` (the check's ``roll_margins``) to 1e-9."""
    from aerotailor.aeroelastic.flutter_sensitivity import flutter_constraint
    from aerotailor.glider import stability as st
    from aerotailor.glider.effectiveness import aileron_effectiveness

    p, _, free = problem
    basis = st.build_basis(None, "coarse", tmp_path, "reference", "free", 40, free.stability.mach, glider=free.glider)
    truncated = flutter_constraint(basis.model(st.K_VALUES, N_MODES), SEA_LEVEL_DENSITY, SPEEDS_KMH * KMH, 0.0,
                                   KS_WEIGHT)
    ks = p.get_val(KS)[0]
    assert ks == pytest.approx(truncated.value, rel=1e-7) and ks > 0.1  # the aileron circuit's flutter
    found = st.solve(basis, st.default_speeds_kmh(V_D_KMH), st.K_VALUES, 40).flutter
    largest = p.model.g.stability_free.problem.get_val(DAMPING).max(axis=1)
    below = SPEEDS_KMH < found["speed_kmh"]
    assert 140.0 < found["speed_kmh"] < 160.0
    assert np.all(largest[below] < 0.0) and largest[~below][0] > 0.0
    from aerotailor.glider.model import build_glider

    heavy = build_glider(None, "coarse", tmp_path / "maximum", "maximum", circuits=True, mesh=free.glider.mesh)
    basis = st.build_basis(None, "coarse", tmp_path, "maximum", "free", N_MODES, free.stability.mach, glider=heavy)
    truncated = flutter_constraint(basis.model(st.K_VALUES), SEA_LEVEL_DENSITY, SPEEDS_KMH * KMH, 0.0, KS_WEIGHT)
    assert p.get_val(KS_MAXIMUM)[0] == pytest.approx(truncated.value, rel=1e-7)
    roll = aileron_effectiveness(free.glider, [V_D_KMH], controls="free")
    assert p.get_val(RATIO)[0] == pytest.approx(roll.roll_rate_ratio[0], rel=1e-9)
    assert 0.3 < roll.roll_rate_ratio[0] < 0.4  # docs/validation.md §21: 0.356 on the config's 100 N m/rad


@pytest.mark.slow  # 30 runs of the model after the fixture: about 10 minutes on the loaded machine
def test_free_totals_against_finite_differences(problem) -> None:
    """d KS (reference and maximum mass), d ratio / d (zone 0's ply thicknesses 0, 1, 3; zone 2's ply angles 0, 1,
    2) in reverse mode (the adjoint design modes, the PK roots' sensitivities, the roll's adjoint) against central
    differences (thicknesses: relative steps 1e-3, 2e-3; angles 0.5°, 1°, 2° with Richardson;
    tests/finite_differences.py), to 1e-5 of the block's largest entry plus twice the differences' error estimate."""
    p, _, _ = problem
    wrt = {"g.zone0.ply_thickness": (0, 1, 3), "g.zone2.ply_angle": (0, 1, 2)}
    analytic = p.compute_totals(of=[KS, KS_MAXIMUM, RATIO], wrt=list(wrt))
    for name, entries in wrt.items():
        base = p.get_val(name)
        for i in entries:
            steps = (0.5, 1.0, 2.0) if "angle" in name else tuple(h * abs(base.flat[i]) for h in (1e-3, 2e-3))
            reference, estimate = reference_derivative(p, name, i, [KS, KS_MAXIMUM, RATIO], steps)
            for output in (KS, KS_MAXIMUM, RATIO):
                scale = np.abs(analytic[output, name]).max()
                assert scale > 0, (output, name)
                error = abs(analytic[output, name][0, i] - reference[output][0])
                assert error <= 1e-5 * scale + 2 * estimate[output][0] + 1e-14, (output, name, i, error / scale)
    p.run_model()


def test_unknown_controls_setting_is_an_input_error(tmp_path) -> None:
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "studies"))
    from tailoring_setup import build_design_problem

    with pytest.raises(InputError, match="controls"):
        build_design_problem(tmp_path, controls=("fixed", "loose"))
