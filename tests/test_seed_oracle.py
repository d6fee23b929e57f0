"""Cross-checks against the reference oracles in ../shared/reference (skipped when absent).

seed_sim.py is the seed's simulation as listed (rolling resistance only, 'or True'): our `none`
model must reproduce it. friction_quadrature.patch_forces is an independent numpy implementation of
the corrected R-free integrand: our C++ quadrature must agree with it in every motion case.
"""

from __future__ import annotations

import numpy as np
import pytest

import megarover
from megarover import _core


@pytest.mark.parametrize(("ul", "ur"), [(80, 80), (80, 150), (150, 80), (60, 255)])
def test_none_model_reproduces_the_seed_listing(seed_sim, ul, ur):
    seed_sim.FRICTION = False
    _t, records, _v, _wall = seed_sim.run(ul, ur, 0, 3, 0.001)
    rec = np.array(records).T  # t, vL, vR, phi, x, y
    ours = megarover.simulate_open_loop(ul, ur, 3.0, friction="none")
    # The seed records the state after each step: sample k is our sample k + 1.
    assert ours.v_left_m_s[1:] == pytest.approx(rec[1], abs=2e-4)
    assert ours.v_right_m_s[1:] == pytest.approx(rec[2], abs=2e-4)
    # Seed: explicit Euler pose with end-of-step speeds; ours: exact arc with mean speeds.
    assert ours.yaw_rad[-1] == pytest.approx(rec[3, -1], abs=2e-3)
    assert ours.x_m[-1] == pytest.approx(rec[4, -1], abs=3e-3)
    assert ours.y_m[-1] == pytest.approx(rec[5, -1], abs=3e-3)


@pytest.mark.parametrize(
    ("vl", "vr"),
    [(0.709, 0.911), (0.911, 0.709), (0.10, 0.60), (0.5, 0.525), (-0.3, 0.3), (-0.6, -0.2), (1e-3, 0.4)],
)
def test_quadrature_matches_the_independent_numpy_integrand(friction_quadrature, vl, vr):
    p = megarover.PlantParams()
    r = p.wheel_radius_m
    v = 0.5 * (vl + vr)
    yaw_rate = (vr - vl) / (p.alpha * p.track_m)
    friction = _core.sim.ShearFriction(p, 8)
    for side, sign, tread in (("l", -1, vl), ("r", 1, vr)):
        fy, fx, mz = friction_quadrature.patch_forces(v, yaw_rate, tread / r, side, n=8)
        ours = friction.side(v, yaw_rate, tread / r, sign)
        assert ours.longitudinal_n == pytest.approx(fy, abs=1e-10)
        assert ours.lateral_n == pytest.approx(fx, abs=1e-10)
        assert ours.yaw_moment_n_m == pytest.approx(mz, abs=1e-12)


def test_forward_turn_matches_the_seed_integrand(seed_sim, friction_quadrature):
    # MODEL.md 7.4 (e): the R-free form equals the seed's integrand for forward turns.
    q = friction_quadrature.state(0.709, 0.911)
    friction = _core.sim.ShearFriction(megarover.PlantParams(), 12)
    ours = friction.evaluate(q[0, 0], q[1, 0])
    assert ours.left.longitudinal_n == pytest.approx(friction_quadrature.F_gl(q, "l", 12), abs=1e-9)
    assert ours.right.longitudinal_n == pytest.approx(friction_quadrature.F_gl(q, "r", 12), abs=1e-9)


def test_stopped_wheel_is_the_saturated_limit(friction_quadrature):
    # MODEL.md 7.2: at omega = 0 the residence time is infinite and the stress saturates (the oracle
    # takes t = 0 there instead); our value must be the limit of the oracle as omega -> 0+.
    p = megarover.PlantParams()
    v, yaw_rate = 0.2, 0.4 / (p.alpha * p.track_m)
    friction = _core.sim.ShearFriction(p, 8)
    ours = friction.side(v, yaw_rate, 0.0, -1)
    fy, _fx, _mz = friction_quadrature.patch_forces(v, yaw_rate, 1e-9, "l", n=8)
    assert ours.longitudinal_n == pytest.approx(fy, rel=1e-6)
    assert ours.longitudinal_n < 0  # the ground drags the stopped inner tread backwards
