"""The two boards' tick(now_us, inputs) -> outputs and their mode config"""

from collections.abc import Sequence
import enum
from typing import Final

import megarover._core.control
import megarover._core.estimation
import megarover._core.guidance
import megarover._core.link
import megarover._core.sensing


class Variant(enum.Enum):
    seed = 0

    default = 1

class GyroCalibration(enum.Enum):
    running = 0

    done = 1

    abandoned = 2

    off = 3

class TargetKind(enum.Enum):
    relative = 0

    gps = 1

class Environment(enum.Enum):
    indoor = 0

    outdoor = 1

class ConfigStatus(enum.Enum):
    ok = 0

    bad_length = 1

    bad_magic = 2

    bad_crc = 3

    bad_version = 4

    bad_value = 5

class CommandResult(enum.Enum):
    ok = 0

    empty = 1

    unknown_command = 2

    bad_argument = 3

    missing_argument = 4

    too_many_arguments = 5

    out_of_range = 6

CONFIG_VERSION: int = 1

CONFIG_SIZE: int = 33

MAX_TARGET_M: float = 327.0

class BoardConfig:
    def __init__(self) -> None: ...

    @property
    def mode(self) -> megarover._core.link.Mode: ...

    @mode.setter
    def mode(self, arg: megarover._core.link.Mode, /) -> None: ...

    @property
    def observer(self) -> megarover._core.link.ObserverKind: ...

    @observer.setter
    def observer(self, arg: megarover._core.link.ObserverKind, /) -> None: ...

    @property
    def guidance(self) -> Variant: ...

    @guidance.setter
    def guidance(self, arg: Variant, /) -> None: ...

    @property
    def speed(self) -> Variant: ...

    @speed.setter
    def speed(self, arg: Variant, /) -> None: ...

    @property
    def heading(self) -> Variant: ...

    @heading.setter
    def heading(self, arg: Variant, /) -> None: ...

    @property
    def estimator(self) -> Variant: ...

    @estimator.setter
    def estimator(self, arg: Variant, /) -> None: ...

    @property
    def control(self) -> Variant: ...

    @control.setter
    def control(self, arg: Variant, /) -> None: ...

    @property
    def environment(self) -> Environment: ...

    @environment.setter
    def environment(self, arg: Environment, /) -> None: ...

    @property
    def target_kind(self) -> TargetKind: ...

    @target_kind.setter
    def target_kind(self, arg: TargetKind, /) -> None: ...

    @property
    def target_x_m(self) -> float: ...

    @target_x_m.setter
    def target_x_m(self, arg: float, /) -> None: ...

    @property
    def target_y_m(self) -> float: ...

    @target_y_m.setter
    def target_y_m(self, arg: float, /) -> None: ...

    @property
    def target_lat_e7(self) -> int: ...

    @target_lat_e7.setter
    def target_lat_e7(self, arg: int, /) -> None: ...

    @property
    def target_lon_e7(self) -> int: ...

    @target_lon_e7.setter
    def target_lon_e7(self, arg: int, /) -> None: ...

    @property
    def origin_lat_e7(self) -> int: ...

    @origin_lat_e7.setter
    def origin_lat_e7(self, arg: int, /) -> None: ...

    @property
    def origin_lon_e7(self) -> int: ...

    @origin_lon_e7.setter
    def origin_lon_e7(self, arg: int, /) -> None: ...

    def __repr__(self) -> str: ...

def config_valid(config: BoardConfig) -> bool:
    """True when every field of the config is in range."""

def config_status_name(status: ConfigStatus) -> str: ...

def encode_config(config: BoardConfig) -> bytes:
    """
    BoardConfig -> its 33-byte EEPROM image (magic, version, fields, CRC-8).
    """

def decode_config(data: bytes) -> tuple[ConfigStatus, BoardConfig | None]:
    """EEPROM image -> (ConfigStatus, BoardConfig or None)."""

def command_result_name(result: CommandResult) -> str: ...

