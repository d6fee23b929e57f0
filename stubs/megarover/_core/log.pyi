"""SD / serial log record (CSV) and 8.3 log file names"""

import enum


LOG_PERIOD_MS: int = 50

COLUMN_COUNT: int = 40

MAX_ROW_CHARS: int = 268

HEADER_CHARS: int = 474

MAX_LOG_NUMBER: int = 99999

FIRST_LOG_NUMBER: int = 1

LOG_NAME_CHARS: int = 12

class ColumnKind(enum.Enum):
    unsigned = 0

    integer = 1

    real = 2

class ColumnSpec:
    """
    One column of the log table; ranges in raw units (value * 10**decimals).
    """

    @property
    def name(self) -> str: ...

    @property
    def kind(self) -> ColumnKind: ...

    @property
    def decimals(self) -> int: ...

    @property
    def min_raw(self) -> int: ...

    @property
    def max_raw(self) -> int: ...

    def __repr__(self) -> str: ...

def column_spec(i: int) -> ColumnSpec:
    """Column i of the table (0 <= i < COLUMN_COUNT)."""

class LogRecord:
    def __init__(self) -> None: ...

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
    def sonar_left_status(self) -> int: ...

    @sonar_left_status.setter
    def sonar_left_status(self, arg: int, /) -> None: ...

    @property
    def sonar_middle_status(self) -> int: ...

    @sonar_middle_status.setter
    def sonar_middle_status(self, arg: int, /) -> None: ...

    @property
    def sonar_right_status(self) -> int: ...

    @sonar_right_status.setter
    def sonar_right_status(self, arg: int, /) -> None: ...

    @property
    def line_code(self) -> int: ...

    @line_code.setter
    def line_code(self, arg: int, /) -> None: ...

    @property
    def gps_lat_e7(self) -> int: ...

    @gps_lat_e7.setter
    def gps_lat_e7(self, arg: int, /) -> None: ...

    @property
    def gps_lon_e7(self) -> int: ...

    @gps_lon_e7.setter
    def gps_lon_e7(self, arg: int, /) -> None: ...

    @property
    def gps_quality(self) -> int: ...

    @gps_quality.setter
    def gps_quality(self, arg: int, /) -> None: ...

    @property
    def gps_satellites(self) -> int: ...

    @gps_satellites.setter
    def gps_satellites(self, arg: int, /) -> None: ...

    @property
    def gps_hdop(self) -> float: ...

    @gps_hdop.setter
    def gps_hdop(self, arg: float, /) -> None: ...

    @property
    def gps_age_ms(self) -> int: ...

    @gps_age_ms.setter
    def gps_age_ms(self, arg: int, /) -> None: ...

    @property
    def est_x_m(self) -> float: ...

    @est_x_m.setter
    def est_x_m(self, arg: float, /) -> None: ...

    @property
    def est_y_m(self) -> float: ...

    @est_y_m.setter
    def est_y_m(self, arg: float, /) -> None: ...

    @property
    def est_yaw_rad(self) -> float: ...

    @est_yaw_rad.setter
    def est_yaw_rad(self, arg: float, /) -> None: ...

    @property
    def cmd_v_m_s(self) -> float: ...

    @cmd_v_m_s.setter
    def cmd_v_m_s(self, arg: float, /) -> None: ...

    @property
    def cmd_yaw_rate_rad_s(self) -> float: ...

    @cmd_yaw_rate_rad_s.setter
    def cmd_yaw_rate_rad_s(self, arg: float, /) -> None: ...

    @property
    def pwm_left(self) -> int: ...

    @pwm_left.setter
    def pwm_left(self, arg: int, /) -> None: ...

    @property
    def pwm_right(self) -> int: ...

    @pwm_right.setter
    def pwm_right(self, arg: int, /) -> None: ...

    @property
    def dir_left(self) -> int: ...

    @dir_left.setter
    def dir_left(self, arg: int, /) -> None: ...

    @property
    def dir_right(self) -> int: ...

    @dir_right.setter
    def dir_right(self, arg: int, /) -> None: ...

    @property
    def mode(self) -> int: ...

    @mode.setter
    def mode(self, arg: int, /) -> None: ...

    @property
    def observer(self) -> int: ...

    @observer.setter
    def observer(self, arg: int, /) -> None: ...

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

    @property
    def link_lost(self) -> int: ...

    @link_lost.setter
    def link_lost(self, arg: int, /) -> None: ...

    @property
    def link_rejected(self) -> int: ...

    @link_rejected.setter
    def link_rejected(self, arg: int, /) -> None: ...

    def __repr__(self) -> str: ...

class ParseStatus(enum.Enum):
    ok = 0

    empty = 1

    too_few_columns = 2

    too_many_columns = 3

    bad_field = 4

def format_header() -> str:
    """The header line, ending in '\\n'."""

def format_row(record: LogRecord, capacity: int = 269) -> str:
    """
    One row ending in '\\n'; '' if it does not fit `capacity` characters (NUL included).
    """

def parse_row(line: str) -> tuple[ParseStatus, LogRecord | None, int | None]:
    """
    Row -> (ParseStatus, LogRecord or None, offending column index or None).
    """

def is_header(line: str) -> bool:
    """True if the line is this format's header."""

def format_log_name(number: int) -> str | None:
    """'LOGnnnnn.CSV', or None above MAX_LOG_NUMBER."""

def parse_log_name(name: str) -> int | None:
    """Number of a log file name, or None if it is not one."""

def next_log_number(any_existing: bool, highest_existing: int) -> int | None:
    """Next free log number, or None when none is left."""

class LogNameScanner:
    """Collects directory entries, then names the next free log."""

    def __init__(self) -> None: ...

    def add(self, name: str) -> bool: ...

    def any(self) -> bool: ...

    def highest(self) -> int: ...

    def next_number(self) -> int | None: ...

    def next_name(self) -> str | None: ...
