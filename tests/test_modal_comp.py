"""ModalComp and the zoned design modes: values against the FE solver, partials against finite differences."""

import numpy as np
import openmdao.api as om
import pytest
from fe_models import new_deck, plate_grid, plate_quads, plate_trias, write
from openmdao.utils.assert_utils import assert_check_partials, assert_check_totals

from aerotailor import InputError
from aerotailor.components import LaminateComp, ModalComp
from aerotailor.materials import Laminate, Ply, Stacking
from aerotailor.nastran.laminate_cards import add_laminate_cards
from aerotailor.nastran.structure_reader import read_structure
from aerotailor.structure.design_modes import ZonedModes
from aerotailor.structure.modes import normal_modes


@pytest.fixture
def cantilever_plate(tmp_path, t300_5208: Ply):
    """A 0.6 x 0.25 m composite cantilever plate, two spanwise zones (root, tip)."""
    model = new_deck()
    lam = Laminate(t300_5208, [0.25e-3] * 4, [0, 45, -45, 90])
    add_laminate_cards(model, lam, pid=1, first_mid=1)
    ids = plate_grid(model, 6, 3, 0.6, 0.25)
    plate_quads(model, ids, 1)
    model.add_spc1(1, "123456", [int(i) for i in ids[:, 0]])
    structure = read_structure(write(model, tmp_path / "plate.bdf", spc_id=1), shell="mitc4")
    centres = structure.points.xyz[structure.shells.nodes].mean(axis=1)
    zones = (centres[:, 0] > 0.3).astype(int)
    tip = structure.points.dof(ids[:, -1], [3] * ids.shape[0])
    return structure, zones, tip, lam


def test_zoned_modes_reproduce_the_solver(cantilever_plate) -> None:
    structure, zones, tip, lam = cantilever_plate
    zoned = ZonedModes(structure, zones, 2, tip, n_modes=4)
    a = np.broadcast_to(lam.A, (2, 3, 3))
    result = zoned.solve(a, np.broadcast_to(lam.B, (2, 3, 3)), np.broadcast_to(lam.D, (2, 3, 3)),
                         np.broadcast_to(lam.transverse_shear, (2, 2, 2)), np.full(2, lam.mass_per_area),
                         derivatives=False)
    # the design zones' shells are the solver's: the incompatible membrane modes condensed
    reference = normal_modes(structure, 4)
    np.testing.assert_allclose(result.omega2, reference.eigenvalues, rtol=1e-6)
    np.testing.assert_allclose(np.abs(result.shapes), np.abs(reference.shapes[tip]), rtol=1e-5, atol=1e-9)


def test_triangles_in_design_zones_are_named(tmp_path, t300_5208: Ply) -> None:
    """The cantilever plate meshed in CTRIA3: the design model refuses them, naming the elements."""
    model = new_deck()
    add_laminate_cards(model, Laminate(t300_5208, [0.25e-3] * 4, [0, 45, -45, 90]), pid=1, first_mid=1)
    ids = plate_grid(model, 6, 3, 0.6, 0.25)
    plate_trias(model, ids, 1)
    model.add_spc1(1, "123456", [int(i) for i in ids[:, 0]])
    structure = read_structure(write(model, tmp_path / "trias.bdf", spc_id=1), shell="mitc4")
    zones = np.zeros(len(structure.shells.ids), dtype=int)
    with pytest.raises(InputError, match=r"CTRIA3 1, 2, 3, 4, 5 \(36 in all\) lie in design zones"):
        ZonedModes(structure, zones, 1, structure.points.dof(ids[:, -1], [3] * ids.shape[0]), n_modes=3)


