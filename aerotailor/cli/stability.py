"""``aerotailor stability``: the G18's flutter and divergence by the PK method over a speed range (km/h EAS at
sea level) for every mass case, controls fixed and free, the aileron's effectiveness and reversal (each controls
setting, :mod:`aerotailor.glider.effectiveness`), and the clearance to 1.2 V_D (:mod:`aerotailor.glider.stability`)."""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from aerotailor.aeroelastic.flight import KMH, SEA_LEVEL_SPEED_OF_SOUND
from aerotailor.cli.speeds import parse_speeds
from aerotailor.errors import InputError
from aerotailor.glider import stability as st
from aerotailor.glider.config import load_config
from aerotailor.glider.effectiveness import EFFECTIVENESS_COLUMNS, aileron_effectiveness

LATTICE_DENSITIES = (1.0, 1.5, 2.0)  # --lattice-convergence: box density factors (641, 1464, 2516 boxes on the G18)


def _speed(c: dict | None) -> float | None:
    return None if c is None else c["speed_kmh"]


def _static_clearance(static, limit_kmh: float) -> dict:
    """The static divergence's clearance: none up to the lattice's Mach range counts as cleared."""
    speed = static.speed_kmh if static.found else None
    return {"speed_kmh": speed, "cleared": speed is None or speed > limit_kmh,
            "margin": None if speed is None else speed / limit_kmh - 1.0}


def _flutter_block(solved: st.StabilityResult) -> dict:
    found = solved.flutter
    return {"speed_kmh": _speed(found), "frequency_hz": None if found is None else found["frequency_hz"],
            "mode": None if found is None else found["mode"], "kfreq": None if found is None else found["kfreq"],
            "required_damping": st.G_REQUIRED,
            "speed_required_damping_kmh": _speed(st.lowest(
                [c for c in solved.crossings if c["required_damping"] == st.G_REQUIRED], "flutter")),
            "crossings": solved.crossings}


def _clearance(flutter: dict, divergence: dict | None, static, highest: float, v_d: float) -> dict:
    return {"flutter": st.clearance(flutter["speed_kmh"], highest, v_d),
            "flutter_required_damping": st.clearance(flutter["speed_required_damping_kmh"], highest, v_d),
            "divergence": st.clearance(_speed(divergence), highest, v_d),
            "divergence_static": _static_clearance(static, st.CLEARANCE_FACTOR * v_d)}


def _critical_key(runs: dict) -> tuple[str, str]:
    """The (mass case, controls) of the lowest flutter speed; with none, that of the lowest PK divergence, else
    the first run."""
    def rank(key):
        solved = runs[key]["solved"]
        return (_speed(solved.flutter) or math.inf, _speed(solved.divergence) or math.inf)
    return min(runs, key=rank)


def _shape_root(solved: st.StabilityResult) -> tuple:
    """The flutter root's eigenvector (the point just above the crossing) and a label; without a crossing the
    least-damped oscillatory root at the highest speed."""
    result, found = solved.result, solved.flutter
    if found is not None:
        track = [p for p in result.track(found["mode_index"]) if p.velocity / KMH >= found["speed_kmh"]]
        point = track[0] if track else result.track(found["mode_index"])[-1]
        return point, f"flutter at {found['speed_kmh']:.0f} km/h, {found['frequency_hz']:.2f} Hz: {found['mode']}"
    last = max(p.condition for p in result.points)
    point = max((p for p in result.points if p.condition == last and p.frequency_hz > 0 and p.vector is not None),
                key=lambda p: p.damping)
    return point, (f"no flutter crossing: the least-damped root at {point.velocity / KMH:.0f} km/h "
                   f"(g = {point.damping:.3f}, {point.frequency_hz:.2f} Hz)")