def apply_command(config: BoardConfig, line: str) -> CommandResult:
    """
    Parse one serial command line and apply it to config in place (changed only on CommandResult.ok).
    """

def mode_name(mode: megarover._core.link.Mode) -> str: ...

def observer_name(observer: megarover._core.link.ObserverKind) -> str: ...

def variant_name(variant: Variant) -> str: ...

def environment_name(environment: Environment) -> str: ...

SENSOR_BOARD_RAM_BUDGET: int = 1536

class SensorBoardParams:
    def __init__(self) -> None: ...

    @property
    def encoder(self) -> megarover._core.sensing.EncoderSpeedParams: ...

    @encoder.setter
    def encoder(self, arg: megarover._core.sensing.EncoderSpeedParams, /) -> None: ...

    @property
    def gyro(self) -> megarover._core.sensing.GyroParams: ...

    @gyro.setter
    def gyro(self, arg: megarover._core.sensing.GyroParams, /) -> None: ...

    @property
    def compass(self) -> megarover._core.sensing.CompassParams: ...

    @compass.setter
    def compass(self, arg: megarover._core.sensing.CompassParams, /) -> None: ...

    @property
    def sonar(self) -> megarover._core.sensing.SonarParams: ...

    @sonar.setter
    def sonar(self, arg: megarover._core.sensing.SonarParams, /) -> None: ...

    @property
    def line(self) -> megarover._core.sensing.LineSensorsParams: ...

    @line.setter
    def line(self, arg: megarover._core.sensing.LineSensorsParams, /) -> None: ...

    @property
    def nmea(self) -> megarover._core.sensing.NmeaParserParams: ...

    @nmea.setter
    def nmea(self, arg: megarover._core.sensing.NmeaParserParams, /) -> None: ...

    @property
    def frame_period_us(self) -> int: ...

    @frame_period_us.setter
    def frame_period_us(self, arg: int, /) -> None: ...

    @property
    def log_period_us(self) -> int: ...

    @log_period_us.setter
    def log_period_us(self, arg: int, /) -> None: ...

    @property
    def sonar_period_us(self) -> int: ...

    @sonar_period_us.setter
    def sonar_period_us(self, arg: int, /) -> None: ...

    @property
    def sonar_stale_us(self) -> int: ...

    @sonar_stale_us.setter
    def sonar_stale_us(self, arg: int, /) -> None: ...

    @property
    def gyro_timeout_us(self) -> int: ...

    @gyro_timeout_us.setter
    def gyro_timeout_us(self, arg: int, /) -> None: ...

    @property
    def compass_timeout_us(self) -> int: ...

    @compass_timeout_us.setter
    def compass_timeout_us(self, arg: int, /) -> None: ...

    @property
    def alpha(self) -> float: ...

    @alpha.setter
    def alpha(self, arg: float, /) -> None: ...

    @property
    def track_m(self) -> float: ...

    @track_m.setter
    def track_m(self, arg: float, /) -> None: ...

    @property
    def gyro_calibration(self) -> megarover._core.sensing.GyroBiasCalibratorParams: ...

    @gyro_calibration.setter
    def gyro_calibration(self, arg: megarover._core.sensing.GyroBiasCalibratorParams, /) -> None: ...

    def __repr__(self) -> str: ...