def test_modal_comp_partials(cantilever_plate, t300_5208: Ply) -> None:
    structure, zones, tip, lam = cantilever_plate
    zoned = ZonedModes(structure, zones, 2, tip, n_modes=3)
    prob = om.Problem()
    stacking = Stacking([t300_5208] * 4)
    prob.model.add_subsystem("laminate", LaminateComp(stacking=stacking, num_zones=2), promotes=["*"])
    prob.model.add_subsystem("modes", ModalComp(zoned=zoned), promotes=["*"])
    prob.setup()
    prob.set_val("ply_thickness", [[0.25, 0.25, 0.25, 0.25], [0.2, 0.3, 0.2, 0.25]], units="mm")
    # unbalanced stacks: no zero entry in A, B, D, H, so that relative finite-difference steps are defined
    prob.set_val("ply_angle", [[5, 50, -40, 85], [10, 40, -50, 80]], units="deg")
    prob.run_model()
    assert np.all(np.diff(prob.get_val("omega2")) > 0)
    data = prob.check_partials(includes=["modes"], method="fd", form="central", step=3e-4,
                               step_calc="rel_avg", out_stream=None)
    # finite differences of eigen solutions carry ~1e-9 relative noise in ω², which a relative step on the
    # small entries (D16, B12, ...) turns into ~1e-3; the exactness is shown by Richardson differences below
    assert_check_partials(data, atol=1e-6, rtol=2e-3)
    totals = prob.check_totals(of=["omega2", "mode_shapes"], wrt=["ply_thickness", "ply_angle"], method="fd",
                               form="central", step=1e-3, step_calc="rel_avg", out_stream=None)
    assert_check_totals(totals, atol=1e-6, rtol=2e-3)


def test_design_derivatives_against_richardson_differences(cantilever_plate) -> None:
    structure, zones, tip, lam = cantilever_plate
    zoned = ZonedModes(structure, zones, 2, tip, n_modes=3)
    inputs = {"A": np.array([lam.A] * 2), "B": np.array([lam.B] * 2), "D": np.array([lam.D] * 2),
              "H": np.array([lam.transverse_shear] * 2), "mass": np.full(2, lam.mass_per_area)}
    result = zoned.solve(inputs["A"], inputs["B"], inputs["D"], inputs["H"], inputs["mass"])

    def omega2(name, index, delta):
        perturbed = {k: v.copy() for k, v in inputs.items()}
        perturbed[name][index] += delta
        r = zoned.solve(perturbed["A"], perturbed["B"], perturbed["D"], perturbed["H"], perturbed["mass"], False)
        return np.r_[r.omega2, r.shapes.ravel()]

    # (H is left to check_partials: on this thin plate its sensitivities are 1e-8 of the others, below the
    # resolution of differences of eigen solutions)
    for name, index in (("D", (1, 0, 0)), ("D", (0, 1, 1)), ("A", (0, 0, 1)), ("B", (0, 0, 0)), ("mass", (0,))):
        h = 1e-2 * abs(inputs[name][index])
        central = [(omega2(name, index, s) - omega2(name, index, -s)) / (2 * s) for s in (h, h / 2)]
        richardson = (4 * central[1] - central[0]) / 3  # error O(h^4)
        block = {"mass": "mass"}.get(name, name)
        analytic = np.r_[result.derivatives[f"domega2_d{block}"][(slice(None), *index)],
                         result.derivatives[f"dshapes_d{block}"][(slice(None), slice(None), *index)].ravel()]
        scale = np.abs(analytic).max()
        assert np.abs(analytic - richardson).max() <= 1e-5 * scale, (name, index)


def test_free_free_design_derivatives_skip_the_rigid_modes(tmp_path, t300_5208: Ply) -> None:
    """A free-free plate: the six rigid-body modes (ω² = 0 for every design) are skipped with n_skip = 6;
    the elastic modes' exact derivatives (Nelson's method with K − λM singular only along φ) agree with
    Richardson differences to 1e-5."""
    model = new_deck()
    lam = Laminate(t300_5208, [0.25e-3] * 4, [0, 45, -45, 90])
    add_laminate_cards(model, lam, pid=1, first_mid=1)
    ids = plate_grid(model, 6, 3, 0.6, 0.25)
    plate_quads(model, ids, 1)
    structure = read_structure(write(model, tmp_path / "free.bdf"), shell="mitc4")
    centres = structure.points.xyz[structure.shells.nodes].mean(axis=1)
    zones = (centres[:, 0] > 0.3).astype(int)
    tip = structure.points.dof(ids[:, -1], [3] * ids.shape[0])
    zoned = ZonedModes(structure, zones, 2, tip, n_modes=3, n_skip=6)
    inputs = {"A": np.array([lam.A] * 2), "B": np.array([lam.B] * 2), "D": np.array([lam.D] * 2),
              "H": np.array([lam.transverse_shear] * 2), "mass": np.full(2, lam.mass_per_area)}
    result = zoned.solve(inputs["A"], inputs["B"], inputs["D"], inputs["H"], inputs["mass"])
    reference = normal_modes(structure, 9)
    assert reference.n_zero == 6
    np.testing.assert_allclose(result.omega2, reference.eigenvalues[6:], rtol=1e-6)
    for name, index in (("D", (1, 0, 0)), ("A", (0, 2, 2)), ("mass", (1,))):
        h = 1e-2 * abs(inputs[name][index])

        def omega2(delta, name=name, index=index):
            perturbed = {k: v.copy() for k, v in inputs.items()}
            perturbed[name][index] += delta
            return zoned.solve(perturbed["A"], perturbed["B"], perturbed["D"], perturbed["H"], perturbed["mass"],
                               False).omega2

        central = [(omega2(s) - omega2(-s)) / (2 * s) for s in (h, h / 2)]
        richardson = (4 * central[1] - central[0]) / 3
        analytic = result.derivatives[f"domega2_d{name}"][(slice(None), *index)]
        assert np.abs(analytic - richardson).max() <= 1e-5 * np.abs(analytic).max(), (name, index)


