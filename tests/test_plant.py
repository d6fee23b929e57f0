"""megarover.plant: the Python API of the vehicle model (MODEL.md section 9 numbers, bad input)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import megarover
from megarover import Plant, make_params, simulate_open_loop


@pytest.mark.parametrize("friction", ["none", "full", "table"])
def test_straight_80_80(friction):
    r = simulate_open_loop(80, 80, 3.0, friction=friction)
    f = r.final()
    assert f["v_left_m_s"] == pytest.approx(0.6378, abs=1e-4)
    assert f["v_right_m_s"] == pytest.approx(0.6378, abs=1e-4)
    assert r.t95_s == pytest.approx(0.184, abs=1e-3)
    assert f["x_m"] == pytest.approx(1.874, abs=1.5e-3)
    assert f["y_m"] == 0.0 and f["yaw_rad"] == 0.0
    assert len(r.time_s) == 3001 and r.time_s[-1] == pytest.approx(3.0)


def test_turn_80_150_without_shear_friction():
    f = simulate_open_loop(80, 150, 3.0, friction="none").final()
    assert 100 * f["v_left_m_s"] == pytest.approx(63.78, abs=0.01)
    assert 100 * f["v_right_m_s"] == pytest.approx(96.95, abs=0.01)
    assert f["yaw_rate_rad_s"] == pytest.approx(1.332, abs=5e-4)
    assert f["speed_m_s"] / f["yaw_rate_rad_s"] == pytest.approx(0.603, abs=1e-3)
    assert math.degrees(f["yaw_total_rad"]) == pytest.approx(225.5, abs=0.3)


@pytest.mark.parametrize("friction", ["full", "table"])
def test_turn_80_150_with_shear_friction(friction):
    f = simulate_open_loop(80, 150, 3.0, friction=friction).final()
    assert 100 * f["v_left_m_s"] == pytest.approx(70.91, abs=0.01)
    assert 100 * f["v_right_m_s"] == pytest.approx(91.06, abs=0.01)
    assert f["yaw_rate_rad_s"] == pytest.approx(0.810, abs=5e-4)
    assert f["speed_m_s"] / f["yaw_rate_rad_s"] == pytest.approx(1.000, abs=2e-3)
    assert math.degrees(f["yaw_total_rad"]) == pytest.approx(136.7, abs=0.5)


def test_pivot_and_reverse_are_physical():
    pivot = simulate_open_loop(150, 150, 2.0, dir_left=-1, friction="full")
    assert pivot.yaw_rate_rad_s[-1] > 0  # right forward, left back: CCW
    assert np.max(np.abs(pivot.x_m)) < 1e-9 and np.max(np.abs(pivot.speed_m_s)) < 1e-9
    rev = simulate_open_loop(80, 80, 3.0, dir_left=-1, dir_right=-1, friction="full")
    assert rev.final()["x_m"] == pytest.approx(-1.874, abs=1.5e-3)
    assert rev.final()["speed_m_s"] == pytest.approx(-0.6378, abs=1e-4)


def test_no_creep_at_zero_pwm():
    r = simulate_open_loop(0, 0, 2.0, friction="full")
    assert not np.any(r.omega_left_rad_s) and not np.any(r.x_m) and not np.any(r.yaw_rad)
    assert r.t95_s is None


def test_time_varying_commands_and_step_api_agree():
    pwm = np.concatenate([np.full(500, 120.0), np.zeros(1500)])
    r = simulate_open_loop(pwm, pwm, 2.0, friction="table")
    plant = Plant(friction="table")
    for u in pwm:
        plant.step(u, u, 1e-3)
    assert plant.state.x_m == pytest.approx(r.x_m[-1], rel=1e-12)
    assert r.speed_m_s[-1] == 0.0  # braked to rest


def test_params_override_changes_the_result():
    heavy = make_params(mass_kg=1.0)
    assert simulate_open_loop(80, 80, 1.0, params=heavy).t95_s > simulate_open_loop(80, 80, 1.0).t95_s


def test_param_table_lists_units_ranges_and_seed_defaults():
    rows = {row["name"]: row for row in megarover.param_table()}
    assert rows["mass_kg"]["unit"] == "kg" and rows["mass_kg"]["default"] == 0.5
    assert rows["alpha"]["default"] == 1.9 and rows["alpha"]["min"] == 1.0
    assert rows["no_load_speed_rad_s_per_v"]["default"] == pytest.approx(3.840, abs=1e-3)
    p = megarover.PlantParams()
    for name, row in rows.items():
        assert getattr(p, name) == row["default"]


@pytest.mark.parametrize(
    ("call", "fragment"),
    [
        (lambda: simulate_open_loop(300, 80, 1.0), "pwm_left = 300 is outside the allowed range [0, 255]"),
        (lambda: simulate_open_loop(80, -1, 1.0), "pwm_right = -1 is outside the allowed range [0, 255]"),
        (lambda: simulate_open_loop(80, float("nan"), 1.0), "pwm_right = nan"),
        (lambda: simulate_open_loop(80, 80, 1.0, dt_s=0.0), "dt_s = 0.0 must be a finite number > 0"),
        (lambda: simulate_open_loop(80, 80, float("inf")), "duration_s = inf"),
        (lambda: simulate_open_loop(80, 80, 1.0, friction="coulomb"), "friction = 'coulomb' is not one of"),
        (lambda: simulate_open_loop(80, 80, 1.0, dir_left=0), "dir_left = 0 must be +1"),
        (lambda: make_params(mass_kg=-2), "mass_kg = -2 is outside the allowed range (0, 100] kg"),
        (lambda: make_params(alpha=float("nan")), "alpha = nan is outside the allowed range [1, 10]"),
        (lambda: make_params(wheel_radius=0.03), "unknown vehicle parameter 'wheel_radius'"),
        (lambda: make_params(patch_gap_m=0.2), "patch_gap_m must be smaller than patch_span_m"),
        (lambda: Plant().step(80, 80, dt_s=-1e-3), "dt_s = -0.001 must be a finite number > 0"),
        (lambda: simulate_open_loop([80, 90], 80, 1.0), "pwm_left must be one PWM value or one per step"),
    ],
)
def test_bad_input_names_the_parameter_and_range(call, fragment):
    with pytest.raises(ValueError) as info:
        call()
    assert fragment in str(info.value)


def test_setting_a_bad_parameter_fails_at_once():
    p = megarover.PlantParams()
    with pytest.raises(ValueError, match=r"track_m = 0 is outside the allowed range \(0, 5\] m"):
        p.track_m = 0.0
    assert p.track_m == 0.131
