"""The trim on the whole structure (DirectTrim, DirectTrimComp) against the modal trim with every mode of a
small free-free composite plate, its design derivatives, and on the G18 against many modes."""

import numpy as np
import openmdao.api as om
import pytest
import scipy.linalg as la
from fe_models import new_deck, plate_grid, plate_quads, write
from openmdao.utils.assert_utils import assert_check_partials

from aerotailor.aeroelastic.direct_trim import DirectTrim, FlightTerms
from aerotailor.aeroelastic.flight import FlightCondition
from aerotailor.aeroelastic.trim import ModalAero, TrimError, trim_system
from aerotailor.components.direct_trim_comp import DirectTrimComp
from aerotailor.materials import Laminate, Ply
from aerotailor.nastran.laminate_cards import add_laminate_cards
from aerotailor.nastran.structure_reader import read_structure
from aerotailor.structure.design_modes import ZonedModes
from aerotailor.structure.load_ritz import mean_axis_matrix


@pytest.fixture
def plate(tmp_path, t300_5208: Ply):
    """A free-free 0.6 x 0.5 m plate symmetric about y = 0 (two chordwise design zones, mirror-symmetric),
    the z displacement of every grid as output DOFs (the first 20 as "spline" DOFs), two flight points of
    made-up but trimmable aerodynamic terms on 14 "boxes" (fewer than the spline DOFs, as on the G18), scaled
    so that q∞ F W is about 0.3 (far from divergence)."""
    deck = new_deck()
    laminate = Laminate(t300_5208, [0.25e-3] * 4, [10, 50, -40, 80])  # unbalanced: every A, B, D entry nonzero
    add_laminate_cards(deck, laminate, pid=1, first_mid=1)
    ids = plate_grid(deck, 6, 4, 0.6, 0.5, mapping=lambda x, y: (x, y - 0.25, 0.0))
    plate_quads(deck, ids, 1)
    structure = read_structure(write(deck, tmp_path / "plate.bdf"), shell="mitc4")
    centres = structure.points.xyz[structure.shells.nodes].mean(axis=1)
    zones = (centres[:, 0] > 0.3).astype(int)
    outputs = structure.points.dof(ids.ravel(), [3] * ids.size)
    zoned = ZonedModes(structure, zones, 2, outputs, n_modes=4, n_skip=3, symmetric=True)
    n_a, n_b, n_points = 20, 14, 2
    design = {"A": np.array([laminate.A] * 2), "B": np.array([laminate.B] * 2), "D": np.array([laminate.D] * 2),
              "H": np.array([laminate.transverse_shear] * 2), "mass": np.full(2, laminate.mass_per_area)}
    rng = np.random.default_rng(11)  # the same terms for every test, whatever their order
    basis = rng.normal(size=(n_points, n_b, n_b))
    # A⁻¹ symmetric positive definite and G_A = D_s: W = D_sᵀ A⁻¹ D_s symmetric, its divergence eigenvalues real
    influence = basis @ np.swapaxes(basis, 1, 2)
    normalwash = rng.normal(size=(n_b, n_a))
    terms = FlightTerms(influence, rng.normal(size=(n_points, n_b, 4)), rng.normal(size=(n_points, n_b, 3)),
                        np.array([[6.0, 2.0, 0.6, 0.3]] * n_points), np.array([[-1.0, -3.0, -2.0, 0.1]] * n_points),
                        normalwash, normalwash.copy(),
                        [FlightCondition(30.0, 1.0, 1.2), FlightCondition(60.0, 3.0, 1.2)], 0.2)
    direct = DirectTrim(zoned, structure.points, n_a, terms, "plate.bdf")
    mass = 0.3
    terms.influence *= 0.3 / _divergence_eigenvalues(direct, design, mass)[0]
    # the elastic lift of a unit α (r_Lᵀ q F g_α) about a tenth of the rigid one, so that the made-up terms
    # keep their elevator authority
    f_aa = _flexibility(direct, design, mass)
    q = 0.5 * 1.2 * 60.0**2
    forces = terms.forces[1]
    scale = np.sqrt(0.1 * 6.0 / (q * np.linalg.norm(f_aa, 2) * np.linalg.norm(forces[:, 4])
                                 * np.linalg.norm(forces[:, 0])))
    terms.pressures *= scale
    terms.balances *= scale
    return direct, design, mass


