"""Scenario files (megarover.scenario): the contract's keys load, every bad key is named in one line."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import pytest
import yaml

from megarover.cli import main
from megarover.scenario import (
    SUMMARY_KEYS,
    Scenario,
    ScenarioError,
    bundled_scenario,
    bundled_scenarios,
    load_scenario,
    parse_scenario,
    scenario_json_schema,
)

# The example of ARCHITECTURE.md "Contracts", verbatim: it must stay a valid scenario.
CONTRACT_EXAMPLE = """
name: box-avoid
mode: target                  # target | line
duration_s: 60
robot: {pose: {x_m: 0, y_m: 0, yaw_deg: 0}}   # params: {...} overrides vehicle parameters
observer: dead_reckoning      # dead_reckoning | kalman | ekf | locator
guidance: default             # default | seed
target: {x_m: 4.0, y_m: 0.0}  # or {lat_deg: ..., lon_deg: ...}
gps: {origin: {lat_deg: 50.377799, lon_deg: -4.126823}}  # outdoor runs; absent = indoor
world:
  obstacles:
    - {box: {center_m: [2.0, 0.0], size_m: [0.4, 0.6], yaw_deg: 0}}
    - {circle: {center_m: [3.0, 1.0], radius_m: 0.2}}
    - {wall: {from_m: [0, 2], to_m: [5, 2]}}
  line: {width_m: 0.05, paths_m: [[[0, 0], [2, 0], [2, 2]]]}
faults:                       # any number; times from the start of the run
  - {link_blackout: {start_s: 2.0, duration_s: 0.5}}
  - {link_corruption: {byte_error_rate: 0.05}}         # whole run unless start_s/duration_s given
  - {gyro_freeze: {start_s: 5, duration_s: 2}}
  - {compass_disturbance: {center_m: [1, 0], radius_m: 0.5, deflection_deg: 40}}
  - {gps_outage: {start_s: 10, duration_s: 20}}
  - {gps_jump: {start_s: 30, offset_m: [8, -3], duration_s: 5}}
  - {sonar_dropout: {sensor: middle, start_s: 3, duration_s: 4}}   # left | middle | right
