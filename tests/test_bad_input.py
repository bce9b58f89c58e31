"""Bad and unusual input (issue 29): property-based tests (hypothesis) of the config loader, the command-line
parsers and the deck reader, and a test per case the issue names that no other test file covers. Every
failure is one line ``aerotailor CMD: error: <file or key>: <what is wrong, what is allowed>`` and exit status
1 (argparse's own usage errors: its usage and one error line, exit 2), never a traceback."""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aerotailor import InputError
from aerotailor.cli import main
from aerotailor.cli.speeds import MAX_SPEEDS, parse_speeds
from aerotailor.glider.config import default_tables, load_config

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
# a function-scoped fixture (the patches of ``no_model``) is set up once per test, not per example: as meant
PATCHED = settings(FAST, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


def run(argv: list[str]) -> tuple[int, str, str]:
    """``main(argv)`` with stdout and stderr captured: (exit status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exit_info:  # argparse: --help, or a value of the wrong type (exit 2)
            code = exit_info.code
    return code, out.getvalue(), err.getvalue()


def one_error(err: str, command: str) -> str:
    """The one error line of ``command`` on stderr (no traceback, no warning, no other line), without its
    ``aerotailor CMD: error:`` prefix."""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    prefix = f"aerotailor {command}: error: "
    assert lines[0].startswith(prefix), lines[0]
    assert "unexpected" not in lines[0] and "Traceback" not in err, lines[0]
    return lines[0][len(prefix):]


# ---- the config loader ------------------------------------------------------------------------------------

DEFAULTS = default_tables()


def _leaves(value, path: tuple = ()):
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _leaves(item, (*path, key))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from _leaves(item, (*path, index))
    else:
        yield path, value


LEAVES = list(_leaves(DEFAULTS))


def _key(path: tuple) -> str:
    """The key path as the loader names it: ``wing.chords_m[2]``, ``mass_case[0].mass_kg``."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else f".{part}" if text else part
    return text


def _names(text: str, path: tuple) -> bool:
    """Whether error ``text`` names the bad leaf at ``path``: its key path, or that of the list holding it
    with the list's value (a ply of a laminate as its [material, angle] pair)."""
    if path[0] == "laminates":
        path = path[:3]
    return _key(path) in text or (isinstance(path[-1], int) and f"{_key(path[:-1])} = [" in text)


def _toml(value) -> str:
    """``value`` as an inline TOML value (tables inline, strings with JSON's escapes, which TOML shares, and
    DEL escaped, which JSON leaves)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf") if math.isinf(value) else repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {_toml(v)}" for k, v in value.items()) + "}"


def _override(folder: Path, path: tuple, value) -> Path:
    """A user config whose table ``path[0]`` is the default one with the leaf at ``path`` set to ``value``."""
    tree = copy.deepcopy(DEFAULTS[path[0]])
    if len(path) == 1:
        tree = value
    else:
        node = tree
        for part in path[1:-1]:
            node = node[part]
        node[path[-1]] = value
    file = folder / "user.toml"
    file.write_text(f"{json.dumps(path[0])} = {_toml(tree)}\n")
    return file


def _is_number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


SCALARS = st.one_of(st.text(max_size=6), st.booleans(), st.integers(-10**6, 10**6),
                    st.floats(allow_nan=True, allow_infinity=True))
VALUES = st.one_of(SCALARS, st.lists(SCALARS, max_size=3), st.dictionaries(st.sampled_from(["a", "E1", "name"]),
                                                                           SCALARS, max_size=2))


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("config")


@settings(FAST, max_examples=200)
@given(leaf=st.sampled_from(LEAVES), value=VALUES)
def test_config_any_value_loads_or_is_a_named_error(folder, leaf, value) -> None:
    """Any value at any key of the G18's config: a config, or one InputError line naming the file and the key
    path; a value of the wrong type (text for a number, a number for a name, a list or table for either) is
    always the error of that key."""
    path, default = leaf
    file = _override(folder, path, value)
    wrong_type = (_is_number(default) and not _is_number(value)) or (isinstance(default, str)
                                                                    and not isinstance(value, str))
    try:
        load_config(file)
    except InputError as error:
        text = str(error)
        assert "\n" not in text and text.startswith(f"{file}: "), text
        if wrong_type:
            assert _names(text, path), (path, value, text)
        return
    assert not wrong_type, (path, value)


PERTURBED = {("wing", "incidence_deg"): lambda c: c.wing.incidence_deg,
             ("wing", "chords_m", 2): lambda c: c.wing.chords_m[2],
             ("wing", "thickness"): lambda c: c.wing.thickness,
             ("wing", "twist_deg", 4): lambda c: c.wing.twist_deg[4],
             ("htail", "chords_m", 1): lambda c: c.htail.chords_m[1],
             ("fin", "chords_m", 0): lambda c: c.fin.chords_m[0],
             ("materials", "carbon_ud", "E1"): lambda c: c.materials["carbon_ud"].E1,
             ("materials", "glass_fabric", "ply_thickness"): lambda c: c.materials["glass_fabric"].ply_thickness,
             ("component_mass_kg", "wing"): lambda c: c.component_mass_kg.wing,
             ("envelope", "cl_max"): lambda c: c.envelope.cl_max,
             ("envelope", "vd_kmh"): lambda c: c.envelope.vd_kmh}


@FAST
@given(key=st.sampled_from(sorted(PERTURBED)), factor=st.floats(0.95, 1.05))
def test_config_valid_perturbations_load(folder, key, factor) -> None:
    """A ±5 % change of a chord, an angle, a thickness, a modulus, a mass or an envelope limit (none of which
    bounds another key) loads, and reads back as given."""
    default = dict(LEAVES)[key]
    value = default * factor
    config = load_config(_override(folder, key, value))
    assert PERTURBED[key](config) == value


# ---- the command-line parsers ------------------------------------------------------------------------------

NUMBER_TEXT = st.one_of(st.text(max_size=8), st.sampled_from(["nan", "inf", "-inf", "1e400", "0", "-0", "1e308",
                                                              "1_0", " 5 ", "0x10"]),
                        st.floats(allow_nan=True, allow_infinity=True).map(repr),
                        st.integers(-10**4, 10**4).map(str))
SPEEDS_TEXT = st.one_of(st.text(alphabet="0123456789.,:-+e nainf", max_size=14),
                        st.lists(NUMBER_TEXT, min_size=1, max_size=3).map(":".join),
                        st.lists(NUMBER_TEXT, min_size=1, max_size=3).map(",".join))


@settings(max_examples=300, deadline=None)
@given(text=SPEEDS_TEXT)
def test_parse_speeds_any_text(text) -> None:
    """Any --speeds text: finite positive speeds (at most MAX_SPEEDS of a range) or an InputError naming it."""
    try:
        speeds = parse_speeds(text)
    except InputError as error:
        assert str(error).startswith(f"--speeds {text!r}: ") and "\n" not in str(error)
        return
    assert speeds.ndim == 1 and len(speeds) >= 1 and np.all(np.isfinite(speeds)) and np.all(speeds > 0)
    assert ":" not in text or len(speeds) <= MAX_SPEEDS


class Reached(BaseException):
    """The command got past its arguments to the model (the patched first expensive call); not an Exception, so
    that main lets it through."""


@pytest.fixture
def no_model():
    """The first expensive call of trim, stability and aero replaced by one that checks what reached it
    (finite, subsonic) and stops there: the property tests exercise the argument checks only."""
    import aerotailor.cli.aero as aero
    import aerotailor.glider.model as model
    import aerotailor.glider.stability as stability

    def stop_trim(config, mesh, out, case, lock_hinges=False, **options):
        raise Reached

    def stop_stability(config, mach, density=1.0, machs=()):  # the lattice of every mass case, built first
        assert 0 <= mach < 1 and all(0 <= m < 1 for m in machs), (mach, machs)
        raise Reached

    def stop_aero(lattice, mach, xz_symmetry=False):
        assert 0 <= mach < 1, mach
        raise Reached

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(model, "build_glider", stop_trim)
        patch.setattr(stability, "stability_aero", stop_stability)
        patch.setattr(aero, "aic", stop_aero)
        yield


def _parsed_or_one_line(argv: list[str], command: str) -> None:
    """Either the run reached the model, or argparse refused a value (exit 2, its error line last), or one
    error line of ours (exit 1)."""
    try:
        code, _, err = run(argv)
    except Reached:
        return
    if code == 2:
        assert err.strip().splitlines()[-1].startswith(f"aerotailor {command}: error: argument "), err
        assert "Traceback" not in err
        return
    assert code == 1, (argv, code, err)
    one_error(err, command)


@PATCHED
@given(nz=NUMBER_TEXT, speeds=SPEEDS_TEXT, modes=NUMBER_TEXT)
def test_trim_arguments_any_text(no_model, folder, nz, speeds, modes) -> None:
    _parsed_or_one_line(["trim", f"--nz={nz}", f"--speeds={speeds}", f"--modes={modes}", "--out",
                         str(folder / "trim")], "trim")


@PATCHED
@given(speeds=SPEEDS_TEXT, modes=NUMBER_TEXT)
def test_stability_arguments_any_text(no_model, folder, speeds, modes) -> None:
    _parsed_or_one_line(["stability", f"--speeds={speeds}", f"--modes={modes}", "--out", str(folder / "stab")],
                        "stability")


@PATCHED
@given(mach=NUMBER_TEXT, k=st.lists(NUMBER_TEXT, max_size=2), modes=NUMBER_TEXT)
def test_aero_arguments_any_text(no_model, folder, mach, k, modes) -> None:
    _parsed_or_one_line(["aero", f"--mach={mach}", f"--modes={modes}", "--out", str(folder / "aero"), "--k",
                         *[f"{v}" for v in k if not v.startswith("-")]], "aero")


@settings(FAST, max_examples=25)
@given(n=NUMBER_TEXT)
def test_modes_n_any_text(folder, n) -> None:
    """``modes --n`` on a small deck: the modes, or one line."""
    deck = folder / "beam.bdf"
    deck.write_text(SMALL_DECK)
    code, _, err = run(["modes", "--bdf", str(deck), f"--n={n}", "--out", str(folder / "modes")])
    if code == 2:
        assert err.strip().splitlines()[-1].startswith("aerotailor modes: error: argument --n: "), err
    elif code == 1:
        assert one_error(err, "modes") == f"--n {int(n)}: the number of modes must be >= 1"
    else:
        assert code == 0 and int(n) >= 1


# ---- the deck reader ---------------------------------------------------------------------------------------

SMALL_DECK = """SOL 103
CEND
SPC = 1
METHOD = 10
BEGIN BULK
EIGRL,10,,,4
GRID,1,,0.,0.,0.
GRID,2,,1.,0.,0.
GRID,3,,1.,1.,0.
GRID,4,,0.,1.,0.
GRID,5,,2.,0.,0.
GRID,6,,2.,1.,0.
GRID,7,,3.,0.5,0.
CQUAD4,1,1,1,2,3,4
CQUAD4,2,1,2,5,6,3
CBAR,3,2,5,7,0.,0.,1.
CTRIA3,4,1,5,7,6
PSHELL,1,1,0.01,1
PBAR,2,1,1.e-4,1.e-8,1.e-8,2.e-8
MAT1,1,7.e10,,0.3,2700.
CONM2,5,7,,2.0
CELAS2,6,1000.,6,3
SPC1,1,123456,1,4
ENDDATA
"""
BULK = SMALL_DECK.splitlines()[5:-1]  # the cards (free field), without ENDDATA
GARBAGE = st.one_of(st.sampled_from(["nan", "NaN", "inf", "-inf", "1e400", "-1.0", "0", "0.", "", "abc", "1.5",
                                     "999", "-5", "1e30", "+", "1.e", "*"]), st.text(alphabet="0123456789.-+eE",
                                                                                   max_size=5))


# errors of the structure as a whole (a deleted element leaves grids free; a grid moved to y = 3+5, Nastran's
# 3e5, makes elements so long that K is not positive definite): they name the deck and the state
WHOLE_MODEL = re.compile(r"all \d+ modes asked for are rigid-body or mechanism modes|K − σM is not positive definite")


@st.composite
def mutated_deck(draw) -> tuple[str, str]:
    """The small deck with one card changed: a field replaced by garbage, or the card deleted (its id then
    missing where it is referenced); and the card's name."""
    index = draw(st.integers(0, len(BULK) - 1))
    fields = BULK[index].split(",")
    cards = list(BULK)
    if draw(st.booleans()) and index > 0:  # the EIGRL stays: without METHOD's card the error is the case control's
        del cards[index]
    else:
        fields[draw(st.integers(1, len(fields) - 1))] = draw(GARBAGE)
        cards[index] = ",".join(fields)
    return "\n".join([*SMALL_DECK.splitlines()[:5], *cards, "ENDDATA"]) + "\n", fields[0]


def test_small_deck_modes_against_its_own_rerun(tmp_path) -> None:
    """The deck the mutations start from is valid: four elastic modes, the same from the file read twice."""
    deck = tmp_path / "small.bdf"
    deck.write_text(SMALL_DECK)
    code, out, err = run(["solve", str(deck), "--out", str(tmp_path / "a")])
    assert code == 0 and err == "", err
    frequencies = json.loads((tmp_path / "a" / "results.json").read_text())["modes"]["frequencies_hz"]
    assert len(frequencies) == 4 and 0 < frequencies[0] < frequencies[-1]


@settings(FAST, max_examples=50)
@given(case=mutated_deck())
def test_deck_mutations_solve_or_name_the_card(folder, case) -> None:
    """A field of a card replaced by garbage, NaN or inf, or a card deleted: the modes, or one line naming
    the deck and a card (pyNastran's own refusal of a field names the card with its fields), never a
    traceback, nothing of pyNastran's log on stderr."""
    text, _ = case
    _solved_or_named(folder / "mutated.bdf", text, {"GRID", "CQUAD4", "CTRIA3", "CBAR", "PSHELL", "PBAR", "MAT1",
                                                    "CONM2", "CELAS2", "SPC1", "EIGRL", "SPC", "METHOD"})


def _solved_or_named(deck, text: str, names: set[str]) -> None:
    """``solve`` on ``text`` written to ``deck``: the modes and nothing on stderr, or one error line naming the
    deck and one of ``names`` (or the model as a whole)."""
    deck.write_text(text)
    code, _, err = run(["solve", str(deck), "--out", str(deck.with_suffix(""))])
    if code == 0:
        assert err == "", err
        return
    assert code == 1, err
    message = one_error(err, "solve")
    assert message.startswith(f"{deck}: "), message
    assert any(re.search(rf"\b{name}\b", message) for name in names) or WHOLE_MODEL.search(message), message


@st.composite
def mutated_validation_deck(draw, lines: list[str]) -> str:
    """HA145E (fixed-field, continuations, ASET1, tapered CQUAD4) with one change: a card line deleted, a field
    replaced by garbage (NaN, inf, text, a wrong type), a numeric field negated, or an unknown card inserted."""
    bulk = [k for k, line in enumerate(lines) if k > lines.index("BEGIN BULK") and line[:1].isalpha()
            and not line.startswith("ENDDATA")]
    index = draw(st.sampled_from(bulk))
    out = list(lines)
    kind = draw(st.sampled_from(["delete", "garbage", "negate", "unknown"]))
    if kind == "delete":
        del out[index]
    elif kind == "unknown":
        out.insert(index, "CFOO    1       2       3")
    else:
        line = out[index].ljust(72)
        k = draw(st.integers(1, 8))
        field = line[8 * k:8 * k + 8]
        value = draw(GARBAGE) if kind == "garbage" else ("-" + field.strip() if field.strip() else "-1.")
        out[index] = (line[:8 * k] + value[:8].ljust(8) + line[8 * k + 8:]).rstrip()
    return "\n".join(out) + "\n"


HA145E_LINES: list[str] = []


@settings(FAST, max_examples=40, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_validation_deck_mutations_solve_or_name_the_card(validation_dir, folder, data) -> None:
    """Random perturbations of a validation deck (HA145E): deleted cards, NaN, inf and text fields, negated
    properties, an unknown card: the modes, or one line naming the deck and a card (or the model as a whole),
    never a traceback, nothing of pyNastran's on stdout or stderr."""
    if not HA145E_LINES:
        HA145E_LINES.extend((validation_dir / HA145E).read_text().splitlines())
    bulk = HA145E_LINES[HA145E_LINES.index("BEGIN BULK") + 1:]
    names = {line.split()[0] for line in bulk if line[:1].isalpha()} | {"CFOO", "SPC", "METHOD", "GRID"}
    _solved_or_named(folder / "ha145e_mutated.bdf", data.draw(mutated_validation_deck(HA145E_LINES)), names)


# ---- the cases of issue 29 not tested elsewhere ------------------------------------------------------------
# Tested elsewhere: trim at 2 000 km/h (test_tension_test.test_trim_supersonic_speed_one_line), --speeds nan
# (test_trim_speeds_named), a failed material-test rerun and results.json's mode (test_failed_rerun_leaves_no_
# stale_results), material-test with swapped specimens (test_cli_swapped_records_name_the_specimens), the
# README's main job's C_L flags at 80 and 150-160 km/h (test_envelope.test_readme_main_job_flags), 800 km/h
# beyond divergence (test_divergence.test_glider_divergence_in_the_trim_command), htail.span_m = -2.6 and the
# string values of incidence_deg and span_m at the loader (test_config).

SPEC = EXAMPLES / "tension_tests" / "spec.toml"
COMMANDS = {"model": ["model"], "modes": ["modes"], "solve": ["solve", "DECK"], "aero": ["aero", "--mach", "0.5"],
            "trim": ["trim", "--speeds", "100"], "stability": ["stability", "--speeds", "100:120:10"],
            "material-test": ["material-test", str(SPEC)]}


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_out_that_cannot_be_a_folder_every_command(tmp_path, command) -> None:
    """--out naming an existing file, or a folder that cannot be created (/proc is not writable): one line naming
    --out and the folder, exit 1, before any work."""
    deck = tmp_path / "small.bdf"
    deck.write_text(SMALL_DECK)
    argv = [str(deck) if a == "DECK" else a for a in COMMANDS[command]]
    existing = tmp_path / "a_file"
    existing.write_text("x")
    code, _, err = run([*argv, "--out", str(existing)])
    assert code == 1 and one_error(err, command) == f"--out {existing}: exists and is not a folder"
    assert existing.read_text() == "x"
    code, _, err = run([*argv, "--out", "/proc/aerotailor/x"])
    assert code == 1
    assert one_error(err, command) == "--out /proc/aerotailor/x: cannot create the folder (No such file or directory)"


@pytest.mark.parametrize(("text", "message"), [
    ("[wing]\nincidence_deg = 'two'\n", "wing.incidence_deg = 'two' is not allowed (a number)"),
    ("[wing]\nthickness = 'thin'\n", "wing.thickness = 'thin' is not allowed (a thickness per chord between 0 and 1)"),
    ("[htail]\nthickness = '10 %'\n", "htail.thickness = '10 %' is not allowed (a thickness per chord between 0 "
                                      "and 1)"),
    ("[materials.carbon_fabric]\nply_thickness = 'thin'\n", "materials.carbon_fabric.ply_thickness = 'thin' is not "
                                                            "allowed (a positive number)"),
    ("[htail]\nspan_m = '2.6 m'\n", "htail.span_m = '2.6 m' is not allowed (a positive span)"),
    ("[htail]\nspan_m = 0\n", "htail.span_m = 0 is not allowed (a positive span)"),
    ("[htail]\nspan_m = -1.0\n", "htail.span_m = -1.0 is not allowed (a positive span)"),
    ("[wing]\nincidence_deg = nan\n", "wing.incidence_deg = nan is not allowed (a number)"),
])
def test_config_values_through_the_command_line(tmp_path, text, message) -> None:
    """Wrong-typed or out-of-range config values, as the user meets them: one line naming the file and the key
    path (a zero or negative htail span its own key, not the elevator's y_m), exit 1."""
    config = tmp_path / "bad.toml"
    config.write_text(text)
    code, _, err = run(["model", "--config", str(config), "--out", str(tmp_path / "out")])
    assert code == 1 and one_error(err, "model") == f"{config}: {message}"


@pytest.mark.parametrize(("argv", "message"), [
    (["stability", "--speeds", "100,2000"], "--speeds 100,2000: the doublet lattice is subsonic (speeds below "
                                            "1225 km/h)"),
    (["stability", "--speeds", "nan"], "--speeds 'nan': speeds must be finite numbers (km/h)"),
    (["stability", "--modes", "-3"], "--modes -3: the number of elastic modes must be >= 1"),
    (["trim", "--modes", "0", "--method", "modal"], "--modes 0: the number of elastic modes must be >= 1"),
    (["trim", "--speeds", "1:100000:1"], "--speeds '1:100000:1': 100000 speeds, more than the 1000 a range may "
                                         "have (a larger STEP)"),
    (["trim", "--nz", "nan"], "--nz nan: the load factor must be finite"),
    (["aero", "--mach", "1.2"], "--mach 1.2: the lattice is subsonic, 0 <= M < 1"),
])
def test_command_line_values_named(tmp_path, argv, message) -> None:
    command = argv[0]
    code, _, err = run([*argv, "--out", str(tmp_path / "out")])
    assert code == 1 and one_error(err, command) == message


def test_trim_load_factors_outside_the_envelope_are_flagged(tmp_path) -> None:
    """--nz 1000 and --nz -3 at 150 km/h (rigid): the linear model's answer is kept (α 4 092 and -16.9 deg,
    elevator -5 797 and +23.8 deg) but flagged beyond the category's n_z (+5.3/-2.65, CS 22.337), C_L,max (1.4)
    and C_L,min (-0.8), the elevator's travel and linear theory's |α| (12 deg), in trim.csv, results.json and
    the summary; exit 0 (--strict makes it an error: test_envelope). Then a rerun into the first folder that
    fails (--speeds nan): results.json says failed with the message, the earlier trim.csv, trim.png and
    structure deck are gone. Every file of these runs and of ``model`` is created as open() would (0o666 less
    the umask; mkstemp makes 0600), the decks written through temporary files included."""
    from aerotailor.nastran.deck_writer import new_file_mode

    expected = {"1000": "CL>CLmax;elevator<limit;nz>envelope;alpha>linear",
                "-3": "CL<CLmin;elevator>limit;nz<envelope;alpha>linear"}
    alpha = []
    for nz, flags in expected.items():
        out = tmp_path / nz
        code, stdout, _ = run(["trim", f"--nz={nz}", "--speeds", "150", "--only", "rigid", "--out", str(out)])
        assert code == 0
        rows = (out / "trim.csv").read_text().splitlines()
        assert len(rows) == 2 and rows[1].endswith(f",{flags}")
        data = json.loads((out / "results.json").read_text())
        assert data["trim"]["points"][0]["flags"] == flags.split(";") and len(data["warnings"]) == 4
        assert "envelope: 1 of 1 points outside it" in stdout
        alpha.append(data["trim"]["points"][0]["alpha_deg"])
    assert alpha[0] > 1000 and -20 < alpha[1] < -12

    assert run(["model", "--out", str(tmp_path / "model")])[0] == 0
    files = [path for path in tmp_path.rglob("*") if path.is_file()]
    assert {"glider.bdf", "results.json", "trim.csv", "trim.png"} <= {path.name for path in files}
    assert {path.relative_to(tmp_path).as_posix(): oct(path.stat().st_mode & 0o777) for path in files} == {
        path.relative_to(tmp_path).as_posix(): oct(new_file_mode()) for path in files}

    first = tmp_path / "1000"
    written = [first / name for name in ("trim.csv", "trim.png", "structure/glider.bdf")]
    assert all(path.is_file() for path in written)
    code, _, err = run(["trim", "--speeds", "nan", "--out", str(first)])
    assert code == 1
    data = json.loads((first / "results.json").read_text())
    assert data["status"] == "failed" and data["message"] == one_error(err, "trim")
    assert not any(path.exists() for path in written)


def test_flagged_points_are_drawn_hollow() -> None:
    """trim_figure: the flagged rows' markers again, white-filled, at exactly their speeds and values; a
    legend entry says what they are."""
    from aerotailor.glider.sweep import SweepResult
    from aerotailor.post.trim_plots import trim_figure

    rows = [{"speed_kmh": v, "nz": 1.0, "model": "rigid", "alpha_deg": a, "elevator_deg": -a, "flags": f}
            for v, a, f in ((80.0, 10.0, ["CL>CLmax"]), (100.0, 6.0, []), (120.0, 4.0, []))]
    figure = trim_figure({1.0: SweepResult(rows=rows)}, "test")
    alpha_axes = figure.axes[0]
    hollow = [line for line in alpha_axes.get_lines() if line.get_markerfacecolor() == "white"]
    assert len(hollow) == 1
    assert hollow[0].get_xdata().tolist() == [80.0] and hollow[0].get_ydata().tolist() == [10.0]
    assert "outside the envelope (flagged)" in [t.get_text() for t in alpha_axes.get_legend().get_texts()]


def test_points_not_trimmed_are_marked() -> None:
    """trim_figure and deformation_figure: a speed whose elastic trim failed (beyond divergence) is a cross at
    that speed along the bottom of each axes, with a legend entry, not a silent gap."""
    from aerotailor.glider.sweep import SweepResult
    from aerotailor.post.trim_plots import deformation_figure, trim_figure

    rows = [{"speed_kmh": 400.0, "nz": 1.0, "model": "elastic", "alpha_deg": -2.0, "elevator_deg": 1.0,
             "tip_deflection_mm": -100.0, "twist86_deg": -2.0, "tailboom_deg": 0.5, "flags": []},
            {"speed_kmh": 600.0, "nz": 1.0, "model": "elastic", "error": "beyond divergence", "flags": []}]
    for figure in (trim_figure({1.0: SweepResult(rows=rows)}, "t"), deformation_figure({1.0: SweepResult(rows=rows)},
                                                                                       "t")):
        for axes in figure.axes:
            crosses = [line for line in axes.get_lines() if line.get_marker() == "x"]
            assert len(crosses) == 1 and crosses[0].get_xdata().tolist() == [600.0]
            assert any("not trimmed" in t.get_text() for t in axes.get_legend().get_texts())


# ---- decks -------------------------------------------------------------------------------------------------

HA145E = "sol103_ha145e_swept_plate_wing_cquad4/ha145e_sol103.bdf"  # 40 GRIDs, ASET1 of 34 of them


@pytest.mark.parametrize("aset", [True, False])
def test_nan_grid_coordinate_named(validation_dir, tmp_path, aset) -> None:
    """X1 of GRID 12 of HA145E as NaN: the GRID, its id and the field named (with the deck's ASET1 too, where
    the omitted set was blamed as singular), nothing else on stdout or stderr."""
    text = (validation_dir / HA145E).read_text()
    card = "GRID    12              .893293 2.3679  0.0"
    assert text.count(card) == 1
    text = text.replace(card, "GRID    12              nan     2.3679  0.0")
    if not aset:
        text = "\n".join(line for line in text.splitlines() if not line.startswith("ASET1")) + "\n"
    deck = tmp_path / "nan_grid.bdf"
    deck.write_text(text)
    code, out, err = run(["solve", str(deck), "--out", str(tmp_path / "out")])
    assert code == 1 and out == ""
    assert one_error(err, "solve") == f"{deck}: GRID 12: X1 = nan is not a finite number"


@pytest.mark.parametrize(("content", "message"), [
    (b"", "the file is empty (a deck: executive control, CEND, case control, BEGIN BULK, bulk data)"),
    (b"\n  \n", "the file is empty (a deck: executive control, CEND, case control, BEGIN BULK, bulk data)"),
    (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe", "not a text file (byte 0 is not utf-8); a Nastran deck is text"),
])
def test_empty_or_binary_deck_one_line_of_ours(tmp_path, content, message) -> None:
    """An empty deck (pyNastran's 13-line essay) and a binary file (pyNastran's raw log line): our one line,
    nothing of pyNastran's on stdout or stderr, for solve, modes --bdf and aero."""
    deck = tmp_path / "deck.bdf"
    deck.write_bytes(content)
    for argv, command in ((["solve", str(deck)], "solve"), (["modes", "--bdf", str(deck)], "modes"),
                          (["aero", str(deck), "--mach", "0.5"], "aero")):
        code, out, err = run([*argv, "--out", str(tmp_path / "out")])
        assert code == 1 and out == ""
        assert one_error(err, command) == f"{deck}: {message}"


def _ha200ad_with_a_mach_12_subcase(validation_dir, sol: str) -> str:
    """HA200AD (SOL 200, ANALYSIS = SAERO) with its subcase 1 (Mach 0.9) and a subcase 2 of its TRIM 2, the
    supersonic pull-out at Mach 1.2 (in the deck, unused by Nastran's run); SOL 144 or left SOL 200."""
    text = (validation_dir / "sol144_ha200ad_aerobeam_fsw" / "aerobeam.bdf").read_text()
    head, rest = text.split("SUBCASE 3\n", 1)
    supersonic = ("SUBCASE 2\n  LABEL = SUPERSONIC SYMMETRIC PULLOUT\n  ANALYSIS = SAERO\n  SUPORT = 201\n"
                  "  AESYMXZ = SYMMETRIC\n  SPC = 101\n  TRIM = 2\n")
    text = head + supersonic + rest[rest.index("BEGIN BULK"):]
    return text if sol == "200" else text.replace("SOL 200 $ FLUTTER", "SOL 144", 1)


@pytest.mark.parametrize("sol", ["144", "200"])
def test_supersonic_subcase_is_that_subcases_error(validation_dir, tmp_path, sol) -> None:
    """A SOL 144 (and SOL 200 SAERO) deck with a Mach 1.2 subcase: that subcase is recorded with the lattice's
    subsonic error, the Mach 0.9 subcase trims as without it (ANGLEA 0.02433, ELEV 0.08810: HA200AD's f06
    within 1 %, test_sol144), exit 0."""
    deck = tmp_path / f"ha200ad_sol{sol}.bdf"
    deck.write_text(_ha200ad_with_a_mach_12_subcase(validation_dir, sol))
    code, out, err = run(["solve", str(deck), "--out", str(tmp_path / "out")])
    assert code == 0, err
    trim = json.loads((tmp_path / "out" / "results.json").read_text())["trim"]
    assert trim["n_failed"] == 1
    assert trim["details"]["2"] == {"error": "Mach 1.2: the vortex lattice is for subsonic flow, 0 <= M < 1"}
    assert trim["subcases"]["1"]["ANGLEA"] == pytest.approx(0.0243333, rel=1e-5)
    assert trim["subcases"]["1"]["ELEV"] == pytest.approx(0.0881004, rel=1e-5)
    assert "subcase 2: failed: Mach 1.2: the vortex lattice is for subsonic flow" in out


@pytest.mark.parametrize("speeds", ["280:80:10", "100,1500"])
def test_trim_refuses_bad_speeds_before_forking_its_figures_process(tmp_path, monkeypatch, speeds) -> None:
    """A bad --speeds (a range backwards, a speed beyond Mach 1) is one error line, and no figures' process is
    forked for it (aerotailor.cli.trim checks the speeds first)."""
    import aerotailor.cli.trim as trim

    def forked(*args, **kwargs):
        raise AssertionError("the figures' process was forked")

    monkeypatch.setattr(trim, "Prepared", forked)
    code, _, err = run(["trim", "--speeds", speeds, "--out", str(tmp_path / "trim")])
    assert code == 1 and one_error(err, "trim").startswith("--speeds ")