class SensorInputs:
    """Raw readings since the previous SensorBoard.tick()."""

    def __init__(self) -> None: ...

    MAX_EDGES: Final[int] = ...
    """(arg: object, /) -> int"""

    @property
    def edges_left_us(self) -> list[int]:
        """
        New left encoder edge timestamps, oldest first [us] (at most MAX_EDGES).
        """

    @edges_left_us.setter
    def edges_left_us(self, arg: Sequence[int], /) -> None: ...

    @property
    def edges_right_us(self) -> list[int]:
        """
        New right encoder edge timestamps, oldest first [us] (at most MAX_EDGES).
        """

    @edges_right_us.setter
    def edges_right_us(self, arg: Sequence[int], /) -> None: ...

    def add_edge_left(self, t_us: int) -> bool: ...

    def add_edge_right(self, t_us: int) -> bool: ...

    @property
    def direction_left(self) -> int: ...

    @direction_left.setter
    def direction_left(self, arg: int, /) -> None: ...

    @property
    def direction_right(self) -> int: ...

    @direction_right.setter
    def direction_right(self, arg: int, /) -> None: ...

    @property
    def gyro_z_raw(self) -> int: ...

    @gyro_z_raw.setter
    def gyro_z_raw(self, arg: int, /) -> None: ...

    @property
    def gyro_fresh(self) -> bool: ...

    @gyro_fresh.setter
    def gyro_fresh(self, arg: bool, /) -> None: ...

    @property
    def mag_x_raw(self) -> int: ...

    @mag_x_raw.setter
    def mag_x_raw(self, arg: int, /) -> None: ...

    @property
    def mag_y_raw(self) -> int: ...

    @mag_y_raw.setter
    def mag_y_raw(self, arg: int, /) -> None: ...

    @property
    def mag_z_raw(self) -> int: ...

    @mag_z_raw.setter
    def mag_z_raw(self, arg: int, /) -> None: ...

    @property
    def compass_fresh(self) -> bool: ...

    @compass_fresh.setter
    def compass_fresh(self, arg: bool, /) -> None: ...

    @property
    def echo_us(self) -> list[int]:
        """Echo pulse width per sonar (left, middle, right) [us]."""

    @echo_us.setter
    def echo_us(self, arg: Sequence[int], /) -> None: ...

    @property
    def echo_fresh(self) -> list[bool]:
        """
        Which sonars completed a measurement since the last tick (left, middle, right).
        """

    @echo_fresh.setter
    def echo_fresh(self, arg: Sequence[bool], /) -> None: ...

    @property
    def ir_left_high(self) -> bool: ...

    @ir_left_high.setter
    def ir_left_high(self, arg: bool, /) -> None: ...

    @property
    def ir_middle_high(self) -> bool: ...

    @ir_middle_high.setter
    def ir_middle_high(self, arg: bool, /) -> None: ...

    @property
    def ir_right_high(self) -> bool: ...

    @ir_right_high.setter
    def ir_right_high(self, arg: bool, /) -> None: ...

    def clear(self) -> None:
        """Back to 'nothing new' (keeps IR levels and direction overrides)."""

class SensorOutputs:
    """What the sensor board's HAL does after a tick."""

    def __init__(self) -> None: ...

    @property
    def sensor_frame(self) -> bytes: ...

    @property
    def sensor_frame_fresh(self) -> bool: ...

    @property
    def gps_frame(self) -> bytes: ...

    @property
    def gps_frame_fresh(self) -> bool: ...

    @property
    def log_line(self) -> str: ...

    @property
    def log_fresh(self) -> bool: ...

    @property
    def fire_sonar(self) -> bool: ...

    @property
    def sonar_to_fire(self) -> megarover._core.sensing.SonarId: ...

    @property
    def status(self) -> megarover._core.link.StatusFrame: ...

    @property
    def status_fresh(self) -> bool: ...

    @property
    def status_result(self) -> megarover._core.link.DecodeStatus: ...

