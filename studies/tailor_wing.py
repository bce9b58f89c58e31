"""Size the G18 wing for least mass (its skin laminates, spar webs, ribs and spar caps) over the ply thicknesses
and angles of the fourteen design zones: the twelve skin zones of ``tailor_wing_zones.toml`` (six spanwise
stations, upper and lower skins apart), the spar webs and the ribs (each one zone over the span: the mesh gives
them one laminate each), and the spar caps' thickness at the wing's five stations (``wing.stations_y_m``,
interpolated along the span as the mesher does), SLSQP on analytic totals, from the G18's laminates and caps.

Constraints (limits from the config's ``[limits]`` and ``[envelope]``), for every mass case of the config (the
reference and the maximum: each case's CS-22 limit load cases and level flight trimmed elastically on the whole
structure with its own mass matrix; the empty case, lighter than the reference, its level flight alone: its limit
loads are below the reference's, docs/validation.md §17.3): at ultimate load (1.5 × each limit load case) the KS ply
failure index (Tsai-Wu, maximum strain) of every zone, skins, webs and ribs (the ribs of the control surfaces too),
the KS skin-panel buckling index of every skin zone, the KS face-wrinkling and core-shear indices of every sandwich
skin zone and the spar caps' KS strain index ≤ 1; |tip deflection| at every limit load case ≤ ``tip_deflection_mm``;
|twist at 86 % span| in level flight at 150 km/h and V_D ≤ ``twist86_deg``; the elevator within its travel in level
flight and the manoeuvres of the reference mass case (the gust cases are not trimmed by the pilot); flutter free (KS
of the PK dampings ≤ 0) to 1.2 V_D, controls fixed and free (each control surface on its circuit spring, the PK on
30 elastic modes of the whole structure), every mass case, and the divergence dynamic pressure above that of 1.2 V_D
on the reference mass case (the mass enters only through the mean axes and the modal basis: ``aerotailor check``
finds the other cases' within 2.2 %, docs/validation.md §17.3); the aileron's roll-rate ratio at V_D (elastic over
rigid, controls fixed and free) ≥ ``roll_rate_ratio_min``.
Manufacturing: every ply at least one cured ply of its material thick (at most four), angles within ±90°; a
sandwich core (a ply softer than ``CORE_MODULUS``: a foam) between ``CORE_MM`` thick, its angle not designed (an
isotropic foam's stiffness does not depend on it); the caps between ``CAP_MM``; and with ``wing.skin_balanced``
each zone balanced, A16 = A26 = 0 (no extension-shear coupling).
Load cases: each mass case's for its mass in the design's deck, as ``aerotailor check`` sets them (V_A and the gust
load factors grow with the mass): the first pass for the G18 deck's masses, each further pass (at most
``--passes``) from the last optimum for the masses of its final.toml, until the two agree within
``MASS_TOLERANCE`` and final.toml's ultimate-load indices on the ``--check-mesh`` (medium) mesh, as
``aerotailor check`` computes them, are all at most 1 or the pass was sized for them (no mesh factor grew by more
than ``FACTOR_TOLERANCE``). The ultimate-load indices are kept ``INDEX_RESERVE`` below 1 and each zone's index
entries below that over its mesh factor: the largest ratio of a zone's index on the finer mesh to the study
model's at the same rounded design, measured on each pass's final.toml (at least 1; the next pass is sized for
it: a zeroth-order multi-fidelity correction, the study's model the low fidelity). The rounded design (plies up to whole
cured plies, cores to whole millimetres, caps to 0.1 mm) loses the balance and moves the indices: its ply angles are
re-optimised at its fixed plies and caps (the mass held; SLSQP's least step to the constraints) and final.toml
takes them where they violate less. The control
circuits of ``tailor_wing_zones.toml`` (the design's requirement on them) go into final.toml with the laminates.
Not in the loop: the twist between 150 km/h and V_D (``aerotailor check`` has it).

Writes results.json (``initial``, ``final`` with ``constraints`` {name: value, limit, active} and ``active``, the
active set), ``final.toml`` (a config override: the optimum's plies rounded up to whole cured plies, each core up to
whole millimetres as a material of its own, the caps up to 0.1 mm; usable with ``--config``) and
``convergence.png`` (the passes one after the other); ``optimizer.passes`` each pass's load-case masses,
final.toml's deck masses, optimum, iterations and ``mesh_check`` (its indices on the finer mesh and the study's,
the mesh factors used and after it); after every iteration ``iterate.toml``, the last iterate's
override (as final.toml), for a run stopped before its end."""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np
import openmdao.api as om
from openmdao.recorders.case_recorder import CaseRecorder
from tailoring_setup import MASS_CASE, ZONES_TOML, build_design_problem, deck_masses

from aerotailor.errors import InputError
from aerotailor.glider.config import load_config
from aerotailor.post.files import save_figure, write_json

CHECKS = {"strength": "g.checks.strength", "buckling": "g.checks.buckling", "spar_cap": "g.cap_checks.spar_cap",
          "wrinkling": "g.checks.wrinkling", "core_shear": "g.checks.core_shear"}
