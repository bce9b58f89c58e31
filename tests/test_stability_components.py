"""FlutterComp and DivergenceComp: values against the core, partials against central differences, and the totals
of the chain ply thicknesses and angles → laminates → modes (Nelson) → Q_hh(k) → the constraints against finite
differences, fast on a two-zone plate and (slow) through TailoringGroup on the coarse G18."""

import numpy as np
import openmdao.api as om
import pytest
import scipy.linalg as la
from finite_differences import reference_derivative
from openmdao.utils.assert_utils import assert_check_partials
from test_flutter import A, section_q, section_structure, theodorsen
from test_modal_comp import cantilever_plate  # noqa: F401 (a fixture)

from aerotailor.aeroelastic.flutter import AeroelasticModel, pk
from aerotailor.components import DivergenceComp, FlutterComp, LaminateComp, ModalComp, OscillatoryGAFComp
from aerotailor.materials import Ply, Stacking
from aerotailor.structure.design_modes import ZonedModes

K = np.array([0.02, 0.1, 0.3, 0.6, 1.0])
SPEEDS = np.array([1.5, 2.0, 2.3, 2.5])  # U/(b ω_θ): through the section's flutter at 2.17
SECTION_K = np.array([0.001, 0.05, 0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0, 1.5])
# central differences at an absolute step of 1e-7 (the entries are 1e-3 to 10; at 1e-6 the truncation error of
# the entries at k = 0.001, whose derivatives are ~300 through Q^I/k, is 1e-5 of them): their rounding, g to
# 1e-16 over 2e-7, is ~2e-9, the absolute tolerance 1e-8 of derivatives of 0.1 to 300
STEP = 1e-7


def _section_modes(c_of_k=theodorsen, k=SECTION_K):
    """Theodorsen's typical section (test_flutter's, ρ = b = ω_θ = 1) in its mass-normalised in-vacuo modes:
    ω², Q_φ(k) = φᵀ Q(k) φ."""
    mass, stiffness = section_structure()
    omega2, phi = la.eigh(stiffness, mass)
    return omega2, np.array([phi.T @ section_q(kk, c_of_k=c_of_k) @ phi for kk in np.atleast_1d(k)])


def _assert_totals(totals: dict, rtol: float = 1e-5) -> None:
    """Every block of check_totals' analytic derivatives (forward or reverse) within ``rtol`` of its largest
    entry of the finite differences (the issue's 1e-5; entry by entry, the smallest entries sit at the
    differences' noise)."""
    for key, value in totals.items():
        exact, difference = value["J_fwd" if "J_fwd" in value else "J_rev"], value["J_fd"]
        scale = np.abs(difference).max()
        assert np.abs(exact - difference).max() <= rtol * scale, (key, np.abs(exact - difference).max() / scale)


def _problem(component, values) -> om.Problem:
    problem = om.Problem(reports=False)
    problem.model.add_subsystem("c", component, promotes=["*"])
    problem.setup()
    for name, value in values.items():
        problem.set_val(name, value)
    problem.run_model()
    return problem


def test_flutter_comp_equals_the_core_pk_and_its_partials() -> None:
    """The typical section through its flutter speed: FlutterComp's damping is PK's on the same modes, its KS
    within ln N/ρ of the largest g − g_req; partials against central differences."""
    omega2, q = _section_modes()
    comp = FlutterComp(n_modes=2, k=SECTION_K, c_ref=2.0, speeds=SPEEDS, density=1.0, modal_damping=0.02,
                       required_damping=0.01, ks_weight=50.0)
    problem = _problem(comp, {"omega2": omega2, "Qhh_real": q.real, "Qhh_imag": q.imag})
    model = AeroelasticModel(np.eye(2), np.diag(0.02 * np.sqrt(omega2)), np.diag(omega2), SECTION_K, q, 2.0)
    reference = pk(model, 1.0, SPEEDS, eps=1e-9)
    damping = problem.get_val("damping")
    for point in reference.points:
        if point.branch == 0:
            assert abs(damping[point.condition, point.mode] - point.damping) < 1e-7
    g = np.array([p.damping for p in reference.points]) - 0.01
    assert g.max() <= problem.get_val("ks")[0] <= g.max() + np.log(len(g)) / 50.0
    assert damping.max() > 0.0 > damping[0].max()  # flutter inside the range, stable at the first speed
    data = problem.check_partials(method="fd", form="central", step=STEP, out_stream=None)
    assert_check_partials(data, atol=1e-8, rtol=1e-6)


