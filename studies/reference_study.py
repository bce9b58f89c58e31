"""The reference study's findings (DESIGN §4) against the G18, with the runs that show why they differ.

Two kinds of run on the coarse G18, level flight (n_z = 1) and the n_z = 4 pull-up:

- the study's method beside ours: the modal-subspace trim on the first 10, 15 and 20 symmetric elastic
  modes (control surfaces locked at zero, flaps neutral) and the trim on the whole structure (converged);
- G18 variants that change one property at a time (airfoil camber, i.e. the zero-lift pitching moment;
  geometric washout; spar-cap bending stiffness; skin torsional stiffness; the torsion box's chordwise
  position, i.e. the shear centre; wing incidence; CG), each a config override written as TOML into the
  output folder and trimmed on the whole structure, elastic and rigid.

Besides trim.csv's outputs, per level-flight point: the right wing's centre of lift (fraction of the
semi-span, from the lattice's box loads of the trimmed state), the tail's lift, and per variant the first
symmetric bending frequency, the flexural axis near the tip (the chord point of the tip rib where a
vertical force leaves the 86 % rib untwisted) and the section's thin-airfoil Cm0 and zero-lift angle.

Writes reference_study.csv (one row per variant, method, speed, n_z and model), results.json,
reference_study.png (tip deflection and twist at 86 % span against speed), span_loading.png and tables.md
(the tables of docs/reference_study.md).
"""

from __future__ import annotations

import argparse
import copy
import json
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.linalg as la
from scipy.integrate import trapezoid

from aerotailor.aero.derivatives import normalwash_alpha, normalwash_pitch_rate
from aerotailor.aero.gaf import force_points
from aerotailor.aero.spline import spline_dofs
from aerotailor.aero.vlm import aic
from aerotailor.aeroelastic.flight import SEA_LEVEL_SPEED_OF_SOUND, FlightCondition, G, pitch_rate_hat
from aerotailor.cli.speeds import parse_speeds
from aerotailor.glider.config import default_tables
from aerotailor.glider.lattice import glider_lattice
from aerotailor.glider.lifting_surface import wing_planform, wing_surface
from aerotailor.glider.model import build_glider
from aerotailor.glider.normalwash import camber_and_twist, control_rotation
from aerotailor.glider.splines import glider_splines
from aerotailor.glider.sweep import direct_sweep, sweep
from aerotailor.glider.tailoring import TailoringData, build_tailoring_data
from aerotailor.glider.trim_model import _rib_pairs, build_trim_model
from aerotailor.post.files import save_figure, write_csv, write_json, write_text
from aerotailor.structure.assembly import mass_matrix
from aerotailor.structure.mass_properties import mass_properties

RIGHT_WING = ("wing", "flap_right", "aileron_right")
COLUMNS = ("variant", "method", "speed_kmh", "nz", "model", "CL", "alpha_deg", "elevator_deg", "tip_deflection_mm",
           "twist86_deg", "tailboom_deg", "root_bending_Nm", "wing_lift_centre", "tail_lift_N", "error")
MODAL_COUNTS = (10, 15, 20)
COLOURS = ("C0", "C1", "C2", "C3", "C4", "C5", "C6", "C8", "C9", "C7", "m")  # the baseline is black
STUDY_PULLUP_TIP = ((150.0, 426.0), (280.0, 526.0))  # DESIGN §4: the study's n_z = 4 tip deflection (km/h, mm)
STUDY_TWIST_POSITIVE_KMH = 104.0  # DESIGN §4: the study's twist at 86 % span is leading edge up above this speed
RIGID_CHECK_KMH = 145.0  # the study's rigid trim point (α = 0, elevator 0), added to the level speeds
_AIC_FACTORS: dict = {}  # (lattice, Mach) -> LU of A_jj


@dataclass(frozen=True)
class Variant:
    name: str
    change: str  # what differs from the G18
    isolates: str  # the property whose effect it shows
    override: dict  # the config override (tables merge, lists replace)


