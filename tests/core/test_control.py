"""megarover._core.control: the bound firmware/core controller (PWM map, PID, allocation, cascade),
checked from Python against closed forms and a small first-order wheel model."""

from __future__ import annotations

import math

import pytest

from megarover import _core

c = _core.control

R, B, ALPHA = 0.034, 0.131, 1.9
LOSS = R * 0.0735 / (2 * 2.344e-3)  # r f / (n_m b_m): speed lost to rolling resistance [rad/s]


def wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


# --- PWM map ----------------------------------------------------------------------------------


def test_pwm_map_seed_values_and_inverse():
    m = c.PwmMap()
    assert m.voltage(80) == pytest.approx(5.024, abs=5e-4)
    assert m.voltage(150) == pytest.approx(7.565, abs=5e-4)
    assert m.voltage(40) == 0.0
    for u in (55, 90, 200, 255):
        assert m.pwm_for_voltage(m.voltage(u)) == pytest.approx(u, abs=0.1)
    assert m.pwm_for_voltage(1.0) == 0.0
    assert "dead_band_pwm=55" in repr(c.PwmMapParams())


# --- PID --------------------------------------------------------------------------------------


def pid(kp=0.0, ki=0.0, kd=0.0, **kw):
    p = c.PidParams()
    p.kp, p.ki, p.kd = kp, ki, kd
    for k, v in kw.items():
        setattr(p, k, v)
    return c.Pid(p)


def test_pid_proportional_integral_and_repr():
    assert pid(kp=2.5).update(1.0, 0.2, 0.02) == pytest.approx(2.0)
    q = pid(ki=4.0)
    for _ in range(50):
        u = q.update(1.0, 0.5, 0.02)
    assert u == pytest.approx(2.0, rel=1e-5)
    assert q.integral() == pytest.approx(2.0, rel=1e-5)
    assert repr(c.PidParams()).startswith("PidParams(kp=1")


def test_pid_derivative_on_measurement_has_no_setpoint_kick():
    q = pid(kd=1.0)
    q.update(0.0, 0.0, 0.02)
    assert q.update(10.0, 0.0, 0.02) == 0.0
    assert q.update(10.0, 0.1, 0.02) == pytest.approx(-5.0, rel=1e-4)
    # The heading loop passes the gyro rate: e - kd * rate.
    assert pid(kp=1.0, kd=0.3).update_error(0.5, 2.0, 0.02) == pytest.approx(-0.1, abs=1e-6)


def test_pid_anti_windup_freezes_integral():
    with_aw = pid(kp=1.0, ki=10.0, out_min=-1.0, out_max=1.0)
    without = pid(kp=1.0, ki=10.0, out_min=-1.0, out_max=1.0, anti_windup=False)
    for _ in range(250):
        with_aw.update(5.0, 0.0, 0.02)
        without.update(5.0, 0.0, 0.02)
    assert with_aw.saturated() and with_aw.integral() <= 1.0
    assert without.integral() > 200.0
    assert with_aw.update(-1.0, 0.0, 0.02) < 0.5
    assert without.update(-1.0, 0.0, 0.02) == 1.0


def test_pid_bad_input_holds_last_output():
    q = pid(kp=1.0, ki=1.0)
    u = q.update(1.0, 0.0, 0.02)
    assert q.update(1.0, 0.0, 0.0) == u
    assert q.update(float("nan"), 0.0, 0.02) == u
    q.reset()
    assert q.last_output() == 0.0 and q.integral() == 0.0


# --- allocation -------------------------------------------------------------------------------


def test_allocation_formulas_limit_and_seed_sign():
    a = c.Allocator()
    w = a.allocate(0.5, 1.0)
    assert w.left_rad_s == pytest.approx((0.5 - ALPHA * B / 2) / R, rel=1e-5)
    assert w.right_rad_s == pytest.approx((0.5 + ALPHA * B / 2) / R, rel=1e-5)
    assert a.yaw_rate_rad_s(w.left_rad_s, w.right_rad_s) == pytest.approx(1.0, rel=1e-5)
    lim = a.allocate(1.2, 2.0)  # over 30 rad/s: the speed gives way, the turn is kept
    assert lim.limited and lim.yaw_rate_rad_s == pytest.approx(2.0, rel=1e-5)
    assert max(abs(lim.left_rad_s), abs(lim.right_rad_s)) == pytest.approx(30.0, rel=1e-5)
    sp = c.AllocationParams()
    sp.variant = c.AllocationVariant.seed
    ws = c.Allocator(sp).allocate(0.5, 1.0)
    assert (ws.left_rad_s, ws.right_rad_s) == pytest.approx((w.right_rad_s, w.left_rad_s))


# --- cascade ----------------------------------------------------------------------------------