MAX_PLIES = 4  # a ply's upper bound: this many cured plies of its material
CORE_MODULUS = 1e9  # Pa: a ply material with E1 below this is a sandwich core (foams: 10-500 MPa; fibre plies > 10 GPa)
CORE_MM = (3.0, 15.0)  # a core's thickness bounds (mm): PVC foam sheet stock
CAP_MM = (0.5, 25.0)  # the spar caps' thickness bounds (mm): one layer of carbon rovings; the spar's depth leaves room
CAP_ROUND_MM = 0.1  # final.toml rounds the caps' thickness up to this
INDEX_RESERVE = 0.02  # the ultimate-load indices (strength, buckling, caps, sandwich) kept this far below 1 (the
# rounding's and the repair's room), beside the mesh factors
INDEX_LIMIT = 1.0 / (1.0 + INDEX_RESERVE)  # the index bound: a margin 1/index − 1 of at least INDEX_RESERVE
MASS_TOLERANCE = 0.5  # kg: final.toml's deck masses and those its load cases were set for agree within this
MAX_PASSES = 4  # default --passes: optimisations, each from the last optimum for its final.toml's masses and the
# mesh factors of its final.toml
CHECK_MESH = "medium"  # default --check-mesh: the mesh on which each pass's final.toml's indices are checked
FACTOR_TOLERANCE = 0.005  # the mesh factors have settled when none grew by more than this in a pass
MESH_CHECKS = {"strength": "strength", "buckling": "buckling", "wrinkling": "wrinkling", "core_shear": "core_shear",
               "spar_cap": "strength"}  # each study check's rows in `aerotailor check` (the caps: zone spar_cap)
ACTIVE = 1e-3  # a constraint is active within this fraction of its limit's scale
TOLERANCE = 1e-4  # SLSQP's: the scaled objective's change between iterates (1 g of wing mass at ref 10 kg) and the
# scaled constraints' violation


class ObjectiveHistory(CaseRecorder):
    """The objective at every driver iteration, in memory: a SqliteRecorder would also store every system's
    options (the model's basis matrices and AICs, about a gigabyte for this model)."""

    def __init__(self, design: dict[str, np.ndarray | None], checkpoint=None) -> None:
        super().__init__(record_viewer_data=False)
        self.values: list[float] = []
        self.design, self.last = design, {}  # {design variable: flat indices or None (all)}; values at the last iterate
        self.checkpoint = checkpoint  # called after every iteration (writes iterate.toml)

    def record_metadata_system(self, system, run_number=None) -> None:
        pass

    def record_metadata_solver(self, solver, run_number=None) -> None:
        pass

    def record_iteration_driver(self, recording_requester, data, metadata) -> None:
        self.values += [float(v[0]) for k, v in data["output"].items() if k.endswith("mass.structural_mass")]
        print(f"evaluation {len(self.values)}: wing mass {self.values[-1]:.3f} kg", flush=True)
        values = recording_requester.get_design_var_values(driver_scaling=False)
        self.last = {name: values[name].copy() for name in self.design}
        if self.checkpoint is not None:
            self.checkpoint()

    def record_viewer_data(self, model_viewer_data) -> None:
        pass

    def record_derivatives_driver(self, recording_requester, data, metadata) -> None:
        pass


def _bounds(config, zone: str) -> tuple[np.ndarray, list[str]]:
    """The cured ply thickness (m) and the material of each ply of ``zone``'s laminate."""
    plies = config.laminates[config.zones[zone]]
    return np.array([config.materials[p.material].ply_thickness for p in plies]), [p.material for p in plies]


def _cores(config, zone: str) -> np.ndarray:
    """Which plies of ``zone``'s laminate are sandwich cores (an orthotropic material with E1 < CORE_MODULUS)."""
    return np.array([getattr(config.materials[p.material], "E1", np.inf) < CORE_MODULUS
                     for p in config.laminates[config.zones[zone]]])


def _controls(skip: set[str]) -> tuple[str, ...]:
    """The control settings whose flutter and roll the study constrains: fixed, and free unless skipped."""
    return ("fixed",) if "free" in skip else ("fixed", "free")


def _other_cases(config) -> tuple[str, ...]:
    """The config's mass cases other than the reference: their flutter is constrained too (controls fixed and
    free), in every problem the study builds (the passes, the repair, final.toml's re-analysis)."""
    return tuple(case.name for case in config.mass_cases if case.name != MASS_CASE)


def _balance_entries(stacking) -> list[int]:
    """The flat entries of A (1, 3, 3) that balance sets to zero: A16 and A26, or A16 alone when every ply is
    square-symmetric (a fabric, E1 = E2, G13 = G23: then A26 = −A16 at any angles, and the two equalities would be
    one, a singular constraint Jacobian)."""
    square = all(ply.E1 == ply.E2 and ply.G13 == ply.G23 for ply in stacking.plies)
    return [2] if square else [2, 5]


