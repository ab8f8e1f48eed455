"""Input decks (issue 14, item 1): `cwjax init KIND` writes a commented deck of the
defaults, `cwjax run DECK` runs it, `--deck` gives a study command its defaults.

- every kind's template parses and validates to the defaults, its commented-out optional
  keys are valid values (the vehicle's are the preset's own), the JSON Schema accepts it;
- an unknown key is one line naming the key path and the nearest valid key; a bad value
  names the key path, the value and the allowed range; both before anything compiles (the
  compiled run is replaced by one that fails the test if it is reached);
- round trip: `init single` → a short quick case with an override → `run` gives the
  numbers of the equivalent Python calls `cw.run(spec, params)`, bit for bit (one compile:
  the module-scoped fixture runs it once for every test);
- a study deck's keys are its command's options with the command's defaults; on the
  command line a flag given explicitly wins over the deck.
"""

from __future__ import annotations

import argparse
import ast
import csv
import dataclasses
import json
import pathlib
import re
import time
import tomllib

import jax
import numpy as np
import pytest

import cwjax as cw
import cwjax.pipeline._run as pipeline_run
import cwjax.studies
import cwjax.studies._cwc
import cwjax.studies._monte_carlo
import cwjax.studies._sensitivity
from cwjax.cli import build_parser, main
from cwjax.cli._deck_options import STUDY_COMMANDS, apply_deck, option_actions, study_parser
from cwjax.deck import (
    KINDS,
    DeckError,
    build_vehicle,
    deck_schema,
    default_deck,
    parse_deck,
    read_deck,
)
from cwjax.deck._keys import DeckTable

ROOT = pathlib.Path(cw.__file__).resolve().parent


class Computed(Exception):
    """Raised by the stand-ins of the compute entry points: the command got past its checks."""


def _stop(*args, **kwargs):
    raise Computed


@pytest.fixture
def no_compute(monkeypatch):
    """The compiled single run and the study entry points fail the test if reached."""
    monkeypatch.setattr(pipeline_run, "_run", _stop)
    for module, name in (
        (cwjax.studies, "paper_study"),
        (cwjax.studies._monte_carlo, "monte_carlo"),
        (cwjax.studies._sensitivity, "sensitivity_problem"),
        (cwjax.studies, "characteristic_wind_curves"),
    ):
        monkeypatch.setattr(module, name, _stop)


def _init(kind: str, folder: pathlib.Path) -> pathlib.Path:
    path = folder / f"{kind}.toml"
    assert main(["init", kind, "--out", str(path)]) == 0
    return path


def _edit(text: str, table: str, key: str, value: str) -> str:
    """`text` with `key = value` in `[table]`, replacing the key's line (commented or not)."""
    head = f"[{table}]\n"
    start = text.index(head) + len(head)
    end = text.find("\n[", start)
    end = len(text) if end < 0 else end
    body, n = re.subn(rf"^(# )?{key} =.*$", f"{key} = {value}", text[start:end], flags=re.M)
    assert n == 1, (table, key)
    return text[:start] + body + text[end:]


def _is_key_line(line: str) -> bool:
    """A `key = value` line, or one commented out (`# key = value`)."""
    try:
        data = tomllib.loads(line.removeprefix("# "))
    except tomllib.TOMLDecodeError:
        return False
    return len(data) == 1 and not isinstance(next(iter(data.values())), dict)  # not [table]


def _uncomment(text: str) -> str:
    """`text` with every commented-out key line (`# key = value`) made a key line."""
    lines = text.splitlines(keepends=True)
    return "".join(
        x.removeprefix("# ") if x.startswith("# ") and _is_key_line(x) else x for x in lines
    )


# -- init ------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_init_writes_a_deck_of_the_defaults_that_validates(kind, tmp_path, capsys):
    path = _init(kind, tmp_path)
    assert capsys.readouterr().out == f"wrote {path}\n"
    text = path.read_text()
    assert read_deck(path) == default_deck(kind)
    assert tomllib.loads(text)["kind"] == kind
    # every key is commented with what it allows
    lines = text.splitlines()
    keys = 0
    for i, line in enumerate(lines):
        if _is_key_line(line):
            keys += 1
            assert "allowed: " in " ".join(lines[max(0, i - 4) : i]), line
    assert keys >= len(_flat_defaults(default_deck(kind)))
    # uncommenting every optional key gives a valid deck (examples are allowed values)
    opened = _uncomment(text)
    if kind == "single":
        opened = re.sub(r"^cant_mm = .*$", "", opened, flags=re.M)  # one of D and E
    assert parse_deck(opened, "opened.toml").kind == kind


def test_the_single_deck_has_the_keys_of_the_issue(tmp_path):
    data = tomllib.loads(_init("single", tmp_path).read_text())
    overrides = {"primary": {}, "secondary": {"bump_stop": {}, "yaw_damper": {}}, "wheel_rail": {}}
    assert data["vehicle"] == {"preset": "class365_like"} | overrides  # commented out
    irregularities = {"distance_column": "distance_m", "unit": "mm"}  # no file: none
    assert data["track"] == {
        "case": "A",
        "twist_ratio": 126.0,
        "twist_sign": 1,
        "geometry": {},  # no file: the paper case (segments are commented out too)
        "irregularities": irregularities,
    }
    assert data["wind"] == {"model": "turbulent", "mean_wind_m_s": 20.0, "seed": 0, "gust": {}}
    assert data["run"] == {"speed_m_s": 44.704, "quick": False}
    assert set(data["outputs"]) == {"metrics_csv", "metrics_json", "csv_histories"}


