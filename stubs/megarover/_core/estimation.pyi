"""Heading fusion and position observers (firmware/core estimation)."""

from collections.abc import Sequence
import enum
from typing import TypeAlias, overload


class Pose:
    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, x_m: float, y_m: float, yaw_rad: float = 0.0) -> None: ...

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

    def __repr__(self) -> str: ...

class ObserverStatus:
    def __init__(self) -> None: ...

    @property
    def gps_accepted(self) -> int: ...

    @gps_accepted.setter
    def gps_accepted(self, arg: int, /) -> None: ...

    @property
    def gps_rejected(self) -> int: ...

    @gps_rejected.setter
    def gps_rejected(self, arg: int, /) -> None: ...

    @property
    def heading_accepted(self) -> int: ...

    @heading_accepted.setter
    def heading_accepted(self, arg: int, /) -> None: ...

    @property
    def heading_rejected(self) -> int: ...

    @heading_rejected.setter
    def heading_rejected(self, arg: int, /) -> None: ...

    @property
    def gps_resets(self) -> int: ...

    @gps_resets.setter
    def gps_resets(self, arg: int, /) -> None: ...

    @property
    def heading_resets(self) -> int: ...

    @heading_resets.setter
    def heading_resets(self, arg: int, /) -> None: ...

    def __repr__(self) -> str: ...

CHI2_GATE_99_DIM1: float = 6.635000228881836

CHI2_GATE_99_DIM2: float = 9.210000038146973

CHI2_GATE_99_DIM3: float = 11.345000267028809

def chi2_gate_99(dim: int) -> float:
    """99 % chi-square quantile for dim 1..3."""

def gps_sigma_from_hdop(hdop: float, uere_m: float) -> float:
    """Horizontal 1-sigma per axis, hdop * uere_m [m]."""

def odometry_speed_m_s(v_left_m_s: float, v_right_m_s: float) -> float:
    """Mean tread speed (v_l + v_r)/2 [m/s]."""

def odometry_yaw_rate_rad_s(v_left_m_s: float, v_right_m_s: float, alpha: float, track_m: float) -> float:
    """Yaw rate (v_r - v_l)/(alpha B) [rad/s, CCW+]."""

def arc_step(yaw_rad: float, v_m_s: float, yaw_rate_rad_s: float, dt_s: float) -> tuple[float, float]:
    """
    Exact-arc displacement (dx_m, dy_m) over one step from the start heading.
    """

class HeadingFusionVariant(enum.Enum):
    seed = 0

    default = 1

class HeadingFusionParams:
    def __init__(self) -> None: ...

    @property
    def variant(self) -> HeadingFusionVariant: ...

    @variant.setter
    def variant(self, arg: HeadingFusionVariant, /) -> None: ...

    @property
    def gyro_deadband_rad_s(self) -> float: ...

    @gyro_deadband_rad_s.setter
    def gyro_deadband_rad_s(self, arg: float, /) -> None: ...

    @property
    def gate_rad(self) -> float: ...

    @gate_rad.setter
    def gate_rad(self, arg: float, /) -> None: ...

    @property
    def yaw_gain_per_s(self) -> float: ...

    @yaw_gain_per_s.setter
    def yaw_gain_per_s(self, arg: float, /) -> None: ...

    @property
    def bias_gain_per_s2(self) -> float: ...

    @bias_gain_per_s2.setter
    def bias_gain_per_s2(self, arg: float, /) -> None: ...

    @property
    def max_bias_rad_s(self) -> float: ...

    @max_bias_rad_s.setter
    def max_bias_rad_s(self, arg: float, /) -> None: ...

    @property
    def initial_bias_rad_s(self) -> float: ...

    @initial_bias_rad_s.setter
    def initial_bias_rad_s(self, arg: float, /) -> None: ...

    @property
    def reopen_after_s(self) -> float: ...

    @reopen_after_s.setter
    def reopen_after_s(self, arg: float, /) -> None: ...

    @property
    def reopen_spread_rad(self) -> float: ...

    @reopen_spread_rad.setter
    def reopen_spread_rad(self, arg: float, /) -> None: ...

    @property
    def init_from_compass(self) -> bool: ...

    @init_from_compass.setter
    def init_from_compass(self, arg: bool, /) -> None: ...

    def __repr__(self) -> str: ...