def _constraints(problem, data, n_level: int, limits, elevator: tuple[float, float], balanced: bool,
                 manoeuvres: list[int], stability: bool, effectiveness: bool, skip: set[str],
                 mesh_scale: dict[str, np.ndarray]) -> dict:
    """Each constraint's worst value, its limit and whether it is active (its value within ACTIVE of the limit);
    the indices times their mesh factors ``mesh_scale`` (:func:`entry_factors`)."""
    out = {}

    def entry(name: str, value: float, limit: float, scale: float) -> None:
        out[name] = {"value": float(value), "limit": float(limit), "active": bool(abs(value - limit) <= ACTIVE * scale)}

    for name, path in CHECKS.items():
        if name not in skip:
            entry(name, (mesh_scale[name] * problem.get_val(path).ravel()).max(), INDEX_LIMIT, 1.0)
    tip = np.concatenate([problem.get_val(f"g.{path}.tip_deflection", units="mm")[n_level:]
                          for path in _deformations(data)])
    entry("tip_deflection_mm", np.abs(tip).max(), limits.tip_deflection_mm, limits.tip_deflection_mm)
    twist = np.concatenate([problem.get_val(f"g.{path}.twist86", units="deg")[:n_level]
                            for path in _deformations(data)])
    entry("twist86_deg", np.abs(twist).max(), limits.twist86_deg, limits.twist86_deg)
    delta = problem.get_val("g.trim.elevator", units="deg")[manoeuvres]
    entry("elevator_down_deg", delta.max(), elevator[1], abs(elevator[1]))
    entry("elevator_up_deg", -delta.min(), -elevator[0], abs(elevator[0]))
    if effectiveness:  # ratio ≥ its minimum, as −ratio ≤ −minimum
        entry("roll_rate_ratio_negated", -problem.get_val("g.effectiveness.roll_rate_ratio")[0],
              -limits.roll_rate_ratio_min, limits.roll_rate_ratio_min)
    group = problem.model.g  # the other mass cases' flutter chains the problem holds, fixed and free
    free = group.options["free"]
    free_cases = tuple(free.cases) if free is not None and free.stability is not None else ()
    if stability:
        entry("flutter_ks", problem.get_val("g.flutter.ks")[0], 0.0, 1.0)
        for case in group.options["stability_cases"]:
            entry(f"flutter_{case}_ks", problem.get_val(f"g.flutter_{case}.ks")[0], 0.0, 1.0)
        entry("divergence_margin", problem.get_val("g.divergence.margin")[0], 0.0, 1.0)
    if "free" in _controls(skip):
        if stability:
            entry("flutter_free_ks", problem.get_val("g.flutter_free.ks")[0], 0.0, 1.0)
            for case in free_cases:
                entry(f"flutter_free_{case}_ks", problem.get_val(f"g.flutter_free_{case}.ks")[0], 0.0, 1.0)
        if effectiveness:
            entry("roll_rate_ratio_free_negated", -problem.get_val("g.effectiveness_free.roll_rate_ratio")[0],
                  -limits.roll_rate_ratio_min, limits.roll_rate_ratio_min)
    if balanced:
        stiffness = [problem.get_val(f"g.zone{z}.A")[0] for z in range(len(data.zone_names))]
        ratio = [np.abs(a[[0, 1], [2, 2]]).max() / a[0, 0] for a in stiffness]
        entry("balance_A16_A26_over_A11", max(ratio), 0.0, 1.0)
    return out


def _design(problem, data) -> tuple[list[np.ndarray], list[np.ndarray], np.ndarray]:
    """The ply thicknesses (m) and angles (deg) of every zone and the caps' thickness (m) in ``problem``."""
    return ([problem.get_val(f"g.zone{z}.ply_thickness", units="m")[0].copy() for z in range(len(data.zone_names))],
            [problem.get_val(f"g.zone{z}.ply_angle", units="deg")[0].copy() for z in range(len(data.zone_names))],
            problem.get_val("g.caps.thickness", units="m").copy())


def _check_zones(data) -> dict[str, list[str]]:
    """Per study check (CHECKS) the zone of each of a checked point's entries."""
    return {"strength": list(data.zone_names),
            "buckling": [data.zone_names[z] for z in data.checks.panel_zones],
            "wrinkling": [data.zone_names[z] for z in data.checks.sandwich_zones],
            "core_shear": [data.zone_names[z] for z in data.checks.sandwich_zones],
            "spar_cap": ["spar_cap"]}


def entry_factors(data, factors: dict[str, float]) -> dict[str, np.ndarray]:
    """Per study check (CHECKS) the mesh factor of each of its entries (checked point-major, as the group gathers
    them): ``factors`` {"check/zone": factor} (:func:`mesh_factors`; 1 where absent)."""
    n_points = len(data.checks.points) + sum(len(case.checks.points) for case in data.mass_cases
                                             if case.checks is not None)
    return {name: np.tile([factors.get(f"{MESH_CHECKS[name]}/{zone}", 1.0) for zone in names], n_points)
            for name, names in _check_zones(data).items()}


def study_indices(problem, data) -> dict[str, float]:
    """The study model's largest index of each check and zone over its checked points, keyed as
    :func:`mesh_indices`."""
    out = {}
    for name, names in _check_zones(data).items():
        largest = problem.get_val(CHECKS[name]).reshape(-1, len(names)).max(axis=0)
        out.update({f"{MESH_CHECKS[name]}/{zone}": float(v) for zone, v in zip(names, largest, strict=True)})
    return out


def mesh_indices(config_path: Path, mesh: str, out: Path) -> dict[str, float]:
    """``aerotailor check``'s ultimate-load indices of ``config_path``'s glider on ``mesh`` ({"check/zone": the
    zone's largest over every mass case's limit load cases}: strength, buckling, wrinkling, core shear; the spar
    caps as "strength/spar_cap"), its load cases alone (no flutter)."""
    from aerotailor.glider.check import load_margins
    from aerotailor.glider.mesh import build_glider_mesh
    from aerotailor.glider.stability import CLEARANCE_FACTOR

    config = load_config(config_path)
    names = [case.name for case in config.mass_cases]
    loads = load_margins(config, mesh, out, names, build_glider_mesh(config, mesh),
                         CLEARANCE_FACTOR * config.envelope.vd_kmh)
    return {f"{m.check}/{m.zone}": float(m.value) for m in loads.margins
            if m.check in set(MESH_CHECKS.values()) and m.unit == "index"}