def test_the_commented_vehicle_overrides_are_the_presets_values(tmp_path):
    text = _init("single", tmp_path).read_text()
    head = text.index("[vehicle]")
    vehicle = text[head : text.index("[track]")]
    opened = text[:head] + _uncomment(vehicle)
    opened = opened.replace("track_stiffness_mn_m = 62.0", "")  # rigid, as the preset
    yaw = opened.index("[vehicle.secondary.yaw_damper]")  # the preset has none: its
    opened = opened[:yaw] + opened[opened.index("[vehicle.wheel_rail]") :]  # keys add them
    deck = parse_deck(opened + text[text.index("[track]") :], "opened.toml")
    assert deck.vehicle.car_mass is not None and deck.vehicle.primary.stiffness is not None
    built, preset = build_vehicle(deck.vehicle), cw.vehicle.class365_like()
    a, b = jax.tree.leaves(built), jax.tree.leaves(preset)
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_allclose(np.asarray(x), np.asarray(y), rtol=1e-15, atol=0)


def test_yaw_dampers_in_a_deck():
    """[vehicle.secondary.yaw_damper]: `damping` adds dampers to a preset without them (at
    the air springs' semi-spacing and height), overrides a preset's own, and `damping = 0`
    on class365_public is a zero-force damper; without `damping` on a preset without
    dampers the deck is refused naming the table."""
    head = 'kind = "single"\n[vehicle]\npreset = "%s"\n[vehicle.secondary.yaw_damper]\n'
    sec = cw.vehicle.class365_like().secondary
    built = build_vehicle(parse_deck(head % "class365_like" + "damping = 2e5\n", "y.toml").vehicle)
    yd = built.secondary.yaw_damper
    assert float(yd.damping) == 2e5 and yd.blow_off_force is None
    assert float(yd.semi_spacing) == float(sec.semi_spacing)
    assert float(yd.height) == float(sec.height)
    text = head % "class365_public" + "damping = 0.0\nblow_off_force = 5e3\n"
    own = cw.vehicle.class365_public().secondary.yaw_damper
    yd = build_vehicle(parse_deck(text, "y.toml").vehicle).secondary.yaw_damper
    assert float(yd.damping) == 0.0 and float(yd.blow_off_force) == 5e3
    assert float(yd.semi_spacing) == float(own.semi_spacing)
    with pytest.raises(ValueError, match=r"vehicle.secondary.yaw_damper: the preset has no yaw"):
        build_vehicle(parse_deck(head % "class365_like" + "height = 0.8\n", "y.toml").vehicle)


@pytest.mark.parametrize("name", sorted(cw.vehicle.PRESETS))
def test_every_vehicle_preset_is_a_deck_preset(name):
    """`[vehicle] preset` accepts every `cw.vehicle.PRESETS` name and builds that preset,
    compared leaf by leaf with the preset function called directly."""
    deck = parse_deck(f'kind = "single"\n[vehicle]\npreset = "{name}"\n', "p.toml")
    built, preset = build_vehicle(deck.vehicle), cw.vehicle.PRESETS[name]()
    for x, y in zip(jax.tree.leaves(built), jax.tree.leaves(preset), strict=True):
        np.testing.assert_array_equal(np.asarray(x), np.asarray(y))
    with pytest.raises(DeckError, match="vehicle.preset"):
        parse_deck('kind = "single"\n[vehicle]\npreset = "class_365"\n', "p.toml")


def test_every_vehicle_parameter_has_a_deck_key():
    """A new float field of `Vehicle` (or its suspension Modules) shows up in [vehicle]."""
    from cwjax.deck._vehicle import (
        BumpStopTable,
        PrimaryTable,
        SecondaryTable,
        VehicleTable,
        WheelRailTable,
        YawDamperTable,
    )

    v = cw.vehicle.class365_like()
    pairs = [
        (v, VehicleTable),
        (v.primary, PrimaryTable),
        (v.secondary, SecondaryTable),
        (v.secondary.bump_stop, BumpStopTable),
        (cw.vehicle.class365_public().secondary.yaw_damper, YawDamperTable),
        (v.wheel_rail, WheelRailTable),
    ]
    for module, table in pairs:
        fields = {f.name for f in dataclasses.fields(module)}
        keys = set(table.model_fields) - {"preset"}
        if table is WheelRailTable:  # the contact table and creep model are the preset's
            fields -= {"table", "creep", "track_stiffness"}
            keys -= {"track_stiffness_mn_m"}
        assert fields == keys, table.__name__


