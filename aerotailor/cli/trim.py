"""``aerotailor trim``: the G18's elastic and rigid longitudinal trim over a speed range (km/h at the edge)."""

from __future__ import annotations

import argparse
from functools import partial
from importlib import import_module
from pathlib import Path

import numpy as np

from aerotailor.aeroelastic.flight import KMH, SEA_LEVEL_SPEED_OF_SOUND, FlightCondition
from aerotailor.cli import paused_collector
from aerotailor.cli.speeds import parse_speeds
from aerotailor.errors import InputError
from aerotailor.post.beside import Prepared

WRITERS = ("aerotailor.post.trim_plots", "aerotailor.post.vtk")  # matplotlib and meshio: a sixth of the command


def _import(modules: tuple[str, ...]) -> None:
    """Import ``modules`` (in the figures' process, while the command computes); a failure is left to their use,
    which reports it."""
    for name in modules:
        try:
            import_module(name)
        except Exception:  # raised again where the module is used
            return


def run(args: argparse.Namespace) -> None:
    if args.convergence and args.only == "rigid":
        raise InputError("--convergence with --only rigid: the convergence table is the elastic trim's")
    if not np.isfinite(args.nz):
        raise InputError(f"--nz {args.nz}: the load factor must be finite")
    if args.modes < 1:
        raise InputError(f"--modes {args.modes}: the number of elastic modes must be >= 1")
    case = args.mass_case or "reference"
    flights = [FlightCondition.from_kmh(v, args.nz, case) for v in parse_speeds(args.speeds)]
    fastest = max(flights, key=lambda f: f.mach)
    if fastest.mach >= 1.0:
        raise InputError(f"--speeds {args.speeds}: {fastest.speed_kmh:g} km/h is Mach {fastest.mach:.2f} in sea-level "
                         f"air; the lattice is subsonic (speeds below {SEA_LEVEL_SPEED_OF_SOUND / KMH:.0f} km/h)")
    # the figures' process, forked first (before the command starts threads, and while this process is small: the
    # pages it shares copy-on-write with the figures' are few), imports matplotlib and meshio on the other core
    # while this one imports the trim's modules and computes
    figures = Prepared(partial(_import, WRITERS))
    try:
        with paused_collector():
            import_module("aerotailor.glider.sweep")
        _sweep(args, flights, figures)
    finally:
        figures.close()  # (after a failure here: the figures' process ended)