class HeadingFusionStatus:
    def __init__(self) -> None: ...

    @property
    def compass_accepted(self) -> int: ...

    @compass_accepted.setter
    def compass_accepted(self, arg: int, /) -> None: ...

    @property
    def compass_rejected(self) -> int: ...

    @compass_rejected.setter
    def compass_rejected(self, arg: int, /) -> None: ...

    @property
    def compass_invalid(self) -> int: ...

    @compass_invalid.setter
    def compass_invalid(self, arg: int, /) -> None: ...

    @property
    def reopened(self) -> int: ...

    @reopened.setter
    def reopened(self, arg: int, /) -> None: ...

    @property
    def last_accepted(self) -> bool: ...

    @last_accepted.setter
    def last_accepted(self, arg: bool, /) -> None: ...

    def __repr__(self) -> str: ...

class HeadingFusion:
    """
    Gyro + compass heading: gated complementary filter with bias, or the seed's rule.
    """

    def __init__(self, params: HeadingFusionParams = ...) -> None: ...

    @staticmethod
    def default_params() -> HeadingFusionParams: ...

    @staticmethod
    def seed_params() -> HeadingFusionParams: ...

    def step(self, gyro_rate_rad_s: float, compass_yaw_rad: float, compass_valid: bool, dt_s: float) -> float:
        """One step; returns the fused yaw [rad]."""

    def reset(self, yaw_rad: float) -> None: ...

    def clear(self) -> None: ...

    def yaw_rad(self) -> float: ...

    def bias_rad_s(self) -> float: ...

    def set_bias_rad_s(self, bias_rad_s: float) -> None: ...

    def rate_rad_s(self) -> float: ...

    def initialised(self) -> bool: ...

    def status(self) -> HeadingFusionStatus: ...

    def params(self) -> HeadingFusionParams: ...

    Params: TypeAlias = HeadingFusionParams

    Variant: TypeAlias = HeadingFusionVariant

class DeadReckoningVariant(enum.Enum):
    seed = 0

    default = 1

class DeadReckoningParams:
    def __init__(self) -> None: ...

    @property
    def variant(self) -> DeadReckoningVariant: ...

    @variant.setter
    def variant(self, arg: DeadReckoningVariant, /) -> None: ...

    def __repr__(self) -> str: ...

class DeadReckoning:
    """Odometry pose: exact arc, or the seed's Euler."""

    def __init__(self, params: DeadReckoningParams = ..., initial: Pose = ...) -> None: ...

    @staticmethod
    def default_params() -> DeadReckoningParams: ...

    @staticmethod
    def seed_params() -> DeadReckoningParams: ...

    def predict(self, v_m_s: float, yaw_rate_rad_s: float, dt_s: float) -> None: ...

    def update_gps(self, x_m: float, y_m: float, sigma_m: float = 0.0) -> bool: ...

    def update_heading(self, yaw_rad: float, sigma_rad: float = 0.0) -> bool: ...

    def reset(self, pose: Pose) -> None: ...

    def pose(self) -> Pose: ...

    def distance_m(self) -> float: ...

    def status(self) -> ObserverStatus: ...

    def params(self) -> DeadReckoningParams: ...

    Params: TypeAlias = DeadReckoningParams

    Variant: TypeAlias = DeadReckoningVariant

class KalmanXyVariant(enum.Enum):
    seed = 0

    default = 1

