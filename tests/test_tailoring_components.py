"""Partials of the tailoring model's small components against complex step, on random data of the
right shapes (the assembled model's totals are checked against finite differences in test_tailoring.py)."""

import numpy as np
import openmdao.api as om
from openmdao.utils.assert_utils import assert_check_partials

from aerotailor.components.deflection_comp import DeflectionComp
from aerotailor.components.deformation_comp import DeformationComp
from aerotailor.components.mass_comp import MassComp
from aerotailor.components.modal_aero_comp import ModalAeroComp
from aerotailor.components.root_bending_comp import RootBendingComp
from aerotailor.components.zone_stack_comp import ZoneStackComp

RNG = np.random.default_rng(7)
N_POINTS, N_MODES, N_SPLINE, N_ZONES = 2, 3, 5, 2


def _check(component: om.ExplicitComponent, values: dict) -> None:
    problem = om.Problem(reports=False)
    problem.model.add_subsystem("c", component, promotes=["*"])
    problem.setup(force_alloc_complex=True)
    for name, value in values.items():
        problem.set_val(name, value)
    problem.run_model()
    assert_check_partials(problem.check_partials(method="cs", out_stream=None), atol=1e-10, rtol=1e-10)


def test_modal_aero_comp_partials() -> None:
    comp = ModalAeroComp(work=RNG.normal(size=(N_POINTS, N_SPLINE, N_SPLINE)),
                         forces=RNG.normal(size=(N_POINTS, N_SPLINE, 7)), n_rows=N_SPLINE + 2, n_modes=N_MODES)
    _check(comp, {"mode_shapes": RNG.normal(size=(N_SPLINE + 2, N_MODES))})


def test_deformation_comp_partials() -> None:
    """Tip deflection, twist at 86 %, tail boom and the twist at two stations."""
    comp = DeformationComp(matrix=RNG.normal(size=(5, 4)), first_row=N_SPLINE, n_points=N_POINTS, n_modes=N_MODES)
    _check(comp, {"mode_shapes": RNG.normal(size=(N_SPLINE + 4, N_MODES)), "eta": RNG.normal(size=(N_POINTS, N_MODES))})


def test_deflection_comp_partials_and_values() -> None:
    """The whole-structure trim's deformation outputs: C times the output grids' displacements."""
    matrix = RNG.normal(size=(5, 4))
    comp = DeflectionComp(matrix=matrix, first_row=N_SPLINE, n_points=N_POINTS)
    displacements = RNG.normal(size=(N_POINTS, N_SPLINE + 4))
    _check(comp, {"displacements": displacements})
    problem = om.Problem(reports=False)
    problem.model.add_subsystem("c", DeflectionComp(matrix=matrix, first_row=N_SPLINE, n_points=N_POINTS),
                                promotes=["*"])
    problem.setup()
    problem.set_val("displacements", displacements)
    problem.run_model()
    expected = displacements[:, N_SPLINE:] @ matrix.T
    np.testing.assert_allclose(problem.get_val("tip_deflection"), expected[:, 0], rtol=1e-14)
    np.testing.assert_allclose(problem.get_val("twist"), expected[:, 3:], rtol=1e-14)


def test_mass_comp_partials() -> None:
    comp = MassComp(mass0=525.0, moment0=525.0 * 0.29, area=np.array([3.0, 2.0]), x=np.array([0.2, 0.4]),
                    mass_per_area0=np.array([1.1, 0.9]))
    _check(comp, {"mass_per_area": np.array([1.3, 0.7])})


def test_zone_stack_comp_partials() -> None:
    values = {f"{name}_{z}": RNG.normal(size=(1, *shape)) for z in range(N_ZONES)
              for name, shape in (("A", (3, 3)), ("B", (3, 3)), ("D", (3, 3)), ("transverse_shear", (2, 2)),
                                  ("mass_per_area", ()))}
    _check(ZoneStackComp(n_zones=N_ZONES), values)


def test_root_bending_comp_partials() -> None:
    comp = RootBendingComp(n_points=N_POINTS, n_modes=N_MODES, bending_r=RNG.normal(size=(N_POINTS, 4)),
                           reference_chord=0.66, mass_moment0=180.0, zone_moment=np.array([4.0, 9.0]),
                           mass_per_area0=np.array([1.1, 0.9]))
    _check(comp, {"eta": RNG.normal(size=(N_POINTS, N_MODES)), "bending_e": RNG.normal(size=(N_POINTS, N_MODES)),
                  "alpha": [0.02, 0.05], "elevator": [-0.01, 0.03], "mass_per_area": [1.2, 0.8],
                  "speed": [41.7, 77.8], "density": [1.225, 1.1], "nz": [1.0, 4.0]})


def test_root_bending_of_a_rigid_point_by_hand() -> None:
    """With η = 0 the moment is q (B_r · [α, q̂, δ, 1]) − n_z g S_m; at n_z = 1, q̂ = 0."""
    comp = RootBendingComp(n_points=1, n_modes=1, bending_r=np.array([[2.0, 5.0, 0.5, 0.1]]), reference_chord=0.66,
                           mass_moment0=100.0, zone_moment=np.array([3.0]), mass_per_area0=np.array([1.0]))
    problem = om.Problem(reports=False)
    problem.model.add_subsystem("c", comp, promotes=["*"])
    problem.setup()
    for name, value in {"alpha": 0.1, "elevator": 0.2, "mass_per_area": 1.5, "speed": 40.0, "density": 1.2,
                        "nz": 1.0, "eta": 0.0}.items():
        problem.set_val(name, value)
    problem.run_model()
    q = 0.5 * 1.2 * 40.0**2
    expected = q * (2.0 * 0.1 + 0.5 * 0.2 + 0.1) - 9.80665 * (100.0 + 3.0 * 0.5)
    assert abs(problem.get_val("root_bending")[0] / expected - 1) < 1e-12