def variants(base: dict) -> list[Variant]:
    """The baseline and the one-property variants, their overrides built from the shipped config."""
    wing = base["wing"]
    caps = [3.0 * t for t in wing["spar_cap_thickness_m"]]
    forward = copy.deepcopy(wing["control_surface"])
    for control in forward:
        control["hinge"] = 0.55
    pilot_aft = copy.deepcopy(base["mass_item"])
    for item in pilot_aft:
        if item["name"] == "pilot":
            item["xyz_m"][0] += 0.25
    skins = {}
    for zone in ("wing_skin_inner", "wing_skin_mid", "wing_skin_outer"):  # every carbon ±45° ply doubled
        skins[zone] = [ply for ply in base["laminates"][zone]
                       for _ in range(2 if ply[0] == "carbon_fabric" and abs(ply[1]) == 45.0 else 1)]
    none = [0.0] * len(wing["twist_deg"])
    return [
        Variant("baseline", "the G18 as shipped", "-", {}),
        Variant("no_camber", f"camber {wing['camber']:g} -> 0 (symmetric section)",
                "zero-lift moment Cm0 -> 0", {"wing": {"camber": 0.0}}),
        Variant("no_washout", f"washout {wing['twist_deg']} -> 0", "geometric washout",
                {"wing": {"twist_deg": none}}),
        Variant("no_camber_no_washout", "camber 0 and washout 0", "both at once",
                {"wing": {"camber": 0.0, "twist_deg": none}}),
        Variant("reflex", f"camber {wing['camber']:g} -> -0.01 (reflexed mean line)", "Cm0 > 0",
                {"wing": {"camber": -0.01}}),
        Variant("caps_x3", "spar-cap thickness x3", "bending stiffness EI",
                {"wing": {"spar_cap_thickness_m": caps}}),
        Variant("skins_torsion", "carbon ±45° skin plies doubled", "torsional stiffness GJ",
                {"laminates": skins}),
        Variant("box_forward", f"front spar {wing['front_spar']:g} -> 0.12, flaperon hinge "
                f"{wing['control_surface'][0]['hinge']:g} -> 0.55 (torsion box 12-55 % chord)",
                "shear centre moved forward", {"wing": {"front_spar": 0.12, "control_surface": forward}}),
        Variant("incidence_minus1", f"wing incidence {wing['incidence_deg']:g} -> {wing['incidence_deg'] - 1:g} deg",
                "wing incidence", {"wing": {"incidence_deg": wing["incidence_deg"] - 1.0}}),
        Variant("cg_aft", "pilot 0.25 m aft", "CG position", {"mass_item": pilot_aft}),
        Variant("caps_x3_no_camber_no_washout", "spar caps x3, camber 0 and washout 0",
                "the causes found, together", {"wing": {"spar_cap_thickness_m": caps, "camber": 0.0,
                                                        "twist_deg": none}}),
    ]


def toml_text(table: dict, path: tuple[str, ...] = ()) -> str:
    """A config override as TOML: scalars and lists first, then sub-tables, then arrays of tables."""
    def value(v) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, int | float):
            return repr(float(v)) if isinstance(v, float) else str(v)
        if isinstance(v, str):
            return json.dumps(v)
        return "[" + ", ".join(value(x) for x in v) + "]"

    scalars = {k: v for k, v in table.items() if not isinstance(v, dict) and not _array_of_tables(v)}
    lines = [f"{k} = {value(v)}" for k, v in scalars.items()]
    for key, sub in table.items():
        if isinstance(sub, dict):
            lines += ["", f"[{'.'.join((*path, key))}]", toml_text(sub, (*path, key))]
    for key, items in table.items():
        if _array_of_tables(items):
            for item in items:
                lines += ["", f"[[{'.'.join((*path, key))}]]", toml_text(item, (*path, key))]
    text = "\n".join(lines).strip("\n")
    return text + "\n" if not path else text


def _array_of_tables(v) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


