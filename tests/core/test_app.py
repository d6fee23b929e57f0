"""megarover._core.app: the bound boards (SensorBoard / MotorBoard tick), their inputs and outputs,
the mode config with its EEPROM image and serial command parser, driven from Python."""

from __future__ import annotations

import itertools
import math

import pytest

from megarover import _core

A = _core.app
L = _core.link
S = _core.sensing


def sensor_frame(seq: int, t_ms: int, ticks: int = 0, yaw_rad: float = 0.0, line_code: int = 0) -> bytes:
    f = L.SensorFrame()
    f.seq = seq % 256
    f.t_ms = t_ms
    f.ticks_left = ticks
    f.ticks_right = ticks
    f.yaw_rad = yaw_rad
    f.compass_yaw_rad = yaw_rad
    f.gyro_valid = True
    f.compass_valid = True
    f.line_code = line_code
    return L.encode_sensor_frame(f)


def frames(*data: bytes) -> A.MotorInputs:
    m = A.MotorInputs()
    for d in data:
        assert m.add_frame(d)
    return m


def drive(board: A.MotorBoard, n: int, t0_us: int = 0, seq0: int = 0) -> int:
    """n valid sensor frames 20 ms apart; returns the time of the last one [us]."""
    t = t0_us
    for i in range(n):
        t += 20000
        board.tick(t, frames(sensor_frame(seq0 + i, 1000 + t // 1000)))
    return t


# ---- BoardConfig -----------------------------------------------------------------------------------


def test_config_defaults_and_repr():
    c = A.BoardConfig()
    assert c.mode == L.Mode.target
    assert c.observer == L.ObserverKind.dead_reckoning
    assert c.guidance == A.Variant.default
    assert c.environment == A.Environment.indoor
    assert c.target_kind == A.TargetKind.relative
    assert (c.target_x_m, c.target_y_m) == (4.0, 0.0)
    assert A.config_valid(c)
    assert "observer=ObserverKind.dead_reckoning" in repr(c)


def test_config_image_round_trip_and_rejects_every_bit_flip():
    c = A.BoardConfig()
    c.mode = L.Mode.line
    c.observer = L.ObserverKind.locator
    c.control = A.Variant.seed
    c.environment = A.Environment.outdoor
    c.target_x_m = -1.5
    img = A.encode_config(c)
    assert len(img) == A.CONFIG_SIZE == 33
    assert img[:3] == b"MR" + bytes([A.CONFIG_VERSION])
    status, back = A.decode_config(img)
    assert status == A.ConfigStatus.ok
    assert repr(back) == repr(c)
    for i in range(len(img) * 8):
        bad = bytearray(img)
        bad[i // 8] ^= 1 << (i % 8)
        status, value = A.decode_config(bytes(bad))
        assert status != A.ConfigStatus.ok and value is None
    assert A.decode_config(b"\xff" * 33)[0] == A.ConfigStatus.bad_magic
    assert A.decode_config(img[:-1])[0] == A.ConfigStatus.bad_length


def test_encode_config_refuses_out_of_range():
    c = A.BoardConfig()
    c.target_x_m = float("nan")
    assert not A.config_valid(c)
    with pytest.raises(ValueError):
        A.encode_config(c)


@pytest.mark.parametrize(
    ("line", "field", "value"),
    [
        ("mode line", "mode", L.Mode.line),
        ("observer ekf", "observer", L.ObserverKind.ekf),
        ("observer kf", "observer", L.ObserverKind.kalman),
        ("guidance seed", "guidance", A.Variant.seed),
        ("env outdoor", "environment", A.Environment.outdoor),
        ("target 2.5 -1.25", "target_y_m", -1.25),
        ("target gps 50.3779123 -4.1268235", "target_lon_e7", -41268235),
        ("origin 51.5 -0.1275", "origin_lat_e7", 515000000),
    ],
)
def test_good_commands(line, field, value):
    c = A.BoardConfig()
    assert A.apply_command(c, line) == A.CommandResult.ok
    assert getattr(c, field) == value


@pytest.mark.parametrize(
    ("line", "result"),
    [
        ("", A.CommandResult.empty),
        ("fly", A.CommandResult.unknown_command),
        ("mode", A.CommandResult.missing_argument),
        ("mode sideways", A.CommandResult.bad_argument),
        ("target 1 2 3", A.CommandResult.too_many_arguments),
        ("target 1e3 0", A.CommandResult.bad_argument),
        ("target 400 0", A.CommandResult.out_of_range),
        ("target gps 95 0", A.CommandResult.out_of_range),
    ],
)
def test_bad_commands_change_nothing(line, result):
    c = A.BoardConfig()
    before = repr(c)
    assert A.apply_command(c, line) == result
    assert repr(c) == before
    assert A.command_result_name(result) == result.name


# ---- SensorBoard -----------------------------------------------------------------------------------


def test_sensor_board_frames_at_50_hz_with_speed_and_ranges():
    board = A.SensorBoard()
    inputs = A.SensorInputs()
    inputs.direction_left = inputs.direction_right = 1
    edge_m = S.distance_per_edge_m(S.EncoderSpeedParams())
    speed = 0.5
    next_edge = 1
    sent = []
    last = None
    for ms in range(1, 1001):
        inputs.clear()
        edges = []
        while next_edge * edge_m / speed <= ms * 1e-3:
            edges.append(round(next_edge * edge_m / speed * 1e6))
            next_edge += 1
        inputs.edges_left_us = edges
        inputs.edges_right_us = edges
        if ms == 900:
            inputs.echo_us = [S.sonar_echo_us(1.5), 0, 0]
            inputs.echo_fresh = [True, False, False]
        out = board.tick(ms * 1000, inputs)
        if out.sensor_frame_fresh:
            sent.append(ms)
            last = out.sensor_frame
    assert len(sent) == 50
    assert all(b - a == 20 for a, b in itertools.pairwise(sent))
    status, f = L.decode_sensor_frame(last)
    assert status == L.DecodeStatus.ok
    assert f.v_left_m_s == pytest.approx(speed, abs=0.01)
    assert f.ticks_right == pytest.approx(f.t_ms * 1e-3 * speed / edge_m, abs=1.5)
    assert f.sonar_left_status == L.SonarStatus.ok
    assert f.sonar_left_m == pytest.approx(1.5, abs=0.002)
    assert board.frames_sent() == 50
    assert board.encoder_left().ticks() > 0


def test_sensor_board_log_row_parses_with_the_log_codec():
    board = A.SensorBoard()
    out = board.tick(0, A.SensorInputs())
    assert out.log_fresh
    assert out.log_line.endswith("\n")
    status, record, _ = _core.log.parse_row(out.log_line)
    assert status == _core.log.ParseStatus.ok
    assert record.t_ms == 0 and record.gps_age_ms == 2**32 - 1
    assert not board.tick(49000, A.SensorInputs()).log_fresh
    assert board.tick(50000, A.SensorInputs()).log_fresh


def test_sensor_board_reads_the_status_frame_back():
    board = A.SensorBoard()
    st = L.StatusFrame()
    st.x_m = 1.25
    st.dir_left = L.MotorDirection.backward
    good = L.encode_status_frame(st)
    out = board.tick(0, A.SensorInputs(), status=good)
    assert out.status_fresh and out.status_result == L.DecodeStatus.ok
    assert out.status.x_m == pytest.approx(1.25, abs=0.01)
    bad = bytearray(good)
    bad[5] ^= 0x01
    out = board.tick(1000, A.SensorInputs(), status=bytes(bad))
    assert not out.status_fresh and out.status_result == L.DecodeStatus.bad_crc
    assert board.status_link().counters().bad_crc == 1


def test_sensor_board_gps_bytes_make_one_gps_frame():
    body = "GPGGA,123519.00,5022.66794,N,00407.60938,W,1,08,0.9,45.0,M,50.0,M,,"
    checksum = 0
    for ch in body:
        checksum ^= ord(ch)
    sentence = f"${body}*{checksum:02X}\r\n".encode()
    board = A.SensorBoard()
    out = board.tick(0, A.SensorInputs(), gps=sentence)
    assert out.gps_frame_fresh
    status, g = L.decode_gps_frame(out.gps_frame)
    assert status == L.DecodeStatus.ok
    assert (g.lat_e7, g.lon_e7, g.satellites) == (503777990, -41268230, 8)


def test_sensor_inputs_limit_edges():
    inputs = A.SensorInputs()
    with pytest.raises(ValueError):
        inputs.edges_left_us = list(range(A.SensorInputs.MAX_EDGES + 1))
    for i in range(A.SensorInputs.MAX_EDGES):
        assert inputs.add_edge_right(i)
    assert not inputs.add_edge_right(99)


def test_sonar_firing_schedule():
    board = A.SensorBoard()
    fired = []
    for ms in range(0, 240):
        out = board.tick(ms * 1000, A.SensorInputs())
        if out.fire_sonar:
            fired.append((ms, out.sonar_to_fire))
    assert fired == [
        (0, S.SonarId.left),
        (40, S.SonarId.middle),
        (80, S.SonarId.right),
        (120, S.SonarId.left),
        (160, S.SonarId.middle),
        (200, S.SonarId.right),
    ]


# ---- MotorBoard ------------------------------------------------------------------------------------


def test_motor_board_drives_forward_then_failsafe_at_100_ms():
    board = A.MotorBoard()
    assert board.tick(0, A.MotorInputs()).failsafe
    t = drive(board, 10)
    out = board.outputs()
    assert not out.failsafe
    assert out.left.direction == L.MotorDirection.forward and out.left.pwm > 0
    assert out.right.direction == L.MotorDirection.forward and out.right.pwm > 0
    assert not board.tick(t + 99000, A.MotorInputs()).failsafe
    late = board.tick(t + 101000, A.MotorInputs())
    assert late.failsafe and late.events.failsafe_entered
    assert late.left.direction == L.MotorDirection.brake and late.left.pwm == 0
    status, st = L.decode_status_frame(late.status_frame)
    assert status == L.DecodeStatus.ok and st.failsafe


def test_motor_board_never_acts_on_a_corrupted_frame():
    board = A.MotorBoard()
    good = sensor_frame(0, 1020)
    for i in range(len(good) * 8):
        bad = bytearray(good)
        bad[i // 8] ^= 1 << (i % 8)
        out = board.tick(20000 + i * 1000, frames(bytes(bad)))
        assert out.failsafe and not out.control_ran
    counters = board.link().counters()
    assert counters.ok == 0 and counters.rejected() == len(good) * 8
    assert not board.started()


def test_motor_board_lcd_and_command():
    board = A.MotorBoard()
    out = board.tick(0, A.MotorInputs())
    assert out.lcd_fresh
    assert out.lcd_line1 == "TGT DR FAILSAFE "
    assert len(out.lcd_line2) == A.LCD_COLUMNS
    assert board.command("observer ekf") == A.CommandResult.ok
    assert board.config().observer == L.ObserverKind.ekf
    assert board.command("observer nope") == A.CommandResult.bad_argument
    st = L.StatusFrame()
    st.mode = L.Mode.line
    line1, line2 = A.format_lcd(st, 0b101)
    assert line1.startswith("LIN DR ") and line2.startswith("IR 101")
    assert A.guidance_state_name(L.Mode.target, 2) == "reached"


def test_motor_board_odometry_and_relative_target():
    board = A.MotorBoard()
    edge_m = S.distance_per_edge_m(S.EncoderSpeedParams())
    yaw = math.pi / 2
    ticks = 0.0
    for i in range(51):
        ticks += 0.5 * 0.02 / edge_m
        board.tick((i + 1) * 20000, frames(sensor_frame(i, 1000 + 20 * i, round(ticks), yaw)))
    pose = board.pose()
    assert pose.x_m == pytest.approx(0.0, abs=0.01)
    assert pose.y_m == pytest.approx(0.5, abs=0.02)  # 50 frame intervals of 1 cm
    tx, ty = board.target_m()
    assert (tx, ty) == (pytest.approx(0.0, abs=1e-4), pytest.approx(4.0, abs=1e-4))
    assert board.control_steps() == 50  # the first frame only starts the run, then resume after two


def test_closed_loop_reaches_a_target_2_m_ahead():
    """SensorBoard -> MotorBoard -> a unicycle, raw readings synthesised from it (2 ms ticks)."""
    cfg = A.BoardConfig()
    assert A.apply_command(cfg, "target 2.0 0.0") == A.CommandResult.ok
    sensor, motor = A.SensorBoard(cfg), A.MotorBoard(cfg)
    edge_m = S.distance_per_edge_m(S.EncoderSpeedParams())
    gyro_lsb = S.gyro_rad_s_per_lsb(S.GyroRange.dps_250)
    x = y = yaw = 0.0
    v = [0.0, 0.0]
    travelled = [0.0, 0.0]
    next_edge = [edge_m, edge_m]
    status = b""
    reached_at = None
    dt = 0.002
    for k in range(int(12.0 / dt)):
        t0 = k * dt
        inputs = A.SensorInputs()
        lists = ([], [])
        for side in (0, 1):
            end = travelled[side] + abs(v[side]) * dt
            while abs(v[side]) > 0 and next_edge[side] <= end:
                lists[side].append(round((t0 + (next_edge[side] - travelled[side]) / abs(v[side])) * 1e6))
                next_edge[side] += edge_m
            travelled[side] = end
        inputs.edges_left_us, inputs.edges_right_us = lists
        w = (v[1] - v[0]) / (1.9 * 0.131)
        inputs.gyro_z_raw = round(w / gyro_lsb) + (k & 1)
        inputs.gyro_fresh = True
        now = round((t0 + dt) * 1e6)
        so = sensor.tick(now, inputs, status=status)
        m = A.MotorInputs()
        if so.sensor_frame_fresh:
            m.add_frame(so.sensor_frame)
        mo = motor.tick(now, m)
        if so.sensor_frame_fresh:
            status = mo.status_frame
        if mo.events.target_reached and reached_at is None:
            reached_at = t0
        # Unicycle: each tread tends to 0.0025 m/s per PWM step above the dead band, lag 0.1 s.
        for side, cmd in enumerate((mo.left, mo.right)):
            sign = {L.MotorDirection.forward: 1.0, L.MotorDirection.backward: -1.0}.get(cmd.direction, 0.0)
            target = sign * max(0.0, (cmd.pwm - 55) * 0.0045 + 0.15) if cmd.pwm >= 55 else 0.0
            v[side] += (target - v[side]) * dt / 0.1
        vm = 0.5 * (v[0] + v[1])
        w = (v[1] - v[0]) / (1.9 * 0.131)
        x += vm * math.cos(yaw) * dt
        y += vm * math.sin(yaw) * dt
        yaw += w * dt
        if reached_at is not None and t0 > reached_at + 1.0:
            break
    assert reached_at is not None and reached_at < 10.0
    assert math.hypot(x - 2.0, y) < 0.45
    assert abs(y) < 0.15


def test_motor_board_module_overrides_and_snapshots():
    cfg = A.BoardConfig()
    cfg.mode = L.Mode.line
    board = A.MotorBoard(cfg)
    params = _core.guidance.LineFollowerParams()
    params.speed_m_s = 0.2
    board.set_line_params(params)
    t = 0
    for i in range(10):
        t += 20000
        board.tick(t, frames(sensor_frame(i, 1000 + t // 1000, line_code=0b010)))
    assert board.line_follower().params().speed_m_s == pytest.approx(0.2)
    assert board.last_control().wheels.speed_m_s == pytest.approx(0.2, abs=1e-4)
    assert A.guidance_state_name(L.Mode.line, board.guidance_state()) == "straight"
    assert board.cascade().params().allocation.alpha == pytest.approx(1.9)


def test_gyro_calibration_state_is_bound_and_starts_running():
    board = A.SensorBoard()
    assert board.gyro_calibration() == A.GyroCalibration.running
    params = A.SensorBoardParams()
    assert params.gyro_calibration.samples > 0
