"""The trim's steady aerodynamic terms per flight point (aerotailor.glider.tailoring.flight_terms): each point's
A_jj⁻¹ and its products are those of the lattice at the point's own Mach number, computed once per Mach number
(points at one speed and other load factors share it), against aic_inverse and SteadyTerms.at called directly."""

import numpy as np
from threadpoolctl import threadpool_limits

from aerotailor.aero.vlm import aic, aic_inverse
from aerotailor.aeroelastic.flight import FlightCondition
from aerotailor.glider.config import load_config
from aerotailor.glider.lattice import glider_lattice
from aerotailor.glider.normalwash import trim_inputs
from aerotailor.glider.tailoring import SteadyTerms, flight_terms


def test_each_point_has_the_terms_of_its_own_mach_number() -> None:
    config = load_config()
    lattice, groups = glider_lattice(config)
    n_b = len(lattice.area)
    inputs = trim_inputs(config, lattice, groups, np.array([2.9, 0.0, 0.0]), 0.75)
    weights = np.random.default_rng(3).normal(size=(n_b, 3))
    steady = SteadyTerms(lattice, inputs, weights)
    # two speeds, the first at two load factors: two Mach numbers for three points
    flights = [FlightCondition.from_kmh(150.0, 1.0), FlightCondition.from_kmh(250.0, 1.0),
               FlightCondition.from_kmh(150.0, 4.0)]
    splines = np.zeros((n_b, 2))
    terms, bending_r = flight_terms(steady, splines, splines, flights, 0.75)
    for p, flight in enumerate(flights):
        with threadpool_limits(limits=1, user_api="blas"):  # as flight_terms computes them: the same rounding
            influence, pressures, balances, lift_r, moment_r, bending = steady.at(flight.mach)
        assert np.array_equal(terms.influence[p], influence)
        assert np.array_equal(terms.pressures[p], pressures) and np.array_equal(terms.balances[p], balances)
        assert np.array_equal(terms.lift_r[p], lift_r) and np.array_equal(terms.moment_r[p], moment_r)
        assert np.array_equal(bending_r[p], bending)
    assert np.array_equal(terms.influence[0], terms.influence[2])
    # A_jj⁻¹ itself: the inverse of the lattice's AIC at that Mach number (not of the other speed's)
    for p in (0, 1):
        matrix = aic(lattice, flights[p].mach)
        assert np.abs(terms.influence[p] @ matrix - np.eye(n_b)).max() < 1e-9
        with threadpool_limits(limits=1, user_api="blas"):
            assert np.array_equal(terms.influence[p], aic_inverse(lattice, flights[p].mach))
    assert np.abs(terms.influence[1] - terms.influence[0]).max() > 1e-3 * np.abs(terms.influence[0]).max()