def _sweep(args: argparse.Namespace, flights: list[FlightCondition], figures: Prepared) -> None:
    from aerotailor.glider.envelope import check_strict, describe, flag_rows, flag_warnings
    from aerotailor.glider.lifting_surface import wing_planform
    from aerotailor.glider.model import build_glider
    from aerotailor.glider.sweep import COLUMNS, DIVERGENCE_KIND, mode_convergence, trim_sweep
    from aerotailor.glider.trim_model import build_trim_model
    from aerotailor.post.files import write_csv, write_json
    from aerotailor.post.trim_files import write_trim_figures

    case = flights[0].mass_case
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    models = (args.only,) if args.only else ("elastic", "rigid")
    glider = build_glider(args.config, args.mesh, out / "structure", case, lock_hinges=True)  # meshed once
    modal = None
    if args.method == "modal" or args.convergence:  # the modal model: its modes, its trim, the convergence table
        modal = build_trim_model(args.config, args.mesh, out / "structure", case, args.modes, glider=glider)
    solved = trim_sweep(glider, flights, models, args.method, args.modes, modal)
    result, mass, cg, chord, method = solved.result, solved.mass, solved.cg, solved.chord, solved.method
    envelope = glider.config.envelope
    wing_area = wing_planform(glider.config)["wing_area_m2"]
    flag_rows(result.rows, flights, mass, wing_area, envelope)
    if args.strict:
        check_strict(result.rows)
    warnings = flag_warnings(result.rows, envelope)
    write_csv(out / "trim.csv", [*COLUMNS, "error", "flags"],
              [[r.get(c, "") for c in COLUMNS] + [r.get("error", ""), ";".join(r["flags"])] for r in result.rows])
    title = f"G18, mass case {case} ({mass:.0f} kg, CG x {cg[0]:.3f} m), n_z = {args.nz:g}"
    shapes = solved.deformed_shapes(glider.model)
    structure = glider.model
    mesh = {"points": structure.points.xyz, "quads": structure.shells.nodes[~structure.shells.is_tria],
            "trias": structure.shells.nodes[structure.shells.is_tria][:, :3], "beams": structure.beams.nodes}
    biggest = max((np.abs(t).max() for t in shapes.values()), default=0.0)
    scale = float(max(1.0, round(1.5 / max(biggest, 1e-9))))  # the largest shows as about 1.5 m
    figures.send(write_trim_figures, out, args.nz, result.rows, title, mesh if shapes else {}, shapes, scale)
    files = {"csv": "trim.csv", "trim_png": "trim.png", "deck": "structure/glider.bdf"}
    data_out = {"glider": {"config": glider.config.source, "mesh": args.mesh, "mass_case": case,
                           "mass_kg": mass, "cg_m": cg.tolist(), "mac_m": chord,
                           "wing_area_m2": wing_area},
                "trim": {"method": args.method, "solution": method, "nz": args.nz,
                         "speeds_kmh": [f.speed_kmh for f in flights],
                         "points": result.rows, "n_failed": sum("error" in r for r in result.rows),
                         "n_flagged": sum(bool(r["flags"]) for r in result.rows),
                         "units": "speed km/h, angles deg (elevator trailing edge down +, twist leading edge up +, "
                                  "tail boom bent down +), tip deflection mm relative to the fuselage, root bending "
                                  "N m (wing bent up +), CL = n_z m g/(q S); sea-level ISA air, lattice at each "
                                  "speed's Mach number"},
                "envelope": {"cl_max": envelope.cl_max, "cl_min": envelope.cl_min,
                             "elevator_deg": list(envelope.elevator_deg), "nz": list(envelope.nz),
                             "vd_kmh": envelope.vd_kmh, "alpha_linear_deg": envelope.alpha_linear_deg},
                "warnings": warnings}
    divergence = next(iter(result.divergence.values()), None)  # the sweep's one air: sea level
    if divergence is not None:
        data_out["divergence"] = divergence.as_dict()
    if modal is not None:
        data_out["modes"] = {"n_elastic_symmetric": len(modal.omega2), "frequencies_hz": modal.frequencies_hz.tolist()}
    if shapes:
        files |= {"deformation_png": "deformation.png", "deformed_png": "deformed.png", "vtk": "deformed.vtk"}
    elastic = [r for r in result.rows if r["model"] == "elastic"]
    solved = [p for p, r in enumerate(elastic) if "error" not in r]
    if args.convergence and not solved:
        data_out["convergence"] = {"note": "no elastic point was trimmed: no convergence table"}
    elif args.convergence:
        last = max(solved)
        reference = elastic[last]
        data_out["convergence"] = {
            "speed_kmh": reference["speed_kmh"], "rows": mode_convergence(modal, flights[last]),
            "note": "the modal trim with the first n symmetric elastic modes"
                    + (f"; the whole-structure trim at this speed: tip {reference['tip_deflection_mm']:.1f} mm, "
                       f"twist86 {reference['twist86_deg']:.3f} deg, alpha {reference['alpha_deg']:.3f} deg"
                       if args.method == "direct" else "")}
    figures.wait()
    data_out["files"] = files
    write_json(out / "results.json", data_out)
    print(f"G18 trim, n_z = {args.nz:g}, {mass:.0f} kg, {method} "
          "(speed km/h, α deg, elevator deg, tip mm, twist86 deg):")
    if divergence is not None:
        held = divergence.held
        print(f"divergence: {held.label() if hasattr(held, 'label') else f'not found ({held})'} "
              f"({DIVERGENCE_KIND}); a speed at or beyond it is not trimmed")
    for r in result.rows:
        flags = f"  {';'.join(r['flags'])}" if r["flags"] else ""
        if "error" in r:
            print(f"  {r['speed_kmh']:6.0f} {r['model']:8s} failed: {r['error']}{flags}")
        else:
            print(f"  {r['speed_kmh']:6.0f} {r['model']:8s} {r['alpha_deg']:7.2f} {r['elevator_deg']:7.2f} "
                  f"{r['tip_deflection_mm']:7.0f} {r['twist86_deg']:7.3f}{flags}")
    flagged = [r for r in result.rows if r["flags"]]
    print(f"envelope: {len(flagged)} of {len(result.rows)} points outside it (kept, flagged in trim.csv)"
          + (f", the first at {describe(flagged[0])}" if flagged else ""))
    for line in warnings:
        print(f"  {line}")
    print(f"wrote {out / 'trim.csv'}, results.json and the PNG/VTK files in {out}")