def mesh_factors(coarse: dict[str, float], fine: dict[str, float], factors: dict[str, float]) -> dict[str, float]:
    """The mesh factors of each check and zone: the finer mesh's index (``fine``, the check's) over the study
    model's (``coarse``, :func:`study_indices` of the same design; at least 1: the study's indices are not relaxed
    where the finer mesh gives less), the largest of ``factors``' and these."""
    out = dict(factors)
    for key, value in fine.items():
        if key in coarse and coarse[key] > 0 and np.isfinite(value) and np.isfinite(coarse[key]):
            out[key] = max(out.get(key, 1.0), value / coarse[key])
    return out


def _deformations(data) -> list[str]:
    """The DeflectionComps of the mass cases: the reference case's, then each other case's."""
    return ["deformation"] + [f"deformation_{case.name}" for case in data.mass_cases]


def _exceeded(constraints: dict) -> list[str]:
    """The constraints whose value lies beyond their limit by more than ACTIVE of its scale."""
    return [name for name, c in constraints.items() if c["value"] > c["limit"] + ACTIVE * max(abs(c["limit"]), 1.0)]


def _state(problem, data, names, n_level, constraints) -> dict:
    return {"objective": float(problem.get_val("g.mass.structural_mass", units="kg")[0]),
            "objective_name": "wing mass: skin laminates and spar caps (kg)",
            "cap_mass_kg": float(data.caps.area @ problem.get_val("g.caps.mass_per_area", units="kg/m**2")),
            "cap_thickness_mm": problem.get_val("g.caps.thickness", units="mm").tolist(),
            "active": sorted(name for name, c in constraints.items() if c["active"]),
            "feasible": not _exceeded(constraints),
            "constraints": constraints,
            "points": names, "tip_deflection_mm": problem.get_val("g.deformation.tip_deflection", units="mm").tolist(),
            "twist86_deg": problem.get_val("g.deformation.twist86", units="deg").tolist(),
            "mass_cases": {case.name: {
                "tip_deflection_mm": problem.get_val(f"g.deformation_{case.name}.tip_deflection", units="mm").tolist(),
                "twist86_deg": problem.get_val(f"g.deformation_{case.name}.twist86", units="deg").tolist()}
                for case in data.mass_cases},
            "elevator_deg": problem.get_val("g.trim.elevator", units="deg").tolist(),
            "strength": problem.get_val(CHECKS["strength"]).reshape(-1, len(data.zone_names)).tolist(),
            "buckling": problem.get_val(CHECKS["buckling"]).reshape(-1, len(data.checks.panel_zones)).tolist(),
            "wrinkling": problem.get_val(CHECKS["wrinkling"]).reshape(-1, len(data.checks.sandwich_zones)).tolist(),
            "core_shear": problem.get_val(CHECKS["core_shear"]).reshape(-1, len(data.checks.sandwich_zones)).tolist(),
            "spar_cap": problem.get_val(CHECKS["spar_cap"]).ravel().tolist()}


def final_override(config, thickness: list[np.ndarray], angle: list[np.ndarray], zones: tuple[str, ...],
                   caps: np.ndarray | None = None,
                   mass_change: float | None = None) -> tuple[str, list[np.ndarray], np.ndarray | None]:
    """The config override of a design: the [wing] zone keys of ``config`` (with ``caps``, the spar caps' thickness
    at the stations in m, ``spar_cap_thickness_m`` rounded up to CAP_ROUND_MM; with ``mass_change``, the design's
    laminates and caps less the config's in kg for both wings, ``component_mass_kg.wing`` raised by half of it, so
    that the deck's wing non-structural mass, the configured wing mass less its laminates and bars, stays the
    config's as in the study's model), per zone a laminate
    ``tailored_{zone}`` of its plies, each rounded up to whole cured plies of its material (ply k of thickness t_k:
    ⌈t_k / t_ply − 1e-6⌉ plies at its angle; a core to whole millimetres, one ply of a material ``{core}_{n}mm`` with
    the core's properties), and the zones on them; the rounded thicknesses (per zone, per design ply) and caps."""
    wing = config.wing
    lines = ["# The tailoring study's optimum, plies rounded up to whole cured plies; use with --config.",
             "[wing]", f"skin_zones_y_m = {list(wing.skin_zones_y_m)}",
             f"skin_surfaces_apart = {str(wing.skin_surfaces_apart).lower()}",
             f"skin_balanced = {str(wing.skin_balanced).lower()}"]
    rounded_caps = None
    if caps is not None:
        rounded_caps = 1e-3 * CAP_ROUND_MM * np.ceil(1e3 * np.asarray(caps) / CAP_ROUND_MM - 1e-6)
        lines.append(f"spar_cap_thickness_m = {[round(float(t), 6) for t in rounded_caps]}")
    lines += ["", "[laminates]"]
    rounded, cores = [], {}
    for zone, t, a in zip(zones, thickness, angle, strict=True):
        cured, materials = _bounds(config, zone)
        core = _cores(config, zone)
        count = np.maximum(np.ceil(np.asarray(t) / cured - 1e-6), 1).astype(int)
        millimetres = np.ceil(1e3 * np.asarray(t) - 1e-6).astype(int)
        for k in np.flatnonzero(core):  # a core of another thickness than its material's: a material of its own
            if abs(1e-3 * millimetres[k] - cured[k]) > 1e-9:
                cores[f"{materials[k]}_{millimetres[k]}mm"] = (materials[k], 1e-3 * millimetres[k])
                materials[k], cured[k] = f"{materials[k]}_{millimetres[k]}mm", 1e-3 * millimetres[k]
            count[k] = 1
        rounded.append(count * cured)
        plies = [f'["{m}", {float(x):.4f}]' for m, x, n in zip(materials, a, count, strict=True) for _ in range(n)]
        lines.append(f"tailored_{zone} = [{', '.join(plies)}]")
    lines += ["", "[zones]"] + [f'{zone} = "tailored_{zone}"' for zone in zones]
    if mass_change is not None:
        lines += ["", "[component_mass_kg]", f"wing = {config.component_mass_kg.wing + 0.5 * mass_change:.4f}"]
    lines += _control_surfaces(config)
    for name, (base, t) in sorted(cores.items()):
        fields = {**dataclasses.asdict(config.materials[base]), "ply_thickness": t}
        lines += ["", f"[materials.{name}]"] + [f"{key} = {value!r}" for key, value in fields.items()
                                                 if value is not None]
    return "\n".join(lines) + "\n", rounded, rounded_caps