class Lift:
    """Box loads of a trimmed state: Δc_p = A_jj⁻¹ (D_s u_a + w_α α + w_q q̂ + w_δ δ + w_0); the lift of each box
    q∞ A Δc_p N_z. The AIC's LU per lattice and Mach number is kept for the other variants."""

    def __init__(self, glider, data: TailoringData) -> None:
        self.lattice, groups = glider_lattice(glider.config)
        lattice = self.lattice
        g_kg, d_jg, _ = glider_splines(glider.mesh, glider.model, lattice)
        self.d_s = d_jg[:, spline_dofs(g_kg, d_jg)].toarray()
        cg = mass_properties(glider.model.points, mass_matrix(glider.model)).cg  # as the trim's q̂ column
        self.inputs = np.column_stack([normalwash_alpha(lattice), normalwash_pitch_rate(lattice, cg, data.chord),
                                       control_rotation(lattice, groups, "elevator"),
                                       camber_and_twist(glider.config, lattice)])
        points = force_points(lattice)
        self.y = points[:, 1]
        self.right = np.isin(groups, RIGHT_WING) & (points[:, 1] > 0)
        self.tail = np.isin(groups, ("htail", "elevator"))
        self.key = hash(lattice.corners.tobytes())

    def box_lift(self, speed: float, density: float, n_z: float, chord: float, alpha: float, elevator: float,
                 u_a: np.ndarray) -> np.ndarray:
        mach = speed / SEA_LEVEL_SPEED_OF_SOUND
        key = (self.key, round(mach, 9))
        if key not in _AIC_FACTORS:
            _AIC_FACTORS[key] = la.lu_factor(aic(self.lattice, mach))
        w = self.d_s @ u_a + self.inputs @ np.array([alpha, pitch_rate_hat(speed, n_z, chord), elevator, 1.0])
        delta_cp = la.lu_solve(_AIC_FACTORS[key], w)
        return 0.5 * density * speed**2 * self.lattice.area * delta_cp * self.lattice.normal[:, 2]


def flexural_axis(glider, data: TailoringData, solution) -> float:
    """Chord fraction of the tip rib at which a vertical force leaves the 86 % rib untwisted: the twist at 86 %
    span of unit forces on the tip rib's front and rear spar grids (the free aircraft's flexibility, mean
    axes), interpolated linearly to zero."""
    points = glider.model.points
    front, rear = _rib_pairs(glider)["tip"]
    output = list(data.zoned.output_dofs)
    for grid in (front, rear):
        if not np.allclose(points.cd_axes[grid], np.eye(3)):
            raise ValueError("tip rib spar grid not in basic axes")
    columns = [output.index(points.dof_offset[grid] + 2) for grid in (front, rear)]
    twist = data.output_matrix[1] @ data.direct.flexibility(solution, columns)[data.n_spline:]
    x_f, x_r = points.xyz[front, 0], points.xyz[rear, 0]
    x_zero = x_f - twist[0] * (x_r - x_f) / (twist[1] - twist[0])
    surface = wing_surface(glider.config)
    y = np.array(points.xyz[front, 1])
    return float((x_zero - surface.leading_edge_x(y)) / surface.chord(y))


def thin_airfoil(config: dict) -> tuple[float, float]:
    """The wing section's zero-lift moment about the quarter chord and zero-lift angle (deg) by thin-airfoil
    theory from its mean line z_c(x): with x = (1 − cos θ)/2 and A_n = (2/π) ∫ z_c' cos nθ dθ,
    Cm_c/4 = −(π/4)(A_1 − A_2) and α_L0 = −(1/π) ∫ z_c' (cos θ − 1) dθ."""
    airfoil = wing_surface(config).airfoil
    theta = np.linspace(0.0, np.pi, 4001)
    x, step = 0.5 * (1 - np.cos(theta)), 1e-5
    slope = (airfoil.camber(np.clip(x + step, 0, 1)) - airfoil.camber(np.clip(x - step, 0, 1))) / (2 * step)
    a1, a2 = (2 / np.pi * trapezoid(slope * np.cos(n * theta), theta) for n in (1, 2))
    return float(-np.pi / 4 * (a1 - a2)), float(np.degrees(-trapezoid(slope * (np.cos(theta) - 1), theta) / np.pi))