"""


@pytest.fixture()
def example() -> dict:
    return yaml.safe_load(CONTRACT_EXAMPLE)


def test_contract_example_loads_with_every_key(tmp_path):
    path = tmp_path / "box.yaml"
    path.write_text(CONTRACT_EXAMPLE)
    s = load_scenario(path)
    assert (s.name, s.mode, s.duration_s, s.observer, s.guidance) == (
        "box-avoid",
        "target",
        60,
        "dead_reckoning",
        "default",
    )
    assert [o.kind for o in s.world.obstacles] == ["box", "circle", "wall"]
    assert s.world.obstacles[0].spec.size_m == (0.4, 0.6)
    assert s.world.line is not None and s.world.line.paths_m[0][2] == (2, 2)
    assert [f.kind for f in s.faults] == [
        "link_blackout",
        "link_corruption",
        "gyro_freeze",
        "compass_disturbance",
        "gps_outage",
        "gps_jump",
        "sonar_dropout",
    ]
    assert s.faults[1].spec.duration_s is None  # whole run
    assert s.faults[5].spec.offset_m == (8, -3)
    assert s.gps is not None and s.gps.origin.lat_deg == 50.377799 and not s.indoor
    assert s.target is not None and not s.target.is_gps


def test_minimal_scenario_gets_the_documented_defaults():
    s = parse_scenario({"name": "m", "mode": "target", "duration_s": 5, "target": {"x_m": 1, "y_m": 0}})
    assert (s.seed, s.friction, s.observer, s.guidance) == (1, "full", "dead_reckoning", "default")
    assert s.indoor and s.robot.pose.yaw_deg == 0 and s.world.obstacles == [] and s.faults == []
    assert s.sim.physics_dt_s == 0.001 and s.sim.target_tolerance_m == 0.5 and s.link.latency_us == 500


def test_bundled_scenarios_all_load_and_are_named_after_their_file():
    found = bundled_scenarios()
    assert {
        "default",
        "dr-straight-2s",
        "dr-straight-6s",
        "dr-straight-12s",
        "dr-straight-then-turn",
        "wall-between",
        "u-trap",
        "line-straight",
        "line-curve",
        "line-corner-90",
        "line-t-crossing",
        "line-x-crossing",
        "line-end",
        "gps-stationary-locator",
        "gps-stationary-kalman",
        "fault-link-blackout",
        "fault-link-corruption",
        "fault-gyro-freeze",
        "fault-compass-disturbance",
        "fault-gps-outage",
        "fault-gps-jump",
        "fault-sonar-dropout",
    } <= set(found)
    for name, path in found.items():
        s = load_scenario(path)
        assert s.name == name
        assert s.expect is not None and s.expect.outcome, f"{name} has no expected outcome"
        assert s.description
    with pytest.raises(ValueError, match="no bundled scenario 'nope'"):
        bundled_scenario("nope")


def _error(data: dict) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(data, "bad.yaml")
    return info.value


BAD = [
    # (mutation, key path, fragment of the reason)
    (
        lambda d: d["world"]["obstacles"][0]["box"].__setitem__("size_m", [0.4, -1]),
        "world.obstacles[0].box.size_m[1]",
        "greater than 0",
    ),
    (
        lambda d: d["world"]["obstacles"][1].__setitem__("circle", {"center_m": [1, 1]}),
        "world.obstacles[1].circle.radius_m",
        "required key is missing",
    ),
    (
        lambda d: d["world"]["obstacles"][0]["box"].__setitem__("size_m", [0.4, 0.5, 0.6]),
        "world.obstacles[0].box.size_m",
        "at most 2 items",
    ),
    (
        lambda d: d["world"]["obstacles"].__setitem__(1, {"cube": {}}),
        "world.obstacles[1].cube",
        "unknown key (allowed here: box, circle, wall)",
    ),
    (
        lambda d: d["world"]["obstacles"][0].__setitem__("circle", {"center_m": [0, 0], "radius_m": 1}),
        "world.obstacles[0]",
        "exactly one key",
    ),
    (
        lambda d: d["world"]["obstacles"][2]["wall"].__setitem__("to_m", [0, 2]),
        "world.obstacles[2].wall.to_m",
        "two distinct end points",
    ),
    (lambda d: d["world"].__setitem__("obstacle", []), "world.obstacle", "allowed here: obstacles, line"),
    (lambda d: d["world"]["line"].__setitem__("paths_m", [[[0, 0]]]), "world.line.paths_m[0]", "at least 2"),
    (lambda d: d.__setitem__("mode", "fly"), "mode", "'target' or 'line'"),
    (lambda d: d.pop("duration_s"), "duration_s", "required key is missing"),
    (lambda d: d.__setitem__("duration_s", -1), "duration_s", "greater than 0"),
    (lambda d: d.__setitem__("duration_s", "60"), "duration_s", "must be a number"),
    (lambda d: d.__setitem__("duration_s", True), "duration_s", "must be a number"),
    (lambda d: d.__setitem__("duration_s", math.inf), "duration_s", "finite number"),
    (
        lambda d: d.__setitem__("observer", "gps"),
        "observer",
        "'dead_reckoning', 'kalman', 'ekf' or 'locator'",
    ),
    (lambda d: d.__setitem__("target", {"x_m": 1}), "target", "x_m and y_m go together"),
    (
        lambda d: d.__setitem__("target", {"x_m": 1, "y_m": 1, "lat_deg": 50, "lon_deg": 1}),
        "target",
        "not both",
    ),
    (
        lambda d: d.__setitem__("target", {"lat_deg": 91, "lon_deg": 0}),
        "target.lat_deg",
        "less than or equal",
    ),
    (
        lambda d: d["robot"].__setitem__("params", {"mass_kg": -1}),
        "robot.params.mass_kg",
        "outside the allowed range (0, 100] kg",
    ),
    (
        lambda d: d["robot"].__setitem__("params", {"mas_kg": 1}),
        "robot.params.mas_kg",
        "unknown vehicle parameter",
    ),
    (lambda d: d["robot"].__setitem__("params", {"patch_gap_m": 0.2}), "robot.params", "patch_gap_m"),
    (lambda d: d["robot"]["pose"].__setitem__("yaw", 0), "robot.pose.yaw", "allowed here: x_m, y_m, yaw_deg"),
    (
        lambda d: d["faults"].__setitem__(0, {"link_blackout": {"start_s": 99, "duration_s": 1}}),
        "faults[0].link_blackout.start_s",
        "after the run ends",
    ),
    (
        lambda d: d["faults"].__setitem__(0, {"link_blackout": {"start_s": 1, "duration_s": 0}}),
        "faults[0].link_blackout.duration_s",
        "greater than 0",
    ),
    (
        lambda d: d["faults"][6]["sonar_dropout"].__setitem__("sensor", "top"),
        "faults[6].sonar_dropout.sensor",
        "'left', 'middle', 'right' or 'all'",
    ),
    (lambda d: d["faults"].__setitem__(0, {"earthquake": {}}), "faults[0].earthquake", "unknown key"),
    (lambda d: d["faults"].__setitem__(0, {}), "faults[0]", "exactly one key"),
    (
        lambda d: d["faults"].append({"link_corruption": {"byte_error_rate": 0.1}}),
        "faults[7].link_corruption",
        "only one link_corruption",
    ),
    (
        lambda d: d["faults"][1]["link_corruption"].__setitem__("byte_error_rate", 2),
        "faults[1].link_corruption.byte_error_rate",
        "less than or equal to 1",
    ),
    (lambda d: d.__setitem__("colour", "red"), "colour", "unknown key"),
    (
        lambda d: d.__setitem__("expect", {"max": {"colisions": 0}}),
        "expect.max.colisions",
        "not a summary.json key",
    ),
    (
        lambda d: d.__setitem__("mode", "line") or d["world"].pop("line"),
        "world.line",
        "a line run needs world.line",
    ),
    (lambda d: d.pop("target"), "target", "a target run needs a target"),
    (
        lambda d: d.pop("gps") and d.__setitem__("target", {"lat_deg": 50.4, "lon_deg": -4.1}),
        "target",
        "needs gps.origin",
    ),
]


@pytest.mark.parametrize(("mutate", "key", "fragment"), BAD, ids=[b[1] + ":" + b[2][:18] for b in BAD])
def test_invalid_content_names_file_key_and_reason_in_one_line(example, mutate, key, fragment):
    data = copy.deepcopy(example)
    mutate(data)
    err = _error(data)
    message = str(err)
    assert "\n" not in message
    assert message.startswith(f"bad.yaml: {key}: "), message
    assert fragment in message, message
    assert (err.file, err.key) == ("bad.yaml", key)


def test_file_level_errors_are_one_line(tmp_path):
    cases = {
        "dup.yaml": ("name: a\nmode: target\nmode: line\n", "line 3 column 1: duplicate key 'mode'"),
        "syntax.yaml": ("name: [a\n", "invalid YAML"),
        "empty.yaml": ("", "this file is empty"),
        "list.yaml": ("- 1\n- 2\n", "this file is a list"),
    }
    for name, (text, fragment) in cases.items():
        (tmp_path / name).write_text(text)
        with pytest.raises(ScenarioError) as info:
            load_scenario(tmp_path / name)
        message = str(info.value)
        assert message.startswith(str(tmp_path / name) + ": ") and fragment in message and "\n" not in message
    with pytest.raises(ScenarioError, match="no such file"):
        load_scenario(tmp_path / "absent.yaml")
    with pytest.raises(ScenarioError, match="is a directory"):
        load_scenario(tmp_path)


def test_json_files_load_too(tmp_path, example):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(example))
    assert load_scenario(path).name == "box-avoid"


def test_schema_describes_every_top_level_key_and_the_cli_prints_it(capsys):
    schema = scenario_json_schema()
    assert set(Scenario.model_fields) == set(schema["properties"])
    assert {"name", "mode", "duration_s"} <= set(schema["required"])
    assert schema["additionalProperties"] is False
    assert main(["schema"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == json.loads(json.dumps(schema))


def test_bundled_scenarios_validate_against_the_json_schema():
    jsonschema = pytest.importorskip("jsonschema", reason="jsonschema is not installed")
    schema = scenario_json_schema()
    for path in bundled_scenarios().values():
        jsonschema.validate(yaml.safe_load(Path(path).read_text()), schema)


def test_summary_keys_are_the_contract():
    assert SUMMARY_KEYS == (
        "scenario",
        "mode",
        "outcome",
        "reached_target",
        "collisions",
        "time_s",
        "final_distance_m",
        "path_length_m",
        "min_clearance_m",
        "localisation_error_rms_m",
        "localisation_error_final_m",
        "line_cross_track_rms_m",
        "line_cross_track_max_m",
        "line_lost_s",
        "line_progress",
        "sim_time_s",
        "wall_time_s",
        "real_time_factor",
    )


def test_world_target_becomes_the_boards_relative_target():
    from megarover.sitl import _world_to_start_frame

    s = parse_scenario(
        {
            "name": "r",
            "mode": "target",
            "duration_s": 5,
            "target": {"x_m": 1.0, "y_m": 3.0},
            "robot": {"pose": {"x_m": 1.0, "y_m": 1.0, "yaw_deg": 90}},
        }
    )
    ahead, left = _world_to_start_frame(s)
    assert ahead == pytest.approx(2.0) and left == pytest.approx(0.0, abs=1e-12)
    s = s.model_copy(update={"target": s.target.model_copy(update={"x_m": 0.0, "y_m": 1.0})})
    ahead, left = _world_to_start_frame(s)
    assert ahead == pytest.approx(0.0, abs=1e-12) and left == pytest.approx(1.0)


def test_noise_overrides_are_checked_against_the_simulators_sensor_model():
    from megarover.scenario import sensor_noise_defaults

    defaults = sensor_noise_defaults()
    if defaults is None:
        pytest.skip("megarover._core was built without the simulator")
    assert {"gyro_bias_rad_s", "gps_rate_hz", "encoder_slots", "gps_outage_sends_invalid"} <= set(defaults)
    base = {"name": "n", "mode": "target", "duration_s": 5, "target": {"x_m": 1, "y_m": 0}}
    ok = parse_scenario({**base, "noise": {"gyro_bias_rad_s": 0.0, "encoder_slots": 40, "gyro_z_sign": -1}})
    assert ok.noise["encoder_slots"] == 40
    for noise, key, fragment in (
        ({"gyro_bias": 0}, "noise.gyro_bias", "unknown sensor-noise setting"),
        ({"encoder_slots": 20.5}, "noise.encoder_slots", "not a whole number"),
        ({"gps_outage_sends_invalid": 1}, "noise.gps_outage_sends_invalid", "not true/false"),
        ({"gps_rate_hz": "fast"}, "noise.gps_rate_hz", "not a finite number"),
    ):
        err = _error({**base, "noise": noise})
        assert err.key == key and fragment in err.reason