def run(args: argparse.Namespace) -> None:
    from tqdm import tqdm

    from aerotailor.glider.mesh import build_glider_mesh
    from aerotailor.glider.model import build_glider, control_surface_inertia
    from aerotailor.post.files import save_figure, write_csv, write_json
    from aerotailor.post.flutter_shape import flutter_shape_figure, flutter_translations, write_flutter_vtk
    from aerotailor.post.stability_plots import effectiveness_figure, vg_figure

    if args.modes < 1:
        raise InputError(f"--modes {args.modes}: the number of elastic modes must be >= 1")
    started = time.perf_counter()
    config = load_config(args.config)
    v_d = config.envelope.vd_kmh  # the glider's design diving speed
    speeds = st.default_speeds_kmh(v_d) if args.speeds is None else parse_speeds(args.speeds)
    mach = st.mach_of(speeds)
    if max(speeds) * KMH / SEA_LEVEL_SPEED_OF_SOUND >= 1.0:
        raise InputError(f"--speeds {args.speeds}: the doublet lattice is subsonic (speeds below "
                         f"{SEA_LEVEL_SPEED_OF_SOUND / KMH:.0f} km/h)")
    cases = [config.mass_case(args.mass_case).name] if args.mass_case else [c.name for c in config.mass_cases]
    controls = list(st.CONTROLS) if args.controls == "both" else [args.controls]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    n = args.modes
    n_large = math.ceil(1.5 * n)
    highest = float(max(speeds))
    timing = {}
    with tqdm(total=4, desc="stability", unit="step") as bar:
        bar.set_postfix_str("modes")
        clock = time.perf_counter()
        mesh = build_glider_mesh(config, args.mesh)
        aero = st.stability_aero(config, mach, machs=st.interpolation_machs(speeds))
        bases, splines = {}, {}
        for setting in controls:
            for case in cases:
                glider = build_glider(config, args.mesh, out / "structure" / setting / case, case,
                                      lock_hinges=setting == "fixed", circuits=setting == "free", mesh=mesh)
                bases[(case, setting)] = st.build_basis(None, args.mesh, out, case, setting, n_large, mach, glider,
                                                        aero, splines.get(setting))
                splines[setting] = bases[(case, setting)].splines
        timing["modes_s"] = time.perf_counter() - clock
        bar.update()
        bar.set_postfix_str("doublet lattice")
        clock = time.perf_counter()
        st.add_k(list(bases.values()), st.K_VALUES, progress=True)
        timing["doublet_lattice_s"] = time.perf_counter() - clock
        bar.update()
        bar.set_postfix_str("PK")
        clock = time.perf_counter()
        runs = {key: {"basis": basis, "solved": st.solve(basis, speeds, st.K_VALUES, n)}
                for key, basis in bases.items()}
        critical = _critical_key(runs)
        basis, solved = runs[critical]["basis"], runs[critical]["solved"]
        larger = st.solve(basis, speeds, st.K_VALUES, n_large)
        timing["pk_s"] = time.perf_counter() - clock
        bar.update()
        bar.set_postfix_str("static divergence")
        clock = time.perf_counter()
        for run_ in runs.values():
            run_["static"] = st.static_divergence(run_["basis"], speeds, n)
        timing["static_divergence_s"] = time.perf_counter() - clock
        bar.update()
    lattice = _lattice_convergence(config, args, basis, speeds, n, mach) if args.lattice_convergence else None

    mass_cases: dict = {}
    for (case, setting), run_ in runs.items():
        block = _flutter_block(run_["solved"])
        divergence = run_["solved"].divergence
        mass_cases.setdefault(case, {})[setting] = {
            "flutter": block,
            "divergence": {"speed_kmh": _speed(divergence), "static": run_["static"].as_dict()},
            "clearance": _clearance(block, divergence, run_["static"], highest, v_d),
            "modes": [{"index": i, "frequency_hz": float(f), "name": name} for i, (f, name) in
                      enumerate(zip(run_["basis"].frequencies_hz[:n], run_["basis"].names[:n], strict=True))]}
    found, divergence, static = solved.flutter, solved.divergence, runs[critical]["static"]
    flutter_out = _flutter_block(solved)
    flutter_out["case"] = {"mass_case": critical[0], "controls": critical[1]}
    convergence = {"n_modes": [n, n_large], "speed_kmh": [_speed(found), _speed(larger.flutter)],
                   "divergence_kmh": [_speed(divergence), _speed(larger.divergence)],
                   "note": "the flutter (g = 0) and PK divergence speeds with N and ⌈1.5 N⌉ elastic modes, the same "
                           "lattice and k list, on the critical mass case and controls (null: none up to the "
                           "highest speed)"}
    flutter_out["convergence"] = convergence
    every = [_clearance(_flutter_block(r["solved"]), r["solved"].divergence, r["static"], highest, v_d)
             for r in runs.values()]
    clearance = {"V_D_kmh": v_d, "limit_kmh": st.CLEARANCE_FACTOR * v_d, "highest_speed_kmh": highest,
                 **_clearance(flutter_out, divergence, static, highest, v_d),
                 "all_cleared": all(c[k]["cleared"] for c in every for k in ("flutter", "divergence",
                                                                              "divergence_static")),
                 "note": f"V_D = {v_d:g} km/h (the config's envelope.vd_kmh); cleared: no crossing up to "
                         f"{st.CLEARANCE_FACTOR:g} V_D; margin = speed / (1.2 V_D) − 1; the phenomena of the "
                         "critical run, all_cleared over every mass case and controls setting run and the "
                         "aileron reversal of every controls setting"}
    surfaces = _control_surfaces(runs, control_surface_inertia, config)

    # files: flutter.csv (every run), vg.png (the critical one) and vg_{case}_{controls}.png, the flutter shape
    rows = []
    for (case, setting), run_ in runs.items():
        rows += [row + [case, setting] for row in st.points_table(run_["basis"], run_["solved"].result)]
    write_csv(out / "flutter.csv", ["speed_kmh", "mode", "frequency_hz", "damping_g", "kfreq", "mass_case",
                                    "controls"], rows)
    files = {"csv": "flutter.csv", "vg_png": "vg.png", "vg_per_case": {}}
    for (case, setting), run_ in runs.items():
        machs = aero.machs or (mach,)
        title = (f"G18 {case}, controls {setting}, {n} modes, PKNL at sea level, Mach {machs[0]:.2f}-"
                 f"{machs[-1]:.2f}, g_s = {st.G_MODAL}")
        figure = vg_figure(run_["basis"].names, run_["solved"], v_d, st.CLEARANCE_FACTOR, st.G_REQUIRED, title)
        name = f"vg_{case}_{setting}.png"
        save_figure(out / name, figure)
        files["vg_per_case"][f"{case}/{setting}"] = name
        if (case, setting) == critical:
            save_figure(out / "vg.png", figure)
    point, label = _shape_root(solved)
    model = basis.glider.model
    translations = flutter_translations(model, basis.shapes[:, :n], point.vector)
    write_flutter_vtk(out / "flutter_mode.vtk", model, translations)
    save_figure(out / "flutter_mode.png", flutter_shape_figure(
        model, translations, f"G18 {critical[0]}, controls {critical[1]}: {label}"))
    files |= {"flutter_mode_vtk": "flutter_mode.vtk", "flutter_mode_png": "flutter_mode.png"}

    # the aileron's roll effectiveness and reversal for every controls setting run, on the whole structure of the
    # critical mass case (glider.effectiveness)
    clock = time.perf_counter()
    roll_case = critical[0]
    rolls = {setting: aileron_effectiveness(bases[(roll_case, setting)].glider, speeds, progress=True,
                                            controls=setting) for setting in controls}
    blocks = {setting: roll.as_dict() | {"mass_case": roll_case} for setting, roll in rolls.items()}
    for setting, roll in rolls.items():
        run_clearance = mass_cases[roll_case][setting]["clearance"]
        run_clearance["reversal"] = st.clearance(roll.speed_kmh(), highest, v_d)
        mass_cases[roll_case][setting]["reversal"] = blocks[setting]
    roll_setting = min(rolls, key=lambda s: (blocks[s]["computed_speed_kmh"] or math.inf,
                                             float(np.interp(v_d, speeds, rolls[s].roll_rate_ratio))))
    reversal = blocks[roll_setting]
    clearance["reversal"] = st.clearance(rolls[roll_setting].speed_kmh(), highest, v_d)
    clearance["all_cleared"] = clearance["all_cleared"] and all(
        mass_cases[roll_case][s]["clearance"]["reversal"]["cleared"] for s in controls)
    write_csv(out / "effectiveness.csv", [*EFFECTIVENESS_COLUMNS, "controls", "mass_case"],
              [row + [setting, roll_case] for setting, roll in rolls.items() for row in roll.rows()])
    curves = {setting: {"speeds_kmh": roll.speeds_kmh, "roll_rate_ratio": roll.roll_rate_ratio,
                        "roll_moment_ratio": roll.roll_moment_ratio,
                        "reversal_kmh": blocks[setting]["computed_speed_kmh"],
                        "divergence_kmh": blocks[setting]["antisymmetric_divergence_kmh"]}
              for setting, roll in rolls.items()}
    save_figure(out / "effectiveness.png", effectiveness_figure(
        curves, v_d, st.CLEARANCE_FACTOR,
        f"G18 {roll_case}: aileron effectiveness, whole structure in mean axes, sea level",
        config.limits.roll_rate_ratio_min))
    files |= {"effectiveness_csv": "effectiveness.csv", "effectiveness_png": "effectiveness.png"}
    timing["reversal_s"] = time.perf_counter() - clock
    timing["total_s"] = time.perf_counter() - started

    data = {
        "glider": {"config": config.source, "mesh": args.mesh, "mass_case": critical[0], "controls": critical[1]},
        "controls": args.controls,
        "mass_cases_run": cases,
        "analysis": {"method": "PKNL", "speeds_kmh": speeds.tolist(), "density_kg_m3": st.SEA_LEVEL_DENSITY,
                     "mach": mach, "machs": (speeds * KMH / SEA_LEVEL_SPEED_OF_SOUND).tolist(),
                     "aero_machs": list(aero.machs) or [mach], "k_values": list(st.K_VALUES),
                     "c_ref_m": basis.c_ref, "n_modes": n,
                     "n_boxes": int(aero.lattice.n), "modal_damping_g": st.G_MODAL, "dlm_method": st.DLM_METHOD,
                     "modes": mass_cases[critical[0]][critical[1]]["modes"],
                     "assumptions": [
                         f"the first {n} elastic free-free modes, both symmetries; controls fixed: hinges locked; "
                         "controls free: each surface's rotation on its control circuit's spring "
                         "(circuit_stiffness_nm_per_rad), the mechanism modes in the basis, the control "
                         "surfaces' lattice boxes splined to their own grids",
                         "no mass balance: the control surfaces' masses as meshed (control_surfaces)",
                         f"modal damping g = {st.G_MODAL} (viscous, ζ = g/2 at each mode's frequency; "
                         "no measured damping)",
                         f"doublet lattice ({st.DLM_METHOD} span fit) at Mach "
                         f"{', '.join(f'{m:.3f}' for m in aero.machs or (mach,))} (the lowest, middle and highest "
                         "speed's), "
                         "Q_hh linear in Mach between them: each speed at its own Mach number (PKNL)",
                         "speeds EAS at sea-level ISA density"]},
        "divergence": {"speed_kmh": _speed(divergence),
                       "frequency_hz": 0.0 if divergence else None,
                       "mode": None if divergence is None else divergence["mode"],
                       "kind": "a PK real root passing Re p = 0 (null: none up to the highest speed)",
                       "static": static.as_dict() | {
                           "kind": "(Ω − q∞ Q_hh(0)) x = 0 of the same modes and lattice at its own Mach number"}},
        "reversal": reversal,
        "flutter": flutter_out,
        "flutter_shape": {"label": label, "speed_kmh": point.velocity / KMH, "frequency_hz": point.frequency_hz,
                          "damping_g": point.damping,
                          "note": "u(t) = Re(Φ q e^{iωt}), q the root's eigenvector (largest coordinate real): "
                                  "flutter_mode.vtk fields flutter_phase_0 and flutter_quarter_period"},
        "mass_cases": mass_cases,
        "control_surfaces": surfaces,
        "convergence": {"modes": convergence, "lattice": lattice},
        "clearance": clearance,
        "timing_s": timing,
        "files": files,
        "units": "speeds km/h EAS, frequencies Hz, damping g = 2 Re p / Im p, kfreq = ω c_ref / (2V)",
    }
    write_json(out / "results.json", data)
    print(f"G18 stability, {n} elastic modes, {speeds.min():g}..{highest:g} km/h:")
    for (case, setting), run_ in runs.items():
        f, d = run_["solved"].flutter, run_["solved"].divergence
        print(f"  {case:>10s}, controls {setting}: flutter "
              + (f"{f['speed_kmh']:.0f} km/h, {f['frequency_hz']:.2f} Hz, {f['mode']}" if f else
                 f"none up to {highest:g} km/h")
              + "; divergence " + (f"{d['speed_kmh']:.0f} km/h" if d else f"none up to {highest:g} km/h")
              + f" (static: {run_['static'].label()})")
    for setting, roll in rolls.items():
        print(f"  aileron reversal (controls {setting}): "
              + (f"{roll.speed_kmh():.0f} km/h" if roll.speed_kmh() is not None else f"none up to {highest:g} km/h")
              + f" (roll-rate effectiveness at V_D {float(np.interp(v_d, roll.speeds_kmh, roll.roll_rate_ratio)):.2f})")
    limit = st.CLEARANCE_FACTOR * v_d
    print(f"  1.2 V_D = {limit:.0f} km/h: {'cleared' if clearance['all_cleared'] else 'NOT cleared'} "
          f"(critical: {critical[0]}, controls {critical[1]})")
    print(f"wrote {out / 'results.json'}, flutter.csv, vg.png, flutter_mode.vtk/.png, effectiveness.csv/.png "
          f"({timing['total_s']:.0f} s)")