def first_bending_hz(trim_model) -> float:
    """The wing's first bending: the lowest symmetric elastic mode whose tip deflection per unit modal coordinate
    is at least half the largest among the first four."""
    tip = np.abs(trim_model.output_rows["tip_deflection_m"][:4])
    return float(trim_model.frequencies_hz[int(np.argmax(tip >= 0.5 * tip.max()))])


def run_variant(variant: Variant, out: Path, mesh: str, level: np.ndarray, pullup: np.ndarray,
                modal: bool) -> dict:
    """Write the variant's override to ``out/variants/NAME/NAME.toml``, trim it on the whole structure, elastic
    and rigid, at the ``level`` (n_z = 1) and ``pullup`` (n_z = 4) speeds (km/h), and with ``modal`` also on
    MODAL_COUNTS symmetric elastic modes. Returns the rows, the variant's summary and the span loading of the
    elastic trim at the first and last level speeds."""
    folder = out / "variants" / variant.name
    folder.mkdir(parents=True, exist_ok=True)
    config = folder / f"{variant.name}.toml"
    text = toml_text(variant.override) if variant.override else "# the G18 as shipped\n"
    if tomllib.loads(text) != variant.override:
        raise RuntimeError(f"{variant.name}: the TOML override does not read back as written")
    write_text(config, text)
    glider = build_glider(config, mesh, folder, "reference", lock_hinges=True)
    points = [FlightCondition.from_kmh(float(v), n_z) for n_z, speeds in ((1.0, level), (4.0, pullup)) for v in speeds]
    data = build_tailoring_data(config, mesh, folder, points, zones=(), glider=glider)
    result, solution = direct_sweep(data, ("elastic", "rigid"))
    lift = Lift(glider, data)
    planform = wing_planform(glider.config)
    area, semi_span = planform["wing_area_m2"], 0.5 * planform["span_m"]
    rows, loads = [], {}
    index = {(round(p.speed_kmh, 6), p.n_z): k for k, p in enumerate(points)}
    for r in result.rows:
        p = index[(round(r["speed_kmh"], 6), r["nz"])]
        lift_coefficient = r["nz"] * data.mass0 * G / (0.5 * data.density[p] * data.speed[p] ** 2 * area)
        row = {"variant": variant.name, "method": "direct", "CL": float(lift_coefficient)} | r \
            | {"speed_kmh": round(r["speed_kmh"], 6)}  # km/h -> m/s -> km/h leaves 120.00000000000001
        if "error" not in r:
            u_a = (solution.displacements[p][:data.n_spline] if r["model"] == "elastic"
                   else np.zeros(data.n_spline))
            box = lift.box_lift(data.speed[p], data.density[p], r["nz"], data.chord, np.radians(r["alpha_deg"]),
                                np.radians(r["elevator_deg"]), u_a)
            total = box.sum()
            weight = r["nz"] * data.mass0 * G
            if abs(total / weight - 1) > 1e-6:
                raise RuntimeError(f"{variant.name} {r['speed_kmh']} km/h: box lift {total:.1f} N against "
                                   f"n_z m g {weight:.1f} N")
            row["wing_lift_centre"] = float((box[lift.right] @ lift.y[lift.right]) / box[lift.right].sum()
                                            / semi_span)
            row["tail_lift_N"] = float(box[lift.tail].sum())
            if r["model"] == "elastic" and r["nz"] == 1.0 and row["speed_kmh"] in (level[0], level[-1]):
                loads[row["speed_kmh"]] = strip_loading(lift, box)
        rows.append(row)
    trim_model = build_trim_model(config, mesh, folder, "reference", max(MODAL_COUNTS) if modal else 4,
                                  glider=glider)
    if modal:
        for count in MODAL_COUNTS:
            for n_z, speeds in ((1.0, level), (4.0, pullup)):
                flights = [FlightCondition.from_kmh(float(v), n_z) for v in speeds]
                for r in sweep(trim_model, flights, ("elastic",), count, progress=False).rows:
                    rows.append({"variant": variant.name, "method": f"modal {count}"} | r)
    summary = {"name": variant.name, "change": variant.change, "isolates": variant.isolates,
               "config": str(config.relative_to(out)), "mass_kg": float(data.mass0),
               "cg_x_m": float(data.moment0 / data.mass0), "first_bending_hz": first_bending_hz(trim_model),
               "flexural_axis_tip_chord": flexural_axis(glider, data, solution)}
    summary["section_cm0"], summary["section_zero_lift_deg"] = thin_airfoil(glider.config)
    if modal:
        summary["modal_frequencies_hz"] = trim_model.frequencies_hz.tolist()
        rows_ = trim_model.output_rows
        summary["modal_twist86_deg_per_unit"] = np.degrees(rows_["twist86_rad"]).tolist()
        summary["modal_tip_mm_per_unit"] = (1000 * rows_["tip_deflection_m"]).tolist()
    return {"summary": summary, "rows": rows, "loads": loads}