def test_init_refuses_to_overwrite_and_writes_to_stdout(tmp_path, capsys):
    path = _init("risk", tmp_path)
    capsys.readouterr()
    assert main(["init", "risk", "--out", str(path)]) == 2
    err = capsys.readouterr().err
    assert err == (
        f"cwjax init: error: --out = {str(path)!r} exists; allowed: a new file, or --force "
        "to replace it\n"
    )
    assert main(["init", "cwc", "--out", str(path), "--force"]) == 0
    assert read_deck(path).kind == "cwc"
    capsys.readouterr()
    assert main(["init", "paper", "--out", "-"]) == 0
    assert parse_deck(capsys.readouterr().out).kind == "paper"
    assert main(["init"]) == 2
    assert "give the deck KIND" in capsys.readouterr().err


def test_schema_accepts_every_default_deck_and_refuses_an_unknown_key(tmp_path):
    jsonschema = pytest.importorskip("jsonschema")
    path = tmp_path / "deck.schema.json"
    assert main(["init", "--schema", "--out", str(path)]) == 0
    schema = json.loads(path.read_text())
    assert schema == json.loads(json.dumps(deck_schema()))
    assert sorted(schema["discriminator"]["mapping"]) == sorted(KINDS)
    for kind in KINDS:
        jsonschema.validate(tomllib.loads(_init(kind, tmp_path / kind).read_text()), schema)
    bad = {"kind": "single", "wind": {"mean_wnd_m_s": 20.0}}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)


# -- errors before anything compiles ---------------------------------------------------


@pytest.fixture(scope="module")
def single_text(tmp_path_factory) -> str:
    folder = tmp_path_factory.mktemp("single")
    assert main(["init", "single", "--out", str(folder / "s.toml")]) == 0
    return _edit((folder / "s.toml").read_text(), "run", "quick", "true")


#: (table, key line as written, the message after "<deck>: ")
UNKNOWN = [
    ("wind", "mean_wnd_m_s = 20.0",
     "unknown key wind.mean_wnd_m_s (did you mean wind.mean_wind_m_s?)"),
    ("run", "mean_wind_m_s = 20.0",
     "unknown key run.mean_wind_m_s (did you mean wind.mean_wind_m_s?)"),
    ("track", "twist = 91", "unknown key track.twist (did you mean track.twists?)"),
    ("vehicle.primary", "stifness = [1.0, 2.0, 3.0]",
     "unknown key vehicle.primary.stifness (did you mean vehicle.primary.stiffness?)"),
    ("outputs", "figures = true", "unknown key outputs.figures"),
]  # fmt: skip


