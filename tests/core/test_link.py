"""megarover._core.link: the bound board-to-board codec (frames, CRC-16, sequence monitor, UART
COBS framing). Python tools use exactly this codec; these tests drive it from Python."""

from __future__ import annotations

import math
import random

import pytest

from megarover import _core

L = _core.link

# The C++ golden frame of firmware/tests/link/test_frame_codec.cpp (SensorFrameGoldenBytes).
GOLDEN_SENSOR = bytes.fromhex("02114204030201d2040cfe2c01feff6400004000c0fa00a00f00001835" "9ec6")


def sample_sensor() -> L.SensorFrame:
    f = L.SensorFrame()
    f.seq = 0x42
    f.t_ms = 0x01020304
    f.v_left_m_s = 1.234
    f.v_right_m_s = -0.5
    f.ticks_left = 300
    f.ticks_right = -2
    f.yaw_rate_rad_s = 0.1
    f.yaw_rad = math.pi / 2
    f.compass_yaw_rad = -math.pi / 2
    f.compass_valid = True
    f.gyro_valid = True
    f.sonar_left_m = 0.25
    f.sonar_middle_m = 4.0
    f.sonar_right_m = 0.0
    f.sonar_left_status = L.SonarStatus.ok
    f.sonar_middle_status = L.SonarStatus.too_far
    f.sonar_right_status = L.SonarStatus.timeout
    f.line_code = 2
    return f


def sample_gps() -> L.GpsFrame:
    g = L.GpsFrame()
    g.seq = 7
    g.t_ms = 123456
    g.lat_e7 = 503777990
    g.lon_e7 = -41268230
    g.quality = 1
    g.satellites = 9
    g.hdop = 0.9
    g.age_ms = 120
    return g


def sample_status() -> L.StatusFrame:
    s = L.StatusFrame()
    s.seq = 200
    s.ack_seq = 0x41
    s.t_ms = 99999
    s.x_m, s.y_m, s.yaw_rad = 1.23, -4.56, 0.75
    s.v_cmd_m_s, s.yaw_rate_cmd_rad_s = 0.3, -0.2
    s.pwm_left, s.pwm_right = 120, 255
    s.dir_left, s.dir_right = L.MotorDirection.forward, L.MotorDirection.backward
    s.mode = L.Mode.line
    s.observer = L.ObserverKind.ekf
    s.failsafe = True
    s.guidance_state = 5
    s.target_x_m, s.target_y_m = 4.0, -1.5
    return s


ENCODERS = {
    "sensor": (L.encode_sensor_frame, L.decode_sensor_frame, sample_sensor),
    "gps": (L.encode_gps_frame, L.decode_gps_frame, sample_gps),
    "status": (L.encode_status_frame, L.decode_status_frame, sample_status),
}


def resign(frame: bytes) -> bytes:
    """Replace the trailing CRC (2 bytes, high first) so an altered frame reaches the later checks."""
    return frame[:-2] + L.crc16(frame[:-2]).to_bytes(2, "big")


def reference_crc16(data: bytes) -> int:
    """Bitwise MSB-first CRC, the definition the table-driven C++ must match."""
    reg = 0xFFFF
    for byte in data:
        reg ^= byte << 8
        for _ in range(8):
            reg = ((reg << 1) ^ 0xC107) & 0xFFFF if reg & 0x8000 else (reg << 1) & 0xFFFF
    return reg


def test_constants_fit_one_wire_transfer():
    assert L.PROTOCOL_VERSION == 2
    assert L.I2C_ADDRESS == 0x08
    assert (L.HEADER_SIZE, L.CRC_SIZE) == (3, 2)
    assert (L.SENSOR_FRAME_SIZE, L.GPS_FRAME_SIZE, L.STATUS_FRAME_SIZE) == (31, 22, 29)
    assert L.MAX_FRAME_SIZE <= L.MAX_FRAME_SIZE_HD5 <= L.WIRE_BUFFER_SIZE == 32
    assert L.frame_size(L.FrameType.sensor.value) == 31
    assert L.frame_size(0x13) == 0
    assert L.UART_MAX_ENCODED_SIZE == 1 + 32 + 1


