"""The strength, buckling and spar-cap checks in the TailoringGroup: the right wing's element strains and the
caps' strains as extra rows of the direct trim, at ultimate (1.5 × limit) loads, per design zone of the study's
twelve and per checked flight point; against the core's checks on the full displacement field, analytic
partials of the new components by complex step, total derivatives against central differences."""

from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest
from finite_differences import reference_derivative
from openmdao.utils.assert_utils import assert_check_partials

from aerotailor.aeroelastic.flight import FlightCondition
from aerotailor.components.buckling_comp import BucklingComp
from aerotailor.components.panel_loads_comp import PanelLoadsComp
from aerotailor.components.spar_cap_comp import SparCapComp
from aerotailor.components.strength_comp import StrengthComp
from aerotailor.components.zone_plies_comp import ZonePliesComp
from aerotailor.glider.allowables import zone_laminate
from aerotailor.glider.skin_panels import shell_zones_and_parts
from aerotailor.glider.tailoring import build_tailoring_data
from aerotailor.glider.wing_strength import wing_strength
from aerotailor.materials.failure import zone_failure
from aerotailor.structure.ply_strain import shell_strain_matrix

ZONES_TOML = Path(__file__).parents[1] / "studies" / "tailor_wing_zones.toml"
CHECKS = ("g.checks.strength", "g.checks.buckling", "g.cap_checks.spar_cap")


@pytest.fixture(scope="module")
def problem(tmp_path_factory):
    """The study's twelve zones; level flight at 150 km/h (not checked) and the 280 km/h n_z = 4 pull-up
    (checked)."""
    from aerotailor.components.tailoring_group import TailoringGroup

    flights = [FlightCondition.from_kmh(v, n_z) for v, n_z in ((150.0, 1.0), (280.0, 4.0))]
    data = build_tailoring_data(ZONES_TOML, "coarse", tmp_path_factory.mktemp("checks"), flights, checked=(1,))
    p = om.Problem(reports=False)
    p.model.add_subsystem("g", TailoringGroup(data=data))
    p.setup()
    p.run_model()
    return p, data


def test_checks_equal_the_core_on_the_displacement_field(problem) -> None:
    """The group's per-zone indices equal the core's on 1.5 × the trimmed displacement field of every DOF
    (strains by shell_strain_matrix, wing_strength's buckling and caps per wing; the strength KS over the
    right wing's elements of the zone: wing_strength's over both wings is larger by about ln 2 / ρ)."""
    p, data = problem
    trim = p.model.g.trim
    field = 1.5 * data.direct.displacement_field(trim._solve(trim._inputs), 1)
    core = wing_strength(data.glider, field)
    right = {(c.kind, c.zone): c.index for c in core.checks if c.part.startswith("wing_right")}
    strains = (shell_strain_matrix(data.glider.model.shells, data.glider.model.points) @ field).reshape(-1, 6)
    zone, part = shell_zones_and_parts(data.glider)
    strength, buckling = p.get_val("g.checks.strength").ravel(), p.get_val("g.checks.buckling").ravel()
    assert len(strength) == len(buckling) == 12
    for z, name in enumerate(data.zone_names):
        stacking, t, angles, allowables = zone_laminate(data.glider.config, name)
        elements = (part == "wing_right") & (zone == name)
        assert strength[z] == pytest.approx(zone_failure(stacking, allowables, t, angles, strains[elements]).index,
                                            rel=1e-9), name
        assert buckling[z] == pytest.approx(right[("buckling", name)], rel=1e-9), name
    assert p.get_val("g.cap_checks.spar_cap")[0] == pytest.approx(right[("spar_cap", "spar_cap")], rel=1e-9)
    assert 0.3 < strength.max() < 1.0 and buckling.max() > 1.0  # the G18's skin buckles without a core


def test_new_components_partials() -> None:
    """PanelLoadsComp and ZonePliesComp, and the load factor of the three checks, by complex step."""
    rng = np.random.default_rng(3)
    weights = rng.uniform(0, 1, (3, 7))
    p = om.Problem(reports=False)
    p.model.add_subsystem("loads", PanelLoadsComp(averaging=weights / weights.sum(axis=1, keepdims=True)))
    p.model.add_subsystem("plies", ZonePliesComp(n_plies=4))
    p.setup(force_alloc_complex=True)
    for name, shape, scale in (("A", (1, 3, 3), 4e7), ("B", (1, 3, 3), 1e3), ("strains", (7, 3), 2e-3),
                               ("curvatures", (7, 3), 1.0)):
        p.set_val(f"loads.{name}", scale * rng.normal(size=shape))
    p.set_val("plies.ply_thickness", rng.uniform(1e-4, 3e-4, (1, 4)))
    p.run_model()
    a, b = p.get_val("loads.A")[0], p.get_val("loads.B")[0]
    resultants = p.get_val("loads.strains") @ a.T + p.get_val("loads.curvatures") @ b.T
    np.testing.assert_allclose(p.get_val("loads.nx"), p.model.loads.options["averaging"] @ resultants[:, 0])
    assert_check_partials(p.check_partials(method="cs", out_stream=None), atol=1e-8, rtol=1e-8)