@dataclasses.dataclass
class Pass:
    """One optimisation at fixed load cases: its problem, data, flight points and outcome."""

    problem: om.Problem
    data: object
    names: list[str]
    n_level: int
    state: tuple
    history: ObjectiveHistory
    initial: dict | None  # the state at the G18's laminates (with ``baseline``)
    final: dict
    failure: str | None
    started: dict | None  # the state at ``start`` (the repair's)


def _optimise(args, config, skip: set[str], masses: dict[str, float], out: Path,
              start: tuple | None, factors: dict[str, float], angles_only: bool = False,
              baseline: bool = False) -> Pass:
    """SLSQP on the sizing model whose limit load cases are set for ``masses`` (kg per mass case), from the G18's
    laminates or from ``start`` (thicknesses, angles, caps of an earlier pass), each index entry bounded by
    INDEX_LIMIT over its mesh factor (``factors``: :func:`mesh_factors`); iterate.toml after each iteration.
    ``angles_only``: the ply angles alone designed, the thicknesses and caps held at ``start``'s (the mass fixed:
    SLSQP then takes the least step to the constraints, the repair of a rounded design); ``baseline``: the state at
    the G18's laminates analysed first (``initial``; otherwise None)."""
    driver = om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=args.maxiter, tol=TOLERANCE, disp=True)
    others = _other_cases(config)
    problem, data, names, n_level = build_design_problem(out, args.mesh, driver, "stability" not in skip,
                                                         effectiveness="effectiveness" not in skip, masses=masses,
                                                         controls=_controls(skip), stability_mass_cases=others,
                                                         free_mass_cases=others)
    model = problem.model
    limits, envelope = config.limits, config.envelope
    manoeuvres = list(range(n_level)) + [n_level + k for k, name in enumerate(names[n_level:])
                                         if not name.startswith("gust")]
    designed = {}  # {design variable: its flat indices, None for all}
    for z, zone in enumerate(data.zone_names):
        cured, _ = _bounds(config, zone)
        core = _cores(config, zone)
        lower = np.where(core, 1e-3 * CORE_MM[0], cured)
        upper = np.where(core, 1e-3 * CORE_MM[1], MAX_PLIES * cured)
        if not angles_only:
            model.add_design_var(f"g.zone{z}.ply_thickness", lower=lower[None], upper=upper[None],
                                 ref=cured[None], units="m")
            designed[f"g.zone{z}.ply_thickness"] = None
        angles = np.flatnonzero(~core)
        model.add_design_var(f"g.zone{z}.ply_angle", indices=angles, flat_indices=True, lower=-90.0, upper=90.0,
                             ref=45.0, units="deg")
        designed[f"g.zone{z}.ply_angle"] = angles
        if config.wing.skin_balanced:  # A16 = A26 = 0, relative to the baseline's A11
            a11 = float(data.stackings[z].properties(data.thickness[z][None], data.angle[z][None]).A[0, 0, 0])
            model.add_constraint(f"g.zone{z}.A", indices=_balance_entries(data.stackings[z]), flat_indices=True,
                                 equals=0.0, ref=a11, units="N/m")
    cap0 = data.caps.thickness0
    if not angles_only:
        model.add_design_var("g.caps.thickness", lower=1e-3 * CAP_MM[0], upper=1e-3 * CAP_MM[1], ref=cap0,
                             units="m")
        designed["g.caps.thickness"] = None
    model.add_objective("g.mass.structural_mass", ref=10.0, units="kg")
    scale = entry_factors(data, factors)
    for name, path in CHECKS.items():
        if name not in skip:
            model.add_constraint(path, upper=INDEX_LIMIT / scale[name])
    for path, case in zip(_deformations(data), [None, *data.mass_cases], strict=True):
        n_points = len(names) if case is None else len(case.flights)
        if n_points > n_level:  # a case with limit load cases
            model.add_constraint(f"g.{path}.tip_deflection", indices=list(range(n_level, n_points)),
                                 lower=-limits.tip_deflection_mm, upper=limits.tip_deflection_mm, ref=1000.0,
                                 units="mm")
        model.add_constraint(f"g.{path}.twist86", indices=list(range(n_level)), lower=-limits.twist86_deg,
                             upper=limits.twist86_deg, units="deg")
    model.add_constraint("g.trim.elevator", indices=manoeuvres, lower=envelope.elevator_deg[0],
                         upper=envelope.elevator_deg[1], ref=10.0, units="deg")
    if "stability" not in skip:
        for suffix in ("", *(f"_{case}" for case in others)):
            model.add_constraint(f"g.flutter{suffix}.ks", upper=0.0, ref=0.01)
        model.add_constraint("g.divergence.margin", upper=0.0)
    if "effectiveness" not in skip:
        model.add_constraint("g.effectiveness.roll_rate_ratio", lower=limits.roll_rate_ratio_min)
    if "free" in _controls(skip):
        if "stability" not in skip:
            for suffix in ("", *(f"_{case}" for case in others)):
                model.add_constraint(f"g.flutter_free{suffix}.ks", upper=0.0, ref=0.01)
        if "effectiveness" not in skip:
            model.add_constraint("g.effectiveness_free.roll_rate_ratio", lower=limits.roll_rate_ratio_min)

    def checkpoint() -> None:
        """iterate.toml: the override of the last iterate (as final.toml), for a run stopped before its end."""
        thickness, angle, caps = _design(problem, data)
        _, rounded, rounded_caps = final_override(config, thickness, angle, data.zone_names, caps)
        n = len(data.zone_names)
        mass = sum(area * float(stacking.properties(t[None], a[None]).mass_per_area[0])
                   for area, stacking, t, a in zip(data.zone_area[:n], data.stackings, rounded, angle, strict=True))
        mass += float(data.caps.area @ (data.caps.density * rounded_caps))
        change = mass - float(data.zone_area @ data.mass_per_area0)
        text, _, _ = final_override(config, thickness, angle, data.zone_names, caps, change)
        (args.out / "iterate.toml").write_text(text)

    history = ObjectiveHistory(designed, checkpoint)
    problem.driver.add_recorder(history)
    problem.driver.recording_options["includes"] = ["g.mass.structural_mass"]
    problem.driver.recording_options["record_inputs"] = False
    problem.setup()  # mode "auto": reverse when the constraints' entries are fewer than the design variables'
    state = (problem, data, n_level, limits, tuple(envelope.elevator_deg), config.wing.skin_balanced, manoeuvres,
             "stability" not in skip, "effectiveness" not in skip, skip, scale)
    initial = started = None
    if baseline:
        problem.run_model()
        initial = _state(problem, data, names, n_level, _constraints(*state))
    if start is not None:
        _set_design(problem, data, *start)
    if angles_only:
        problem.run_model()
        started = _state(problem, data, names, n_level, _constraints(*state))
    failure = None
    try:
        problem.run_driver()
    except om.AnalysisError as exc:  # a step the model cannot analyse (a PK root that does not converge): the last
        failure = str(exc)  # iterate the driver recorded is the result
        for name, value in history.last.items():
            full = problem.get_val(name).copy()
            full.flat[slice(None) if designed[name] is None else designed[name]] = value
            problem.set_val(name, full)
    problem.run_model()
    final = _state(problem, data, names, n_level, _constraints(*state))
    return Pass(problem, data, names, n_level, state, history, initial, final, failure, started)


