"""The spar caps' thickness at the wing's stations as design zones of the tailoring model
(:func:`~aerotailor.glider.tailoring.add_cap_stations`): their stiffness and mass against the deck's bars with
those sections, SparCapSectionComp's partials, and the group's total derivatives by the caps' thicknesses against
finite differences."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest
from finite_differences import reference_derivative
from openmdao.utils.assert_utils import assert_check_partials

from aerotailor.aeroelastic.flight import FlightCondition
from aerotailor.components.spar_cap_section_comp import SparCapSectionComp
from aerotailor.glider.config import skin_zones
from aerotailor.glider.deck import design_zone_laminates
from aerotailor.glider.model import build_glider
from aerotailor.glider.skin_panels import spar_caps
from aerotailor.glider.tailoring import add_cap_stations, append_cap_bases, build_stability_terms, build_tailoring_data
from aerotailor.structure.assembly import mass_matrix, stiffness_matrix
from aerotailor.structure.constraints import congruence
from aerotailor.structure.design_modes import ZonedModes

ZONES_TOML = Path(__file__).parents[1] / "studies" / "tailor_wing_zones.toml"
SCALE = np.array([1.3, 0.8, 1.5, 1.2, 2.0])  # the config's five stations' thicknesses times these


def test_cap_zones_are_the_decks_bars_with_those_sections(tmp_path) -> None:
    """K(t) − K(t0) and M(t) − M(t0) of the cap zones equal those of the deck's cap bars (both wings) given the
    sections the mesher makes of thickness t (A = b t, I2 = t b³/12, mass ρ b t per length, torsional inertia
    ρ I2; I1 and J held), to 1e-10 of the largest entry; at t0 the bars' thickness is the mesher's and the cap
    zones' mass Σ ρ t0_s area_s the bars' mass (15.06 kg)."""
    glider = build_glider(ZONES_TOML, "coarse", tmp_path, "reference", lock_hinges=True)
    model = glider.model
    zones = tuple(skin_zones(glider.config.wing))
    design, laminates, stackings = design_zone_laminates(glider, zones)
    zoned = ZonedModes(model, design, len(zones), np.arange(3), 1, n_skip=3, symmetric=True)
    caps = add_cap_stations(zoned, glider)
    beams, bars = model.beams, caps.bars
    t0 = caps.weights @ caps.thickness0
    mesher = np.concatenate([np.repeat(2.0 * spar_caps(glider, side).half_depth, 2)
                             for side in ("wing_right", "wing_left")])
    np.testing.assert_allclose(t0, mesher, rtol=1e-12)
    np.testing.assert_allclose(caps.width * t0, beams.area[bars], rtol=1e-12)
    length = np.linalg.norm(np.diff(model.points.xyz[beams.nodes[bars]], axis=1)[:, 0], axis=1)
    assert caps.density * caps.thickness0 @ caps.area == pytest.approx(beams.mass_per_length[bars] @ length, rel=1e-12)
    assert beams.mass_per_length[bars] @ length == pytest.approx(15.064, abs=1e-3)

    properties = [st.properties(lam.thicknesses[None], lam.angles_deg[None])
                  for st, lam in zip(stackings, laminates, strict=True)]
    n_st = caps.n_stations
    a, b, d, h = (np.concatenate([getattr(p, f) for p in properties]
                                 + [np.zeros((n_st, *getattr(properties[0], f).shape[1:]))])
                  for f in ("A", "B", "D", "transverse_shear"))
    mu = np.concatenate([np.concatenate([p.mass_per_area for p in properties]), caps.density * caps.thickness0])

    def design_matrices(thickness):
        a_t, mu_t = a.copy(), mu.copy()
        a_t[len(zones):, 0, 0] = caps.modulus * thickness
        mu_t[len(zones):] = caps.density * thickness
        return zoned.matrices(zoned.parameters(a_t, b, d, h), mu_t)

    def deck_matrices(thickness):
        t = caps.weights @ thickness
        sections = replace(beams, area=beams.area.copy(), i2=beams.i2.copy(),
                           mass_per_length=beams.mass_per_length.copy())
        sections.area[bars] = caps.width * t
        sections.i2[bars] = t * caps.width**3 / 12.0
        sections.mass_per_length[bars] += caps.density * caps.width * (t - t0)
        changed = replace(model, beams=sections)
        return (congruence(zoned.transform, stiffness_matrix(changed)),
                congruence(zoned.transform, mass_matrix(changed)))

    t1 = SCALE * caps.thickness0
    (k1, m1), (k0, m0) = design_matrices(t1), design_matrices(caps.thickness0)
    (dk1, dm1), (dk0, dm0) = deck_matrices(t1), deck_matrices(caps.thickness0)
    for ours, deck in ((k1 - k0, dk1 - dk0), (m1 - m0, dm1 - dm0)):
        scale = abs(deck).max()
        assert scale > 0
        assert abs(ours - deck).max() <= 1e-10 * scale


def test_section_partials() -> None:
    weights = np.array([[1.0, 0.0, 0.0], [0.4, 0.6, 0.0], [0.0, 0.3, 0.7]])
    p = om.Problem(reports=False)
    p.model.add_subsystem("c", SparCapSectionComp(modulus=120e9, density=1550.0, weights=weights))
    p.setup(force_alloc_complex=True)
    p.set_val("c.thickness", [0.012, 0.006, 0.002])
    p.run_model()
    np.testing.assert_allclose(p.get_val("c.A")[:, 0, 0], 120e9 * np.array([0.012, 0.006, 0.002]), rtol=1e-14)
    assert np.count_nonzero(p.get_val("c.A")) == 3
    np.testing.assert_allclose(p.get_val("c.bar_thickness"), [0.012, 0.0084, 0.0032], rtol=1e-14)
    assert_check_partials(p.check_partials(method="cs", out_stream=None), atol=1e-8, rtol=1e-10)


@pytest.mark.slow
def test_cap_totals_against_finite_differences(tmp_path) -> None:
    """d(laminate and cap mass, aircraft mass, tip deflection, twist86, strength, buckling and cap indices,
    root bending, flutter KS, divergence margin, roll-rate ratio)/d(the caps' thickness at each station) through
    the direct trim, the symmetric modes and the roll design on the cap zones, against central differences as
    Richardson extrapolations R(h) = (4 D(h) − D(2h))/3 at h = 1e-2 relative, estimate |R(h) − R(h/2)|, with
    the eigen solver's residual at 1e-13 (as test_tailoring_group_totals), to 1e-5 of each block's largest
    entry plus twice the estimate. The step: the trim's rounding, ~6e-11 of the root bending, over the tip
    station's step (its 1 mm cap) grows as 1/h, 3e-5 of the block at 1e-3; D(h) of the stability outputs
    carries an h² truncation of 1.3e-5 of the block at 1e-2 (the divergence margin by station 2), and at the
    tailoring's residual 1e-10 the margin jumps by 2.5e-9 between steps (validation §9)."""
    from aerotailor.components.tailoring_group import TailoringGroup
    from aerotailor.glider.effectiveness import roll_design

    flights = [FlightCondition.from_kmh(v, n_z) for v, n_z in ((150.0, 1.0), (280.0, 4.0))]
    data = build_tailoring_data(ZONES_TOML, "coarse", tmp_path, flights, checked=(1,), cap_stations=True)
    roll = roll_design(data.glider, data.zone_names, data.glider.config.envelope.vd_kmh).design
    append_cap_bases(roll.zoned, data.glider.model, data.caps)
    p = om.Problem(reports=False)
    p.model.add_subsystem("g", TailoringGroup(data=data, stability=build_stability_terms(data), effectiveness=roll))
    p.setup()
    p.run_model()
    outputs = ("g.mass.structural_mass", "g.mass.mass", "g.deformation.tip_deflection", "g.deformation.twist86",
               "g.checks.strength", "g.checks.buckling", "g.cap_checks.spar_cap", "g.bending.root_bending",
               "g.flutter.ks", "g.divergence.margin", "g.effectiveness.roll_rate_ratio")
    name = "g.caps.thickness"
    analytic = p.compute_totals(of=list(outputs), wrt=[name])
    base = p.get_val(name).copy()
    data.zoned.tolerance = 1e-13
    for i in range(data.caps.n_stations):
        reference, estimate = reference_derivative(p, name, i, outputs, tuple(h * base[i] for h in (5e-3, 1e-2, 2e-2)))
        for o in outputs:
            scale = np.abs(analytic[o, name]).max()
            assert scale > 0, o
            error = np.abs(analytic[o, name][:, i] - reference[o].ravel())
            assert np.all(error <= 1e-5 * scale + 2 * estimate[o].ravel() + 1e-14), (o, i, error.max())
