"""The ``aerotailor`` command line: argument parsing, units at the edge (km/h, deg, mm; SI inside) and
printing; one module per command, the physics in the core packages."""

from __future__ import annotations

import argparse
import gc
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from importlib import import_module
from pathlib import Path

from aerotailor import __version__
from aerotailor.errors import InputError
from aerotailor.structure.model import SHELL_FORMULATIONS

SHELL_HELP = ("the deck's CQUAD4: mitc4 (MITC4 shear, full bending) or quad4 (MSC's QUAD4 of 1998: MacNeal's shear, "
              "the twist at the centre; default, docs/validation.md §4.1)")
GC_THRESHOLD = 10_000  # container allocations between the cyclic collector's youngest-generation passes (700 by
# default): a command allocates hundreds of thousands (cards, matplotlib artists), little of it cyclic garbage


_FREEZING: ContextVar[bool] = ContextVar("freezing", default=False)  # within a command that froze its modules


@contextmanager
def paused_collector() -> Iterator[None]:
    """The cyclic collector paused while the block imports modules; within a command (:func:`_command`) what they
    made is kept out of the collector's passes until the command ends (:func:`gc.freeze`)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if _FREEZING.get():
            gc.freeze()
        if enabled:
            gc.enable()


def _command(name: str):
    """The ``run`` of command module ``name``, imported when the command runs (``--help`` stays fast). The
    modules' objects live as long as the process: they are imported with the cyclic collector paused and kept
    out of its passes while the command runs (:func:`paused_collector`; a full pass would scan them all again),
    and the collector is as it was afterwards (for callers of :func:`main` in one process, e.g. the tests)."""
    def run(args: argparse.Namespace) -> None:
        threshold = gc.get_threshold()
        frozen = gc.get_freeze_count() == 0  # (a caller's own frozen objects are left as they are)
        freezing = _FREEZING.set(frozen)
        try:
            with paused_collector():
                module = import_module(f"aerotailor.cli.{name}")
            gc.set_threshold(GC_THRESHOLD, *threshold[1:])
            module.run(args)
        finally:
            if frozen:
                gc.unfreeze()
            _FREEZING.reset(freezing)
            gc.set_threshold(*threshold)
    return run


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="aerotailor",
        description="Aeroelastic analysis and tailoring of composite sailplanes. "
        "Command-line units: speeds km/h, angles deg, deflections mm; results files say their units.",
    )
    parser.add_argument("--version", action="version", version=f"aerotailor {__version__}")
    parser.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def add(name: str, help_text: str) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=help_text, description=help_text)
        p.add_argument("--out", required=True, type=Path, help="output folder (created if missing)")
        return p

    mesh_choices = ("coarse", "medium", "fine")
    p = add("model", "build the glider: glider.bdf (SOL 103 deck), results.json (mass, CG, inertia), mesh PNG")
    p.add_argument("--config", type=Path, help="glider TOML (default: the built-in G18)")
    p.add_argument("--mesh", choices=mesh_choices, default="coarse", help="mesh density (default coarse)")
    p.add_argument("--mass-case", default="reference", help="mass case of the deck (default: reference)")
    p.add_argument("--sol", type=int, choices=(103, 144, 145), default=103,
                   help="the deck's solution: 103 normal modes (default), 144 static aeroelastic trim (glider144.bdf: "
                        "a TRIM subcase per --speeds at --nz), 145 flutter (glider145.bdf: PKNL at --speeds on --modes "
                        "elastic modes); 144 and 145 with the hinges locked, as trim and stability")
    p.add_argument("--nz", type=float, help="--sol 144: load factor n_z (default 1)")
    p.add_argument("--speeds", help="--sol 144: A:B:STEP or V1,V2,... in km/h, sea-level ISA (default 100:280:20); "
                                    "--sol 145: km/h EAS at sea level (default 100 km/h to 1.3 V_D in 10 km/h)")
    p.add_argument("--modes", type=int, help="--sol 145: elastic modes (default 40, as stability)")
    p.set_defaults(run=_command("model"))

    p = add("modes", "free-free normal modes of the glider or of a Nastran deck")
    p.add_argument("--config", type=Path, help="glider TOML (default: the built-in G18)")
    p.add_argument("--mesh", choices=mesh_choices, default="coarse", help="mesh density (default coarse)")
    p.add_argument("--mass-case", default="reference", help="mass case of the glider (default: reference)")
    p.add_argument("--bdf", type=Path, help="a Nastran bulk data deck instead of the glider")
    p.add_argument("--n", type=int, help="number of modes (default: the deck's EIGRL/EIGR ND, else 20; "
                   "glider: 30)")
    p.add_argument("--shell", choices=tuple(SHELL_FORMULATIONS), help=SHELL_HELP)
    p.set_defaults(run=_command("modes"))

    p = add("solve", "run a Nastran deck (SOL 103, 144, 145 as far as supported), results as JSON")
    p.add_argument("deck", type=Path, help="Nastran input deck (.bdf/.dat)")
    p.add_argument("--shell", choices=tuple(SHELL_FORMULATIONS), help=SHELL_HELP)
    p.set_defaults(run=_command("solve"))

    p = add("aero", "lattice, AIC matrices and rigid aerodynamic derivatives")
    p.add_argument("source", nargs="?", type=Path, help="a Nastran deck with CAERO cards (default: the glider)")
    p.add_argument("--config", type=Path, help="glider TOML (default: the built-in G18)")
    p.add_argument("--mach", type=float, required=True, help="Mach number")
    p.add_argument("--k", type=float, nargs="*", default=[],
                   help="reduced frequencies k = ω c_ref/(2U) of the doublet lattice (c_ref: AERO REFC, else AEROS "
                        "REFC; the glider's MAC)")
    p.add_argument("--dlm-method", choices=("quartic", "parabolic"), default="quartic",
                   help="doublet-lattice span fit (default quartic, as Nastran)")
    p.add_argument("--modes", type=int, default=0, help="generalised forces of the glider's first N elastic modes")
    p.add_argument("--mesh", choices=mesh_choices, default="coarse", help="structural mesh for --modes")
    p.set_defaults(run=_command("aero"))

    p = add("trim", "elastic and rigid longitudinal trim over a speed range (km/h)")
    p.add_argument("--config", type=Path, help="glider TOML (default: the built-in G18)")
    p.add_argument("--mass-case", help="mass case of the config (default: the reference case)")
    p.add_argument("--nz", type=float, default=1.0, help="load factor n_z (default 1)")
    p.add_argument("--speeds", default="100:280:20", help="A:B:STEP in km/h (default 100:280:20)")
    p.add_argument("--only", choices=("rigid", "elastic"), help="trim only one model")
    p.add_argument("--mesh", choices=mesh_choices, default="coarse", help="structural mesh (default coarse)")
    p.add_argument("--method", choices=("direct", "modal"), default="direct",
                   help="trim on the whole structure (default; no modal truncation) or on --modes elastic modes")
    p.add_argument("--modes", type=int, default=20,
                   help="symmetric elastic modes of the modal trim and of its convergence table (default 20)")
    p.add_argument("--convergence", action="store_true",
                   help="also the modal trim's convergence in the number of modes at the highest speed (results.json)")
    p.add_argument("--strict", action="store_true",
                   help="a trim point outside the config's [envelope] is an error (default: kept and flagged)")
    p.set_defaults(run=_command("trim"))

    p = add("stability", "flutter and divergence of the glider by the PK method, aileron effectiveness and reversal, "
                         "over a speed range (km/h EAS, sea level), clearance to 1.2 V_D")
    p.add_argument("--config", type=Path, help="glider TOML (default: the built-in G18)")
    p.add_argument("--mass-case", help="one mass case of the config (default: every mass case)")
    p.add_argument("--controls", choices=("fixed", "free", "both"), default="both",
                   help="control surfaces fixed (hinges locked), free (each on its control circuit's spring, the "
                        "mechanism modes in the basis) or both (default; CS 22.629 asks for both)")
    p.add_argument("--lattice-convergence", action="store_true",
                   help="also the flutter speed on lattices of 1, 1.5 and 2 times the box density (results.json "
                        "convergence.lattice)")
    p.add_argument("--speeds", help="A:B:STEP in km/h EAS (default 100 km/h to 1.3 V_D in 10 km/h)")
    p.add_argument("--modes", type=int, default=40,
                   help="elastic modes of the analysis, both symmetries (default 40; 1.5 N for the convergence)")
    p.add_argument("--mesh", choices=mesh_choices, default="coarse", help="structural mesh (default coarse)")
    p.set_defaults(run=_command("stability"))

    p = add("check", "certification-style check of a glider: strength and buckling at the CS-22 ultimate loads, "
                     "flutter, divergence and aileron reversal to 1.2 V_D, twist and tip deflection against the "
                     "config's [limits]; margins.csv, results.json (cleared: every margin >= 0)")
    p.add_argument("--config", type=Path, help="glider TOML (default: the built-in G18)")
    p.add_argument("--mesh", choices=("coarse", "medium"), default="coarse", help="structural mesh (default coarse)")
    p.set_defaults(run=_command("check"))

    p = add("material-test", "reduce 0°/90°/45° tension tests to E1, E2, nu12, nu21, G12 and a MAT8 card")
    p.add_argument("spec", type=Path, help="tension-test spec (TOML; docs/cli.md gives its format)")
    p.set_defaults(run=_command("material_test"))
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script. Every error ends as one line ``aerotailor CMD: error: …`` and exit
    code 1 (bad input: our InputError, a file that cannot be read or written; anything unexpected says so and
    that ``--debug`` shows its traceback); a failed run leaves ``results.json`` with ``"status": "failed"`` and
    the message, and none of the files an earlier run wrote there."""
    parser = build_parser()
    args = parser.parse_args(argv)
    out = getattr(args, "out", None)
    try:
        if out is not None:
            _clear_earlier_run(Path(out))
        args.run(args)
    except Exception as exc:  # one line per failure; the traceback only on request
        if args.debug:
            raise
        message = _message(exc)
        print(f"aerotailor {args.command}: error: {message}", file=sys.stderr)
        if out is not None:
            _record_failure(Path(out), args.command, message)
        return 1
    return 0


