"""Benchmark: the README's level sweep, ``aerotailor trim --nz 1 --speeds 80:280:10 --out DIR`` (coarse mesh, 21
speeds, elastic and rigid, the CSV, JSON, three PNGs and the VTK), a new process each run, for two or more installs
side by side: their runs alternate, the order reversed every turn (A B, B A, ...), so that each pair meets the
machine in the same seconds (a shared virtual machine's speed moves by a factor of two within an hour) and neither
always runs first. The first run of each install is left out (numba's cache, the page cache).

Run: python benchmarks/trim_command.py --runs 10 NAME=PATH/TO/aerotailor NAME=...; prints one markdown table of
wall time and CPU (user + sys of the command, its threads and its figures' processes) per install, their medians,
and each install's median ratio of wall time to the first install's over the pairs.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import tempfile
import time

COMMAND = ("trim", "--nz", "1", "--speeds", "80:280:10")


def run_once(executable: str, out: str) -> tuple[float, float]:
    """Wall time and CPU (s) of one run of the command (its children's CPU, waited for, included)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([executable, *COMMAND, "--out", out], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("installs", nargs="+", help="NAME=path of an install's aerotailor executable")
    parser.add_argument("--runs", type=int, default=10, help="measured runs of each install")
    args = parser.parse_args()
    if args.runs < 1:
        parser.error(f"--runs {args.runs}: at least 1")
    installs = {}
    for item in args.installs:
        name, _, executable = item.partition("=")
        if not name or not executable or name in installs:
            parser.error(f"{item!r}: NAME=PATH with a NAME of its own")
        installs[name] = executable
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in installs}
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as scratch:
        for turn in range(args.runs + 1):
            for name, executable in list(installs.items())[::1 if turn % 2 == 0 else -1]:
                measured = run_once(executable, os.path.join(scratch, name))
                if turn:
                    times[name].append(measured)
    first = next(iter(installs))
    print(f"1-minute load average before and after: {load_before:.2f}, {os.getloadavg()[0]:.2f}")
    print("| install | wall (s), runs | wall median | CPU median | wall / " + first + ", median of the pairs |")
    print("|---|---|---|---|---|")
    for name, runs in times.items():
        walls = [w for w, _ in runs]
        ratio = statistics.median(w / w0 for (w, _), (w0, _) in zip(runs, times[first], strict=True))
        print(f"| {name} | {', '.join(f'{w:.2f}' for w in sorted(walls))} | {statistics.median(walls):.2f} | "
              f"{statistics.median(c for _, c in runs):.2f} | {ratio:.3f} |")


if __name__ == "__main__":
    main()