def _set_design(problem, data, thickness: list[np.ndarray], angle: list[np.ndarray], caps: np.ndarray) -> None:
    for z in range(len(data.zone_names)):
        problem.set_val(f"g.zone{z}.ply_thickness", thickness[z][None], units="m")
        problem.set_val(f"g.zone{z}.ply_angle", angle[z][None], units="deg")
    problem.set_val("g.caps.thickness", caps, units="m")


def _control_surfaces(config) -> list[str]:
    """The config's control surfaces as TOML arrays of tables (an override's lists replace the G18's): the circuits
    and balance the design was sized with go with its laminates."""
    lines = []
    for part, span_key in (("wing", "y_m"), ("htail", "y_m"), ("fin", "z_m")):
        for control in getattr(config, part).control_surfaces:
            lines += ["", f"[[{part}.control_surface]]", f'name = "{control.name}"',
                      f"{span_key} = {[float(v) for v in control.span_m]}", f"hinge = {control.hinge!r}",
                      f"mass_balance = {control.mass_balance!r}"]
            for key in ("circuit_stiffness_nm_per_rad", "balance_arm_m"):
                if getattr(control, key) is not None:
                    lines.append(f"{key} = {getattr(control, key)!r}")
    return lines


def _iterations(problem) -> int:
    """The driver's iterations of its last run (SciPy's count, or OpenMDAO's when SciPy gave none)."""
    return int((problem.driver._scipy_optimize_result or {}).get("nit", problem.driver.result.iter_count))


def _violation(state: dict) -> float:
    """The largest constraint violation of ``state``, relative to each limit's scale (≤ 0: feasible)."""
    return max((c["value"] - c["limit"]) / max(abs(c["limit"]), 1.0) for c in state["constraints"].values())