def _series(rows: list[dict], variant: str, method: str, n_z: float, key: str, model: str = "elastic"):
    ok = [r for r in rows if r["variant"] == variant and r["method"] == method and r["nz"] == n_z
          and r["model"] == model and "error" not in r]
    return np.array([r["speed_kmh"] for r in ok]), np.array([r[key] for r in ok])


def comparison_figure(rows: list[dict], names: list[str]):
    from matplotlib.figure import Figure

    figure = Figure(figsize=(15.5, 9.5), layout="constrained")
    axes = figure.subplots(2, 2)
    panels = ((axes[0, 0], 1.0, "tip_deflection_mm", "tip deflection (mm)"),
              (axes[0, 1], 1.0, "twist86_deg", "twist at 86 % span (deg, LE up +)"),
              (axes[1, 0], 4.0, "tip_deflection_mm", "tip deflection (mm)"),
              (axes[1, 1], 4.0, "twist86_deg", "twist at 86 % span (deg, LE up +)"))
    for ax, n_z, key, label in panels:
        for name in names:
            speed, value = _series(rows, name, "direct", n_z, key)
            ax.plot(speed, value, marker="o", ms=2.5, label=name, **_style(name, names))
        for count, ls in zip(MODAL_COUNTS, (":", "-.", "--"), strict=True):
            speed, value = _series(rows, "baseline", f"modal {count}", n_z, key)
            ax.plot(speed, value, color="k", ls=ls, lw=1.1, label=f"baseline, modal trim on {count} modes")
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_xlabel("airspeed (km/h)")
        ax.set_ylabel(label)
        ax.set_title(f"n_z = {n_z:g}: {label.split(' (')[0]}")
        ax.grid(alpha=0.3)
    axes[1, 0].plot(*np.transpose(STUDY_PULLUP_TIP), "k*", ms=12, ls="none", label="the study (DESIGN §4)")
    axes[0, 1].axvline(STUDY_TWIST_POSITIVE_KMH, color="k", ls=(0, (1, 3)), lw=1.0)
    axes[0, 1].annotate("the study: LE up above 104 km/h", (STUDY_TWIST_POSITIVE_KMH, 0.03), xytext=(4, 0),
                        xycoords=("data", "axes fraction"), textcoords="offset points", fontsize=8)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    extra = axes[1, 0].get_legend_handles_labels()
    handles, labels = handles + extra[0][-1:], labels + extra[1][-1:]
    figure.legend(handles, labels, loc="outside right center", fontsize=8)
    figure.suptitle("G18 variants, trim on the whole structure (solid, markers); the baseline's modal-subspace "
                    "trim (black, no markers); coarse mesh, 525 kg")
    return figure


def _style(name: str, names: list[str]) -> dict:
    if name == "baseline":
        return {"color": "k", "lw": 2.2}
    return {"color": COLOURS[(names.index(name) - 1) % len(COLOURS)], "lw": 1.3}


