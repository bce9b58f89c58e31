"""Benchmark: the G18 glider from configuration to 32 free-free modes, step by step, at one density.

Run: python benchmarks/bench_glider.py --mesh fine [--out DIR]; prints one JSON line of wall times (s).
"""

from __future__ import annotations

import argparse
import json
import resource
import tempfile
import time
from pathlib import Path

from aerotailor.geometry.config import load_config
from aerotailor.nastran.glider_deck import write_glider_deck
from aerotailor.nastran.structure_reader import read_structure
from aerotailor.structure.assembly import assemble
from aerotailor.structure.constraints import reduce
from aerotailor.structure.glider_mesh import build_glider_mesh
from aerotailor.structure.modes import solve_eigen


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mesh", choices=("coarse", "medium", "fine"), default="fine")
    parser.add_argument("--out", type=Path, help="folder for the deck (default: a temporary one)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = args.out or Path(tmp)
        times = {}
        start = time.perf_counter()
        config = load_config()
        mesh = build_glider_mesh(config, args.mesh)
        times["mesh_s"] = time.perf_counter() - start
        start = time.perf_counter()
        deck = write_glider_deck(mesh, config, folder / "glider.bdf")
        times["write_deck_s"] = time.perf_counter() - start
        start = time.perf_counter()
        model = read_structure(deck)
        times["read_deck_s"] = time.perf_counter() - start
        start = time.perf_counter()
        stiffness, mass = assemble(model)
        k_ff, m_ff, _ = reduce(model, stiffness, mass)
        times["assemble_reduce_s"] = time.perf_counter() - start
        start = time.perf_counter()
        values, _ = solve_eigen(k_ff, m_ff, 32)
        times["eigen_32_s"] = time.perf_counter() - start
    times |= {"mesh": args.mesh, "n_dof": model.points.n_dof, "n_free_dof": k_ff.shape[0],
              "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}
    print(json.dumps(times))


if __name__ == "__main__":
    main()