def test_divergence_comp_is_the_sections_closed_form_and_its_partials() -> None:
    """The typical section's divergence q_D = k_θ/(S e C_Lα) (Hodges & Pierce, ch. 3) = k_θ/(4π b² (a + ½)) = 4:
    the lift 2πα per unit q∞ on the chord 2b at the quarter chord, (a + ½) b ahead of the elastic axis. In
    modal coordinates with the steady Q (C(k) = 1 at k = 0), μ = 1/q_D; partials against central differences."""
    omega2, q = _section_modes(lambda k: 1.0, 0.0)
    _, stiffness = section_structure()
    q_d = stiffness[1, 1] / (4.0 * np.pi * (A + 0.5))
    assert abs(q_d - 4.0) < 1e-12
    problem = _problem(DivergenceComp(n_modes=2, required_pressure=3.0), {"omega2": omega2, "Qhh": q[0].real})
    assert abs(problem.get_val("inverse_pressure")[0] * q_d - 1.0) < 1e-12
    assert abs(problem.get_val("margin")[0] - (3.0 / q_d - 1.0)) < 1e-12
    data = problem.check_partials(method="fd", form="central", step=STEP, out_stream=None)
    assert_check_partials(data, atol=1e-10, rtol=1e-6)


@pytest.mark.parametrize("mode", ["fwd", "rev"])
def test_plate_chain_totals(cantilever_plate, t300_5208: Ply, mode: str) -> None:  # noqa: F811
    """Two zones of the cantilever plate, its first three modes at the four tip DOFs, W(k) of random coupling:
    the constraints' totals by ply thickness and angle (Nelson's mode derivatives, the GAF's matrix-free
    products, the roots') against central differences, in forward and in reverse mode."""
    structure, zones, tip, _ = cantilever_plate
    zoned = ZonedModes(structure, zones, 2, tip, n_modes=3)
    n_s = len(tip)
    rng = np.random.default_rng(11)  # the same W(k) in either mode
    work = 0.1 * ((0.05 * np.eye(n_s) + 0.02 * rng.normal(size=(n_s, n_s)))[None]
                   + 1j * K[:, None, None] * (-0.03 * np.eye(n_s) + 0.01 * rng.normal(size=(n_s, n_s)))[None])
    work = np.concatenate([work, work[:1].real.astype(complex)])
    prob = om.Problem(reports=False)
    model = prob.model
    model.add_subsystem("laminate", LaminateComp(stacking=Stacking([t300_5208] * 4), num_zones=2), promotes=["*"])
    model.add_subsystem("modes", ModalComp(zoned=zoned), promotes=["*"])
    model.add_subsystem("gaf", OscillatoryGAFComp(work=work, n_modes=3), promotes=["*"])
    model.add_subsystem("flutter", FlutterComp(n_modes=3, k=K, c_ref=0.25, speeds=np.array([10.0, 20.0, 30.0, 40.0]),
                                               density=1.225, modal_damping=0.02, ks_weight=100.0))
    model.add_subsystem("divergence", DivergenceComp(n_modes=3, required_pressure=500.0))
    for name in ("flutter", "divergence"):
        model.connect("omega2", f"{name}.omega2")
    model.connect("Qhh_real", "flutter.Qhh_real", src_indices=om.slicer[:len(K), :, :])
    model.connect("Qhh_imag", "flutter.Qhh_imag", src_indices=om.slicer[:len(K), :, :])
    model.connect("Qhh_real", "divergence.Qhh", src_indices=om.slicer[len(K), :, :])
    prob.setup(mode=mode)
    prob.set_val("ply_thickness", [[0.25, 0.25, 0.25, 0.25], [0.2, 0.3, 0.2, 0.25]], units="mm")
    prob.set_val("ply_angle", [[5, 50, -40, 85], [10, 40, -50, 80]], units="deg")
    prob.run_model()
    damping = prob.get_val("flutter.damping")
    assert damping[0].max() < 0.0 < damping[-1].max() and prob.get_val("flutter.ks")[0] > 0.0  # flutter inside
    assert 0.0 < prob.get_val("divergence.margin")[0] < 0.1  # q_D a little below q_req: both constraints active
    # the angles move the modes so little that steps of 1e-4 of them drown in the eigen solve's rounding
    # (test_modal_comp): 0.05° (its central difference agrees with the Richardson extrapolation of 0.1°, 0.2°
    # to 1e-6)
    for wrt, step, calc in (("ply_thickness", 1e-3, "rel_avg"), ("ply_angle", 0.05, "abs")):
        _assert_totals(prob.check_totals(of=["flutter.ks", "flutter.damping", "divergence.margin"], wrt=[wrt],
                                         method="fd", form="central", step=step, step_calc=calc, out_stream=None))