def _control_surfaces(runs: dict, inertia, config) -> dict:
    """Per control surface its mass, static moment and hinge inertia (from the mesh's shells, plus its balance
    masses), the balance (fraction, arm and the masses' own share), the circuit stiffness and the uncoupled
    rotation frequency sqrt(K/I)/(2π)."""
    from aerotailor.glider.deck import circuit_stiffness
    from aerotailor.glider.mass_balance import balance_properties, surface_balance

    glider = next(iter(runs.values()))["basis"].glider
    stiffness = circuit_stiffness(config)
    settings = surface_balance(config)
    balance = balance_properties(glider.mesh, config)
    keys = ("mass_kg", "static_moment_kgm", "hinge_inertia_kgm2")
    out = {}
    for name, values in inertia(glider).items():
        k = stiffness.get(name)
        added = balance.get(name, dict.fromkeys(keys, 0.0))
        total = {key: values[key] + added[key] for key in keys}
        out[name] = total | {
            "static_moment_unbalanced_kgm": values["static_moment_kgm"], "circuit_stiffness_nm_per_rad": k,
            "mass_balance": {"fraction": settings[name][0], "balance_arm_m": settings[name][1],
                             **{f"balance_{key}": added[key] for key in keys}},
            "uncoupled_frequency_hz": None if k is None else float(np.sqrt(k / total["hinge_inertia_kgm2"])
                                                                   / (2 * np.pi))}
    return out