class KalmanXyParams:
    def __init__(self) -> None: ...

    @property
    def variant(self) -> KalmanXyVariant: ...

    @variant.setter
    def variant(self, arg: KalmanXyVariant, /) -> None: ...

    @property
    def sigma_v_m_s(self) -> float: ...

    @sigma_v_m_s.setter
    def sigma_v_m_s(self, arg: float, /) -> None: ...

    @property
    def sigma_yaw_rad(self) -> float: ...

    @sigma_yaw_rad.setter
    def sigma_yaw_rad(self, arg: float, /) -> None: ...

    @property
    def q_floor_m2_s(self) -> float: ...

    @q_floor_m2_s.setter
    def q_floor_m2_s(self, arg: float, /) -> None: ...

    @property
    def gps_sigma_m(self) -> float: ...

    @gps_sigma_m.setter
    def gps_sigma_m(self, arg: float, /) -> None: ...

    @property
    def gate_chi2(self) -> float: ...

    @gate_chi2.setter
    def gate_chi2(self, arg: float, /) -> None: ...

    @property
    def reset_after_s(self) -> float: ...

    @reset_after_s.setter
    def reset_after_s(self, arg: float, /) -> None: ...

    @property
    def initial_sigma_m(self) -> float: ...

    @initial_sigma_m.setter
    def initial_sigma_m(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

class KalmanXy:
    """Linear Kalman filter on (x, y) with GPS updates."""

    def __init__(self, params: KalmanXyParams = ..., initial: Pose = ...) -> None: ...

    @staticmethod
    def default_params() -> KalmanXyParams: ...

    @staticmethod
    def seed_params() -> KalmanXyParams: ...

    def predict(self, v_m_s: float, yaw_rate_rad_s: float, dt_s: float) -> None: ...

    def update_gps(self, x_m: float, y_m: float, sigma_m: float = 0.0) -> bool: ...

    def update_heading(self, yaw_rad: float, sigma_rad: float = 0.0) -> bool: ...

    def reset(self, pose: Pose, sigma_m: float = 0.0) -> None: ...

    def pose(self) -> Pose: ...

    def covariance(self) -> list[list[float]]:
        """Position covariance [[xx, xy], [yx, yy]] [m^2]."""

    def last_innovation_chi2(self) -> float: ...

    def status(self) -> ObserverStatus: ...

    def params(self) -> KalmanXyParams: ...

    Params: TypeAlias = KalmanXyParams

    Variant: TypeAlias = KalmanXyVariant

class EkfVariant(enum.Enum):
    seed = 0

    default = 1

class EkfParams:
    def __init__(self) -> None: ...

    @property
    def variant(self) -> EkfVariant: ...

    @variant.setter
    def variant(self, arg: EkfVariant, /) -> None: ...

    @property
    def sigma_v_m_s(self) -> float: ...

    @sigma_v_m_s.setter
    def sigma_v_m_s(self, arg: float, /) -> None: ...

    @property
    def sigma_gyro_rad_s(self) -> float: ...

    @sigma_gyro_rad_s.setter
    def sigma_gyro_rad_s(self, arg: float, /) -> None: ...

    @property
    def q_pos_m2_s(self) -> float: ...

    @q_pos_m2_s.setter
    def q_pos_m2_s(self, arg: float, /) -> None: ...

    @property
    def q_yaw_rad2_s(self) -> float: ...

    @q_yaw_rad2_s.setter
    def q_yaw_rad2_s(self, arg: float, /) -> None: ...

    @property
    def gps_sigma_m(self) -> float: ...

    @gps_sigma_m.setter
    def gps_sigma_m(self, arg: float, /) -> None: ...

    @property
    def heading_sigma_rad(self) -> float: ...

    @heading_sigma_rad.setter
    def heading_sigma_rad(self, arg: float, /) -> None: ...

    @property
    def gate(self) -> bool: ...

    @gate.setter
    def gate(self, arg: bool, /) -> None: ...

    @property
    def gps_reset_after_s(self) -> float: ...

    @gps_reset_after_s.setter
    def gps_reset_after_s(self, arg: float, /) -> None: ...

    @property
    def heading_reset_after_s(self) -> float: ...

    @heading_reset_after_s.setter
    def heading_reset_after_s(self, arg: float, /) -> None: ...

    @property
    def initial_sigma_m(self) -> float: ...

    @initial_sigma_m.setter
    def initial_sigma_m(self, arg: float, /) -> None: ...

    @property
    def initial_sigma_yaw_rad(self) -> float: ...

    @initial_sigma_yaw_rad.setter
    def initial_sigma_yaw_rad(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

class Ekf:
    """EKF on (x, y, phi) with input (v, gyro rate) and chi-square gating."""

    def __init__(self, params: EkfParams = ..., initial: Pose = ...) -> None: ...

    class UpdateResult(enum.Enum):
        accepted = 0

        rejected = 1

        reset = 2

        invalid = 3

    ROW_X: int = 1

    ROW_Y: int = 2

    ROW_YAW: int = 4

    ROWS_GPS: int = 3

    ROWS_ALL: int = 7

    @staticmethod
    def default_params() -> EkfParams: ...

    @staticmethod
    def seed_params() -> EkfParams: ...

    def predict(self, v_m_s: float, yaw_rate_rad_s: float, dt_s: float) -> None: ...

    def update_gps(self, x_m: float, y_m: float, sigma_m: float = 0.0) -> bool: ...

    def update_heading(self, yaw_rad: float, sigma_rad: float = 0.0) -> bool: ...

    def update(self, rows: int, y: Sequence[float], sigma: Sequence[float]) -> Ekf.UpdateResult:
        """
        Update with the rows in `rows` (ROW_* bits); y and sigma indexed (x, y, phi).
        """

    def reset(self, pose: Pose, sigma_m: float = 0.0, sigma_yaw_rad: float = 0.0) -> None: ...

    def pose(self) -> Pose: ...

    def covariance(self) -> list[list[float]]:
        """State covariance, order (x, y, phi), as a list of rows."""

    def last_innovation_chi2(self) -> float: ...

    def status(self) -> ObserverStatus: ...

    def params(self) -> EkfParams: ...

    Params: TypeAlias = EkfParams

    Variant: TypeAlias = EkfVariant

class GpsLocatorVariant(enum.Enum):
    seed = 0

    default = 1

class GpsLocatorParams:
    def __init__(self) -> None: ...

    @property
    def variant(self) -> GpsLocatorVariant: ...

    @variant.setter
    def variant(self, arg: GpsLocatorVariant, /) -> None: ...

    @property
    def window_samples(self) -> int: ...

    @window_samples.setter
    def window_samples(self, arg: int, /) -> None: ...

    @property
    def gate_m(self) -> float: ...

    @gate_m.setter
    def gate_m(self, arg: float, /) -> None: ...

    @property
    def gate_min_samples(self) -> int: ...

    @gate_min_samples.setter
    def gate_min_samples(self, arg: int, /) -> None: ...

    @property
    def reacquire_after(self) -> int: ...

    @reacquire_after.setter
    def reacquire_after(self, arg: int, /) -> None: ...

    def __repr__(self) -> str: ...

class GpsLocator:
    """The seed's locator: mean start position from GPS + odometry."""

    def __init__(self, params: GpsLocatorParams = ..., initial: Pose = ...) -> None: ...

    @staticmethod
    def default_params() -> GpsLocatorParams: ...

    @staticmethod
    def seed_params() -> GpsLocatorParams: ...

    def predict(self, v_m_s: float, yaw_rate_rad_s: float, dt_s: float) -> None: ...

    def update_gps(self, x_m: float, y_m: float, sigma_m: float = 0.0) -> bool: ...

    def update_heading(self, yaw_rad: float, sigma_rad: float = 0.0) -> bool: ...

    def reset(self, pose: Pose) -> None: ...

    def pose(self) -> Pose: ...

    def start_x_m(self) -> float: ...

    def start_y_m(self) -> float: ...

    def displacement_x_m(self) -> float: ...

    def displacement_y_m(self) -> float: ...

    def samples(self) -> int: ...

    def status(self) -> ObserverStatus: ...

    def params(self) -> GpsLocatorParams: ...

    Params: TypeAlias = GpsLocatorParams

    Variant: TypeAlias = GpsLocatorVariant