@pytest.mark.slow
def test_tailoring_group_totals(tmp_path) -> None:
    """TailoringGroup(stability=...) on the coarse G18, 6 symmetric elastic modes, 4 k, 4 speeds: the same
    constraints with the direct and the modal trim (one ModalComp either way); compute_totals of flutter.ks
    and divergence.margin by every ply thickness and angle of the three zones against central differences of
    the whole model, as test_tailoring (thicknesses: D(h) at h = 1e-3 relative, estimate |D(h) − D(2h)|;
    angles: the Richardson extrapolation (4 D(1°) − D(2°))/3, estimate its distance from that of 0.5° and
    1°), to 1e-5 plus twice the estimate: of the block's largest entry for flutter.ks; of the largest entry of
    the whole gradient for divergence.margin, whose angle derivatives are 1e-4 of its thickness derivatives
    and sums of cancelling terms (zone 2's second angle: the Q_hh derivatives, analytic against differences
    to 4e-6 of their largest, give dμ to 6e-5 of its block). The differences run on the same model with the
    eigen solver's residual at 1e-14 instead of the tailoring's 1e-10: at 1e-10 the mode shapes carry noise of
    ~1e-10 that the step of 2e-7 m turns into 2e-4 in d margin / d t (zone 1's first ply: differences
    4.83696 at h = 1e-3, 4.83715 at 1e-2, 4.84023 at 1e-4 against the analytic 4.83719, while their estimate
    |D(h) − D(2h)| happened to be 3e-5); at 1e-13 flutter.ks still moves by up to 1e-10 from design to design
    (zone 1's second ply: D(1e-3) off by 3.7e-5 of the block), at 1e-14 by a hundred times less (D(1e-3) off
    by 3e-7; validation §9); the analytic value itself moves by 4e-8. The reverse mode's totals (the adjoint
    mode derivatives) equal the forward ones to 1e-10."""
    from copy import copy
    from dataclasses import replace

    from aerotailor.aeroelastic.flight import FlightCondition
    from aerotailor.components.tailoring_group import TailoringGroup
    from aerotailor.glider.tailoring import build_stability_terms, build_tailoring_data

    data = build_tailoring_data(None, "coarse", tmp_path, [FlightCondition.from_kmh(150.0, 1.0)], n_modes=6)
    terms = build_stability_terms(data, speeds_kmh=[150.0, 250.0, 350.0, 450.0], ks=(0.02, 0.1, 0.3, 0.7))
    outputs = ("g.flutter.ks", "g.divergence.margin")
    values = {}
    for method in ("modal", "direct"):
        problem = om.Problem(reports=False)
        problem.model.add_subsystem("g", TailoringGroup(data=data, method=method, stability=terms))
        problem.setup()
        problem.run_model()
        values[method] = [problem.get_val(o)[0] for o in outputs]
    np.testing.assert_allclose(values["direct"], values["modal"], rtol=1e-12)
    wrt = [f"g.zone{z}.{name}" for z in range(len(data.stackings)) for name in ("ply_thickness", "ply_angle")]
    analytic = problem.compute_totals(of=list(outputs), wrt=wrt)
    gradient_scale = max(np.abs(analytic["g.divergence.margin", name]).max() for name in wrt)
    reverse = om.Problem(reports=False)  # the adjoint mode derivatives (ModalComp, OscillatoryGAFComp) agree
    reverse.model.add_subsystem("g", TailoringGroup(data=data, method="direct", stability=terms))
    reverse.setup(mode="rev")
    reverse.run_model()
    adjoint = reverse.compute_totals(of=list(outputs), wrt=wrt)
    for key, value in analytic.items():
        assert np.abs(adjoint[key] - value).max() <= 1e-10 * np.abs(value).max(), key
    exact = replace(data, zoned=copy(data.zoned))
    exact.zoned.tolerance = 1e-14
    problem = om.Problem(reports=False)
    problem.model.add_subsystem("g", TailoringGroup(data=exact, method="direct", stability=terms))
    problem.setup()
    problem.run_model()
    for name in wrt:
        base = problem.get_val(name).copy()
        for i in range(base.size):
            steps = (0.5, 1.0, 2.0) if "angle" in name else (1e-3 * base.flat[i], 2e-3 * base.flat[i])
            reference, estimate = reference_derivative(problem, name, i, outputs, steps)
            for o in outputs:
                scale = np.abs(analytic[o, name]).max() if o == "g.flutter.ks" else gradient_scale
                error = abs(analytic[o, name][0, i] - reference[o][0])
                assert error <= 1e-5 * scale + 2 * estimate[o][0] + 1e-14, (o, name, i, error / scale)
    problem.run_model()


def test_bad_stability_terms_are_input_errors() -> None:
    from types import SimpleNamespace

    from aerotailor.errors import InputError
    from aerotailor.glider.tailoring import build_stability_terms

    data = SimpleNamespace(glider=SimpleNamespace(config=SimpleNamespace(envelope=SimpleNamespace(vd_kmh=311.0))))
    with pytest.raises(InputError, match=r"speeds \[-10.0\] km/h"):
        build_stability_terms(data, speeds_kmh=[-10.0])
    with pytest.raises(InputError, match=r"k \[0.0, 0.1\]"):
        build_stability_terms(data, speeds_kmh=[100.0], ks=(0.0, 0.1))