def test_load_factor_scales_the_strains() -> None:
    """A check at load factor 1.5 equals the check of 1.5 × the strains (loads); partials by complex step."""
    from aerotailor.glider.allowables import bar_strain_allowables
    from aerotailor.glider.config import load_config

    config = load_config()
    stacking, t, angles, allowables = zone_laminate(config, "wing_skin_1")
    rng = np.random.default_rng(4)
    strain, curvature = rng.normal(0, 2e-3, (5, 3)), rng.normal(0, 1.0, (5, 3))
    nx, nxy = rng.normal(0, 1e3, 4), rng.normal(0, 1e3, 4)
    tension, compression = bar_strain_allowables(config)
    axial, bending = rng.normal(0, 2e-3, 6), rng.normal(0, 0.2, (6, 2))
    values = []
    for factor, scale in ((1.5, 1.0), (1.0, 1.5)):
        p = om.Problem(reports=False)
        p.model.add_subsystem("s", StrengthComp(stacking=stacking, allowables=allowables, num_elements=5,
                                                load_factor=factor))
        p.model.add_subsystem("b", BucklingComp(stacking=stacking, a=np.full(4, 0.5), b=np.full(4, 0.4),
                                                load_factor=factor))
        p.model.add_subsystem("c", SparCapComp(num_bars=6, tension=tension, compression=compression,
                                               load_factor=factor))
        p.setup(force_alloc_complex=True)
        for name, value in (("s.ply_thickness", t), ("s.ply_angle", angles), ("b.ply_thickness", t),
                            ("b.ply_angle", angles), ("s.membrane_strain", scale * strain),
                            ("s.curvature", scale * curvature), ("b.nx", scale * nx), ("b.nxy", scale * nxy),
                            ("c.axial_strain", scale * axial), ("c.curvature", scale * bending)):
            p.set_val(name, value)
        p.run_model()
        values.append([p.get_val(name)[0] for name in ("s.failure", "b.buckling", "c.failure")])
        if factor != 1.0:
            assert_check_partials(p.check_partials(method="cs", out_stream=None), atol=1e-8, rtol=1e-8)
    np.testing.assert_allclose(values[0], values[1], rtol=1e-12)


@pytest.mark.xfail(strict=True, reason="the reference, not the derivative: zone 11's strength index (0.16, a KS over "
                   "maximum-strain ratios, which kink where a ply strain crosses zero) is not differentiable at 15 "
                   "angles within ±2° of the baseline, the nearest 0.046° below it (the total derivative, 2.17e-5 per "
                   "degree, jumps by 3.0e-7 there); the 0.5-2° steps straddle four to fifteen of them (R(1°) off by "
                   "2.3e-2 of the block against 1e-5 allowed), and steps of 0.005-0.04° that stay off them meet the "
                   "outputs' rounding (~1e-9 of each index): off by 4e-6 to 2e-3; at fixed strains D(0.01°) is the "
                   "analytic value to 2e-7 (validation §20)")
def test_check_totals_against_finite_differences(problem) -> None:
    """d(strength, buckling, spar-cap indices)/d(zone 0's ply thicknesses, zone 11's first ply angle): the
    direct trim's strain rows and their design derivatives, the panel loads' A, B terms and the checks' own
    ply terms, against central differences (tests/finite_differences.py: thicknesses relative steps 1e-3,
    2e-3; the angle 0.5°, 1°, 2° with Richardson), to 1e-5 of each block's largest entry plus twice the
    difference's error estimate."""
    p, data = problem
    last = len(data.zone_names) - 1
    _assert_totals(p, {"g.zone0.ply_thickness": range(data.stackings[0].n_plies), f"g.zone{last}.ply_angle": [0]})


@pytest.mark.slow
def test_check_totals_of_every_zone(problem) -> None:
    """As above for every ply thickness and angle of all twelve zones."""
    p, data = problem
    _assert_totals(p, {f"g.zone{z}.{name}": range(stacking.n_plies) for z, stacking in enumerate(data.stackings)
                       for name in ("ply_thickness", "ply_angle")})


def _assert_totals(p, wrt: dict) -> None:
    """The checks' totals by the entries ``wrt`` {design variable: indices} against central differences."""
    analytic = p.compute_totals(of=list(CHECKS), wrt=list(wrt))
    for name, entries in wrt.items():
        base = p.get_val(name)
        for i in entries:
            steps = (0.5, 1.0, 2.0) if "angle" in name else tuple(h * abs(base.flat[i]) for h in (1e-3, 2e-3))
            reference, estimate = reference_derivative(p, name, i, CHECKS, steps)
            for o in CHECKS:
                exact = analytic[o, name][:, i]
                scale = np.abs(analytic[o, name]).max()
                assert scale > 0, (o, name)
                error = np.abs(exact - reference[o].ravel())
                assert np.all(error <= 1e-5 * scale + 2 * estimate[o].ravel() + 1e-14), (o, name, i, error.max())
    p.run_model()