class Vehicle:
    """Per side tau w' = k_w V(u) d - loss - w (MODEL.md 6 straight-line mode), CCW kinematics."""

    def __init__(self, tau=0.0617, k_omega=3.84):
        self.tau, self.k, self.wl, self.wr, self.yaw = tau, k_omega, 0.0, 0.0, 0.0
        self.map = c.PwmMap()

    def _side(self, w, cmd, dt):
        d = {c.MotorDirection.forward: 1.0, c.MotorDirection.backward: -1.0}.get(cmd.direction, 0.0)
        drive = self.k * d * self.map.voltage(cmd.pwm)
        if w == 0.0 and abs(drive) <= LOSS:
            return 0.0
        s = math.copysign(1.0, w if w != 0.0 else drive)
        nxt = w + (drive - s * LOSS - w) / self.tau * dt
        return 0.0 if nxt * w < 0.0 and abs(drive) <= LOSS else nxt

    def step(self, out, dt):
        for _ in range(round(dt / 0.001)):
            self.wl = self._side(self.wl, out.left, 0.001)
            self.wr = self._side(self.wr, out.right, 0.001)
            self.yaw += R * (self.wr - self.wl) / (ALPHA * B) * 0.001

    def measurement(self):
        m = c.CascadeMeasurement()
        m.yaw_rad = wrap(self.yaw)
        m.yaw_rate_rad_s = R * (self.wr - self.wl) / (ALPHA * B)
        m.wheel_left_rad_s, m.wheel_right_rad_s = self.wl, self.wr
        return m


def heading_setpoint(v, heading):
    sp = c.CascadeSetpoint()
    sp.mode, sp.speed_m_s, sp.heading_rad = c.CascadeMode.heading, v, heading
    return sp


def run(cas, veh, sp, seconds, dt=0.02):
    out = None
    for _ in range(round(seconds / dt)):
        out = cas.update(sp, veh.measurement(), dt)
        veh.step(out, dt)
    return out


def test_cascade_defaults_carry_the_robot_constants():
    p = c.CascadeParams()
    a = p.allocation
    assert (a.wheel_radius_m, a.track_m, a.alpha) == pytest.approx((R, B, ALPHA))
    motor = (p.k_omega_rad_s_v, p.motor_damping_nm_s_rad, p.motors_per_side, p.rolling_resistance_n)
    assert motor == pytest.approx((3.840, 2.344e-3, 2.0, 0.0735))
    assert p.feedforward and p.heading.kd >= 0.0
    s = c.cascade_params(c.CascadeVariant.seed)
    assert (s.heading.kp, s.heading.ki, s.heading.kd) == pytest.approx((2.0, 6.0, -0.1))
    assert (s.wheel.kp, s.wheel.ki, s.wheel.kd) == pytest.approx((3.0, 0.3, 1.2))
    assert not s.feedforward and s.allocation.variant == c.AllocationVariant.seed
    p.heading.kp = 7.0  # nested structs edit in place
    assert p.heading.kp == 7.0


def test_cascade_feedforward_inverts_the_steady_state():
    cas = c.Cascade()
    w80 = 3.840 * 5.024 - LOSS  # PWM 80 holds 18.76 rad/s
    assert cas.feedforward_pwm(w80) == pytest.approx(80.0, abs=0.2)
    assert cas.feedforward_pwm(-w80) == pytest.approx(-80.0, abs=0.2)
    assert cas.feedforward_pwm(5.0) == 0.0  # needs less than the dead band


def test_cascade_stop_brakes():
    cas = c.Cascade()
    sp = c.CascadeSetpoint()
    sp.mode = c.CascadeMode.stop
    out = cas.update(sp, c.CascadeMeasurement(), 0.02)
    assert out.left.pwm == 0 and out.right.pwm == 0
    assert out.left.direction == c.MotorDirection.brake == out.right.direction


def test_cascade_heading_step_settles_and_seed_does_not():
    target = math.pi / 6
    cas = c.Cascade()
    veh = Vehicle()
    run(cas, veh, heading_setpoint(0.6, 0.0), 1.0)
    assert R * (veh.wl + veh.wr) / 2 == pytest.approx(0.6, abs=0.01)
    run(cas, veh, heading_setpoint(0.6, target), 3.0)
    assert veh.yaw == pytest.approx(target, abs=0.02)
    # SEED_ERRATA #21-24: the seed variant never settles (positive heading feedback in CCW convention).
    seed = c.Cascade(c.cascade_params(c.CascadeVariant.seed))
    veh = Vehicle()
    worst = 0.0
    for k in range(16):
        out = seed.update(heading_setpoint(0.7, target), veh.measurement(), 0.5)
        veh.step(out, 0.5)
        if k >= 12:
            worst = max(worst, abs(wrap(target - veh.yaw)))
    assert worst > 0.3


def test_cascade_yaw_rate_mode_pivots():
    cas = c.Cascade()
    veh = Vehicle()
    sp = c.CascadeSetpoint()
    sp.mode, sp.yaw_rate_rad_s = c.CascadeMode.yaw_rate, -4.0
    out = run(cas, veh, sp, 1.0)
    assert R * (veh.wr - veh.wl) / (ALPHA * B) == pytest.approx(-4.0, abs=0.1)
    assert out.left.direction == c.MotorDirection.forward
    assert out.right.direction == c.MotorDirection.backward
    assert "CascadeOutput(left=SideCommand(" in repr(out)
