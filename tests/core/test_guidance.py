"""megarover._core.guidance: the bound firmware/core guidance (potential field with escape, line
follower table), checked from Python against the laws of MODEL.md 13-14, the transition tables, and
one point-mass run through the wall trap."""

from __future__ import annotations

import math

import pytest

from megarover import _core

g = _core.guidance


def bits(left: int, middle: int, right: int) -> int:
    return (left << 2) | (middle << 1) | right


# --- potential field: laws --------------------------------------------------------------------


def test_field_laws():
    p = g.PotentialFieldParams()
    p.quadratic_radius_m = 0.0
    pf = g.PotentialField(p)
    fx, fy = pf.attraction((1.0, 1.0), (4.0, 5.0))
    assert (fx, fy) == pytest.approx((0.6 * 0.6, 0.6 * 0.8), rel=1e-6)  # towards the target, |f| = K_t
    rx, ry = pf.repulsion((0.0, 0.0), g.ObstaclePoint(0.5, 0.0, 0.0))
    assert (rx, ry) == pytest.approx((-0.035 * (2 - 1) / 0.25, 0.0), abs=1e-6)
    assert pf.repulsion((0.0, 0.0), g.ObstaclePoint(1.5, 0.0, 0.0)) == (0.0, 0.0)  # beyond d0


def test_seed_laws_are_table5_in_si():
    p = g.potential_field_params(g.FieldVariant.seed)
    assert (p.attraction_gain_m_s, p.seed_side_gain, p.seed_middle_gain) == pytest.approx((0.72, 0.04, 0.032))
    speeds = (p.seed_local_min_speed_m_s, p.speed_max_m_s, p.seed_escape_speed_m_s)
    assert speeds == pytest.approx((0.6, 1.0, 0.55))
    pf = g.PotentialField(p)
    assert pf.repulsion((0, 0), g.ObstaclePoint(0.2, 0.0, math.pi / 6))[0] == pytest.approx(-0.2, rel=1e-5)
    assert pf.repulsion((0, 0), g.ObstaclePoint(0.2, 0.0, 0.0))[0] == pytest.approx(-0.8, rel=1e-5)


def test_field_command_reach_and_escape():
    pf = g.PotentialField()
    cmd = pf.update((0.0, 0.0), 0.0, (3.0, 0.0), [], 0)
    assert cmd.mode == g.FieldMode.attract and cmd.speed_m_s == pytest.approx(0.6)
    assert cmd.distance_to_target_m == pytest.approx(3.0)
    assert "FieldCommand(speed_m_s=" in repr(cmd)
    # An echo ahead cancelling the attraction: escape after the 0.5 s hold.
    echo = [g.ObstaclePoint(0.338, 0.0, 0.0)]
    modes = [pf.update((0.0, 0.0), 0.0, (3.0, 0.0), echo, 20000 * k).mode for k in range(1, 40)]
    assert modes[0] == g.FieldMode.attract and modes[-1] == g.FieldMode.escape
    assert pf.memory_count() == 1 and pf.memory_point(0) == pytest.approx((0.338, 0.0))
    assert pf.memory_point(1) is None
    stop = g.PotentialField().update((0.0, 0.0), 0.4, (0.2, 0.0), [], 0)
    assert stop.mode == g.FieldMode.reached and stop.reached and stop.speed_m_s == 0.0
    assert stop.heading_rad == pytest.approx(0.4)
    assert g.field_mode_name(g.FieldMode.escape) == "escape"


# --- potential field: the wall trap from Python ----------------------------------------------

WALL = ((1.5, -1.0), (1.5, 1.0))
MOUNTS = [(0.11, 0.025, math.pi / 6), (0.11, 0.0, 0.0), (0.11, -0.025, -math.pi / 6)]


def ray_to_wall(ox, oy, a):
    (ax, ay), (bx, by) = WALL
    ux, uy, ex, ey = math.cos(a), math.sin(a), bx - ax, by - ay
    den = ux * ey - uy * ex
    if abs(den) < 1e-12:
        return math.inf
    wx, wy = ax - ox, ay - oy
    t, u = (wx * ey - wy * ex) / den, (wx * uy - wy * ux) / den
    return t if t >= 0 and 0 <= u <= 1 else math.inf


def echoes(x, y, yaw):
    out = []
    for mx, my, myaw in MOUNTS:
        ox, oy = x + mx * math.cos(yaw) - my * math.sin(yaw), y + mx * math.sin(yaw) + my * math.cos(yaw)
        rng = min(ray_to_wall(ox, oy, yaw + myaw + math.radians(k * 5)) for k in range(-3, 4))
        if rng <= 4.0:
            a = yaw + myaw
            out.append(g.ObstaclePoint(ox + rng * math.cos(a), oy + rng * math.sin(a), myaw))
    return out


