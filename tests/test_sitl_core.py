"""megarover._core.sitl: the bound SITL simulator (link transport, world, sensors, stepper).

Checks the translation (config fields, list types, the result dict) and, through it, the
properties issue 5 asks of a run: determinism, reaching a target, the failsafe on a link blackout
and the rejection of corrupted frames."""

from __future__ import annotations

import math

import numpy as np
import pytest

from megarover import _core

T = _core.sitl
A = _core.app
SIM = _core.sim

ARRAYS = [
    "t_s", "x_m", "y_m", "yaw_rad", "v_left_m_s", "v_right_m_s", "est_x_m", "est_y_m", "est_yaw_rad",
    "pwm_left", "pwm_right", "dir_left", "dir_right", "failsafe", "line_bits", "guidance_state",
    "clearance_m", "tape_distance_m", "tape_progress", "target_distance_m", "gyro_rate_rad_s",
    "fused_yaw_rad", "sonar_left_m", "sonar_middle_m", "sonar_right_m",
]
COUNTERS = [
    "collisions", "failsafe_events", "escapes", "line_lost_events", "frames_sent", "frames_lost",
    "frames_corrupted", "frames_rejected", "frames_accepted", "status_rejected", "corrupted_accepted",
    "control_steps", "log_rows",
]
REASONS = {"bad_length", "bad_crc", "bad_version", "bad_type", "bad_value"}
BRAKE = 3
FORWARD = 1


def target_config(x_m: float, duration_s: float, seed: int = 11) -> T.SimConfig:
    c = T.SimConfig()
    c.duration_s = duration_s
    c.friction = SIM.FrictionModel.table
    c.seed = seed
    c.board.target_x_m = x_m
    c.board.target_y_m = 0.0
    return c


def first(result: dict, kind: str, after_s: float = -1.0) -> float | None:
    for t, k, _detail in result["events"]:
        if k == kind and t >= after_s:
            return t
    return None


def test_config_defaults_and_nested_fields_edit_in_place():
    c = T.SimConfig()
    assert c.physics_dt_s == pytest.approx(0.001)
    assert c.record_period_s == pytest.approx(0.02)
    assert c.robot_length_m == pytest.approx(0.25) and c.robot_width_m == pytest.approx(0.16)
    assert c.friction == SIM.FrictionModel.full
    assert c.link.latency_us == 500
    assert math.isinf(c.link.byte_error_end_s)
    # Nested structs are references into the config; list members are edited in place.
    c.world.boxes.append(T.Box(cx=2.0, cy=0.0, sx=0.4, sy=0.6))
    c.world.circles.append(T.Circle(cx=3.0, cy=1.0, r=0.2))
    c.world.walls = [T.Wall(x0=0, y0=2, x1=5, y1=2)]
    c.world.tapes.append(T.TapePath(points=[(0.0, 0.0), (2.0, 0.0)]))
    c.link.blackouts.append(T.LinkWindow(start_s=2.0, end_s=2.5))
    c.sensor_faults.gyro_freeze.append(T.FaultWindow(start_s=5.0, end_s=7.0))
    c.sensor_faults.sonar_dropout.append(T.SonarDropoutWindow(start_s=1.0, end_s=2.0, sonar=1))
    c.noise.gps_rate_hz = 5.0
    c.board.mode = _core.link.Mode.line
    c.plant.mass_kg = 0.6
    assert len(c.world.boxes) == 1 and c.world.boxes[0].sx == pytest.approx(0.4)
    assert c.world.walls[0].y1 == pytest.approx(2.0)
    assert c.world.tapes[0].points == [(0.0, 0.0), (2.0, 0.0)]
    assert c.link.blackouts[0].contains(2.2) and not c.link.blackouts[0].contains(2.5)
    assert c.sensor_faults.sonar_dropout[0].sonar == 1
    assert c.noise.gps_rate_hz == pytest.approx(5.0)
    assert c.board.mode == _core.link.Mode.line
    assert c.plant.mass_kg == pytest.approx(0.6)
    text = repr(c)
    assert text.startswith("SimConfig(") and "duration_s=60" in text and "Box(cx=2" in text


def test_world_queries_are_bound():
    w = T.World()
    w.boxes.append(T.Box(cx=2.0, cy=0.0, sx=0.4, sy=0.6))
    hit, range_m, incidence = w.raycast(0.0, 0.0, 0.0, 4.0)
    assert hit and range_m == pytest.approx(1.8, abs=1e-9) and incidence == pytest.approx(0.0, abs=1e-9)
    assert w.collides(1.8, 0.0, 0.0, 0.25, 0.16)
    assert not w.collides(0.0, 0.0, 0.0, 0.25, 0.16)
    assert w.clearance_m(0.0, 0.0, 0.0, 0.25, 0.16) == pytest.approx(1.8 - 0.125, abs=1e-9)


def test_validation_errors_name_the_field():
    c = T.SimConfig()
    c.physics_dt_s = 0.005
    with pytest.raises(ValueError, match="physics_dt_s"):
        T.validate(c)
    c = T.SimConfig()
    c.link.byte_error_rate = 1.5
    with pytest.raises(ValueError, match="byte_error_rate"):
        T.run(c)


