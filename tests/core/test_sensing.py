"""megarover._core.sensing: the bound firmware/core sensing modules (encoder speed, sonar, IR line
sensors, gyro, compass), checked against closed forms from Python."""

from __future__ import annotations

import math

import pytest

from megarover import _core

s = _core.sensing

EDGE_M = 2 * math.pi * 0.034 / 40  # 0.534 cm of tread per edge


def drive(enc, edges, ticks):
    """Add the edges up to each tick time, then update; returns the speeds."""
    out = []
    i = 0
    for now in ticks:
        while i < len(edges) and edges[i] <= now:
            enc.add_edge(edges[i])
            i += 1
        out.append(enc.update(now))
    return out


# --- encoder speed ---------------------------------------------------------------------------


def test_encoder_params_defaults_and_repr():
    p = s.EncoderSpeedParams()
    assert (p.slots, p.edges_per_slot, p.debounce_us, p.timeout_us) == (20, 2, 1000, 300000)
    assert p.wheel_radius_m == pytest.approx(0.034)
    assert p.variant == s.EncoderSpeedVariant.period
    assert p.seed_window_us == 500000
    assert "EncoderSpeedParams(" in repr(p) and "variant=EncoderSpeedVariant.period" in repr(p)
    assert s.distance_per_edge_m(p) == pytest.approx(EDGE_M, rel=1e-6)
    p.slots = 10
    assert s.distance_per_edge_m(p) == pytest.approx(2 * EDGE_M, rel=1e-6)


@pytest.mark.parametrize("variant", ["period", "seed"])
def test_encoder_constant_speed_is_exact(variant):
    p = s.EncoderSpeedParams()
    p.variant = getattr(s.EncoderSpeedVariant, variant)
    enc = s.EncoderSpeed(p)
    edges = [1000 + 10000 * k for k in range(150)]  # 10 ms per edge: 0.534 m/s
    ticks = list(range(20000, 1500001, 20000))
    speeds = drive(enc, edges, ticks)
    first = 3 if variant == "period" else 25  # the seed's first 500 ms window closes at 520 ms
    assert speeds[first:] == pytest.approx([EDGE_M / 0.010] * (len(speeds) - first), rel=1e-5)
    assert enc.ticks() == 150
    assert enc.distance_m() == pytest.approx(150 * EDGE_M, rel=1e-6)


def test_encoder_debounce_decay_and_direction():
    enc = s.EncoderSpeed()
    enc.set_direction(-1)
    edges = []
    for k in range(30):
        edges += [1000 + 10000 * k, 1000 + 10000 * k + 300]  # each edge bounces once
    speeds = drive(enc, edges, range(20000, 1000001, 20000))
    assert enc.accepted_edges() == 30 and enc.rejected_edges() == 30
    assert enc.ticks() == -30 and enc.distance_m() == pytest.approx(-30 * EDGE_M, rel=1e-6)
    last_edge = 1000 + 10000 * 29
    for now, v in zip(range(20000, 1000001, 20000), speeds, strict=True):
        if now <= last_edge:
            continue
        assert v <= 0.0
        if now - last_edge > 10000:
            assert abs(v) <= EDGE_M / ((now - last_edge) * 1e-6) + 1e-6
        if now - last_edge > 300000:
            assert v == 0.0


def test_encoder_timestamp_wrap():
    enc = s.EncoderSpeed()
    t0 = 2**32 - 100000
    edges = [(t0 + 10000 * k) % 2**32 for k in range(40)]
    for t in edges:
        assert enc.add_edge(t)
    assert enc.update(edges[-1] + 2000) == pytest.approx(EDGE_M / 0.010, rel=1e-5)
    assert enc.rejected_edges() == 0


def test_encoder_rejects_out_of_range_timestamps():
    enc = s.EncoderSpeed()
    with pytest.raises(TypeError):
        enc.add_edge(2**32)
    with pytest.raises(TypeError):
        enc.add_edge(-1)


# --- sonar -----------------------------------------------------------------------------------


