"""The coupled tailoring model on the coarse G18: ply thicknesses and angles of the three wing-skin zones →
laminates → modes → aerodynamic terms → elastic trim → deformation, mass and CG at two flight points."""

import numpy as np
import pytest

from aerotailor.aeroelastic.tailoring import FlightPoint, build_tailoring_data
from aerotailor.aeroelastic.trim import ModalAero, trim

OUTPUTS = ("g.trim.alpha", "g.trim.elevator", "g.deformation.tip_deflection", "g.deformation.twist86",
           "g.mass.structural_mass")


@pytest.fixture(scope="module")
def problem(tmp_path_factory):
    import openmdao.api as om

    from aerotailor.components.tailoring_group import TailoringGroup

    data = build_tailoring_data(None, "coarse", tmp_path_factory.mktemp("tailoring"),
                                [FlightPoint(150.0, 1.0), FlightPoint(280.0, 4.0)], n_modes=12)
    p = om.Problem()
    p.model.add_subsystem("g", TailoringGroup(data=data))
    p.setup()
    p.run_model()
    return p, data


def test_group_equals_the_core_trim(problem) -> None:
    """At the baseline layup the group's α, elevator and tip deflection equal the core's: the zones' modes
    (ZonedModes), the aerodynamic terms from the work matrices, trim() and the output rows; and the mass is
    the glider's 525 kg reference case."""
    p, data = problem
    props = [st.properties(t[None], a[None]) for st, t, a in zip(data.stackings, data.thickness, data.angle,
                                                                  strict=True)]
    modes = data.zoned.solve(*(np.concatenate([getattr(x, f) for x in props])
                               for f in ("A", "B", "D", "transverse_shear", "mass_per_area")), derivatives=False)
    phi = modes.shapes[:data.n_spline]
    assert p.get_val("g.mass.mass")[0] == pytest.approx(525.0, rel=1e-6)
    x_cg = p.get_val("g.mass.x_cg")[0]
    for k in range(len(data.speed)):
        columns = phi.T @ data.rigid_forces[k]
        aero = ModalAero(phi.T @ data.work[k] @ phi, columns[:, :4], columns[:, 4],
                         data.lift_r[k], columns[:, 5] + x_cg * columns[:, 4],
                         data.moment_r[k] + x_cg * data.lift_r[k])
        point = trim(modes.omega2, aero, 525.000057, data.speed[k], data.density[k], data.nz[k], data.chord)
        assert p.get_val("g.trim.alpha")[k] == pytest.approx(point.alpha, rel=1e-6)
        assert p.get_val("g.trim.elevator")[k] == pytest.approx(point.elevator, rel=1e-6)
        tip = data.output_matrix[0] @ modes.shapes[data.n_spline:] @ point.eta
        assert p.get_val("g.deformation.tip_deflection")[k] == pytest.approx(tip, rel=1e-6)


def test_total_derivatives_against_finite_differences(problem) -> None:
    """compute_totals (analytic through every component: CLT, Nelson's eigenvector derivatives, the GAF,
    the trim's own solve) against central differences of the whole model for every ply thickness and
    angle of the three zones, to 1e-5 of the block's largest entry (the issue's figure).

    The reference has its own error. Thicknesses: differences at relative steps h and 2h, and the analytic
    value must lie within 1e-5 of the block's largest entry plus twice the two differences' disagreement
    (their error estimate). Angles: an angle moves the outputs so little that small steps drown in the
    rounding of the eigen solve (at steps of 0.05° the differences of the mode shapes alone are off by
    1e-3, growing as 1/h, and tightening the solver's tolerance from 1e-10 to 1e-14 does not change
    that: it is rounding, not convergence); so the steps are 1° and 2°
    and their truncation error, O(h²), is removed by Richardson extrapolation, (4 D(1°) − D(2°)) / 3,
    which agrees with Nelson's mode-shape derivatives to 1e-6 at ModalComp's output (checked aside)."""
    p, data = problem
    wrt = [f"g.zone{z}.{name}" for z in range(len(data.stackings)) for name in ("ply_thickness", "ply_angle")]
    analytic = p.compute_totals(of=list(OUTPUTS), wrt=wrt)
    for name in wrt:
        angle = "angle" in name
        base = p.get_val(name).copy()
        for i in range(base.size):
            estimates = []
            for h in (1e-3, 2e-3):
                step = 1000.0 * h if angle else h * max(abs(base.flat[i]), 1e-3)
                values = []
                for sign in (1.0, -1.0):
                    trial = base.copy()
                    trial.flat[i] += sign * step
                    p.set_val(name, trial)
                    p.run_model()
                    values.append({o: p.get_val(o).copy() for o in OUTPUTS})
                estimates.append({o: (values[0][o] - values[1][o]) / (2 * step) for o in OUTPUTS})
            p.set_val(name, base)
            for o in OUTPUTS:
                exact = analytic[o, name][:, i]
                fd, fd2 = estimates[0][o], estimates[1][o]
                scale = max(np.abs(analytic[o, name]).max(), 1e-300)
                if angle:
                    assert np.all(np.abs(exact - (4.0 * fd - fd2) / 3.0) <= 1e-5 * scale + 1e-14), (o, name, i)
                else:
                    assert np.all(np.abs(exact - fd) <= 1e-5 * scale + 2 * np.abs(fd - fd2) + 1e-14), (o, name, i)
    p.run_model()