def test_result_dict_has_every_documented_key():
    r = T.run(target_config(2.0, 3.0))
    n = len(r["t_s"])
    assert n >= 100
    for key in ARRAYS:
        assert isinstance(r[key], np.ndarray), key
        assert r[key].shape == (n,), key
    assert r["pwm_left"].dtype == np.uint8 and r["x_m"].dtype == np.float64
    for key in COUNTERS:
        assert isinstance(r[key], int), key
    assert set(r["frames_rejected_by_reason"]) == REASONS
    assert r["link_to_motor"]["sent"] > 100
    assert r["end_reason"] == "duration" and r["end_time_s"] == pytest.approx(3.0)
    assert r["t_s"][-1] == pytest.approx(3.0)
    assert r["log_lines"][0].startswith("t_ms,") and len(r["log_lines"]) > 50
    assert r["wall_time_s"] > 0 and r["real_time_factor"] > 1 and r["cpu_time_s"] > 0
    assert (r["target_x_m"], r["target_y_m"]) == pytest.approx(T.world_target_m(target_config(2.0, 3.0)))
    assert np.all(np.isinf(r["clearance_m"]))  # no obstacles


def test_same_seed_same_arrays_bit_for_bit():
    c = target_config(3.0, 5.0)
    c.world.boxes.append(T.Box(cx=1.5, cy=0.3, sx=0.3, sy=0.4, yaw_rad=0.2))
    c.link.byte_error_rate = 0.01
    c.link.frame_loss_rate = 0.02
    a, b = T.run(c), T.run(c)
    for key in ARRAYS:
        assert a[key].tobytes() == b[key].tobytes(), key
    assert a["events"] == b["events"] and a["log_lines"] == b["log_lines"]
    assert {k: a[k] for k in COUNTERS} == {k: b[k] for k in COUNTERS}
    c.seed = 12
    assert T.run(c)["x_m"].tobytes() != a["x_m"].tobytes()


def test_reaches_a_target_two_metres_ahead():
    r = T.run(target_config(2.0, 30.0))
    assert r["reached"] and not r["collided"] and r["end_reason"] == "reached"
    assert math.hypot(r["x_m"][-1] - 2.0, r["y_m"][-1]) < 0.35
    assert r["collisions"] == 0 and r["frames_rejected"] == 0 and r["failsafe_events"] == 0


def test_blackout_brakes_within_100_ms_and_drives_again():
    c = target_config(6.0, 5.0)
    c.record_period_s = 0.0  # every 1 ms board tick
    c.link.blackouts.append(T.LinkWindow(start_s=2.0, end_s=2.5))
    r = T.run(c)
    entered, left = first(r, "failsafe_entered"), first(r, "failsafe_left", 2.0)
    assert entered is not None and 2.0 <= entered <= 2.1
    assert left is not None and 2.5 <= left <= 2.6
    t = r["t_s"]
    held = (t >= 2.1) & (t < 2.5)
    assert np.all(r["dir_left"][held] == BRAKE) and np.all(r["dir_right"][held] == BRAKE)
    assert np.all(r["pwm_left"][held] == 0) and np.all(r["failsafe"][held] == 1)
    after = (t > 2.6) & (t < 3.0)
    assert np.any((r["dir_left"][after] == FORWARD) & (r["pwm_left"][after] > 0))


def test_corruption_is_rejected_and_causes_no_collision():
    c = target_config(4.0, 40.0)
    c.world.boxes.append(T.Box(cx=2.0, cy=0.0, sx=0.3, sy=0.4))
    c.link.byte_error_rate = 0.05
    r = T.run(c)
    assert r["frames_corrupted"] > 500
    assert r["frames_rejected"] > 400 and r["frames_rejected_by_reason"]["bad_crc"] > 400
    assert r["collisions"] == 0 and not r["collided"]
    # The CRC-16 passes ~7e-6 of these multi-byte corruptions (~0.01 expected here; CRC-8 ~1/450).
    assert r["corrupted_accepted"] == 0


def test_progress_callback_and_stepper_give_the_same_run():
    c = target_config(2.0, 2.0)
    calls: list[tuple[float, float]] = []
    r = T.run(c, progress=lambda t, d: calls.append((t, d)), progress_period_s=0.5)
    assert [t for t, _ in calls] == pytest.approx([0.5, 1.0, 1.5, 2.0])
    assert all(d == pytest.approx(2.0) for _, d in calls)
    s = T.Stepper(c)
    while s.advance(s.time_s + 0.3):
        pass
    assert s.finished and s.time_s == pytest.approx(2.0)
    assert s.result()["x_m"].tobytes() == r["x_m"].tobytes()


def test_compass_disturbance_field_scale_reaches_the_simulator(tmp_path):
    # The scenario key is bound through to the world's magnetic region (it used to raise "not
    # supported by this build" for any value but 1).
    from megarover.scenario import load_scenario
    from megarover.sitl import build_config

    path = tmp_path / "s.yaml"
    path.write_text("name: s\nmode: target\nduration_s: 1\ntarget: {x_m: 1.0, y_m: 0.0}\nfaults:\n"
                    "  - {compass_disturbance: {center_m: [1, 0], radius_m: 0.5, deflection_deg: 40,"
                    " field_scale: 0.5}}\n")
    regions = build_config(load_scenario(path), seed=1).world.magnetic
    assert len(regions) == 1
    assert regions[0].field_scale == pytest.approx(0.5)
    assert regions[0].deflection_rad == pytest.approx(math.radians(40))
    assert T.MagneticRegion().field_scale == 1.0
