"""The tailoring problem the studies share: the coarse G18, its three wing-skin zones as design zones, and
the flight points of DESIGN §4 (level flight at 150 and 280 km/h, an n_z = 4 pull-up at 280 km/h), on the
first 12 symmetric elastic modes (those of the first 24 of either symmetry): with 6 the pull-up's tip
deflection and root bending are 6 % and 3 % short of their converged values, with 12 within 0.1 % of 18's
(as the trim sweep's mode-convergence table shows too)."""

from __future__ import annotations

from pathlib import Path

import openmdao.api as om

from aerotailor.aeroelastic.tailoring import FlightPoint, build_tailoring_data
from aerotailor.components.tailoring_group import TailoringGroup

POINTS = [FlightPoint(150.0, 1.0), FlightPoint(280.0, 1.0), FlightPoint(280.0, 4.0)]


def build_problem(out: Path, mesh: str = "coarse", n_modes: int = 12, driver=None) -> tuple[om.Problem, object]:
    data = build_tailoring_data(None, mesh, out / "structure", POINTS, n_modes=n_modes)
    problem = om.Problem(reports=False)
    problem.model.add_subsystem("g", TailoringGroup(data=data))
    if driver is not None:
        problem.driver = driver
    return problem, data


class DOEDriver(om.DOEDriver):
    """OpenMDAO's DOEDriver, with each case's success recorded: in OpenMDAO 3.41 it sets the case's
    success flag and message (0 after an AnalysisError or another exception) but hands the recorder a
    fresh metadata record, so every case reads as a success; its AnalysisDriver passes its own, as here."""

    def _get_recorder_metadata(self, case_name: str) -> dict:
        metadata = getattr(self, "_metadata", None)
        if metadata is None:
            return super()._get_recorder_metadata(case_name)
        metadata["name"] = case_name
        return metadata