def test_crc16_check_value_and_reference():
    assert L.crc16(b"123456789") == 0x8CB7
    assert L.crc16(b"") == 0xFFFF
    rng = random.Random(5)
    for n in range(40):
        data = bytes(rng.randrange(256) for _ in range(n))
        assert L.crc16(data) == reference_crc16(data)
    # The frame's last two bytes are the CRC of the rest, high byte first.
    frame = L.encode_status_frame(sample_status())
    assert frame[-2:] == reference_crc16(frame[:-2]).to_bytes(2, "big")


def test_sensor_frame_golden_bytes_match_the_cpp_test():
    assert L.encode_sensor_frame(sample_sensor()) == GOLDEN_SENSOR


def test_sensor_round_trip_within_resolution():
    status, f = L.decode_sensor_frame(L.encode_sensor_frame(sample_sensor()))
    assert status == L.DecodeStatus.ok
    assert f.seq == 0x42 and f.t_ms == 0x01020304
    assert f.v_left_m_s == pytest.approx(1.234, abs=5e-4)
    assert f.v_right_m_s == pytest.approx(-0.5, abs=5e-4)
    assert (f.ticks_left, f.ticks_right) == (300, -2)
    assert f.yaw_rad == pytest.approx(math.pi / 2, abs=1e-4)
    assert f.compass_yaw_rad == pytest.approx(-math.pi / 2, abs=1e-4)
    assert f.sonar_middle_m == pytest.approx(4.0)
    assert f.sonar_middle_status == L.SonarStatus.too_far
    assert f.sonar_right_status == L.SonarStatus.timeout
    assert f.line_code == 2 and f.compass_valid and f.gyro_valid
    assert "SensorFrame(seq=66" in repr(f) and "SonarStatus.too_far" in repr(f)


def test_extreme_values_saturate():
    f = L.SensorFrame()
    f.seq = 255
    f.t_ms = 2**32 - 1
    f.v_left_m_s, f.v_right_m_s = 1e3, -1e3
    f.ticks_left, f.ticks_right = -32768, 32767
    f.yaw_rad = -math.pi
    f.sonar_left_m = 1e6
    f.sonar_middle_m = -3.0
    f.yaw_rate_rad_s = math.nan
    status, d = L.decode_sensor_frame(L.encode_sensor_frame(f))
    assert status == L.DecodeStatus.ok
    assert d.seq == 255 and d.t_ms == 2**32 - 1
    assert d.v_left_m_s == pytest.approx(32.767) and d.v_right_m_s == pytest.approx(-32.768)
    assert (d.ticks_left, d.ticks_right) == (-32768, 32767)
    assert d.yaw_rad == pytest.approx(math.pi)  # (-pi, pi]
    assert d.sonar_left_m == pytest.approx(65.535) and d.sonar_middle_m == 0.0
    assert d.yaw_rate_rad_s == 0.0


def test_gps_and_status_round_trip():
    status, g = L.decode_gps_frame(L.encode_gps_frame(sample_gps()))
    assert status == L.DecodeStatus.ok
    assert (g.lat_e7, g.lon_e7, g.quality, g.satellites, g.age_ms) == (503777990, -41268230, 1, 9, 120)
    assert g.hdop == pytest.approx(0.9)
    unknown = sample_gps()
    unknown.hdop = math.nan
    assert math.isnan(L.decode_gps_frame(L.encode_gps_frame(unknown))[1].hdop)

    status, s = L.decode_status_frame(L.encode_status_frame(sample_status()))
    assert status == L.DecodeStatus.ok
    assert (s.seq, s.ack_seq, s.t_ms) == (200, 0x41, 99999)
    assert s.x_m == pytest.approx(1.23, abs=0.005) and s.y_m == pytest.approx(-4.56, abs=0.005)
    assert (s.dir_left, s.dir_right) == (L.MotorDirection.forward, L.MotorDirection.backward)
    assert (s.mode, s.observer, s.failsafe, s.guidance_state) == (L.Mode.line, L.ObserverKind.ekf, True, 5)
    assert s.target_x_m == pytest.approx(4.0) and s.target_y_m == pytest.approx(-1.5)


