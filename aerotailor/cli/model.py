"""``aerotailor model``: the glider built: glider.bdf (SOL 103), or with ``--sol 144|145`` also the SOL 144 trim or
SOL 145 flutter deck of the trim and stability commands' model; mass properties, mesh picture and VTK."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from aerotailor.aeroelastic.flight import KMH, SEA_LEVEL_SPEED_OF_SOUND, FlightCondition
from aerotailor.cli.speeds import parse_speeds
from aerotailor.errors import InputError
from aerotailor.glider.model import build_glider, model_summary
from aerotailor.post.files import write_json
from aerotailor.post.glider_plots import write_glider_pictures


def _aero_deck(args: argparse.Namespace, glider, out: Path) -> dict:
    """Write glider144.bdf or glider145.bdf; results.json's ``deck`` entry."""
    from aerotailor.glider import aero_deck
    from aerotailor.glider import stability as st

    if args.sol == 144:
        nz = 1.0 if args.nz is None else args.nz
        speeds = parse_speeds(args.speeds or "100:280:20")
        flights = [FlightCondition.from_kmh(v, nz, glider.case) for v in speeds]
        path = aero_deck.sol144_deck(glider, flights, out / "glider144.bdf")
        info = {"nz": nz, "speeds_kmh": speeds.tolist(), "subcases": len(flights)}
    else:
        speeds = st.default_speeds_kmh(glider.config.envelope.vd_kmh) if args.speeds is None \
            else parse_speeds(args.speeds)
        path = aero_deck.sol145_deck(glider, speeds, args.modes, st.K_VALUES, st.G_MODAL, out / "glider145.bdf")
        info = {"speeds_kmh": speeds.tolist(), "n_modes": args.modes, "method": "PKNL",
                "machs": (speeds * KMH / SEA_LEVEL_SPEED_OF_SOUND).tolist(), "k_values": list(st.K_VALUES),
                "modal_damping_g": st.G_MODAL}
    return {"sol": args.sol, "file": path.name, **info,
            "units": "deck in SI (m, kg, s, N); speeds here km/h (true = EAS at sea level)"}


def _check(args: argparse.Namespace) -> None:
    """The options of the aerodynamic decks: only with their --sol, values allowed."""
    given = [f"--{name}" for name in ("nz", "speeds", "modes") if getattr(args, name) is not None]
    allowed = {103: [], 144: ["--nz", "--speeds"], 145: ["--speeds", "--modes"]}[args.sol]
    wrong = [name for name in given if name not in allowed]
    if wrong:
        raise InputError(f"{', '.join(wrong)} with --sol {args.sol}: --nz and --speeds go with --sol 144, --speeds "
                         "and --modes with --sol 145")
    if args.nz is not None and not np.isfinite(args.nz):
        raise InputError(f"--nz {args.nz}: the load factor must be finite")
    if args.speeds is not None and max(parse_speeds(args.speeds)) * KMH >= SEA_LEVEL_SPEED_OF_SOUND:
        raise InputError(f"--speeds {args.speeds}: the lattice is subsonic (speeds below "
                         f"{SEA_LEVEL_SPEED_OF_SOUND / KMH:.0f} km/h)")
    if args.sol == 145:
        args.modes = 40 if args.modes is None else args.modes
        if args.modes < 1:
            raise InputError(f"--modes {args.modes}: the number of elastic modes must be >= 1")


def run(args: argparse.Namespace) -> None:
    out = Path(args.out)
    _check(args)
    n_modes = args.modes + 6 if args.sol == 145 else 30
    glider = build_glider(args.config, args.mesh, out, args.mass_case, n_modes, lock_hinges=args.sol != 103)
    data = model_summary(glider)
    data["files"] = write_glider_pictures(glider, out)
    if args.sol != 103:
        data["deck"] = _aero_deck(args, glider, out)
        data["files"]["aero_deck"] = data["deck"]["file"]
    write_json(out / "results.json", data)
    print(f"G18 glider, {args.mesh} mesh: {data['n_grids']} grids, {data['n_dof']} DOF, {data['n_elements']} elements; "
          f"span {data['span_m']:.2f} m, wing area {data['wing_area_m2']:.2f} m², AR {data['aspect_ratio']:.1f}")
    print(f"mass case {glider.case}: {data['mass_kg']:.1f} kg, CG x = {data['cg_m'][0] * 1000:.0f} mm, "
          f"z = {data['cg_m'][2] * 1000:.0f} mm (x aft of the wing root leading edge)")
    extra = f", {data['deck']['file']} (SOL {args.sol})" if args.sol != 103 else ""
    print(f"wrote {out / 'results.json'}, glider.bdf{extra}, mesh.png, glider.vtk")
