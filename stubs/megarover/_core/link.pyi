"""
Board-to-board frames: encode/decode, version, sequence, CRC-16, UART framing
"""

import enum


PROTOCOL_VERSION: int = 2

I2C_ADDRESS: int = 8

WIRE_BUFFER_SIZE: int = 32

HEADER_SIZE: int = 3

CRC_SIZE: int = 2

SENSOR_FRAME_SIZE: int = 31

GPS_FRAME_SIZE: int = 22

STATUS_FRAME_SIZE: int = 29

MAX_FRAME_SIZE: int = 31

MAX_FRAME_SIZE_HD5: int = 32

DECODE_STATUS_COUNT: int = 6

UART_MAX_ENCODED_SIZE: int = 34

UART_MAX_PACKET_SIZE: int = 32

class FrameType(enum.Enum):
    sensor = 17

    gps = 18

    status = 33

class SonarStatus(enum.Enum):
    ok = 0

    no_echo = 1

    too_close = 2

    too_far = 3

    timeout = 4

class MotorDirection(enum.Enum):
    release = 0

    forward = 1

    backward = 2

    brake = 3

class Mode(enum.Enum):
    target = 0

    line = 1

class ObserverKind(enum.Enum):
    dead_reckoning = 0

    kalman = 1

    ekf = 2

    locator = 3

class DecodeStatus(enum.Enum):
    ok = 0

    bad_length = 1

    bad_crc = 2

    bad_version = 3

    bad_type = 4

    bad_value = 5

class SensorFrame:
    def __init__(self) -> None: ...

    @property
    def seq(self) -> int: ...

    @seq.setter
    def seq(self, arg: int, /) -> None: ...

    @property
    def t_ms(self) -> int: ...

    @t_ms.setter
    def t_ms(self, arg: int, /) -> None: ...

    @property
    def v_left_m_s(self) -> float: ...

    @v_left_m_s.setter
    def v_left_m_s(self, arg: float, /) -> None: ...

    @property
    def v_right_m_s(self) -> float: ...

    @v_right_m_s.setter
    def v_right_m_s(self, arg: float, /) -> None: ...

    @property
    def ticks_left(self) -> int: ...

    @ticks_left.setter
    def ticks_left(self, arg: int, /) -> None: ...

    @property
    def ticks_right(self) -> int: ...

    @ticks_right.setter
    def ticks_right(self, arg: int, /) -> None: ...

    @property
    def yaw_rate_rad_s(self) -> float: ...

    @yaw_rate_rad_s.setter
    def yaw_rate_rad_s(self, arg: float, /) -> None: ...

    @property
    def yaw_rad(self) -> float: ...

    @yaw_rad.setter
    def yaw_rad(self, arg: float, /) -> None: ...

    @property
    def compass_yaw_rad(self) -> float: ...

    @compass_yaw_rad.setter
    def compass_yaw_rad(self, arg: float, /) -> None: ...

    @property
    def compass_valid(self) -> bool: ...

    @compass_valid.setter
    def compass_valid(self, arg: bool, /) -> None: ...

    @property
    def gyro_valid(self) -> bool: ...

    @gyro_valid.setter
    def gyro_valid(self, arg: bool, /) -> None: ...

    @property
    def sonar_left_m(self) -> float: ...

    @sonar_left_m.setter
    def sonar_left_m(self, arg: float, /) -> None: ...

    @property
    def sonar_middle_m(self) -> float: ...

    @sonar_middle_m.setter
    def sonar_middle_m(self, arg: float, /) -> None: ...

    @property
    def sonar_right_m(self) -> float: ...

    @sonar_right_m.setter
    def sonar_right_m(self, arg: float, /) -> None: ...

    @property
    def sonar_left_status(self) -> SonarStatus: ...

    @sonar_left_status.setter
    def sonar_left_status(self, arg: SonarStatus, /) -> None: ...

    @property
    def sonar_middle_status(self) -> SonarStatus: ...

    @sonar_middle_status.setter
    def sonar_middle_status(self, arg: SonarStatus, /) -> None: ...

    @property
    def sonar_right_status(self) -> SonarStatus: ...

    @sonar_right_status.setter
    def sonar_right_status(self, arg: SonarStatus, /) -> None: ...

    @property
    def line_code(self) -> int: ...

    @line_code.setter
    def line_code(self, arg: int, /) -> None: ...

    def __repr__(self) -> str: ...

