"""megarover._core.estimation: the bound firmware/core observers (heading fusion, dead reckoning,
KF on (x, y), EKF on (x, y, phi), GPS locator), checked from Python against closed forms and
seeded noisy trajectories."""

from __future__ import annotations

import math

import numpy as np
import pytest

from megarover import _core

e = _core.estimation

OBSERVERS = [e.DeadReckoning, e.KalmanXy, e.Ekf, e.GpsLocator]


def circle(v: float, w: float, t: float, yaw0: float = 0.0) -> tuple[float, float, float]:
    """Analytic pose after t seconds at constant v, w from the origin."""
    if abs(w) < 1e-12:
        return v * t * math.cos(yaw0), v * t * math.sin(yaw0), yaw0
    yaw = yaw0 + w * t
    return v / w * (math.sin(yaw) - math.sin(yaw0)), -v / w * (math.cos(yaw) - math.cos(yaw0)), yaw


def wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


# --- translation ------------------------------------------------------------------------------


@pytest.mark.parametrize("cls", OBSERVERS)
def test_observers_share_one_interface(cls):
    obs = cls(cls.default_params(), e.Pose(1.0, -2.0, 0.5))
    for name in ("predict", "update_gps", "update_heading", "pose", "reset", "status", "params"):
        assert callable(getattr(obs, name)), name
    obs.predict(0.5, 0.1, 0.1)
    assert isinstance(obs.pose(), e.Pose)
    assert isinstance(obs.status(), e.ObserverStatus)
    assert cls.Params is type(obs.params())
    assert obs.params().variant == cls.Variant.default
    assert cls.seed_params().variant == cls.Variant.seed


def test_params_are_read_write_with_repr():
    p = e.EkfParams()
    p.gps_sigma_m = 1.5
    p.gate = False
    assert e.Ekf(p).params().gps_sigma_m == pytest.approx(1.5)
    assert "EkfParams(" in repr(p) and "gate=False" in repr(p)
    assert "variant=HeadingFusionVariant.default" in repr(e.HeadingFusionParams())
    assert repr(e.Pose(1.0, 2.0, 0.25)) == "Pose(x_m=1, y_m=2, yaw_rad=0.25)"


def test_chi2_constants_and_helpers():
    gates = (e.CHI2_GATE_99_DIM1, e.CHI2_GATE_99_DIM2, e.CHI2_GATE_99_DIM3)
    assert gates == pytest.approx((6.635, 9.210, 11.345), abs=1e-3)
    assert [e.chi2_gate_99(d) for d in (1, 2, 3)] == pytest.approx([6.635, 9.21, 11.345], abs=1e-3)
    assert e.gps_sigma_from_hdop(1.2, 2.5) == pytest.approx(3.0)
    assert e.odometry_speed_m_s(0.4, 0.6) == pytest.approx(0.5)
    assert e.odometry_yaw_rate_rad_s(0.4, 0.6, 1.9, 0.131) == pytest.approx(0.2 / (1.9 * 0.131), rel=1e-6)


# --- dead reckoning ---------------------------------------------------------------------------


@pytest.mark.parametrize("dt", [0.02, 0.5, 2.0])
def test_dead_reckoning_exact_arc_on_a_circle_at_any_period(dt):
    dr = e.DeadReckoning()
    steps = round(8.0 / dt)
    for _ in range(steps):
        dr.predict(0.7, 1.0, dt)
    x, y, yaw = circle(0.7, 1.0, steps * dt)
    p = dr.pose()
    assert (p.x_m, p.y_m) == pytest.approx((x, y), abs=3e-5)
    assert wrap(p.yaw_rad - yaw) == pytest.approx(0.0, abs=1e-5)
    assert dr.distance_m() == pytest.approx(0.7 * steps * dt, rel=1e-5)


def test_seed_euler_errs_by_half_v_t_squared_omega():
    v, w, t = 0.7, 1.0, 0.5
    seed = e.DeadReckoning(e.DeadReckoning.seed_params())
    seed.predict(v, w, t)
    dx, dy = e.arc_step(0.0, v, w, t)
    err = math.hypot(seed.pose().x_m - dx, seed.pose().y_m - dy)
    assert err == pytest.approx(v * t * t * w / 2, abs=0.005)  # 8.8 cm (MODEL.md section 8)


# --- heading fusion ---------------------------------------------------------------------------


def test_heading_fusion_learns_bias_and_rejects_a_disturbance():
    rng = np.random.default_rng(7)
    hf = e.HeadingFusion()
    dt, rate, bias = 0.02, 0.2, 0.03
    yaw = 0.5
    for _ in range(int(90 / dt)):
        yaw += rate * dt
        hf.step(rate + bias + rng.normal(0, 0.005), wrap(yaw + rng.normal(0, 0.017)), True, dt)
    assert hf.bias_rad_s() == pytest.approx(bias, abs=0.003)
    before = hf.status().compass_rejected
    for _ in range(int(3 / dt)):  # 40 deg compass deflection for 3 s
        yaw += rate * dt
        hf.step(rate + bias, wrap(yaw + math.radians(40)), True, dt)
    assert abs(wrap(hf.yaw_rad() - yaw)) < math.radians(1.0)
    assert hf.status().compass_rejected - before == int(3 / dt)
    assert -math.pi < hf.yaw_rad() <= math.pi


def test_heading_fusion_seed_rule_takes_the_compass_inside_the_gate():
    hf = e.HeadingFusion(e.HeadingFusion.seed_params())
    hf.step(0.0, 0.3, True, 0.02)
    assert hf.step(0.2, 0.35, True, 0.02) == pytest.approx(0.35)
    assert hf.step(0.0, 1.5, True, 0.02) == pytest.approx(0.35)  # outside the gate: prediction
    assert hf.status().compass_rejected == 1