@pytest.mark.parametrize("kind", sorted(ENCODERS))
def test_every_single_bit_flip_is_rejected(kind):
    encode, decode, sample = ENCODERS[kind]
    good = encode(sample())
    assert decode(good)[0] == L.DecodeStatus.ok
    for bit in range(len(good) * 8):
        bad = bytearray(good)
        bad[bit // 8] ^= 1 << (bit % 8)
        status, frame = decode(bytes(bad))
        assert status == L.DecodeStatus.bad_crc, f"bit {bit}"
        assert frame is None


@pytest.mark.parametrize("kind", sorted(ENCODERS))
def test_every_double_bit_flip_is_rejected(kind):
    encode, _decode, sample = ENCODERS[kind]
    good = encode(sample())
    nbits = len(good) * 8
    for i in range(nbits):
        for j in range(i + 1, nbits):
            bad = bytearray(good)
            bad[i // 8] ^= 1 << (i % 8)
            bad[j // 8] ^= 1 << (j % 8)
            assert L.check_frame(bytes(bad))[0] != L.DecodeStatus.ok, f"bits {i}, {j}"


def test_random_multi_byte_corruption_is_rejected():
    # The simulator's fault model (5 % of the bytes XORed with random non-zero masks); the C++ test
    # runs 10^6 of these with a bound, this checks the bound binding sees the same decoder.
    rng = random.Random(11)
    kinds = [ENCODERS[k] for k in sorted(ENCODERS)]
    accepted = 0
    for trial in range(20000):
        encode, decode, sample = kinds[trial % 3]
        good = encode(sample())
        bad = bytearray(good)
        while bad == good:
            for k in range(len(bad)):
                if rng.random() < 0.05:
                    bad[k] ^= rng.randrange(1, 256)
        accepted += decode(bytes(bad))[0] == L.DecodeStatus.ok
    assert accepted == 0  # ~0.13 expected for the CRC-16, ~40 for the CRC-8 it replaced


@pytest.mark.parametrize("kind", sorted(ENCODERS))
def test_wrong_version_type_and_length(kind):
    encode, decode, sample = ENCODERS[kind]
    good = encode(sample())
    assert decode(resign(bytes([1]) + good[1:]))[0] == L.DecodeStatus.bad_version  # the CRC-8 layout
    assert decode(resign(bytes([3]) + good[1:]))[0] == L.DecodeStatus.bad_version
    assert decode(resign(good[:1] + bytes([0x13]) + good[2:]))[0] == L.DecodeStatus.bad_type
    assert decode(resign(good + b"\x00"))[0] == L.DecodeStatus.bad_length
    assert decode(resign(good[:-1]))[0] == L.DecodeStatus.bad_length
    assert decode(b"")[0] == L.DecodeStatus.bad_length
    assert decode(good[:4])[0] == L.DecodeStatus.bad_length
    others = [k for k in ENCODERS if k != kind]
    for other in others:
        assert ENCODERS[other][1](good)[0] == L.DecodeStatus.bad_type


def test_check_frame_dispatches():
    for kind, expected in (
        ("sensor", L.FrameType.sensor),
        ("gps", L.FrameType.gps),
        ("status", L.FrameType.status),
    ):
        encode, _, sample = ENCODERS[kind]
        frame = encode(sample())
        assert L.check_frame(frame) == (L.DecodeStatus.ok, expected, frame[2])
    assert L.check_frame(b"\xff" * 31) == (L.DecodeStatus.bad_crc, None, None)
    assert L.check_frame(b"\x00" * 31) == (L.DecodeStatus.bad_crc, None, None)


def test_reserved_bits_are_rejected():
    good = L.encode_status_frame(sample_status())
    bad = bytearray(good)
    bad[21] |= 0x80
    assert L.decode_status_frame(resign(bytes(bad)))[0] == L.DecodeStatus.bad_value


def test_encode_refuses_undefined_line_code():
    f = sample_sensor()
    f.line_code = 8
    with pytest.raises(ValueError):
        L.encode_sensor_frame(f)


def test_angle_and_tick_helpers():
    assert L.encode_angle(math.pi) == -32768
    assert L.decode_angle(-32768) == pytest.approx(math.pi)
    assert L.encode_angle(3 * math.pi / 2) == -16384
    assert L.tick_delta(-32768, 32767) == 1
    assert L.tick_delta(32767, -32768) == -1
    assert L.decode_status_name(L.DecodeStatus.bad_crc) == "bad_crc"


def test_monitor_sequence_wrap_and_gaps():
    m = L.LinkMonitor()
    assert m.record(L.DecodeStatus.ok, 254) == 0
    assert m.record(L.DecodeStatus.ok, 255) == 0
    assert m.record(L.DecodeStatus.ok, 0) == 0  # 255 -> 0 is one step
    assert m.record(L.DecodeStatus.ok, 4) == 3
    assert m.record(L.DecodeStatus.bad_crc, 5) == 0
    assert m.record(L.DecodeStatus.bad_version, 0) == 0
    assert m.record(L.DecodeStatus.ok, 4) == 0  # duplicate
    c = m.counters()
    assert (c.ok, c.lost, c.duplicates, c.bad_crc, c.bad_version) == (5, 3, 1, 1, 1)
    assert c.rejected() == 2
    assert m.count(L.DecodeStatus.bad_crc) == 1
    assert m.last_seq() == 4 and m.has_seq()
    m.reset()
    assert not m.has_seq() and m.counters().ok == 0


def test_monitor_counts_loss_over_a_lossy_channel():
    rng = random.Random(3)
    m = L.LinkMonitor()
    delivered = dropped = 0
    for i in range(2000):
        frame = sample_sensor()
        frame.seq = i % 256
        if 0 < i < 1999 and rng.random() < 0.1:  # first and last always arrive: loss is bracketed
            dropped += 1
            continue
        status, _ = L.decode_sensor_frame(L.encode_sensor_frame(frame))
        m.record(status, frame.seq)
        delivered += 1
    assert m.counters().ok == delivered
    assert m.counters().lost == dropped


def test_cobs_known_vectors():
    assert L.cobs_encode(b"\x00") == b"\x01\x01"
    assert L.cobs_encode(b"\x11\x22\x00\x33") == b"\x03\x11\x22\x02\x33"
    assert L.cobs_encode(b"") == b"\x01"


def feed(d: L.UartDeframer, data: bytes) -> list[bytes]:
    out = []
    for byte in data:
        if d.push(byte):
            out.append(d.packet())
    return out


def test_uart_framer_resynchronises_after_garbage():
    rng = random.Random(9)
    frames = []
    for seq in range(5):
        f = sample_sensor()
        f.seq = seq
        frames.append(L.encode_sensor_frame(f))
    for trial in range(30):
        garbage = bytes(rng.randrange(256) for _ in range(rng.randrange(120)))
        partial = L.uart_encode_frame(frames[0])[: rng.randrange(20)]
        stream = garbage + partial + b"".join(L.uart_encode_frame(f) for f in frames[1:])
        d = L.UartDeframer()
        good = [p for p in feed(d, stream) if L.decode_sensor_frame(p)[0] == L.DecodeStatus.ok]
        assert good[-4:] == frames[1:], f"trial {trial}"


def test_uart_framer_counts_overflow_and_malformed():
    d = L.UartDeframer()
    assert feed(d, b"\x55" * 300 + L.uart_encode_frame(L.encode_gps_frame(sample_gps()))) == [
        L.encode_gps_frame(sample_gps())
    ]
    assert d.counters().overflows == 1
    assert feed(d, b"\x00\x05\x11\x22\x00") == []
    assert d.counters().malformed == 1
    assert "UartDeframerCounters(packets=1" in repr(d.counters())
