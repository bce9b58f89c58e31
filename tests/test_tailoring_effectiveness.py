"""The aileron's roll-rate effectiveness in the TailoringGroup (EffectivenessComp on the zones' laminates): on
the coarse G18's three wing-skin zones and one level flight point, the group's ratio equals the roll design's
own at the baseline laminates, and its totals by ply thicknesses and angles (CLT, then the adjoint of the
whole-structure roll solve) match central differences of the whole model."""

import pytest
from finite_differences import assert_ply_totals

from aerotailor.aeroelastic.flight import FlightCondition
from aerotailor.glider.tailoring import build_tailoring_data

pytestmark = pytest.mark.slow  # the glider, its roll design and the differences: about 7 minutes on 2 loaded cores

RATIO = "g.effectiveness.roll_rate_ratio"
V_D_KMH = 311.0


@pytest.fixture(scope="module")
def problem(tmp_path_factory):
    import openmdao.api as om

    from aerotailor.components.tailoring_group import TailoringGroup
    from aerotailor.glider.effectiveness import roll_design

    data = build_tailoring_data(None, "coarse", tmp_path_factory.mktemp("roll"), [FlightCondition.from_kmh(150.0, 1.0)])
    roll = roll_design(data.glider, data.zone_names, V_D_KMH)
    p = om.Problem(reports=False)
    p.model.add_subsystem("g", TailoringGroup(data=data, effectiveness=roll.design))
    p.setup(mode="rev")
    p.run_model()
    return p, data, roll


def test_group_ratio_is_the_roll_designs(problem) -> None:
    """The zones' laminates through LaminateComp and ZoneStackComp give the roll design's baseline ratio (its
    laminates read from the deck's PCOMP cards), to 1e-9."""
    p, _, roll = problem
    base = roll.baseline()
    ratio = roll.design.solve(base["A"], base["B"], base["D"], base["transverse_shear"],
                              base["mass_per_area"]).roll_rate_ratio
    assert p.get_val(RATIO)[0] == pytest.approx(ratio, rel=1e-9) and 0.5 < ratio < 0.65


def test_ratio_totals_against_finite_differences(problem) -> None:
    """d ratio / d (zone 0's ply thicknesses, zone 2's ply angles) in reverse mode against central differences
    (thicknesses: relative steps 1e-3, 2e-3; angles 0.5°, 1°, 2° with Richardson, tests/finite_differences.py), to
    1e-5 of the block's largest entry plus twice the difference's error estimate."""
    p, data, _ = problem
    last = len(data.zone_names) - 1
    assert_ply_totals(p, RATIO, {"g.zone0.ply_thickness": range(data.stackings[0].n_plies),
                                 f"g.zone{last}.ply_angle": range(data.stackings[last].n_plies)})