def test_sonar_reading_and_limits():
    r = s.sonar_reading(5831)
    assert r.status == s.SonarStatus.ok and r.valid()
    assert r.range_m == pytest.approx(5831e-6 * 343 / 2, rel=1e-6)
    assert s.sonar_reading(0).status == s.SonarStatus.no_echo
    assert s.sonar_reading(116).status == s.SonarStatus.too_close
    assert s.sonar_reading(23300).status == s.SonarStatus.timeout
    longer = s.SonarParams()
    longer.timeout_us = 60000
    assert s.sonar_reading(23330, longer).status == s.SonarStatus.too_far
    seed = s.seed_sonar_params()
    assert seed.speed_of_sound_m_s == pytest.approx(340.0)
    assert s.sonar_reading(30000, seed).range_m == pytest.approx(30000 * 0.034 / 2 / 100, rel=1e-6)
    assert s.speed_of_sound_m_s(20.0) == pytest.approx(343.2, abs=0.2)


@pytest.mark.parametrize("range_m", [0.02, 0.3, 1.234, 3.99])
def test_sonar_round_trip(range_m):
    echo = s.sonar_echo_us(range_m)
    assert s.sonar_reading(echo).range_m == pytest.approx(range_m, abs=1e-4)


@pytest.mark.parametrize("pose", [(0.0, 0.0, 0.0), (2.0, -1.0, math.pi), (-0.5, 3.0, -2.2), (1.0, 1.0, 0.7)])
def test_sonar_world_points(pose):
    g = s.SonarGeometry()
    x, y, phi = pose
    d = 0.8
    for sid in (s.SonarId.left, s.SonarId.middle, s.SonarId.right):
        m = g.mount(sid)
        qx = x + math.cos(phi) * m.x_m - math.sin(phi) * m.y_m + d * math.cos(phi + m.yaw_rad)
        qy = y + math.sin(phi) * m.x_m + math.cos(phi) * m.y_m + d * math.sin(phi + m.yaw_rad)
        assert s.sonar_world_point(g, sid, x, y, phi, d) == pytest.approx((qx, qy), abs=2e-6)
        assert s.sonar_world_point(m, x, y, phi, d) == pytest.approx((qx, qy), abs=2e-6)
    assert g.left.yaw_rad == pytest.approx(math.pi / 6)
    assert (g.middle.x_m, g.middle.y_m) == pytest.approx((0.11, 0.0))
    assert g.right.y_m == pytest.approx(-0.025)


# --- IR line sensors -------------------------------------------------------------------------


def test_line_sensors_active_low_and_codes():
    ls = s.LineSensors()
    st = ls.update(True, False, True)  # LOW = line under the middle sensor
    assert (st.left, st.middle, st.right) == (False, True, False)
    assert st.code() == 0b010
    assert ls.update(False, False, False).code() == 0b111
    assert ls.update(True, True, True).none()
    for c in range(8):
        assert s.LineState.from_code(c).code() == c
    assert s.line_code(True, False, True) == 5
    assert s.LineState.from_code(3) == s.LineState.from_code(3)


def test_line_sensors_majority_filter():
    p = s.LineSensorsParams()
    p.filter_samples = 3
    ls = s.LineSensors(p)
    seen = [ls.update(True, lvl, True).middle for lvl in (False, False, True, False, False, True, True)]
    assert seen == [True, True, True, True, True, True, False]


# --- gyro ------------------------------------------------------------------------------------


def test_gyro_scale_bias_saturation():
    assert s.gyro_lsb_per_dps(s.GyroRange.dps_250) == pytest.approx(131.0)
    assert s.gyro_lsb_per_dps(s.GyroRange.dps_2000) == pytest.approx(16.4)
    g = s.Gyro()
    assert g.update(1310) == pytest.approx(math.radians(10.0), rel=1e-6)
    assert not g.saturated()
    g.update(32767)
    assert g.saturated()
    p = s.GyroParams()
    p.z_sign = -1
    p.bias_rad_s = 0.01
    assert s.Gyro(p).update(-131) == pytest.approx(math.radians(1.0) - 0.01, rel=1e-5)
    with pytest.raises(TypeError):
        g.update(40000)