def _message(exc: Exception) -> str:
    if isinstance(exc, InputError):
        return str(exc)
    if isinstance(exc, OSError):
        where = exc.filename if exc.filename is not None else "a file"
        return f"{where}: {exc.strerror or exc}"
    return f"unexpected {type(exc).__name__}: {exc} (run again with --debug for the traceback)"


def _clear_earlier_run(out: Path) -> None:
    """Remove what an earlier run wrote into ``out`` (its results.json and the files it lists), so that nothing
    of it looks current beside a new run's files; ``out`` must be a folder or not exist yet (it is created
    before the run: a folder that cannot be made is said at once)."""
    from aerotailor.post.files import owned_files

    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out}: exists and is not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"--out {out}: cannot create the folder ({exc.strerror or exc})") from None
    for path in owned_files(out):
        path.unlink(missing_ok=True)


def _record_failure(out: Path, command: str, message: str) -> None:
    """``"status": "failed"`` and the message in results.json: added to the one this run wrote (an earlier
    run's was removed at the start: e.g. ``solve`` records every subcase's error before it fails), else alone."""
    import json

    from aerotailor.post.files import write_json

    data = {}
    try:
        data = json.loads((out / "results.json").read_text())
    except (OSError, ValueError):
        pass
    try:
        write_json(out / "results.json", (data if isinstance(data, dict) else {})
                   | {"status": "failed", "command": command, "message": message})
    except OSError:
        pass  # the folder itself cannot be written: the message on stderr is all there is


if __name__ == "__main__":
    sys.exit(main())
