"""The tailoring problems the studies share.

:func:`build_problem`: the coarse G18, its three wing-skin zones as design zones, and
the G18's flight points: level flight at 150 and 280 km/h, the n_z = 4 pull-up at V_NE = 280 km/h
and the n_z = 5.3 pull-up at V_A, on the first 12 symmetric elastic modes (those of the first 24 of either
symmetry): with 6 the pull-up's tip deflection and root bending are 6 % and 3 % short of their converged
values, with 12 within 0.1 % of 18's (as the trim sweep's mode-convergence table shows too).

V_A = V_S1 √n_1 (CS 22.335) ≈ 193 km/h: V_S1 = √(2 m g / (ρ S C_L,max)) ≈ 84 km/h for the 525 kg reference
case, S = 11.1 m² and an assumed C_L,max ≈ 1.4 of a 13-14 % glider section with the flaps neutral (the G18's
definition gives no V_A).

:func:`build_design_problem`: the sizing study's (``tailor_wing.py``) on the twelve zones of
``tailor_wing_zones.toml`` (six spanwise stations, upper and lower skins apart, the G18's laminates): level
flight at 150 km/h and V_D for the twist limit, and the CS-22 limit load cases of the reference mass case
(:func:`~aerotailor.glider.design_loads.design_load_cases`, V_A from the config's C_L,max) for the tip-deflection
limit and, at ultimate (1.5 × limit), the strength, buckling and spar-cap checks; optionally the flutter and
divergence constraints (controls fixed, the reference mass case and the flutter of those asked for; PK speeds
100 km/h to 1.2 V_D, CS 22.629) and the aileron's roll-rate ratio, and with ``controls`` including "free" the
controls-free flutter KS (the reference mass case and those asked for) and roll-rate ratio (each control surface on
its circuit spring); the spar caps' thickness at the wing's stations designed with the skins."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import openmdao.api as om

from aerotailor.aeroelastic.flight import FlightCondition
from aerotailor.components.tailoring_group import TailoringGroup
from aerotailor.errors import InputError
from aerotailor.glider.config import load_config, skin_zones
from aerotailor.glider.design_loads import design_load_cases, lift_slope
from aerotailor.glider.model import build_glider, mass_cases
from aerotailor.glider.stability import CLEARANCE_FACTOR
from aerotailor.glider.tailoring import (
    add_mass_case,
    append_cap_bases,
    build_free_terms,
    build_stability_terms,
    build_tailoring_data,
)

V_A_KMH = 193.0
POINTS = [FlightCondition.from_kmh(v, n_z) for v, n_z in ((150.0, 1.0), (280.0, 1.0), (280.0, 4.0), (V_A_KMH, 5.3))]
PULL_UP = 2  # the n_z = 4 pull-up at V_NE among POINTS
MANOEUVRES = [k for k, point in enumerate(POINTS) if point.n_z > 1.0]


def build_problem(out: Path, mesh: str = "coarse", n_modes: int = 12, driver=None,
                  method: str = "direct", config: Path | None = None) -> tuple[om.Problem, object]:
    """The problem with the group as ``g`` on the G18 (with the ``config`` override); ``method`` "direct" (the
    trim on the whole structure) or "modal" (on ``n_modes`` symmetric elastic modes)."""
    data = build_tailoring_data(config, mesh, out / "structure", POINTS, n_modes=n_modes)
    problem = om.Problem(reports=False)
    problem.model.add_subsystem("g", TailoringGroup(data=data, method=method))
    if driver is not None:
        problem.driver = driver
    return problem, data


ZONES_TOML = Path(__file__).resolve().parent / "tailor_wing_zones.toml"
MASS_CASE = "reference"
# ρ_KS of the sizing study's flutter KS: every elastic root keeps about its structural damping g = −0.02 where the
# air does not damp it, so with ρ_KS = 200 the aggregate of the ~400 roots (KS ≤ max + ln N/ρ_KS = max + 0.03)
# sat at −0.0001 on the G18 and above 0 on thicker skins whose largest g was −0.020 at 100 km/h: a flutter
# constraint with no flutter; with 1000 the bound is 0.006
FLUTTER_KS_WEIGHT = 1000.0
STRUCTURE_ZONES = ("wing_web", "wing_rib")  # the sizing study's design zones besides the skins'
# the controls-free flutter's elastic modes of the whole glider (both symmetries): with 24 the reference case's
# aileron-circuit flutter at 152 km/h is missed (its PK roots clear to 1.2 V_D but one crossing at 285 km/h), with
# 30 it is at 151.7 km/h as with 40 (the check's), the KS 0.1613 against 40's 0.1631 (docs/validation.md §17.4)
FREE_MODES = 30


def design_points(config_path=ZONES_TOML, mass_case: str = MASS_CASE,
                  mass: float | None = None) -> tuple[list[FlightCondition], list[str], int]:
    """The sizing study's flight points of ``mass_case`` (level flight at 150 km/h and V_D, then the limit load
    cases of ``mass`` kg, by default the case's configured mass), their names and the number of level-flight points
    before the load cases."""
    config = load_config(config_path)
    mass = config.mass_case(mass_case).mass_kg if mass is None else float(mass)
    cases = design_load_cases(config, mass_case, mass, lift_slope(config))
    level = [FlightCondition.from_kmh(v, 1.0, mass_case) for v in (150.0, config.envelope.vd_kmh)]
    names = [f"level {f.speed_kmh:.0f} km/h" for f in level] + [case.name for case in cases]
    return level + [case.flight() for case in cases], names, len(level)


def build_design_problem(out: Path, mesh: str = "coarse", driver=None, stability: bool = True,
                         config_path=ZONES_TOML, effectiveness: bool = True,
                         cap_stations: bool = True, mass_cases: tuple[str, ...] | None = None,
                         structure_zones: tuple[str, ...] = STRUCTURE_ZONES,
                         masses: dict[str, float] | None = None, controls: tuple[str, ...] = ("fixed",),
                         free_mass_cases: tuple[str, ...] = (), stability_mass_cases: tuple[str, ...] = (),
                         free_modes: int = FREE_MODES) -> tuple[om.Problem, object, list, int]:
    """The sizing problem with the group as ``g``; the data, the flight points' names and the number of
    level-flight points (the load cases follow them, every one checked), both of the reference mass case; every
    other of ``mass_cases`` (default: the config's every case; ``data.mass_cases``, the group's ``trim_{case}``)
    with the same points, a case lighter than the reference with its level flight alone (its limit loads are
    below the reference's: docs/validation.md §17.3). ``effectiveness``: with the aileron's roll-rate ratio at
    V_D (controls fixed, the same locked-hinge glider and zones); ``cap_stations``: the spar caps' thickness at
    the wing's stations designed too (in the roll design's structure as well); ``structure_zones``: design zones
    after the skin zones (by default the wing's spar webs and ribs, each one zone over the span: the mesh gives
    them one laminate each); ``masses``: each mass case's mass (kg) its limit load cases are set for (V_A and the
    gust load factors), by default the config's (the check sets them for the deck's: :func:`deck_masses`).
    ``controls``: the settings whose ``stability`` and ``effectiveness`` constraints the problem holds, "fixed"
    (hinges locked: ``flutter``, ``divergence``, ``effectiveness``) and "free" (each control surface on its circuit
    spring: ``flutter_free``, ``effectiveness_free``, the PK on ``free_modes`` elastic modes of the whole structure
    at the same speeds and ρ_KS; ``flutter_free_{case}`` for each of ``free_mass_cases``);
    ``stability_mass_cases``: the other mass cases whose controls-fixed flutter the problem holds as well
    (``flutter_{case}``)."""
    from aerotailor.glider.effectiveness import roll_design

    unknown = sorted(set(controls) - {"fixed", "free"})
    if unknown or not controls:
        raise InputError(f"controls {list(controls)}: allowed are 'fixed' and 'free', one at least")

    config = load_config(config_path)
    masses = masses or {}
    flights, names, n_level = design_points(config_path, MASS_CASE, masses.get(MASS_CASE))
    data = build_tailoring_data(config_path, mesh, out / "structure", flights, case=MASS_CASE,
                                zones=(*skin_zones(config.wing), *structure_zones),
                                checked=tuple(range(n_level, len(flights))), cap_stations=cap_stations)
    others = [c.name for c in config.mass_cases] if mass_cases is None else list(mass_cases)
    reference_mass = config.mass_case(MASS_CASE).mass_kg
    for case in others:
        if case == MASS_CASE:
            continue
        case_flights, _, case_level = design_points(config_path, case, masses.get(case))
        if config.mass_case(case).mass_kg < reference_mass:  # its limit loads are below the reference's
            case_flights = case_flights[:case_level]
        add_mass_case(data, case, case_flights, out / "structure" / case,
                      checked=tuple(range(case_level, len(case_flights))))
    v_d = config.envelope.vd_kmh
    speeds = np.append(np.arange(100.0, CLEARANCE_FACTOR * v_d, 20.0), CLEARANCE_FACTOR * v_d)  # to 1.2 V_D
    fixed = "fixed" in controls
    terms = build_stability_terms(data, speeds, ks_weight=FLUTTER_KS_WEIGHT) if stability and fixed else None
    roll = roll_design(data.glider, data.zone_names, v_d).design if effectiveness and fixed else None
    if roll is not None and data.caps is not None:
        append_cap_bases(roll.zoned, data.glider.model, data.caps)
    free = None
    if "free" in controls and (stability or effectiveness):
        free = build_free_terms(data, out / "structure" / "free", speeds, free_modes, ks_weight=FLUTTER_KS_WEIGHT,
                                flutter=stability, roll_speed_kmh=v_d if effectiveness else None,
                                mass_cases=tuple(free_mass_cases) if stability else ())
    problem = om.Problem(reports=False)
    problem.model.add_subsystem("g", TailoringGroup(data=data, stability=terms, effectiveness=roll, free=free,
                                                    stability_cases=tuple(stability_mass_cases) if terms else ()))
    if driver is not None:
        problem.driver = driver
    return problem, data, names, n_level


def deck_masses(config_path, out: Path, mesh: str = "coarse") -> dict[str, float]:
    """Every mass case's mass (kg) in the glider's deck of ``config_path`` (its laminates, caps and items), as
    ``aerotailor check`` sets its load cases for."""
    glider = build_glider(config_path, mesh, out, MASS_CASE, lock_hinges=True)
    return {name: float(case["mass_kg"]) for name, case in mass_cases(glider).items()}


class DOEDriver(om.DOEDriver):
    """OpenMDAO's DOEDriver, with each case's success recorded: in OpenMDAO 3.41 it sets the case's
    success flag and message (0 after an AnalysisError or another exception) but hands the recorder a
    fresh metadata record, so every case reads as a success; its AnalysisDriver passes its own, as here."""

    def _get_recorder_metadata(self, case_name: str) -> dict:
        metadata = getattr(self, "_metadata", None)
        if metadata is None:
            return super()._get_recorder_metadata(case_name)
        metadata["name"] = case_name
        return metadata