class GpsFrame:
    def __init__(self) -> None: ...

    @property
    def seq(self) -> int: ...

    @seq.setter
    def seq(self, arg: int, /) -> None: ...

    @property
    def t_ms(self) -> int: ...

    @t_ms.setter
    def t_ms(self, arg: int, /) -> None: ...

    @property
    def lat_e7(self) -> int: ...

    @lat_e7.setter
    def lat_e7(self, arg: int, /) -> None: ...

    @property
    def lon_e7(self) -> int: ...

    @lon_e7.setter
    def lon_e7(self, arg: int, /) -> None: ...

    @property
    def quality(self) -> int: ...

    @quality.setter
    def quality(self, arg: int, /) -> None: ...

    @property
    def satellites(self) -> int: ...

    @satellites.setter
    def satellites(self, arg: int, /) -> None: ...

    @property
    def hdop(self) -> float: ...

    @hdop.setter
    def hdop(self, arg: float, /) -> None: ...

    @property
    def age_ms(self) -> int: ...

    @age_ms.setter
    def age_ms(self, arg: int, /) -> None: ...

    def __repr__(self) -> str: ...

class StatusFrame:
    def __init__(self) -> None: ...

    @property
    def seq(self) -> int: ...

    @seq.setter
    def seq(self, arg: int, /) -> None: ...

    @property
    def ack_seq(self) -> int: ...

    @ack_seq.setter
    def ack_seq(self, arg: int, /) -> None: ...

    @property
    def t_ms(self) -> int: ...

    @t_ms.setter
    def t_ms(self, arg: int, /) -> None: ...

    @property
    def x_m(self) -> float: ...

    @x_m.setter
    def x_m(self, arg: float, /) -> None: ...

    @property
    def y_m(self) -> float: ...

    @y_m.setter
    def y_m(self, arg: float, /) -> None: ...

    @property
    def yaw_rad(self) -> float: ...

    @yaw_rad.setter
    def yaw_rad(self, arg: float, /) -> None: ...

    @property
    def v_cmd_m_s(self) -> float: ...

    @v_cmd_m_s.setter
    def v_cmd_m_s(self, arg: float, /) -> None: ...

    @property
    def yaw_rate_cmd_rad_s(self) -> float: ...

    @yaw_rate_cmd_rad_s.setter
    def yaw_rate_cmd_rad_s(self, arg: float, /) -> None: ...

    @property
    def pwm_left(self) -> int: ...

    @pwm_left.setter
    def pwm_left(self, arg: int, /) -> None: ...

    @property
    def pwm_right(self) -> int: ...

    @pwm_right.setter
    def pwm_right(self, arg: int, /) -> None: ...

    @property
    def dir_left(self) -> MotorDirection: ...

    @dir_left.setter
    def dir_left(self, arg: MotorDirection, /) -> None: ...

    @property
    def dir_right(self) -> MotorDirection: ...

    @dir_right.setter
    def dir_right(self, arg: MotorDirection, /) -> None: ...

    @property
    def mode(self) -> Mode: ...

    @mode.setter
    def mode(self, arg: Mode, /) -> None: ...

    @property
    def observer(self) -> ObserverKind: ...

    @observer.setter
    def observer(self, arg: ObserverKind, /) -> None: ...

    @property
    def failsafe(self) -> bool: ...

    @failsafe.setter
    def failsafe(self, arg: bool, /) -> None: ...

    @property
    def guidance_state(self) -> int: ...

    @guidance_state.setter
    def guidance_state(self, arg: int, /) -> None: ...

    @property
    def target_x_m(self) -> float: ...

    @target_x_m.setter
    def target_x_m(self, arg: float, /) -> None: ...

    @property
    def target_y_m(self) -> float: ...

    @target_y_m.setter
    def target_y_m(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

def decode_status_name(status: DecodeStatus) -> str:
    """Short name: 'ok', 'bad_crc', ..."""

def frame_size(type: int) -> int:
    """Encoded size of a frame type byte [bytes]; 0 if unknown."""

def encode_sensor_frame(frame: SensorFrame) -> bytes:
    """SensorFrame -> its 31 wire bytes."""

def encode_gps_frame(frame: GpsFrame) -> bytes:
    """GpsFrame -> its 22 wire bytes."""

def encode_status_frame(frame: StatusFrame) -> bytes:
    """StatusFrame -> its 29 wire bytes."""

def decode_sensor_frame(data: bytes) -> tuple[DecodeStatus, SensorFrame | None]:
    """bytes -> (DecodeStatus, SensorFrame or None)."""

def decode_gps_frame(data: bytes) -> tuple[DecodeStatus, GpsFrame | None]:
    """bytes -> (DecodeStatus, GpsFrame or None)."""

def decode_status_frame(data: bytes) -> tuple[DecodeStatus, StatusFrame | None]:
    """bytes -> (DecodeStatus, StatusFrame or None)."""

def check_frame(data: bytes) -> tuple[DecodeStatus, FrameType | None, int | None]:
    """
    Validate a received frame: (DecodeStatus, FrameType or None, seq or None).
    """

def encode_angle(yaw_rad: float) -> int:
    """Yaw [rad] -> int16 binary angle (pi/32768 rad)."""

def decode_angle(raw: int) -> float:
    """int16 binary angle -> yaw in (-pi, pi] [rad]."""

def tick_delta(now: int, before: int) -> int:
    """Signed edges between two 16-bit ticks_* samples, across the wrap."""

def crc16(data: bytes) -> int:
    """
    Frame CRC-16 (poly 0xC107, init 0xFFFF, no reflection, xorout 0) of the bytes; sent high byte first.
    """

class LinkCounters:
    def __init__(self) -> None: ...

    @property
    def ok(self) -> int: ...

    @property
    def lost(self) -> int: ...

    @property
    def duplicates(self) -> int: ...

    @property
    def bad_length(self) -> int: ...

    @property
    def bad_crc(self) -> int: ...

    @property
    def bad_version(self) -> int: ...

    @property
    def bad_type(self) -> int: ...

    @property
    def bad_value(self) -> int: ...

    def __repr__(self) -> str: ...

    def rejected(self) -> int: ...

class LinkMonitor:
    """
    Receiver-side counts: accepted, lost (sequence gaps), rejects by reason.
    """

    def __init__(self) -> None: ...

    def record(self, status: DecodeStatus, seq: int) -> int: ...

    def counters(self) -> LinkCounters: ...

    def has_seq(self) -> bool: ...

    def last_seq(self) -> int: ...

    def count(self, status: DecodeStatus) -> int: ...

    def reset(self) -> None: ...

def cobs_encode(data: bytes) -> bytes:
    """COBS encoding of the bytes (no delimiters)."""

def uart_encode_frame(frame: bytes) -> bytes:
    """0x00 + COBS(frame) + 0x00, as sent on the UART link."""

class UartDeframerCounters:
    def __init__(self) -> None: ...

    @property
    def packets(self) -> int: ...

    @property
    def overflows(self) -> int: ...

    @property
    def malformed(self) -> int: ...

    def __repr__(self) -> str: ...

class UartDeframer:
    """Streaming COBS decoder: push received bytes one at a time."""

    def __init__(self) -> None: ...

    def push(self, byte: int) -> bool:
        """Feed one byte; True when it completed a packet."""

    def packet(self) -> bytes:
        """The last completed packet (valid until the next push)."""

    def packet_size(self) -> int: ...

    def counters(self) -> UartDeframerCounters: ...

    def reset(self) -> None: ...