def _lattice_convergence(config, args, basis: st.StabilityBasis, speeds, n: int, mach: float) -> dict:
    """The critical run's flutter and PK divergence speeds on lattices of LATTICE_DENSITIES (the same modes, k
    list and speeds), with the boxes' count and the doublet lattice's time."""
    from aerotailor.glider.splines import glider_splines

    rows = []
    for density in LATTICE_DENSITIES:
        clock = time.perf_counter()
        aero = basis.aero if density == basis.aero.density else st.stability_aero(config, mach, density,
                                                                                   basis.aero.machs)
        glider = basis.glider
        splines = basis.splines if aero is basis.aero else glider_splines(
            glider.mesh, glider.model, aero.lattice, aero.groups if basis.controls == "free" else None)
        other = st.StabilityBasis(glider, basis.omega2[:n], basis.frequencies_hz[:n], basis.names[:n],
                                  basis.shapes[:, :n], aero, splines, basis.controls,
                                  {} if aero is not basis.aero else {k: q[:n, :n] for k, q in basis.q_hh.items()},
                                  {} if aero is not basis.aero else {
                                      m: {k: q[:n, :n] for k, q in f.items()} for m, f in basis.q_hh_machs.items()})
        st.add_k([other], st.K_VALUES, progress=True)
        solved = st.solve(other, speeds, st.K_VALUES, n)
        rows.append({"density": density, "n_boxes": int(aero.lattice.n), "flutter_kmh": _speed(solved.flutter),
                     "flutter_hz": None if solved.flutter is None else solved.flutter["frequency_hz"],
                     "divergence_kmh": _speed(solved.divergence), "time_s": time.perf_counter() - clock})
    return {"points": rows, "note": "the critical run's flutter (g = 0) and PK divergence speeds against the box "
                                    "density factor of glider_lattice (chordwise counts × density, spanwise widths ÷ "
                                    "density); time_s: the doublet lattice and PK of that lattice"}