class SensorBoard:
    """Sensor board logic: tick(now_us, inputs) -> SensorOutputs."""

    def __init__(self, config: BoardConfig = ..., params: SensorBoardParams = ...) -> None: ...

    def tick(self, now_us: int, inputs: SensorInputs, gps: bytes = ..., status: bytes = ...) -> SensorOutputs:
        """
        One step at now_us [us] with the raw readings, the GPS UART bytes and the status frame read back.
        """

    def configure(self, config: BoardConfig) -> None: ...

    def config(self) -> BoardConfig: ...

    def params(self) -> SensorBoardParams: ...

    def outputs(self) -> SensorOutputs: ...

    def clock_ms(self) -> int: ...

    def encoder_left(self) -> megarover._core.sensing.EncoderSpeed: ...

    def encoder_right(self) -> megarover._core.sensing.EncoderSpeed: ...

    def gyro(self) -> megarover._core.sensing.Gyro: ...

    def compass(self) -> megarover._core.sensing.Compass: ...

    def heading(self) -> megarover._core.estimation.HeadingFusion: ...

    def gyro_calibration(self) -> GyroCalibration: ...

    def line(self) -> megarover._core.sensing.LineSensors: ...

    def gps(self) -> megarover._core.sensing.NmeaParser: ...

    def sonar(self, id: megarover._core.sensing.SonarId) -> megarover._core.sensing.SonarReading: ...

    def status_link(self) -> megarover._core.link.LinkMonitor: ...

    def frames_sent(self) -> int: ...

    def log_rows(self) -> int: ...

MOTOR_BOARD_RAM_BUDGET: int = 2176

LCD_COLUMNS: int = 16

class MotorBoardParams:
    def __init__(self) -> None: ...

    @property
    def failsafe_timeout_us(self) -> int: ...

    @failsafe_timeout_us.setter
    def failsafe_timeout_us(self, arg: int, /) -> None: ...

    @property
    def resume_frames(self) -> int: ...

    @resume_frames.setter
    def resume_frames(self, arg: int, /) -> None: ...

    @property
    def nominal_period_us(self) -> int: ...

    @nominal_period_us.setter
    def nominal_period_us(self, arg: int, /) -> None: ...

    @property
    def max_frame_gap_ms(self) -> int: ...

    @max_frame_gap_ms.setter
    def max_frame_gap_ms(self, arg: int, /) -> None: ...

    @property
    def max_odometry_speed_m_s(self) -> float: ...

    @max_odometry_speed_m_s.setter
    def max_odometry_speed_m_s(self, arg: float, /) -> None: ...

    @property
    def odometry_every_frames(self) -> int: ...

    @odometry_every_frames.setter
    def odometry_every_frames(self, arg: int, /) -> None: ...

    @property
    def encoder(self) -> megarover._core.sensing.EncoderSpeedParams: ...

    @encoder.setter
    def encoder(self, arg: megarover._core.sensing.EncoderSpeedParams, /) -> None: ...

    @property
    def sonars(self) -> megarover._core.sensing.SonarGeometry: ...

    @sonars.setter
    def sonars(self, arg: megarover._core.sensing.SonarGeometry, /) -> None: ...

    @property
    def gps_uere_m(self) -> float: ...

    @gps_uere_m.setter
    def gps_uere_m(self, arg: float, /) -> None: ...

    @property
    def min_gps_quality(self) -> int: ...

    @min_gps_quality.setter
    def min_gps_quality(self, arg: int, /) -> None: ...

    @property
    def max_gps_age_ms(self) -> int: ...

    @max_gps_age_ms.setter
    def max_gps_age_ms(self, arg: int, /) -> None: ...

    @property
    def lcd_period_us(self) -> int: ...

    @lcd_period_us.setter
    def lcd_period_us(self, arg: int, /) -> None: ...

    def __repr__(self) -> str: ...

class MotorInputs:
    """Frames received since the previous MotorBoard.tick()."""

    def __init__(self) -> None: ...

    MAX_FRAMES: Final[int] = ...
    """(arg: object, /) -> int"""

    def add_frame(self, data: bytes) -> bool:
        """Append one received frame; False when MAX_FRAMES are queued."""

    @property
    def frames(self) -> list[bytes]: ...

    @property
    def frame_count(self) -> int: ...

    def clear(self) -> None: ...

class MotorSide:
    def __init__(self) -> None: ...

    @property
    def pwm(self) -> int: ...

    @pwm.setter
    def pwm(self, arg: int, /) -> None: ...

    @property
    def direction(self) -> megarover._core.link.MotorDirection: ...

    @direction.setter
    def direction(self, arg: megarover._core.link.MotorDirection, /) -> None: ...

    def __repr__(self) -> str: ...

