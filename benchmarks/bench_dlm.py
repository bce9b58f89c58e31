"""Benchmark: unsteady doublet-lattice A_jj(k) of the same lattices, aerotailor beside PanelAero
(VLM.calc_Ajj + DLM.calc_Ajj, as PanelAero's calc_Qjj adds them): wall time and peak memory, each run in
a fresh process; peak memory is the growth of the resident set during the AIC: the peak (VmHWM) is
reset just before it (Linux /proc/self/clear_refs), so imports, the lattice and the loading of aerotailor's
compiled kernel (numba, cached after its first compilation; a warm-up call on 8 boxes) do not count.

Run: python benchmarks/bench_dlm.py [--boxes 500 2000 4000] [--method parabolic quartic]; one JSON line
per size and method (Mach 0.5, k = 0.3 on c_ref = 1: PanelAero's ω/U = 0.6); times are the best of three
runs up to 2000 boxes (one beyond), the peak memory that of the first run.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

CASE = """
import copy, json, time, numpy as np
from benchmarks.bench_vlm import wing
lattice = wing({boxes})
if {tool!r} == "aerotailor":
    from aerotailor.aero.dlm import dlm_aic
    dlm_aic(wing(8), 0.5, 0.3, 1.0, method={method!r})  # numba's compiled kernel loaded, as an import
else:
    from panelaero import DLM, VLM
def status(key):  # kB in /proc/self/status
    return next(int(line.split()[1]) for line in open("/proc/self/status") if line.startswith(key))
with open("/proc/self/clear_refs", "w") as f:  # reset the peak resident set (VmHWM) to the current one
    f.write("5")
def run():
    if {tool!r} == "aerotailor":
        return dlm_aic(lattice, 0.5, 0.3, 1.0, method={method!r})
    grid = {{"offset_j": lattice.collocation, "offset_P1": lattice.p1, "offset_P3": lattice.p3,
            "offset_l": 0.5 * (lattice.p1 + lattice.p3), "N": lattice.normal, "A": lattice.area,
            "l": lattice.chord, "n": lattice.n}}
    with np.errstate(all="ignore"):
        return VLM.calc_Ajj(copy.deepcopy(grid), 0.5)[0] + DLM.calc_Ajj(copy.deepcopy(grid), 0.5, 0.6,
                                                                          method={method!r})
before = status("VmRSS:")
times = []
for repeat in range({repeats}):
    start = time.perf_counter()
    ajj = run()
    times.append(time.perf_counter() - start)
    if repeat == 0:
        peak = status("VmHWM:")
    if repeat < {repeats} - 1:
        del ajj
seconds = min(times)
np.save({save!r}, ajj)
print(json.dumps(dict(seconds=seconds, peak_mb=(peak - before) / 1024,
                      matrix_mb=ajj.nbytes / 2**20, boxes=lattice.n)))
"""


def run(tool: str, boxes: int, method: str, save: str) -> dict:
    repeats = 3 if boxes <= 2000 else 1  # best of three where it is affordable (PanelAero: 20-30 s at 2000)
    code = CASE.format(tool=tool, boxes=boxes, method=method, save=save, repeats=repeats)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    import numpy as np

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--boxes", type=int, nargs="+", default=[500, 2000, 4000])
    parser.add_argument("--method", nargs="+", default=["parabolic", "quartic"], choices=["parabolic", "quartic"])
    args = parser.parse_args()
    for boxes in args.boxes:
        for method in args.method:
            ours = run("aerotailor", boxes, method, "/tmp/bench_dlm_ours.npy")
            theirs = run("panelaero", boxes, method, "/tmp/bench_dlm_theirs.npy")
            a, b = np.load("/tmp/bench_dlm_ours.npy"), np.load("/tmp/bench_dlm_theirs.npy")
            print(json.dumps({"boxes": ours["boxes"], "method": method, "aerotailor_s": ours["seconds"],
                              "panelaero_s": theirs["seconds"], "ratio": theirs["seconds"] / ours["seconds"],
                              "matrix_mb": ours["matrix_mb"], "aerotailor_peak_mb": ours["peak_mb"],
                              "panelaero_peak_mb": theirs["peak_mb"],
                              "max_rel_difference": float(np.abs(a - b).max() / np.abs(b).max())}), flush=True)


if __name__ == "__main__":
    main()