def _flexibility(direct: DirectTrim, design: dict, mass: float) -> np.ndarray:
    """F_aa = S_a G S_aᵀ of the design (the trims themselves do not enter)."""
    zoned = direct.zoned
    k, m = zoned.matrices(zoned.parameters(design["A"], design["B"], design["D"], design["H"]), design["mass"])
    bordered = mean_axis_matrix(k, m, direct.rigid).toarray()
    rows = zoned.output_rows[:direct.n_a].toarray()
    rhs = np.vstack([rows.T, np.zeros((direct.rigid.shape[1], direct.n_a))])
    return rows @ np.linalg.solve(bordered, rhs)[:k.shape[0]]


def _divergence_eigenvalues(direct: DirectTrim, design: dict, mass: float) -> np.ndarray:
    """Eigenvalues of q∞ F_aa W at the faster point, descending (real: F symmetric positive definite, W = D_sᵀ A⁻¹
    D_s symmetric positive semi-definite)."""
    f_aa = _flexibility(direct, design, mass)
    q = direct.terms.flights[1].dynamic_pressure
    return np.sort(np.linalg.eigvals(q * f_aa @ direct.terms.work[1]).real)[::-1]


def _modal_reference(direct: DirectTrim, design: dict, mass: float, x_cg: float):
    """The modal trim of aerotailor.aeroelastic.trim with every elastic mode (dense eigen solution)."""
    zoned, terms, n_a = direct.zoned, direct.terms, direct.n_a
    k, m = zoned.matrices(zoned.parameters(design["A"], design["B"], design["D"], design["H"]), design["mass"])
    k, m = k.toarray(), m.toarray()
    sigma = -1.0
    theta, vectors = la.eigh(m, k - sigma * m)  # M x = θ (K − σM) x: massless DOFs have θ = 0
    keep = theta > 1e-12 * theta.max()
    values = sigma + 1.0 / theta[keep]
    vectors = vectors[:, keep] / np.sqrt(np.einsum("ij,ij->j", vectors[:, keep], m @ vectors[:, keep]))
    order = np.argsort(values)[3:]  # the three rigid-body modes of the symmetric half left out
    shapes = zoned.output_rows @ vectors[:, order]
    results = []
    for p in range(len(terms.flights)):
        phi = shapes[:n_a]
        columns = phi.T @ terms.forces[p]
        aero = ModalAero(phi.T @ terms.work[p] @ phi, columns[:, :4], columns[:, 4], terms.lift_r[p],
                         columns[:, 5] + x_cg * columns[:, 4], terms.moment_r[p] + x_cg * terms.lift_r[p])
        # trim_system's matrix solved without trim()'s condition limit: with every mode Ω spans 10 decades
        flight = terms.flights[p]
        matrix, rhs = trim_system(values[order], aero, mass, flight.speed, flight.density, flight.n_z, terms.chord)
        solution = np.linalg.solve(matrix, rhs)
        results.append((solution[-2], solution[-1], shapes @ solution[:-2]))
    return results


def test_direct_trim_equals_the_modal_trim_with_every_mode(plate) -> None:
    """G = Σ φφᵀ/ω² over all elastic modes: the bordered (inertia relief) solve and the complete modal basis
    give the same α, elevator and displacements to 1e-9."""
    direct, design, mass = plate
    solution = direct.solve(*design.values(), mass, 0.31)
    for p, (alpha, elevator, displacements) in enumerate(_modal_reference(direct, design, mass, 0.31)):
        assert solution.alpha[p] == pytest.approx(alpha, rel=1e-9)
        assert solution.elevator[p] == pytest.approx(elevator, rel=1e-9)
        np.testing.assert_allclose(solution.displacements[p], displacements, rtol=0,
                                   atol=1e-9 * np.abs(displacements).max())


def test_flexibility_columns(plate) -> None:
    """DirectTrim.flexibility solves the structure for the output DOFs asked for alone: columns of S_o G S_oᵀ,
    the spline DOFs' rows those of the dense bordered solve."""
    direct, design, mass = plate
    solution = direct.solve(*design.values(), mass, 0.31)
    columns = direct.flexibility(solution, [3, 0, 17])
    assert columns.shape == (direct.output_rows.shape[0], 3)
    reference = _flexibility(direct, design, mass)[:, [3, 0, 17]]
    np.testing.assert_allclose(columns[:direct.n_a], reference, rtol=0, atol=1e-10 * np.abs(reference).max())