def span_loading_figure(loads: dict, rows: list[dict], names: list[str]):
    from matplotlib.figure import Figure

    figure = Figure(figsize=(14, 4.8), layout="constrained")
    axes = figure.subplots(1, 3, width_ratios=[1, 1, 1.1])
    for ax, name in zip(axes[:2], [n for n in ("baseline", "no_camber_no_washout") if n in loads], strict=False):
        for speed, (y, per_span) in sorted(loads[name].items()):
            ax.plot(y, per_span, label=f"{speed:g} km/h")
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_xlabel("y (m)")
        ax.set_ylabel("lift per span (N/m), level flight")
        ax.set_title(f"{name}: right wing's lift, elastic trim")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    ax = axes[2]
    for name in names:
        speed, value = _series(rows, name, "direct", 1.0, "wing_lift_centre")
        ax.plot(speed, value, marker="o", ms=2.5, label=name, **_style(name, names))
    ax.set_xlabel("airspeed (km/h)")
    ax.set_ylabel("centre of lift, fraction of the semi-span")
    ax.set_title("n_z = 1: the right wing's centre of lift")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return figure


def strip_loading(lift: Lift, box: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lift per unit span (N/m) of the right wing's box strips against their mid-span y."""
    corners = lift.lattice.corners[lift.right]
    y0, y1 = corners[:, 0, 1], corners[:, 3, 1]
    keys = np.round(0.5 * (y0 + y1), 6)
    strips = np.unique(keys)
    width = np.array([(y1 - y0)[keys == s][0] for s in strips])
    total = np.array([box[lift.right][keys == s].sum() for s in strips])
    return strips, total / width


def _value(rows: list[dict], variant: str, method: str, n_z: float, speed: float, key: str,
           model: str = "elastic") -> float:
    for r in rows:
        if (r["variant"], r["method"], r["nz"], r["model"]) == (variant, method, n_z, model) \
                and abs(r["speed_kmh"] - speed) < 1e-6:
            return r.get(key, float("nan"))
    return float("nan")


def _table(keys: list[str], header: list[str], cells, text_columns: int = 1) -> list[str]:
    """A markdown table: one row per key, ``cells(key)`` its cells after the key; the first ``text_columns``
    left-aligned, the numbers right-aligned."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * text_columns + "---:|" * (len(header) - text_columns)]
    return lines + ["| " + " | ".join([key, *cells(key)]) + " |" for key in keys]


def markdown_tables(rows: list[dict], summaries: list[dict], level: np.ndarray, pullup: np.ndarray) -> str:
    """The variant tables of docs/reference_study.md from this run's rows."""
    lo, hi, p_lo, p_hi = float(level[0]), float(level[-1]), float(pullup[0]), float(pullup[-1])
    names = [s["name"] for s in summaries]

    def f(name, n_z, speed, key, digits=0, model="elastic", method="direct") -> str:
        value = _value(rows, name, method, n_z, speed, key, model)
        return f"{value:.{digits}f}" if np.isfinite(value) else "—"

    def level_cells(n):
        d_alpha = float(f(n, 1.0, hi, "alpha_deg", 3)) - float(f(n, 1.0, hi, "alpha_deg", 3, "rigid"))
        return [f(n, 1.0, lo, "tip_deflection_mm"), f(n, 1.0, RIGID_CHECK_KMH, "tip_deflection_mm"),
                f(n, 1.0, hi, "tip_deflection_mm"), f(n, 1.0, lo, "twist86_deg", 2), f(n, 1.0, hi, "twist86_deg", 2),
                f(n, 1.0, lo, "alpha_deg", 2), f(n, 1.0, hi, "alpha_deg", 2), f"{d_alpha:+.2f}",
                f(n, 1.0, lo, "wing_lift_centre", 3), f(n, 1.0, hi, "wing_lift_centre", 3),
                f(n, 1.0, hi, "wing_lift_centre", 3, "rigid"), f(n, 1.0, lo, "root_bending_Nm"),
                f(n, 1.0, hi, "root_bending_Nm"), f(n, 1.0, hi, "tail_lift_N")]

    def pullup_cells(n):
        return [f(n, 4.0, p_lo, "tip_deflection_mm"), f(n, 4.0, p_hi, "tip_deflection_mm"),
                f(n, 4.0, p_lo, "twist86_deg", 2), f(n, 4.0, p_hi, "twist86_deg", 2), f(n, 4.0, p_lo, "alpha_deg", 2),
                f(n, 4.0, p_hi, "alpha_deg", 2), f(n, 4.0, p_lo, "elevator_deg", 2),
                f(n, 4.0, p_hi, "elevator_deg", 2), f(n, 4.0, p_lo, "CL", 2)]

    summary = {s["name"]: s for s in summaries}

    def variant_cells(n):
        s = summary[n]
        return [s["change"], s["isolates"], f"{round(s['section_cm0'], 3) + 0.0:+.3f}",
                f"{round(s['section_zero_lift_deg'], 2) + 0.0:+.2f}",
                f"{s['first_bending_hz']:.2f}", f"{s['flexural_axis_tip_chord']:.3f}", f"{s['mass_kg']:.1f}",
                f"{s['cg_x_m']:.3f}"]

    def method_cells(m):
        return [f("baseline", 1.0, lo, "tip_deflection_mm", method=m), f("baseline", 1.0, hi, "tip_deflection_mm",
                                                                        method=m),
                f("baseline", 1.0, lo, "twist86_deg", 2, method=m), f("baseline", 1.0, hi, "twist86_deg", 2, method=m),
                f("baseline", 1.0, hi, "alpha_deg", 2, method=m),
                f("baseline", 4.0, p_lo, "tip_deflection_mm", method=m),
                f("baseline", 4.0, p_hi, "tip_deflection_mm", method=m),
                f("baseline", 4.0, p_lo, "twist86_deg", 2, method=m),
                f("baseline", 4.0, p_hi, "twist86_deg", 2, method=m)]

    lines = ["Level flight (n_z = 1), elastic trim on the whole structure unless marked rigid; tip in mm, angles in "
             "deg, centre of lift of the right wing as a fraction of the semi-span, root bending in N m, tail lift "
             "in N.", ""]
    lines += _table(names, ["variant", f"tip {lo:g}", f"tip {RIGID_CHECK_KMH:g}", f"tip {hi:g}", f"twist86 {lo:g}",
                            f"twist86 {hi:g}", f"α {lo:g}", f"α {hi:g}", f"α − α_rigid {hi:g}",
                            f"centre of lift {lo:g}", f"centre of lift {hi:g}", f"rigid: centre of lift {hi:g}",
                            f"root bending {lo:g}", f"root bending {hi:g}", f"tail lift {hi:g}"], level_cells)
    lines += ["", "Pull-up (n_z = 4), elastic trim on the whole structure; tip in mm, angles in deg.", ""]
    lines += _table(names, ["variant", f"tip {p_lo:g}", f"tip {p_hi:g}", f"twist86 {p_lo:g}", f"twist86 {p_hi:g}",
                            f"α {p_lo:g}", f"α {p_hi:g}", f"elevator {p_lo:g}", f"elevator {p_hi:g}",
                            f"CL {p_lo:g}"], pullup_cells)
    lines += ["", "The variants: the section's Cm0 (quarter chord) and zero-lift angle by thin-airfoil theory, the "
              "first symmetric wing bending frequency, the flexural axis near the tip (chord fraction), mass and CG.",
              ""]
    lines += _table(names, ["variant", "change", "isolates", "Cm0", "α_L0 (deg)", "f1 (Hz)", "flexural axis",
                            "mass (kg)", "CG x (m)"], variant_cells, text_columns=3)
    if any(r["method"] != "direct" for r in rows):
        lines += ["", "The baseline by the study's method (modal subspace, control surfaces locked at zero) and on "
                  "the whole structure (direct), elastic; tip in mm, angles in deg.", ""]
        lines += _table([f"modal {c}" for c in MODAL_COUNTS] + ["direct"],
                        ["method", f"tip {lo:g}", f"tip {hi:g}", f"twist86 {lo:g}", f"twist86 {hi:g}", f"α {hi:g}",
                         f"n_z 4: tip {p_lo:g}", f"tip {p_hi:g}", f"twist86 {p_lo:g}", f"twist86 {p_hi:g}"],
                        method_cells)
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--mesh", choices=("coarse", "medium", "fine"), default="coarse")
    parser.add_argument("--level-speeds", default="80:280:20",
                        help=f"level flight speeds A:B:STEP (km/h; {RIGID_CHECK_KMH:g} km/h is always added)")
    parser.add_argument("--pullup-speeds", default="150:280:10", help="n_z = 4 pull-up speeds A:B:STEP (km/h)")
    parser.add_argument("--only", nargs="*", help="run only these variants (the baseline always runs)")
    args = parser.parse_args()
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    level = np.round(np.union1d(parse_speeds(args.level_speeds), [RIGID_CHECK_KMH]), 6)
    pullup = np.round(parse_speeds(args.pullup_speeds), 6)
    every = variants(default_tables())
    unknown = sorted(set(args.only or ()) - {v.name for v in every})
    if unknown:
        parser.error(f"--only {' '.join(unknown)}: no such variant (variants: {', '.join(v.name for v in every)})")
    chosen = [v for v in every if v.name == "baseline" or not args.only or v.name in args.only]
    rows, summaries, loads = [], [], {}
    start = time.perf_counter()
    for number, variant in enumerate(chosen, 1):
        print(f"[{number}/{len(chosen)}] {variant.name}: {variant.change}", flush=True)
        done = run_variant(variant, out, args.mesh, level, pullup, modal=variant.name == "baseline")
        rows += done["rows"]
        summaries.append(done["summary"])
        loads[variant.name] = done["loads"]
        tip = _series(done["rows"], variant.name, "direct", 1.0, "tip_deflection_mm")[1]
        twist = _series(done["rows"], variant.name, "direct", 1.0, "twist86_deg")[1]
        pull = _series(done["rows"], variant.name, "direct", 4.0, "tip_deflection_mm")[1]
        print(f"    level tip {tip[0]:.0f} -> {tip[-1]:.0f} mm, twist86 {twist[0]:+.2f} -> {twist[-1]:+.2f} deg; "
              f"pull-up tip {pull[0]:.0f} -> {pull[-1]:.0f} mm; f1 {done['summary']['first_bending_hz']:.2f} Hz, "
              f"flexural axis {100 * done['summary']['flexural_axis_tip_chord']:.0f} % chord "
              f"({time.perf_counter() - start:.0f} s)", flush=True)
    names = [v.name for v in chosen]
    write_csv(out / "reference_study.csv", COLUMNS, [[r.get(c, "") for c in COLUMNS] for r in rows])
    save_figure(out / "reference_study.png", comparison_figure(rows, names))
    write_text(out / "tables.md", markdown_tables(rows, summaries, level, pullup))
    files = {"csv": "reference_study.csv", "png": "reference_study.png", "tables": "tables.md"}
    if loads:
        save_figure(out / "span_loading.png", span_loading_figure(loads, rows, names))
        files["span_loading_png"] = "span_loading.png"
    write_json(out / "results.json", {
        "mesh": args.mesh, "mass_case": "reference", "level_speeds_kmh": level.tolist(),
        "pullup_speeds_kmh": pullup.tolist(), "variants": summaries, "points": rows,
        "span_loading_N_per_m": {name: {f"{v:g}": {"y_m": y.tolist(), "lift": w.tolist()}
                                        for v, (y, w) in per.items()} for name, per in loads.items()},
        "units": "speed km/h, angles deg (twist leading edge up +, elevator trailing edge down +), tip "
                 "deflection mm, root bending N m, tail lift N; wing_lift_centre: the right wing's centre of "
                 "lift as a fraction of the semi-span; flexural_axis_tip_chord: chord fraction",
        "files": files})
    print(f"wrote {out / 'reference_study.csv'}, results.json and the PNG files ({time.perf_counter() - start:.0f} s)")


if __name__ == "__main__":
    main()