def test_gyro_bias_calibrator():
    cp = s.GyroBiasCalibratorParams()
    cp.samples = 20
    cal = s.GyroBiasCalibrator(s.GyroParams(), cp)
    for _ in range(10):
        cal.add(-50)
    cal.add(600)  # moved
    assert cal.restarts() == 1
    done = [cal.add(-50) for _ in range(20)]
    assert done[-1] and not done[-2]
    assert cal.bias_rad_s() == pytest.approx(math.radians(-50 / 131), rel=1e-6)


# --- compass ---------------------------------------------------------------------------------


def angle_err(a, b):
    """a - b wrapped to [-pi, pi]."""
    return math.remainder(a - b, 2 * math.pi)


def level(heading_deg, h_ut=19.7, lsb_per_ut=10.9):
    h = math.radians(heading_deg)
    return round(h_ut * lsb_per_ut * math.cos(h)), round(h_ut * lsb_per_ut * math.sin(h)), -480


@pytest.mark.parametrize(("heading_deg", "yaw_deg"), [(0, 90), (90, 0), (180, -90), (270, 180)])
def test_compass_cardinal_points(heading_deg, yaw_deg):
    p = s.CompassParams()
    p.declination_rad = 0.0
    r = s.Compass(p).update(*level(heading_deg))
    assert r.valid and not r.disturbed
    assert angle_err(r.heading_rad, math.radians(heading_deg)) == pytest.approx(0, abs=5e-3)
    assert angle_err(r.yaw_rad, math.radians(yaw_deg)) == pytest.approx(0, abs=5e-3)


def test_compass_declination_and_conversions():
    assert s.compass_heading_to_yaw_rad(0.0, math.radians(10)) == pytest.approx(math.radians(80), abs=1e-6)
    for yaw in (-3.0, -1.0, 0.0, 2.5, math.pi):
        h = s.yaw_to_compass_heading_rad(yaw, 0.1)
        assert 0.0 <= h < 2 * math.pi
        assert angle_err(s.compass_heading_to_yaw_rad(h, 0.1), yaw) == pytest.approx(0, abs=1e-5)


def test_compass_calibrator_and_disturbance():
    p = s.CompassParams()
    p.declination_rad = 0.0
    cal = s.CompassCalibrator(p)
    h_lsb = 19.7 * 10.9

    def distorted(deg):
        h = math.radians(deg)
        return round(250 + 1.3 * h_lsb * math.cos(h)), round(-90 + 0.8 * h_lsb * math.sin(h)), -480

    for deg in range(0, 360, 2):
        cal.add(*distorted(deg))
    assert cal.ready() and cal.count() == 180
    assert cal.apply(p)  # p is modified in place
    assert p.hard_iron_forward_lsb == pytest.approx(250, abs=1)
    assert p.hard_iron_left_lsb == pytest.approx(-90, abs=1)
    c = s.Compass(p)
    for deg in range(1, 360, 11):
        r = c.update(*distorted(deg))
        assert angle_err(r.heading_rad, math.radians(deg)) == pytest.approx(0, abs=0.012)
        assert not r.disturbed
    x, y, z = distorted(40)
    assert c.update(3 * x - 500, 3 * y + 180, z).disturbed  # a field three times too strong


def test_compass_axis_map_and_overflow():
    p = s.CompassParams()
    p.forward_axis = s.MagAxis.minus_x
    p.left_axis = s.MagAxis.minus_y
    assert s.compass_robot_axes(p, 10, 20, 30) == pytest.approx((-10.0, -20.0, 30.0))
    c = s.Compass()
    assert c.update(*level(90)).valid
    yaw = c.reading().yaw_rad
    r = c.update(-4096, 0, 0)
    assert not r.valid and r.yaw_rad == yaw
