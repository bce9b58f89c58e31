"""The tailoring study's design zones: the wing skin in six spanwise zones with the upper and lower skins apart
(``wing.skin_surfaces_apart``, zones ``wing_skin_upper_k`` / ``wing_skin_lower_k``), set by the study's config
override; carrying the G18's laminates it is the G18's structure, so its trim is the default's."""

from pathlib import Path

import numpy as np
import pytest

from aerotailor import InputError
from aerotailor.aeroelastic.flight import FlightCondition
from aerotailor.glider.config import load_config, meshed_zones, skin_zones
from aerotailor.glider.model import build_glider
from aerotailor.glider.skin_panels import wing_skin_panels
from aerotailor.glider.sweep import trim_sweep

ZONES_TOML = Path(__file__).parents[1] / "studies" / "tailor_wing_zones.toml"


def _load(tmp_path, text: str):
    path = tmp_path / "user.toml"
    path.write_text(text)
    return load_config(path)


def test_the_default_keeps_three_skin_zones() -> None:
    wing = load_config().wing
    assert not wing.skin_surfaces_apart
    assert skin_zones(wing) == ["wing_skin_1", "wing_skin_2", "wing_skin_3"]


def test_the_study_zones_are_six_stations_upper_and_lower() -> None:
    config = load_config(ZONES_TOML)
    zones = skin_zones(config.wing)
    assert zones == [f"wing_skin_{side}_{k}" for k in range(1, 7) for side in ("upper", "lower")]
    assert set(zones) <= set(meshed_zones(config.wing))
    # the G18's laminates: inner inboard of 3 m, mid to 6 m, outer beyond
    assert [config.zones[z] for z in zones[::2]] == ["wing_skin_inner"] * 2 + ["wing_skin_mid"] * 2 + [
        "wing_skin_outer"] * 2


@pytest.mark.parametrize("text,message", [
    ("[wing]\nskin_surfaces_apart = 1\n", "wing.skin_surfaces_apart = 1 is not allowed (true or false)"),
    ("[wing]\nskin_surfaces_apart = 'yes'\n", "wing.skin_surfaces_apart = 'yes' is not allowed (true or false)"),
    ("[wing]\nskin_surfaces_apart = true\n",
     "zones: no laminate for the zones wing_skin_upper_1, wing_skin_lower_1, wing_skin_upper_2, "
     "wing_skin_lower_2, wing_skin_upper_3, wing_skin_lower_3 of the mesh"),
])
def test_bad_zone_keys_are_named(tmp_path, text, message) -> None:
    with pytest.raises(InputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        _load(tmp_path, text)


def test_the_split_carrying_the_g18_laminates_trims_as_the_g18(tmp_path) -> None:
    """Same elements in the same order, zones renamed: the trim (α, elevator, tip deflection, twist, root bending)
    of the study's skin split (its [wing] and [zones], not its control surfaces: the elevator's balance masses
    change the trim) equals the default's to 1e-12; every skin panel lies in one zone of its own side."""
    flights = [FlightCondition.from_kmh(v, n_z) for v, n_z in ((150.0, 1.0), (280.0, 4.0))]
    text = ZONES_TOML.read_text()
    split = tmp_path / "split.toml"
    split.write_text(text[:text.index("[[")])
    rows = {}
    for name, path in (("default", None), ("split", split)):
        glider = build_glider(path, "coarse", tmp_path / name, "reference", lock_hinges=True)
        rows[name] = trim_sweep(glider, flights, ("elastic",), progress=False).result.rows
    keys = ("alpha_deg", "elevator_deg", "tip_deflection_mm", "twist86_deg", "root_bending_Nm")
    for default, split in zip(rows["default"], rows["split"], strict=True):
        for key in keys:
            assert split[key] == pytest.approx(default[key], rel=1e-12, abs=1e-12), key
    panels = wing_skin_panels(glider, "wing_right")
    for zone, side in zip(panels.zone, panels.side, strict=True):
        assert zone.startswith(f"wing_skin_{side}_")
    assert len(set(panels.zone)) == 12
    assert np.all(np.diff(panels.y) >= 0)