def _earlier(path: Path) -> tuple[tuple, dict[str, float], dict[str, float]]:
    """An earlier run's continuous optimum (thicknesses, angles, caps), its last pass's final.toml masses and the
    mesh factors it found."""
    try:
        earlier = json.loads(path.read_text())
        design, zones = earlier["design"], earlier["zones"]
        start = ([1e-3 * np.array(design[z]["thickness_mm"]) for z in zones],
                 [np.array(design[z]["angle_deg"]) for z in zones],
                 1e-3 * np.array(design["spar_caps"]["thickness_mm"]))
        passes = earlier["optimizer"].get("passes")
    except (OSError, ValueError, KeyError, IndexError) as exc:
        raise InputError(f"{path}: not a tailor_wing results.json with design and optimizer ({exc})") from exc
    if passes:
        return (start, dict(passes[-1]["final_toml_masses_kg"]),
                dict(passes[-1].get("mesh_check", {}).get("factors_after", {})))
    return start, deck_masses(path.parent / "final.toml", path.parent / "final_toml" / "masses"), {}  # one pass


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--maxiter", type=int, default=40, help="SLSQP's iterations per pass")
    parser.add_argument("--mesh", default="coarse", choices=("coarse", "medium"))
    parser.add_argument("--without", nargs="*", default=[], choices=("strength", "buckling", "spar_cap", "wrinkling",
                                                                  "core_shear", "stability", "effectiveness",
                                                                  "free"),
                        help="leave these constraints out (to study the others; free: the controls-free flutter "
                        "and roll)")
    parser.add_argument("--passes", type=int, default=MAX_PASSES, help="at most this many optimisations, each for "
                        "the load cases of the last one's final.toml masses")
    parser.add_argument("--start", type=Path, help="an earlier run's results.json: start from its optimum with its "
                        "last pass's load-case masses and mesh factors")
    parser.add_argument("--check-mesh", default=CHECK_MESH, choices=("medium", "none"),
                        help="check each pass's final.toml's ultimate-load indices on this mesh too and size the "
                        "next pass for the difference (none: the study's mesh alone)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    clock = time.perf_counter()
    skip = set(args.without)
    config = load_config(ZONES_TOML)
    if args.start is None:
        start, masses, factors = None, deck_masses(ZONES_TOML, args.out / "structure" / "masses", args.mesh), {}
    else:
        start, masses, factors = _earlier(args.start)
    check_mesh = None if args.check_mesh == "none" or args.check_mesh == args.mesh else args.check_mesh
    passes, counts, history, baseline = [], [], [], None
    for number in range(1, max(args.passes, 1) + 1):
        run = problem = data = None  # the last pass's problem released before the next is built (4-5 GB each)
        run = _optimise(args, config, skip, masses, args.out / ("structure" if number == 1 else f"pass{number}"),
                        start, factors, baseline=baseline is None)
        baseline = run.initial if baseline is None else baseline  # the G18's laminates: every pass builds on them
        problem, data = run.problem, run.data
        thickness, angle, caps = _design(problem, data)
        _, rounded, rounded_caps = final_override(config, thickness, angle, data.zone_names, caps)
        _set_design(problem, data, rounded, angle, rounded_caps)  # the override's mass (exact in the design model)
        problem.run_model()
        rounded_indices = study_indices(problem, data)
        mass_change = float(problem.get_val("g.mass.structural_mass", units="kg")[0]) - baseline["objective"]
        text, _, _ = final_override(config, thickness, angle, data.zone_names, caps, mass_change)
        (args.out / "final.toml").write_text(text)
        rounded_masses = deck_masses(args.out / "final.toml", args.out / "final_toml" / "masses", args.mesh)
        result = problem.driver.result
        counts.append((int(result.model_evals), int(result.deriv_evals), float(result.runtime)))
        history += run.history.values
        passes.append({"load_case_masses_kg": masses, "final_toml_masses_kg": rounded_masses,
                       "objective_kg": run.final["objective"], "iterations": _iterations(problem),
                       "message": str((problem.driver._scipy_optimize_result or {}).get("message", ""))})
        start, used = (thickness, angle, caps), factors
        sized = True
        if check_mesh is not None:  # final.toml's indices on the finer mesh: the next pass sized for their ratio
            fine = mesh_indices(args.out / "final.toml", check_mesh, args.out / "final_toml" / "mesh_check")
            cleared = all(value <= 1.0 for value in fine.values())
            factors = mesh_factors(rounded_indices, fine, factors)
            sized = cleared or all(factors[k] <= (1.0 + FACTOR_TOLERANCE) * used.get(k, 1.0) for k in factors)
            passes[-1]["mesh_check"] = {"mesh": check_mesh, "cleared": cleared, "indices": fine,
                                        "study_indices": rounded_indices, "factors_used": used,
                                        "factors_after": factors, "sized": sized}
            print(f"pass {number}: final.toml on the {check_mesh} mesh: largest index {max(fine.values()):.4f} "
                  f"({max(fine, key=fine.get)}), {'cleared' if cleared else 'not cleared'}; the mesh factors "
                  f"{'held' if sized else 'grew'}", flush=True)
        converged = max(abs(rounded_masses[k] - masses[k]) for k in masses) <= MASS_TOLERANCE and sized
        if converged or run.failure is not None:
            break
        masses = rounded_masses
    # the rounded design's angles repaired at its fixed plies and caps (the rounding breaks the balance and moves
    # the indices: docs/validation.md §17.3), for final.toml's load cases; kept if it violates less
    try:
        repair = _optimise(args, config, skip, rounded_masses, args.out / "repair", (rounded, angle, rounded_caps),
                           used, angles_only=True)
    except Exception as exc:  # noqa: BLE001 - recorded; final.toml stays the rounded optimum
        repaired = {"used": False, "failure": f"{type(exc).__name__}: {exc}"}
    else:
        repaired = {"violation_before": _violation(repair.started), "violation_after": _violation(repair.final),
                    "iterations": _iterations(repair.problem), "failure": repair.failure}
        repaired["used"] = repaired["violation_after"] < repaired["violation_before"]
    if repaired["used"]:
        angle = _design(repair.problem, repair.data)[1]
        text, _, _ = final_override(config, thickness, angle, data.zone_names, caps, mass_change)
        (args.out / "final.toml").write_text(text)
    repair = None  # released before final.toml's model is built
    problem, data, names, n_level, state = run.problem, run.data, run.names, run.n_level, run.state
    outcome = problem.driver.result
    scipy_result = problem.driver._scipy_optimize_result or {}  # SciPy's OptimizeResult (a dict)
    # final.toml re-analysed in full: its own deck (the caps' I1 and J, cubic in t, as built), as --config runs it,
    # its load cases for its own deck's masses, as `aerotailor check` sets them
    full, full_data, _, _ = build_design_problem(args.out / "final_toml", args.mesh, None, "stability" not in skip,
                                                 config_path=args.out / "final.toml",
                                                 effectiveness="effectiveness" not in skip,
                                                 masses=passes[-1]["final_toml_masses_kg"], controls=_controls(skip),
                                                 stability_mass_cases=_other_cases(config),
                                                 free_mass_cases=_other_cases(config))
    full.setup()
    full.run_model()
    rounded_state = _state(full, full_data, names, n_level, _constraints(full, full_data, *state[2:]))
    runtime = time.perf_counter() - clock
    message = str(scipy_result.get("message", outcome.exit_status)) if run.failure is None else \
        f"stopped: {run.failure}"
    optimizer = {"success": bool(outcome.success) and run.failure is None, "message": message,
                 "iterations": sum(p["iterations"] for p in passes), "passes": passes,
                 "model_evaluations": sum(c[0] for c in counts), "derivative_evaluations": sum(c[1] for c in counts),
                 "driver_runtime_s": round(sum(c[2] for c in counts), 1),
                 "study_runtime_s": round(runtime, 1), "derivative_mode": problem._mode,
                 "n_design_variables": int(sum(m["size"] for m in problem.driver._designvars.values())),
                 "n_constraints": int(sum(m["size"] for m in problem.driver._cons.values()))}
    design = {zone: {"thickness_mm": (1e3 * t).tolist(), "angle_deg": a.tolist(),
                     "rounded_thickness_mm": (1e3 * r).tolist(), "final_toml_angle_deg": b.tolist()}
              for zone, t, a, r, b in zip(data.zone_names, thickness, start[1], rounded, angle, strict=True)}
    design["spar_caps"] = {"y_m": data.caps.y.tolist(), "thickness_mm": (1e3 * caps).tolist(),
                           "rounded_thickness_mm": (1e3 * rounded_caps).tolist()}
    _figure(args.out, history)
    limits, envelope = config.limits, config.envelope
    optimizer["repair"] = repaired
    result = {"initial": baseline, "final": run.final, "final_toml": rounded_state, "optimizer": optimizer,
              "design": design, "zones": list(data.zone_names), "without": sorted(skip),
              "limits": {"tip_deflection_mm": limits.tip_deflection_mm, "twist86_deg": limits.twist86_deg,
                         "elevator_deg": list(envelope.elevator_deg),
                         "roll_rate_ratio_min": limits.roll_rate_ratio_min, "core_mm": list(CORE_MM),
                         "cap_mm": list(CAP_MM), "index_reserve": INDEX_RESERVE, "mesh_factors": used},
              "flight_points": [{"name": n, "speed_kmh": f.speed_kmh, "nz": f.n_z} for n, f in
                                zip(names, data.flights, strict=True)],
              "checked_points": list(data.checks.points), "ultimate_factor": data.checks.ultimate,
              "history_kg": history, "files": {"convergence_png": "convergence.png", "final_toml": "final.toml"}}
    write_json(args.out / "results.json", result)
    print(f"wing mass {baseline['objective']:.3f} kg -> {run.final['objective']:.3f} kg (final.toml "
          f"{rounded_state['objective']:.3f} kg), feasible {run.final['feasible']} ({optimizer['message']}), "
          f"{len(passes)} passes, {runtime:.0f} s; wrote {args.out / 'results.json'}")
    over = _exceeded(rounded_state["constraints"])  # the rounded design's own re-analysis: said, not left to
    if over:  # results.json alone
        print(f"final.toml (plies rounded up, angles repaired) exceeds the study's limits in {', '.join(over)} "
              "(results.json final_toml); aerotailor check --config final.toml says by how much")


def _figure(out: Path, history: list) -> None:
    from matplotlib.figure import Figure

    figure = Figure(figsize=(6, 4), layout="constrained")
    ax = figure.subplots()
    ax.plot(np.arange(len(history)), history, marker="o", ms=3)
    ax.set_xlabel("driver iteration")
    ax.set_ylabel("wing mass: skins, webs, ribs and spar caps (kg)")
    ax.grid(alpha=0.3)
    save_figure(out / "convergence.png", figure)


if __name__ == "__main__":
    main()