class MotorEvents:
    def __init__(self) -> None: ...

    @property
    def failsafe_entered(self) -> bool: ...

    @failsafe_entered.setter
    def failsafe_entered(self, arg: bool, /) -> None: ...

    @property
    def failsafe_left(self) -> bool: ...

    @failsafe_left.setter
    def failsafe_left(self, arg: bool, /) -> None: ...

    @property
    def escape_started(self) -> bool: ...

    @escape_started.setter
    def escape_started(self, arg: bool, /) -> None: ...

    @property
    def line_lost(self) -> bool: ...

    @line_lost.setter
    def line_lost(self, arg: bool, /) -> None: ...

    @property
    def target_reached(self) -> bool: ...

    @target_reached.setter
    def target_reached(self, arg: bool, /) -> None: ...

    def __repr__(self) -> str: ...

class MotorOutputs:
    """What the motor board's HAL does after a tick."""

    def __init__(self) -> None: ...

    @property
    def left(self) -> MotorSide: ...

    @property
    def right(self) -> MotorSide: ...

    @property
    def status_frame(self) -> bytes: ...

    @property
    def status_fresh(self) -> bool: ...

    @property
    def lcd_line1(self) -> str: ...

    @property
    def lcd_line2(self) -> str: ...

    @property
    def lcd_fresh(self) -> bool: ...

    @property
    def events(self) -> MotorEvents: ...

    @property
    def failsafe(self) -> bool: ...

    @property
    def control_ran(self) -> bool: ...

def format_lcd(status: megarover._core.link.StatusFrame, line_code: int = 0) -> tuple[str, str]:
    """The two 16-character LCD lines for a status frame."""

def guidance_state_name(mode: megarover._core.link.Mode, guidance_state: int) -> str: ...

class MotorBoard:
    """
    Motor board logic: tick(now_us, inputs) -> MotorOutputs, with failsafe.
    """

    def __init__(self, config: BoardConfig = ..., params: MotorBoardParams = ...) -> None: ...

    def tick(self, now_us: int, inputs: MotorInputs) -> MotorOutputs:
        """One step at now_us [us] with the frames received since the last one."""

    def configure(self, config: BoardConfig) -> None: ...

    def command(self, line: str) -> CommandResult:
        """
        Parse and apply one serial command line; reconfigures on CommandResult.ok.
        """

    def config(self) -> BoardConfig: ...

    def params(self) -> MotorBoardParams: ...

    def outputs(self) -> MotorOutputs: ...

    def set_cascade_params(self, params: megarover._core.control.CascadeParams) -> None:
        """
        Override the controller gains (after configure(), which restores the variant's).
        """

    def set_field_params(self, params: megarover._core.guidance.PotentialFieldParams) -> None: ...

    def set_line_params(self, params: megarover._core.guidance.LineFollowerParams) -> None: ...

    def started(self) -> bool: ...

    def pose(self) -> megarover._core.estimation.Pose: ...

    def target_m(self) -> tuple[float, float]:
        """Target (x_m, y_m) in the pose frame."""

    def failsafe(self) -> bool: ...

    def link(self) -> megarover._core.link.LinkMonitor: ...

    def control_steps(self) -> int: ...

    def gps_fixes_used(self) -> int: ...

    def last_sensor_frame(self) -> megarover._core.link.SensorFrame: ...

    def last_control(self) -> megarover._core.control.CascadeOutput: ...

    def odometer_m(self) -> float: ...

    def guidance_state(self) -> int: ...

    def cascade(self) -> megarover._core.control.Cascade: ...

    def field(self) -> megarover._core.guidance.PotentialField: ...

    def line_follower(self) -> megarover._core.guidance.LineFollower: ...

    def dead_reckoning(self) -> megarover._core.estimation.DeadReckoning: ...

    def kalman(self) -> megarover._core.estimation.KalmanXy: ...

    def ekf(self) -> megarover._core.estimation.Ekf: ...

    def locator(self) -> megarover._core.estimation.GpsLocator: ...
