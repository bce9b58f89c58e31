"""Benchmark: the sizing study's total derivatives against one analysis.

The problem ``studies/tailor_wing.py`` optimises, built by its own ``_optimise`` (its design variables, constraints
and objective; the driver SLSQP's, whose run is replaced by one analysis): ``run_model`` at the G18's laminates,
``run_model`` at a new design (zone 0's plies +1 %) and ``compute_totals`` of the driver's constraints and objective
by its design variables, as SLSQP asks for them, in the mode the problem set up (OpenMDAO's "auto"). Process CPU
time (``time.process_time``, all threads) beside wall. With ``--profile FILE`` the totals run under cProfile on
process CPU time (stats written to FILE: the seconds a function's threads ran, whatever the machine's load; the
timings then include the profiler's overhead).

Run: python benchmarks/tailoring_totals.py [--without free ...] [--profile FILE] [--save FILE.npz] [--repeats 1];
one JSON line.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import resource
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "studies"))

import numpy as np  # noqa: E402
import openmdao.api as om  # noqa: E402
import tailor_wing  # noqa: E402
from openmdao.core.driver import Driver  # noqa: E402
from tailoring_setup import ZONES_TOML, deck_masses  # noqa: E402

from aerotailor.glider.config import load_config  # noqa: E402


class AnalysisOnly(om.ScipyOptimizeDriver):
    """The study's SLSQP driver (its options, recording and relevance) whose run is one analysis."""

    def run(self) -> bool:
        return Driver.run(self)


def build(out: Path, without: list[str], mesh: str) -> tailor_wing.Pass:
    """The study's first pass's problem, set up and analysed once at the G18's laminates."""
    args = argparse.Namespace(out=out, maxiter=1, mesh=mesh)
    study_build = tailor_wing.build_design_problem

    def analysis_only(out, mesh, driver, *rest, **options):
        return study_build(out, mesh, AnalysisOnly(), *rest, **options)

    tailor_wing.build_design_problem = analysis_only
    try:
        masses = deck_masses(ZONES_TOML, out / "structure" / "masses", mesh)
        return tailor_wing._optimise(args, load_config(ZONES_TOML), set(without), masses, out / "structure", None,
                                    factors={})  # the first pass: no mesh factors yet
    finally:
        tailor_wing.build_design_problem = study_build


def timed(function) -> tuple[object, float, float]:
    """``function()``'s value, wall and process CPU time (s)."""
    wall, cpu = time.perf_counter(), time.process_time()
    value = function()
    return value, time.perf_counter() - wall, time.process_time() - cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--without", nargs="*", default=[], help="tailor_wing.py's --without")
    parser.add_argument("--mesh", default="coarse", choices=("coarse", "medium"))
    parser.add_argument("--repeats", type=int, default=1, help="new designs, each analysed and differentiated")
    parser.add_argument("--profile", type=Path, help="cProfile stats of the (last) totals to this file")
    parser.add_argument("--save", type=Path, help="the (last) totals to this .npz, one array per response and "
                        "design variable (to compare two versions of the code)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        run, build_wall, build_cpu = timed(lambda: build(Path(folder), args.without, args.mesh))
        problem = run.problem
        rows = []
        for repeat in range(args.repeats):
            name = "g.zone0.ply_thickness"
            problem.set_val(name, problem.get_val(name) * 1.01)
            analysis = timed(problem.run_model)[1:]
            profiler = cProfile.Profile(time.process_time) if args.profile and repeat == args.repeats - 1 else None
            if profiler is not None:
                profiler.enable()
            totals, *seconds = timed(problem.compute_totals)
            if profiler is not None:
                profiler.disable()
                profiler.dump_stats(args.profile)
            rows.append((analysis, seconds))
        if args.save:
            np.savez(args.save, **{f"{of}|{wrt}": value for (of, wrt), value in totals.items()})
    designvars, constraints = problem.driver._designvars, problem.driver._cons
    print(json.dumps({
        "case": "tailor_wing first pass", "without": args.without, "mesh": args.mesh, "mode": problem._mode,
        "design_variables": int(sum(m["size"] for m in designvars.values())),
        "constraints": int(sum(m["size"] for m in constraints.values())),
        "build_s": {"wall": round(build_wall, 1), "cpu": round(build_cpu, 1)},
        "run_model_s": [{"wall": round(a[0], 2), "cpu": round(a[1], 2)} for a, _ in rows],
        "compute_totals_s": [{"wall": round(t[0], 2), "cpu": round(t[1], 2)} for _, t in rows],
        "ratio_cpu": [round(t[1] / a[1], 2) for a, t in rows],
        "peak_memory_gb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20, 2)}))


if __name__ == "__main__":
    main()