def test_superlu_fallback_gives_the_same_derivatives(cantilever_plate, monkeypatch) -> None:
    """Without PARDISO (no MKL on the platform) Nelson's systems go to SuperLU: the same derivatives."""
    from aerotailor.structure import design_modes, eigensolver

    if not eigensolver.USE_PARDISO:
        pytest.skip("PARDISO is not installed: every run is the fallback")
    structure, zones, tip, lam = cantilever_plate
    inputs = (np.broadcast_to(lam.A, (2, 3, 3)), np.broadcast_to(lam.B, (2, 3, 3)), np.broadcast_to(lam.D, (2, 3, 3)),
              np.broadcast_to(lam.transverse_shear, (2, 2, 2)), np.full(2, lam.mass_per_area))
    pardiso = ZonedModes(structure, zones, 2, tip, n_modes=3).solve(*inputs).derivatives
    monkeypatch.setattr(eigensolver, "USE_PARDISO", False)
    zoned = design_modes.ZonedModes(structure, zones, 2, tip, n_modes=3)
    superlu = zoned.solve(*inputs).derivatives
    assert zoned._pencil._solver is None
    for name, value in pardiso.items():
        np.testing.assert_allclose(superlu[name], value, rtol=1e-7, atol=1e-9 * np.abs(value).max(), err_msg=name)


def test_adjoint_with_and_without_kept_factors_is_nelsons_transpose(cantilever_plate) -> None:
    """The reverse product λ̄ᵀ dλ + Σ φ̄ᵀ dφ by every zone entry, on factors kept per mode and on one pencil
    factored per mode for the seed alone, equals the seeds contracted with Nelson's Jacobian (whose entries
    the Richardson test above checks) to 1e-10 of its largest entry; two seeds in turn on the kept factors."""
    structure, zones, tip, lam = cantilever_plate
    zoned = ZonedModes(structure, zones, 2, tip, n_modes=3)
    inputs = (np.array([lam.A, 1.1 * lam.A]), np.array([lam.B] * 2), np.array([lam.D, 0.9 * lam.D]),
              np.array([lam.transverse_shear] * 2), np.array([lam.mass_per_area, 1.2 * lam.mass_per_area]))
    modes = zoned.solve(*inputs, derivatives=False)
    nelson = zoned.differentiate(zoned.solve(*inputs, derivatives=False)).derivatives
    rng = np.random.default_rng(5)
    for _ in range(2):
        omega2_bar, shapes_bar = rng.normal(size=3), rng.normal(size=(len(tip), 3))
        kept = zoned.adjoint(modes, omega2_bar, shapes_bar)
        single = zoned.adjoint(modes, omega2_bar, shapes_bar, keep=False)
        for block in ("A", "B", "D", "H", "mass"):
            reference = (np.tensordot(omega2_bar, nelson[f"domega2_d{block}"], axes=1)
                         + np.tensordot(shapes_bar, nelson[f"dshapes_d{block}"], axes=2))
            scale = np.abs(reference).max()
            assert scale > 0, block
            for value in (kept[block], single[block]):
                assert np.abs(value - reference).max() <= 1e-10 * scale, block