def _component_problem(direct, design: dict, mass: float):
    """DirectTrimComp of the plate at its design, mass and x_cg = 0.31 m, run."""
    problem = om.Problem(reports=False)
    problem.model.add_subsystem("trim", DirectTrimComp(direct=direct), promotes=["*"])
    problem.setup()
    for name, key in (("A", "A"), ("B", "B"), ("D", "D"), ("transverse_shear", "H"), ("mass_per_area", "mass")):
        problem.set_val(name, design[key])
    problem.set_val("mass", mass)
    problem.set_val("x_cg", 0.31)
    problem.run_model()
    return problem


def test_direct_trim_comp_partials(plate) -> None:
    """Every partial (each A, B, D, H entry and mass per area of both zones, mass, x_cg) against central
    differences: the derivatives of the flexibility through the bordered system and the trim's own solve."""
    direct, design, mass = plate
    problem = _component_problem(direct, design, mass)
    data = problem.check_partials(method="fd", form="central", step=1e-4, step_calc="rel_avg", out_stream=None)
    assert_check_partials(data, atol=1e-8, rtol=1e-5)


def test_beyond_divergence_is_an_error(plate) -> None:
    """Past the first divergence (the largest eigenvalue of q∞ F W beyond 1, the next below) the trim is an
    error naming the speed, not a number."""
    direct, design, mass = plate
    values = _divergence_eigenvalues(direct, design, mass)
    assert values[1] < values[0] / 1.1
    direct.terms.influence *= 1.1 / values[0]
    with pytest.raises(TrimError, match=r"216\.0 km/h.*beyond divergence"):
        direct.solve(*design.values(), mass, 0.31)


def test_speed_reaches_the_trim(plate) -> None:
    """The component's speed, density and n_z inputs are the trim's: changing them gives the core solve at
    the changed flight conditions (the aerodynamic terms at the built Mach numbers), and differs from the
    built points' solution; their partials are in test_direct_trim_comp_partials."""
    direct, design, mass = plate
    problem = _component_problem(direct, design, mass)
    built = problem.get_val("alpha").copy()
    problem.set_val("speed", [35.0, 60.0])
    problem.set_val("density", [1.2, 1.0])
    problem.set_val("nz", [1.0, 2.5])
    problem.run_model()
    changed = direct.solve(*design.values(), mass, 0.31,
                           flights=[FlightCondition(35.0, 1.0, 1.2), FlightCondition(60.0, 2.5, 1.0)])
    np.testing.assert_allclose(problem.get_val("alpha"), changed.alpha, rtol=1e-12)
    np.testing.assert_allclose(problem.get_val("displacements"), changed.displacements, rtol=1e-12, atol=1e-15)
    assert np.all(np.abs(problem.get_val("alpha") - built) > 1e-3 * np.abs(built))


def test_bar_zone_derivatives(plate) -> None:
    """A third zone linear in one stiffness and one mass number, as a spar cap's (ZonedModes.append_zone; its bases
    zone 1's A11 stiffness and its mass per area, its nominal values a third of zone 1's): the trim's derivatives
    by its 20 other stiffness parameters, which the derivatives do not solve for, are exactly zero; its two
    moving parameters change the trim, and DirectTrimComp's partials by every zone's inputs (the bar zone's
    A11 and mass among them) match central differences."""
    direct, design, mass = plate
    zoned = direct.zoned
    reference = direct.solve(*design.values(), mass, 0.31)
    nominal, nominal_mass = design["A"][1, 0, 0] / 3.0, design["mass"][1] / 3.0
    zoned.append_zone(zoned.linear_basis[1][0], zoned.m_basis[1], nominal, nominal_mass)
    bar = {key: np.concatenate([value, np.zeros((1, *value.shape[1:]))]) for key, value in design.items()}
    bar["A"][2, 0, 0], bar["mass"][2] = nominal, nominal_mass
    solution = direct.solve(*bar.values(), mass, 0.31)
    assert solution.alpha == pytest.approx(reference.alpha, rel=1e-9)  # the zone at its nominal values
    derivatives = direct.derivatives(solution, mass, 0.31)["design"]  # (zones, points, 2 + n_o, 22)
    assert np.all(derivatives[2, :, :, 1:21] == 0.0)
    for parameter in (0, 21):
        assert np.abs(derivatives[2, :, :, parameter]).max() > 1e-3 * np.abs(derivatives[1, :, :, parameter]).max()
    problem = _component_problem(direct, bar, mass)
    data = problem.check_partials(method="fd", form="central", step=1e-4, step_calc="rel_avg", out_stream=None)
    assert_check_partials(data, atol=1e-8, rtol=1e-5)
