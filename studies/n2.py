"""The N2 diagram of the G18 tailoring model as a standalone HTML file (headless)."""

from __future__ import annotations

import argparse
from pathlib import Path

import openmdao.api as om
from tailoring_setup import build_problem

from aerotailor.post.files import write_json


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    problem, _ = build_problem(args.out)
    problem.setup()
    problem.final_setup()
    html = args.out / "n2.html"
    om.n2(problem, outfile=str(html), show_browser=False, display_in_notebook=False,
          title="G18 tailoring model (aerotailor)")
    write_json(args.out / "results.json", {"n2_html": str(html)})
    print(f"wrote {html}")


if __name__ == "__main__":
    main()