@pytest.mark.parametrize(("table", "line", "message"), UNKNOWN)
def test_unknown_key_names_the_nearest_valid_key(
    table, line, message, single_text, tmp_path, capsys, no_compute
):
    head = f"[{table}]\n"
    deck = tmp_path / "bad.toml"
    deck.write_text(single_text.replace(head, head + line + "\n", 1))
    assert main(["run", str(deck), "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err == f"cwjax run: error: {deck}: {message}\n"
    assert not (tmp_path / "out").exists()


#: (table, key, value, the message after "<deck>: ")
BAD_VALUES = [
    ("wind", "mean_wind_m_s", "80.0", "wind.mean_wind_m_s = 80.0 m/s; allowed: [0, 60] m/s"),
    ("wind", "seed", "-1", "wind.seed = -1; allowed: an integer [0, 2147483647]"),
    ("wind", "seed", '"0"', 'wind.seed = "0"; allowed: an integer [0, 2147483647]'),
    ("wind", "model", '"gust"',
     'wind.model = "gust"; allowed: "turbulent" | "steady" | "sudden" | "file" | "chinese_hat" '
     '| "cosine"'),
    ("run", "speed_m_s", "200.0",
     "run.speed_m_s = 200.0 m/s; allowed: [1, 150] m/s, or leave it out"),
    ("run", "quick", "1", "run.quick = 1; allowed: true | false"),
    ("track", "case", '"a"', 'track.case = "a" (did you mean "A"?); allowed: "A" | "B" | "C"'),
    ("track", "twist_ratio", "5", "track.twist_ratio = 5; allowed: ≥ 10"),
    ("track", "deficiency_mm", "400",
     "track.deficiency_mm = 400 mm; allowed: [-300, 300] mm, or leave it out"),
    ("vehicle.primary", "stiffness", "[1.0, 2.0]",
     "vehicle.primary.stiffness = [1.0, 2.0]; allowed: a list of 3 numbers, or leave it out"),
    ("vehicle.wheel_rail", "track_stiffness_mn_m", "0.5",
     "vehicle.wheel_rail.track_stiffness_mn_m = 0.5 MN/m; allowed: [1, 100000] MN/m, or "
     "leave it out"),
    # checked when the run is built (still before any compile)
    ("vehicle", "car_cg_height", "9.0",
     "vehicle.car_cg_height = 9.0 m is outside the allowed range [0.3, 5] m"),
    ("vehicle.wheel_rail", "friction", "0.0",
     "vehicle.wheel_rail.friction = 0.0 - is outside the allowed range (0, 1] -"),
    ("vehicle.secondary.bump_stop", "height", "9.0",
     "vehicle.secondary.bump_stop.height = 9.0 m is outside the allowed range [0, 5] m"),
    ("vehicle.secondary.yaw_damper", "damping", "-1.0",
     "vehicle.secondary.yaw_damper.damping = -1.0 N s/m is outside the allowed range [0, inf] "
     "N s/m"),
    ("vehicle", "gravity", "30.0",
     "vehicle.gravity = 30.0 m/s^2 is outside the allowed range [0, 20] m/s^2"),
    ("run", "speed_m_s", "10.0",
     "[track] applied cant E = -134.7 mm at 10 m/s on R = 1000 m (deficiency 150.0 mm); "
     "allowed: E ≥ 0 mm — give the track's cant_mm, or a deficiency_mm for this speed"),
]  # fmt: skip


@pytest.mark.parametrize(("table", "key", "value", "message"), BAD_VALUES)
def test_bad_value_names_key_value_and_range_before_any_compile(
    table, key, value, message, single_text, tmp_path, capsys, no_compute
):
    deck = tmp_path / "bad.toml"
    deck.write_text(_edit(single_text, table, key, value))
    t0 = time.perf_counter()
    assert main(["run", str(deck), "--out", str(tmp_path / "out")]) == 2
    assert time.perf_counter() - t0 < 10.0  # no compile (which would also hit _stop)
    assert capsys.readouterr().err == f"cwjax run: error: {deck}: {message}\n"
    assert not (tmp_path / "out").exists()


def test_deck_level_errors_are_one_line(tmp_path, capsys, no_compute):
    cases = [
        ('kind = "singel"\n', "kind = 'singel' (did you mean \"single\"?); allowed: "),
        ("[wind]\nseed = 1\n", "missing key kind (the deck's first line); allowed: "),
        ('kind = "single"\n[wind\n', "not valid TOML: "),
        ('kind = "single"\nwind = 3\n', "wind = 3; allowed: a table [wind]"),
        ('kind = "single"\n[track]\ncant_mm = 100\ndeficiency_mm = 50\n', "[track] give "),
        ('kind = "risk"\n[study]\nwinds_m_s = [10, 70]\n', "study.winds_m_s[1] = 70 m/s; "),
    ]
    for text, start in cases:
        deck = tmp_path / "d.toml"
        deck.write_text(text)
        assert main(["run", str(deck)]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"cwjax run: error: {deck}: {start}") and err.count("\n") == 1
    assert main(["run", str(tmp_path / "missing.toml")]) == 2
    assert "No such file or directory" in capsys.readouterr().err


def test_run_checks_out_before_computing(single_text, tmp_path, capsys, no_compute):
    deck = tmp_path / "s.toml"
    deck.write_text(single_text)
    target = tmp_path / "results.txt"
    target.write_text("keep")
    for text in (single_text, 'kind = "paper"\n[study]\nquick = true\n'):
        deck.write_text(text)
        assert main(["run", str(deck), "--out", str(target)]) == 2
        err = capsys.readouterr().err
        assert err.endswith(
            f"error: --out = {str(target)!r} is an existing file; allowed: a folder "
            "(existing or new)\n"
        )
    assert target.read_text() == "keep"
    with pytest.raises(Computed):  # a good --out reaches the compiled run
        deck.write_text(single_text)
        main(["run", str(deck), "--out", str(tmp_path / "new")])
    assert not (tmp_path / "new").exists()


# -- round trip: init -> edit -> run == the Python calls --------------------------------


@pytest.fixture(scope="module")
def round_trip(single_text, tmp_path_factory):
    """A short quick case, run once by `cwjax run` and once by the Python calls (the same
    spec and leaf shapes: one compiled function for both)."""
    folder = tmp_path_factory.mktemp("round_trip")
    text = single_text
    for table, key, value in [
        ("wind", "mean_wind_m_s", "15.0"),
        ("wind", "seed", "3"),
        ("track", "twist_ratio", "91"),
        ("run", "speed_m_s", "40.0"),
        ("vehicle", "car_cg_height", "1.9"),
        ("outputs", "csv_histories", "true"),
    ]:
        text = _edit(text, table, key, value)
    deck = folder / "short.toml"
    deck.write_text(text)
    t0 = time.perf_counter()
    code = main(["run", str(deck), "--out", str(folder / "out")])
    wall_cli = time.perf_counter() - t0
    vehicle = dataclasses.replace(cw.vehicle.class365_like(), car_cg_height=1.9)
    spec = cw.RunSpec.paper("A", quick=True, scenario="constant", wind="turbulent")
    params = cw.RunParams.paper("A", mean_wind=15.0, twist_ratio=91.0, seed=3).replace(
        speed=40.0, vehicle=vehicle
    )
    t0 = time.perf_counter()
    m = cw.run(spec, params)
    jax.block_until_ready(m)
    return {"code": code, "out": folder / "out", "deck": text, "m": m, "wall_cli": wall_cli,
            "wall_python": time.perf_counter() - t0}  # fmt: skip


def test_round_trip_gives_the_numbers_of_the_python_calls(round_trip, capsys):
    m = round_trip["m"]
    assert round_trip["code"] == 0 and bool(m.ok)
    assert round_trip["wall_python"] < 0.5 * round_trip["wall_cli"]  # the compile was shared
    with open(round_trip["out"] / "metrics.csv") as f:
        (row,) = list(csv.DictReader(f))
    wheels = [f"ws{w}{s}" for w in range(1, 5) for s in "LR"]
    for name in ("peak_unloading_ratio", "peak_flange_climb_ratio", "smooth_peak_unloading_ratio",
                 "full_unloading_length", "peak_unloading_at", "distance_reached"):  # fmt: skip
        column = name + ("_m" if name.endswith(("_at", "_length", "_reached")) else "")
        assert float(row[column]) == float(getattr(m, name)), name
    assert row["peak_unloading_wheel"] == wheels[int(m.peak_unloading_wheel)]
    assert int(row["num_steps"]) == int(m.num_steps)
    assert (row["speed_m_s"], row["mean_wind_m_s"], row["seed"]) == ("40.0", "15.0", "3")
    doc = json.loads((round_trip["out"] / "metrics.json").read_text())
    assert doc["metrics"]["peak_flange_climb_ratio"] == float(m.peak_flange_climb_ratio)
    assert doc["deck"]["vehicle"]["car_cg_height"] == 1.9 and doc["failure"] == []
    assert (round_trip["out"] / "deck.toml").read_text() == round_trip["deck"]


def test_round_trip_histories_are_the_run_histories(round_trip):
    m = round_trip["m"]
    data = np.genfromtxt(round_trip["out"] / "histories.csv", delimiter=",", names=True)
    np.testing.assert_array_equal(data["distance_m"], np.asarray(m.distance))
    np.testing.assert_array_equal(data["unloading_ratio_ws1R_1"], np.asarray(m.unloading)[:, 1])
    np.testing.assert_array_equal(data["car_roll_rad"], np.asarray(m.car_roll))


def test_the_vehicle_override_reached_the_run(round_trip):
    """The deck's car_cg_height = 1.9 m is in the run: the preset's 1.8 m gives other wheel
    loads (the same compiled function: leaves only)."""
    m = round_trip["m"]
    spec = cw.RunSpec.paper("A", quick=True)
    params = cw.RunParams.paper("A", mean_wind=15.0, twist_ratio=91.0, seed=3).replace(speed=40.0)
    preset = cw.run(spec, params)
    assert bool(preset.ok)
    gap = np.nanmax(np.abs(np.asarray(preset.unloading) - np.asarray(m.unloading)))
    assert gap > 1e-3  # a 0.1 m higher CoG unloads the windward wheels more
    assert float(m.smooth_peak_unloading_ratio) > float(preset.smooth_peak_unloading_ratio)


# -- study decks -----------------------------------------------------------------------


def _flat_defaults(deck) -> dict:
    """The keys of `deck`'s tables (one level: a study deck's options) and their values."""
    out = {}
    for _, value in deck:
        if isinstance(value, DeckTable):
            out |= dict(value)
    return out


@pytest.mark.parametrize("kind", sorted(STUDY_COMMANDS))
def test_study_deck_keys_are_the_commands_options_with_its_defaults(kind):
    from cwjax.cli._deck_options import _as_parsed

    parser = study_parser(kind)
    actions = option_actions(parser)
    defaults = _flat_defaults(default_deck(kind))
    assert set(defaults) == set(actions) - {"help", "out", "deck"}
    for key, value in defaults.items():
        assert _as_parsed(actions[key], value) == actions[key].default, key


#: (command, deck tables, explicit flags, expected parsed options)
OVERRIDES = [
    ("paper", "[study]\nsamples = 3\nseed = 5\n[outputs]\nno_figures = true\n",
     ["--seed", "7"], {"samples": 3, "seed": 7, "no_figures": True, "quick": False}),
    ("risk", "[scenario]\ncase = \"B\"\n[study]\nwinds_m_s = [12, 18]\n[compute]\nworkers = 2\n",
     ["--winds-m-s", "30"], {"case": "B", "winds_m_s": [30.0], "workers": "2"}),
    ("sensitivity", "[point]\nmean_wind_m_s = 15.0\n[gradients]\nparameters = [\"car_mass\"]\n"
     "fd_ladder = [1e-3]\n[monte_carlo]\nmc_samples = 4\n",
     ["--mc-samples", "2"], {"mean_wind_m_s": 15.0, "parameters": ["car_mass"],
                             "fd_ladder": ["0.001"], "mc_seeds": 2}),
    ("cwc", "[curves]\nspeeds_kmh = [100, 150]\nmethods = [\"dynamic\"]\n",
     ["--methods", "quasi-static"], {"speeds_kmh": [100.0, 150.0], "methods": ["quasi-static"]}),
]  # fmt: skip


@pytest.mark.parametrize(("command", "tables", "flags", "expected"), OVERRIDES)
def test_deck_gives_the_defaults_and_an_explicit_flag_wins(
    command, tables, flags, expected, tmp_path
):
    deck = tmp_path / "d.toml"
    deck.write_text(f'kind = "{command}"\n' + tables)
    argv = [command, "--deck", str(deck), *flags]
    parser = build_parser()
    args = parser.parse_args(argv)
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    args = apply_deck(parser, sub.choices[command], argv, args)
    assert {k: getattr(args, k) for k in expected} == expected


def test_deck_of_another_kind_is_refused(tmp_path, capsys, no_compute):
    deck = tmp_path / "d.toml"
    deck.write_text('kind = "risk"\n')
    assert main(["paper", "--deck", str(deck)]) == 2
    assert capsys.readouterr().err == (
        f"cwjax paper: error: {deck} is a risk deck; allowed: a paper deck (`cwjax init paper`)\n"
    )
    deck.write_text('kind = "paper"\n[study]\nsamples = 0\n')
    assert main(["paper", "--deck", str(deck)]) == 2
    assert capsys.readouterr().err == (
        f"cwjax paper: error: {deck}: study.samples = 0; allowed: an integer ≥ 1\n"
    )


def test_run_of_a_study_deck_takes_the_commands_path(tmp_path, monkeypatch):
    seen = {}

    def fake_study(options, **kwargs):
        seen.update(options=options, workers=kwargs["workers"], vehicle=kwargs["vehicle"],
                    name=kwargs["vehicle_name"])  # fmt: skip
        raise Computed

    monkeypatch.setattr(cwjax.studies, "paper_study", fake_study)
    deck = tmp_path / "p.toml"
    deck.write_text('kind = "paper"\n[study]\nquick = true\nsamples = 2\nseed = 4\n'
                    "[compute]\nworkers = 1\n")  # fmt: skip
    with pytest.raises(Computed):
        main(["run", str(deck), "--out", str(tmp_path / "o")])
    assert seen["options"].quick and seen["options"].seeds == (4, 5) and seen["workers"] == 1
    assert seen["options"].formulation == "reference"
    assert seen["options"].solver_text == "tsit5, rtol 1e-06, atol 1e-08"  # the default
    assert seen["vehicle"].secondary.yaw_damper is None  # class365_like, the default
    # the vehicle preset and the formulation of the study
    deck.write_text('kind = "paper"\n[study]\nquick = true\nvehicle = "class365_public"\n'
                    'formulation = "condensed"\nsolver = "bosh3"\n'
                    "[compute]\nworkers = 1\n")  # fmt: skip
    with pytest.raises(Computed):
        main(["run", str(deck), "--out", str(tmp_path / "o")])
    assert seen["options"].formulation == "condensed" and seen["name"] == "class365_public"
    assert seen["options"].solver == (
        ("formulation", "condensed"),
        ("solver", "bosh3"),
        ("rtol", 1e-5),
        ("atol", 1e-7),
    )
    public = cwjax.vehicle.class365_public()
    damper = seen["vehicle"].secondary.yaw_damper
    assert damper is not None
    assert float(damper.damping) == float(public.secondary.yaw_damper.damping)
    assert float(seen["vehicle"].car_mass) == float(public.car_mass)


# -- the import graph (the help of init and run: test_cli_guards) ----------------------


def test_nothing_below_the_deck_imports_it():
    bad = []
    for f in ROOT.rglob("*.py"):
        rel = f.relative_to(ROOT.parent).with_suffix("").parts
        if rel[1] in ("deck", "cli"):
            continue
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and "deck" in node.module:
                bad.append((".".join(rel), node.module))
            if isinstance(node, ast.Import) and any("cwjax.deck" in a.name for a in node.names):
                bad.append((".".join(rel), "cwjax.deck"))
    assert bad == []


def test_a_study_run_from_a_deck_keeps_a_copy_of_it(tmp_path, monkeypatch, capsys):
    """`cwjax run cwc.toml` writes the command's files and deck.toml, together (the curve
    computation is replaced by one giving no rows: the files are the command's own)."""
    seen = {}

    def no_curves(vehicle, speeds, **kwargs):
        seen.update(speeds=list(speeds), methods=kwargs["methods"])
        return [], []

    monkeypatch.setattr(cwjax.studies, "characteristic_wind_curves", no_curves)
    deck = tmp_path / "cwc.toml"
    text = 'kind = "cwc"\n[curves]\nspeeds_kmh = [150]\nmethods = ["quasi-static"]\n'
    deck.write_text(text + "[outputs]\nno_figures = true\n[compute]\nworkers = 1\n")
    assert main(["run", str(deck), "--out", str(tmp_path / "o")]) == 0
    assert seen == {"speeds": [150.0], "methods": ["quasi-static"]}
    assert (tmp_path / "o" / "deck.toml").read_text() == deck.read_text()
    names = sorted(p.name for p in (tmp_path / "o").iterdir())
    assert names == ["cwc.csv", "cwc_details.csv", "cwc_settings.json", "deck.toml"]
    assert f"wrote {tmp_path / 'o' / 'deck.toml'}" in capsys.readouterr().out


# -- measured wind: [wind] model = "file" (issue 14 item 2) ---------------------------


def _measured_csv(path, duration=8.0, last=380.0, steady=False):
    """A tiny measured field for the quick case A at 44.704 m/s (it needs the wind from the
    onset, 80 m, to the nose at the end, 318.8 m, for 6.7 s): 20 m/s plus a
    3 s oscillation varying along the track, 20 m and 0.1 s apart, from 60 m."""
    t = np.arange(0.0, duration + 1e-9, 0.1)
    xs = np.arange(60.0, last + 1e-9, 20.0)
    gust = 0.0 if steady else 2.0 * np.sin(2 * np.pi * t / 3.0)[None] * np.cos(xs / 50.0)[:, None]
    u = 20.0 + gust * np.ones((xs.size, t.size))
    lines = ["time_s," + ",".join(f"u_at_{x:.1f}_m" for x in xs)]
    lines += [",".join([repr(float(tk))] + [repr(float(v)) for v in u[:, k]])
              for k, tk in enumerate(t)]  # fmt: skip
    path.write_text("\n".join(lines) + "\n")
    return path


def _file_deck(single_text, folder, name="wind.csv"):
    text = _edit(_edit(single_text, "wind", "model", '"file"'), "wind", "file", f'"{name}"')
    text = re.sub(r"^mean_wind_m_s = .*$", "", text, flags=re.M)  # U: the file's mean
    deck = folder / "measured.toml"
    deck.write_text(text)
    return deck


def test_a_missing_wind_file_is_named_by_its_key(single_text, tmp_path, capsys, no_compute):
    from cwjax.deck import DeckError

    deck = _file_deck(single_text, tmp_path, "nowhere.csv")
    assert main(["run", str(deck)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"cwjax run: error: {deck}: [wind.file] wind.file = 'nowhere.csv': no ")
    assert err.count("\n") == 1
    text = _edit(single_text, "wind", "model", '"file"')
    with pytest.raises(DeckError, match=r'model = "file" needs wind.file'):
        parse_deck(text, "d.toml")
    with pytest.raises(DeckError, match=r"wind.file = 'w.txt' has the suffix '.txt'"):
        parse_deck(_edit(text, "wind", "file", '"w.txt"'), "d.toml")


def test_a_wind_file_that_does_not_cover_the_run_is_refused(single_text, tmp_path, no_compute):
    from cwjax.deck import single_inputs, single_run

    deck_path = _file_deck(single_text, tmp_path)
    spec = cw.RunSpec.paper("A", quick=True)  # the deck's quick case
    run, nose = spec.end - spec.start, spec.end + 0.5 * spec.car_length
    for kwargs, message in (
        ({"duration": 5.0}, rf"the field lasts 5 s; the run needs {run / 44.704:g} s "
                            rf"\({run:g} m at 44.704"),
        ({"last": 300.0}, rf"the field ends at 300 m along the track; the run needs wind up to "
                          rf"{nose:g} m"),
    ):  # fmt: skip
        _measured_csv(tmp_path / "wind.csv", **kwargs)
        with pytest.raises(ValueError, match="wind.file: " + message):
            single_inputs(read_deck(deck_path))
    with pytest.raises(ValueError, match='model = "file": a measured wind runs through'):
        single_run(read_deck(deck_path))  # cw.run would synthesise a field instead


def test_a_measured_csv_runs_through_the_pipelines_steps(single_text, tmp_path):
    """The deck's run is `aero_loads` on the file's field then `run_on_loads`, bit for bit
    (one compile, shared); a steady 20 m/s file gives the loads of the steady model."""
    from cwjax.deck import run_single, single_inputs

    csv_path = _measured_csv(tmp_path / "wind.csv")
    deck_path = _file_deck(single_text, tmp_path)
    deck = read_deck(deck_path)
    spec, params, field = single_inputs(deck)
    assert float(params.mean_wind) == pytest.approx(20.0, abs=0.05)  # the file's mean
    m = run_single(spec, params, field)
    # `cwjax run` takes the same path (the same compiled program): the same peak
    assert main(["run", str(deck_path), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    doc = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert doc["metrics"]["peak_unloading_ratio"] == float(m.peak_unloading_ratio)
    direct = cw.wind.field_from_csv(csv_path)
    loads = cw.pipeline.aero_loads(spec, params, direct)
    m2 = cw.pipeline.run_on_loads(spec, params, loads)
    assert bool(m.ok) and bool(m2.ok)
    for name in ("peak_unloading_ratio", "peak_flange_climb_ratio", "smooth_peak_unloading_ratio"):
        assert float(getattr(m, name)) == float(getattr(m2, name)), name
    assert 0.05 < float(m.peak_unloading_ratio) < 1.5
    # a steady file is the steady model, load for load
    _measured_csv(tmp_path / "wind.csv", steady=True)
    _, p_file, flat = single_inputs(deck)
    steady_spec = cw.RunSpec.paper("A", quick=True, wind="steady")
    from_file = cw.pipeline.aero_loads(spec, p_file, flat)
    from_model = cw.pipeline.aero_loads(steady_spec, p_file.replace(mean_wind=20.0), None)
    for a, b in zip(jax.tree.leaves(from_file), jax.tree.leaves(from_model), strict=True):
        np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-12, atol=1e-9)


def test_a_bts_wind_file_and_an_explicit_mean_wind_reach_the_run(single_text, tmp_path):
    """`file = "wind.bts"` reads the TurbSim file (the CSV's field within the int16 step);
    a `mean_wind_m_s` given in the deck is the U of the loads; the CSV reader's own errors
    come out under `wind.file`. (Nothing is solved here.)"""
    from cwjax.deck import single_inputs
    from cwjax.io import bts_quantisation, write_bts

    csv_field = cw.wind.field_from_csv(_measured_csv(tmp_path / "wind.csv"))
    write_bts(tmp_path / "wind.bts", csv_field)
    deck = read_deck(_file_deck(single_text, tmp_path, "wind.bts"))
    _, params, field = single_inputs(deck)
    np.testing.assert_array_equal(field.positions, csv_field.positions)
    np.testing.assert_array_equal(field.times, csv_field.times)
    gap = np.abs(np.asarray(field.u) - np.asarray(csv_field.u)).max()
    assert gap <= bts_quantisation(csv_field)["u"] * (1 + 1e-9)
    assert float(params.mean_wind) == pytest.approx(float(csv_field.mean_speed), rel=1e-6)
    given = _edit(
        _file_deck(single_text, tmp_path).read_text(), "wind", "seed", "0\nmean_wind_m_s = 15.0"
    )
    (tmp_path / "given.toml").write_text(given)
    _, params, field = single_inputs(read_deck(tmp_path / "given.toml"))
    assert float(params.mean_wind) == 15.0 == float(field.mean_speed)
    (tmp_path / "wind.csv").write_text("time_s,u_at_0_m\n0,20\n0.1,nan\n")
    with pytest.raises(ValueError, match=r"^wind.file = '.*wind.csv': .*u_at_0_m at line 3"):
        single_inputs(read_deck(tmp_path / "given.toml"))


# -- measured track irregularities: [track.irregularities] (issue 14 item 2) ---------------


def _recording_csv(path, amplitude_mm, last=400.0):
    """A recording car's CSV: distance in m, cross level and lateral alignment in mm (a
    20 m wave of `amplitude_mm`), every 0.25 m from 0 to `last`."""
    d = np.arange(0.0, last + 1e-9, 0.25)
    xl = amplitude_mm * np.sin(2 * np.pi * d / 20.0)
    lines = ["distance_m,XLEVEL,ALIGN"] + [
        f"{a!r},{b!r},{0.5 * b!r}" for a, b in zip(d.tolist(), xl.tolist(), strict=True)
    ]
    path.write_text("\n".join(lines) + "\n")
    return path


def _track_deck(single_text, folder, name="rec.csv"):
    text = _edit(single_text, "wind", "model", '"steady"')
    for k, v in (("file", f'"{name}"'), ("cross_level", '"XLEVEL"'), ("lateral", '"ALIGN"')):
        text = _edit(text, "track.irregularities", k, v)
    deck = folder / "track.toml"
    deck.write_text(text)
    return deck


def test_bad_irregularity_files_are_refused_before_compiling(single_text, tmp_path, no_compute):
    from cwjax.deck import DeckError, deck_irregularities, single_inputs

    deck = _track_deck(single_text, tmp_path)
    with pytest.raises(DeckError, match=r"track.irregularities.file = 'rec.csv': no such file"):
        read_deck(deck)
    _recording_csv(tmp_path / "rec.csv", 10.0, last=100.0)  # the quick run needs ~300 m
    d = read_deck(deck)
    spec, _, _ = single_inputs(d)
    with pytest.raises(ValueError, match=r"track.irregularities.file: the record covers 0 … 100 m"):
        deck_irregularities(d, spec)
    assert main(["run", str(deck), "--out", str(tmp_path / "o")]) == 2  # one line, no run
    no_channel = re.sub(r'^(cross_level|lateral) = ".*"$', "", deck.read_text(), flags=re.M)
    (tmp_path / "x.toml").write_text(no_channel)
    with pytest.raises(DeckError, match="no channel column"):
        read_deck(tmp_path / "x.toml")


def test_measured_irregularities_reach_the_run(single_text, tmp_path):
    """`cwjax run` with `[track.irregularities]` runs the case's track plus the record:
    the same peak as the Python call with `read_irregularities_csv` (one compiled program
    for the three runs here), and a 10 mm cross-level wave raises ΔQ/Q above the same
    run on a zero record."""
    from cwjax.deck import deck_irregularities, run_single, single_inputs

    deck = _track_deck(single_text, tmp_path)
    peaks = {}
    for amp in (0.0, 10.0):
        _recording_csv(tmp_path / "rec.csv", amp)
        d = read_deck(deck)
        spec, params, field = single_inputs(d)
        irr = deck_irregularities(d, spec)
        peaks[amp] = float(run_single(spec, params, field, irr).peak_unloading_ratio)
    direct = cw.track.read_irregularities_csv(
        tmp_path / "rec.csv",
        {"cross_level": "XLEVEL", "lateral": "ALIGN"},
        distance="distance_m",
        units={"XLEVEL": "mm", "ALIGN": "mm"},
    )
    assert float(np.max(np.abs(np.asarray(direct.values[:, 2])))) == pytest.approx(0.010, rel=1e-3)
    loads = cw.pipeline.aero_loads(spec, params, None)
    m = cw.pipeline.run_on_loads(spec, params, loads, direct)
    assert float(m.peak_unloading_ratio) == peaks[10.0]
    assert main(["run", str(deck), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    doc = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert doc["metrics"]["peak_unloading_ratio"] == peaks[10.0]
    assert peaks[10.0] > peaks[0.0] + 0.02
