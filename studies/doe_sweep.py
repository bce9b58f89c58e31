"""A Latin-hypercube DOE over the ply angles of the G18's three wing-skin zones (thicknesses optional),
recorded; in parallel under MPI by OpenMDAO's own route (``mpirun -n 2 python doe_sweep.py --parallel``,
which needs the ``mpi`` extra: mpi4py, an MPI runtime and petsc4py). A case that fails (a singular trim, an
eigen solve that cannot separate two modes) is recorded as failed and the sweep goes on."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import openmdao.api as om
from openmdao.drivers.doe_generators import DOEGenerator
from openmdao.utils.mpi import MPI
from tailoring_setup import POINTS, PULL_UP, DOEDriver, build_problem
from tqdm import tqdm

from aerotailor.post.files import save_figure, write_json
from aerotailor.structure.row_threads import ranks_sharing_cores, share_cores

OUTPUTS = {"tip_pullup_mm": ("g.deformation.tip_deflection", "mm", PULL_UP),
           "twist86_pullup_deg": ("g.deformation.twist86", "deg", PULL_UP),
           "alpha_150_deg": ("g.trim.alpha", "deg", 0), "structural_mass_kg": ("g.mass.structural_mass", "kg", 0)}


class ProgressGenerator(DOEGenerator):
    """Another generator's cases with a progress bar (the DOE driver iterates them)."""

    def __init__(self, inner: DOEGenerator, total: int, show: bool) -> None:
        super().__init__()
        self.inner, self.total, self.show = inner, total, show

    def __call__(self, design_vars, model=None):
        yield from tqdm(self.inner(design_vars, model), total=self.total, desc="DOE", unit="case",
                        disable=not self.show)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--samples", type=int, default=12, help="Latin-hypercube samples")
    parser.add_argument("--thicknesses", action="store_true", help="vary the ply thicknesses too (±30 %%)")
    parser.add_argument("--parallel", action="store_true", help="DOEDriver run_parallel (under mpirun)")
    parser.add_argument("--seed", type=int, default=7)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    generator = om.LatinHypercubeGenerator(samples=args.samples, seed=args.seed)
    rank0 = MPI is None or MPI.COMM_WORLD.rank == 0
    if MPI is not None:  # ranks that run on the same cores share them, rather than each taking all of them
        share_cores(ranks_sharing_cores(MPI.COMM_WORLD.Split_type(MPI.COMM_TYPE_SHARED)))
    driver = DOEDriver(ProgressGenerator(generator, args.samples, rank0))
    driver.options["run_parallel"] = args.parallel
    driver.options["procs_per_model"] = 1
    problem, data = build_problem(args.out, driver=driver)
    for z, (thickness, angle) in enumerate(zip(data.thickness, data.angle, strict=True)):
        problem.model.add_design_var(f"g.zone{z}.ply_angle", lower=angle - 30.0, upper=angle + 30.0, units="deg")
        if args.thicknesses:
            problem.model.add_design_var(f"g.zone{z}.ply_thickness", lower=0.7 * thickness, upper=1.3 * thickness,
                                         units="m")
    for path, units, _ in OUTPUTS.values():
        if path.endswith("structural_mass"):
            problem.model.add_objective(path, units=units)
        else:
            problem.model.add_constraint(path, units=units)  # recorded responses, no bounds
    recorder = args.out / "doe.sql"
    problem.driver.add_recorder(om.SqliteRecorder(str(recorder)))
    problem.setup()
    problem.run_driver()
    problem.cleanup()
    if MPI is not None:
        MPI.COMM_WORLD.barrier()  # every rank's recorder closed before rank 0 reads them
    if not rank0:
        return
    rows = []
    for file in sorted(args.out.glob("doe.sql*")):  # doe.sql, or doe.sql_<rank> per process of a parallel run
        rank = file.name.rsplit("_", 1)[-1]
        if file.suffix != ".sql" and not rank.isdigit():
            continue  # the metadata file of a parallel run
        for case in om.CaseReader(str(file)).get_cases("driver"):
            row = {"success": bool(case.success), "rank": int(rank) if rank.isdigit() else 0,
                   "design": {name: np.ravel(value).tolist() for name, value in case.get_design_vars().items()}}
            if case.success:
                for name, (path, units, index) in OUTPUTS.items():
                    row[name] = float(np.ravel(case.get_val(path, units=units))[index])
            rows.append(row)
    good = [r for r in rows if r["success"]]
    if good:
        _pairs(args.out / "pairs.png", good)
    result = {"n_cases": len(rows), "n_failed": len(rows) - len(good), "cases": rows,
              "flight_points": [{"speed_kmh": p.speed_kmh, "nz": p.n_z} for p in POINTS],
              "files": {"recorder": recorder.name, "pairs_png": "pairs.png"}}
    write_json(args.out / "results.json", result)
    print(f"{len(rows)} cases, {len(rows) - len(good)} failed; wrote {args.out / 'results.json'}")


def _pairs(path: Path, rows: list) -> None:
    from matplotlib.figure import Figure

    names = list(OUTPUTS)
    figure = Figure(figsize=(10, 10), layout="constrained")
    axes = figure.subplots(len(names), len(names))
    values = {n: np.array([r[n] for r in rows]) for n in names}
    for i, a in enumerate(names):
        for j, b in enumerate(names):
            ax = axes[i, j]
            if i == j:
                ax.hist(values[a], bins=8)
            else:
                ax.scatter(values[b], values[a], s=8)
            if i == len(names) - 1:
                ax.set_xlabel(b, fontsize=8)
            if j == 0:
                ax.set_ylabel(a, fontsize=8)
    save_figure(path, figure)


if __name__ == "__main__":
    main()