# --- Kalman filter and EKF --------------------------------------------------------------------


def test_kalman_xy_gate_rejects_a_20_m_jump():
    rng = np.random.default_rng(3)
    kf = e.KalmanXy()
    for _ in range(60):
        for _ in range(10):
            kf.predict(0.0, 0.0, 0.1)
        kf.update_gps(rng.normal(0, 2), rng.normal(0, 2), 2.0)
    assert kf.status().gps_rejected <= 4
    p = kf.pose()
    assert not kf.update_gps(p.x_m + 20.0, p.y_m, 2.0)
    assert kf.last_innovation_chi2() > e.CHI2_GATE_99_DIM2
    assert kf.pose().x_m == p.x_m
    cov = np.array(kf.covariance())
    assert cov.shape == (2, 2)
    assert np.allclose(cov, cov.T) and np.all(np.linalg.eigvalsh(cov) > 0)


def test_ekf_converges_on_a_circle_and_stays_positive_definite():
    rng = np.random.default_rng(5)
    ekf = e.Ekf(e.Ekf.default_params(), e.Pose(3.0, -2.0, 0.3))
    v, w, dt = 0.5, 0.2, 0.1
    errs = []
    for i in range(1, 1501):
        t = i * dt
        ekf.predict(v + rng.normal(0, 0.03), w + rng.normal(0, 0.01), dt)
        x, y, yaw = circle(v, w, t)
        ekf.update_heading(wrap(yaw + rng.normal(0, 0.05)), 0.05)
        if i % 10 == 0:
            ekf.update_gps(x + rng.normal(0, 2), y + rng.normal(0, 2), 2.0)
            cov = np.array(ekf.covariance())
            assert np.allclose(cov, cov.T)
            assert np.all(np.linalg.eigvalsh(cov) > 0)
        p = ekf.pose()
        errs.append(math.hypot(p.x_m - x, p.y_m - y))
    assert np.mean(errs[750:]) < 0.8
    assert abs(wrap(ekf.pose().yaw_rad - yaw)) < math.radians(3)


def test_ekf_gate_thresholds_and_row_subsets():
    sp = math.sqrt(0.5)  # S = I for the position rows
    ekf = e.Ekf()
    ekf.reset(e.Pose(0.0, 0.0, 0.0), sp, 0.1)
    assert ekf.update(e.Ekf.ROW_X, (math.sqrt(6.5), 0.0, 0.0), (sp, 1.0, 1.0)) == e.Ekf.UpdateResult.accepted
    ekf.reset(e.Pose(0.0, 0.0, 0.0), sp, 0.1)
    assert ekf.update(e.Ekf.ROW_X, (math.sqrt(6.8), 0.0, 0.0), (sp, 1.0, 1.0)) == e.Ekf.UpdateResult.rejected
    ekf.reset(e.Pose(0.0, 0.0, 0.0), sp, sp)
    assert ekf.update(e.Ekf.ROWS_ALL, (2.0, 2.0, math.sqrt(3.2)), (sp, sp, sp)) == e.Ekf.UpdateResult.accepted
    ekf.reset(e.Pose(0.0, 0.0, 0.0), sp, sp)
    assert ekf.update(e.Ekf.ROWS_ALL, (2.0, 2.0, math.sqrt(3.5)), (sp, sp, sp)) == e.Ekf.UpdateResult.rejected
    assert ekf.update(e.Ekf.ROWS_GPS, (math.nan, 0.0, 0.0), (1.0, 1.0, 1.0)) == e.Ekf.UpdateResult.invalid


def test_ekf_heading_update_wraps_at_pi():
    ekf = e.Ekf()
    ekf.reset(e.Pose(0.0, 0.0, math.pi - 0.05), 1.0, 0.1)
    assert ekf.update_heading(-math.pi + 0.05, 0.1)
    assert ekf.last_innovation_chi2() == pytest.approx(0.5, abs=1e-3)  # innovation +0.1, not -6.18
    assert abs(wrap(ekf.pose().yaw_rad - math.pi)) < 1e-5


# --- GPS locator ------------------------------------------------------------------------------


def test_seed_locator_is_the_mean_of_translated_fixes():
    loc = e.GpsLocator(e.GpsLocator.seed_params())
    fixes = [(2.45, -2.66), (1.0, 0.5), (-0.5, 0.2), (0.3, -1.1)]
    for k, (fx, fy) in enumerate(fixes, start=1):
        loc.predict(0.5, 0.0, 1.0)
        assert loc.update_gps(0.5 * k + fx, fy)
    mean = np.mean(fixes, axis=0)
    assert (loc.start_x_m(), loc.start_y_m()) == pytest.approx(tuple(mean), abs=1e-5)
    assert loc.pose().x_m == pytest.approx(mean[0] + 2.0, abs=1e-5)
    assert loc.samples() == len(fixes)


def test_default_locator_rejects_a_jump_the_seed_swallows():
    rng = np.random.default_rng(11)
    seed = e.GpsLocator(e.GpsLocator.seed_params())
    default = e.GpsLocator()
    for _ in range(20):
        x, y = rng.normal(0, 1, 2)
        seed.update_gps(x, y)
        default.update_gps(x, y)
    before = default.pose().x_m
    assert seed.update_gps(20.0, 0.0)
    assert not default.update_gps(20.0, 0.0)
    assert default.pose().x_m == before
    assert seed.pose().x_m > before + 0.5