def wall_clearance(x, y):
    return abs(x - 1.5) if -1.0 <= y <= 1.0 else math.hypot(x - 1.5, abs(y) - 1.0)


@pytest.mark.parametrize("variant", ["default", "seed"])
def test_wall_trap_point_mass(variant):
    pf = g.PotentialField(g.potential_field_params(getattr(g.FieldVariant, variant)))
    x = y = yaw = v = 0.0
    escapes, reached, contact, closest = 0, False, False, math.inf
    for k in range(3000):  # 60 s at 20 ms
        cmd = pf.update((x, y), yaw, (3.0, 0.0), echoes(x, y, yaw), 20000 * k)
        escapes += cmd.escape_started
        if cmd.mode == g.FieldMode.reached:
            reached = True
            break
        err = math.atan2(math.sin(cmd.heading_rad - yaw), math.cos(cmd.heading_rad - yaw))
        yaw += max(-2.5, min(2.5, 3.0 * err)) * 0.02
        v = max(0.0, v + max(-0.04, min(0.04, cmd.speed_m_s - v)))
        nx, ny = x + v * math.cos(yaw) * 0.02, y + v * math.sin(yaw) * 0.02
        if wall_clearance(nx, ny) < 0.08:
            contact, v = True, 0.0  # the wall stops the robot
        else:
            x, y = nx, ny
        closest = min(closest, wall_clearance(x, y))
    if variant == "default":
        assert reached and escapes >= 1 and not contact and closest > 0.12
    else:
        assert not reached and contact  # the baseline: it ends up against the wall


# --- line follower ----------------------------------------------------------------------------


def test_line_tables_and_rows():
    assert len(g.line_table(g.LineVariant.default)) == 21
    assert len(g.line_table(g.LineVariant.seed)) == 13
    d, s = g.LineVariant.default, g.LineVariant.seed
    st = g.LineState
    assert g.line_match(d, st.straight, bits(1, 1, 1), bits(0, 1, 0), 0) == 4
    assert g.line_transition(d, st.straight, bits(1, 1, 1), bits(0, 1, 0), 0, g.LineSide.right) == st.crossing
    assert g.line_transition(d, st.crossing, 0, bits(1, 1, 1), g.LINE_COND_CROSS_FLAG, g.LineSide.left) == (
        st.reverse_left
    )
    assert g.line_transition(d, st.straight, 0, bits(0, 1, 0), 0, g.LineSide.right) == st.end
    assert g.line_match(s, st.straight, bits(1, 0, 1), bits(0, 1, 0), 0) == g.LINE_NO_ROW  # Table 6 gap
    row = g.line_table(d)[12]
    assert row.next == st.reverse_left and row.default_side and row.cond_mask == g.LINE_COND_CROSS_FLAG
    names = {g.line_state_name(getattr(st, n)) for n in ("straight", "slight_left", "pivot_right", "lost")}
    assert names == {"straight", "slight_left", "pivot_right", "lost"}


def test_line_follower_steps_over_an_x_and_stops_at_the_end():
    lf = g.LineFollower()
    seq = [bits(0, 1, 0), bits(1, 1, 1), bits(1, 1, 1), bits(0, 1, 0), bits(0, 1, 0), 0]
    states = []
    for k, b in enumerate(seq):
        inp = g.LineInputs()
        inp.line_bits, inp.odometer_m = b, 0.01 * k
        states.append(lf.step(inp, 20000 * k).state)
    st = g.LineState
    assert states == [st.straight, st.crossing, st.crossing, st.straight, st.straight, st.end]
    assert lf.previous_bits() == bits(0, 1, 0)
    inp = g.LineInputs()
    assert lf.step(inp, 200000).stop


def test_line_follower_lost_without_line():
    lf = g.LineFollower()
    inp = g.LineInputs()
    assert lf.step(inp, 0).state == g.LineState.search_right  # default side right
    cmd = lf.step(inp, 4_200_000)
    assert cmd.state == g.LineState.lost and cmd.stop
    p = g.line_follower_params(g.LineVariant.seed)
    assert p.variant == g.LineVariant.seed and p.default_side == g.LineSide.right
    assert "LineFollowerParams(variant=LineVariant.seed" in repr(p)


def test_junction_flag_is_bound():
    assert g.LINE_COND_JUNCTION == 16
    assert g.LineCommand().junction_flag is False
