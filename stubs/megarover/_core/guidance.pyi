"""
firmware/core guidance: potential field (MODEL.md 13), line follower (14)
"""

from collections.abc import Sequence
import enum
from typing import Final


class FieldVariant(enum.Enum):
    seed = 0

    default = 1

class FieldMode(enum.Enum):
    attract = 0

    escape = 1

    reached = 2

def field_mode_name(mode: FieldMode) -> str: ...

class ObstaclePoint:
    """A sonar echo in the world frame and the beam's body bearing."""

    def __init__(self, x_m: float = 0.0, y_m: float = 0.0, bearing_rad: float = 0.0) -> None: ...

    @property
    def position_m(self) -> tuple[float, float]:
        """Echo point (x_m, y_m), world ENU."""

    @position_m.setter
    def position_m(self, arg: tuple[float, float], /) -> None: ...

    @property
    def bearing_rad(self) -> float: ...

    @bearing_rad.setter
    def bearing_rad(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

class PotentialFieldParams:
    def __init__(self) -> None: ...

    @property
    def variant(self) -> FieldVariant: ...

    @variant.setter
    def variant(self, arg: FieldVariant, /) -> None: ...

    @property
    def attraction_gain_m_s(self) -> float: ...

    @attraction_gain_m_s.setter
    def attraction_gain_m_s(self, arg: float, /) -> None: ...

    @property
    def quadratic_radius_m(self) -> float: ...

    @quadratic_radius_m.setter
    def quadratic_radius_m(self, arg: float, /) -> None: ...

    @property
    def speed_max_m_s(self) -> float: ...

    @speed_max_m_s.setter
    def speed_max_m_s(self, arg: float, /) -> None: ...

    @property
    def reach_distance_m(self) -> float: ...

    @reach_distance_m.setter
    def reach_distance_m(self, arg: float, /) -> None: ...

    @property
    def reach_release_m(self) -> float: ...

    @reach_release_m.setter
    def reach_release_m(self, arg: float, /) -> None: ...

    @property
    def repulsion_gain(self) -> float: ...

    @repulsion_gain.setter
    def repulsion_gain(self, arg: float, /) -> None: ...

    @property
    def influence_distance_m(self) -> float: ...

    @influence_distance_m.setter
    def influence_distance_m(self, arg: float, /) -> None: ...

    @property
    def unseen_influence_distance_m(self) -> float: ...

    @unseen_influence_distance_m.setter
    def unseen_influence_distance_m(self, arg: float, /) -> None: ...

    @property
    def seed_side_gain(self) -> float: ...

    @seed_side_gain.setter
    def seed_side_gain(self, arg: float, /) -> None: ...

    @property
    def seed_middle_gain(self) -> float: ...

    @seed_middle_gain.setter
    def seed_middle_gain(self, arg: float, /) -> None: ...

    @property
    def seed_local_min_speed_m_s(self) -> float: ...

    @seed_local_min_speed_m_s.setter
    def seed_local_min_speed_m_s(self, arg: float, /) -> None: ...

    @property
    def seed_escape_speed_m_s(self) -> float: ...

    @seed_escape_speed_m_s.setter
    def seed_escape_speed_m_s(self, arg: float, /) -> None: ...

    @property
    def seed_escape_gain(self) -> float: ...

    @seed_escape_gain.setter
    def seed_escape_gain(self, arg: float, /) -> None: ...

    @property
    def stagnation_force_ratio(self) -> float: ...

    @stagnation_force_ratio.setter
    def stagnation_force_ratio(self, arg: float, /) -> None: ...

    @property
    def stagnation_hold_s(self) -> float: ...

    @stagnation_hold_s.setter
    def stagnation_hold_s(self, arg: float, /) -> None: ...

    @property
    def progress_distance_m(self) -> float: ...

    @progress_distance_m.setter
    def progress_distance_m(self, arg: float, /) -> None: ...

    @property
    def progress_window_s(self) -> float: ...

    @progress_window_s.setter
    def progress_window_s(self, arg: float, /) -> None: ...

    @property
    def follow_distance_m(self) -> float: ...

    @follow_distance_m.setter
    def follow_distance_m(self, arg: float, /) -> None: ...

    @property
    def follow_corner_margin_m(self) -> float: ...

    @follow_corner_margin_m.setter
    def follow_corner_margin_m(self, arg: float, /) -> None: ...

    @property
    def follow_speed_m_s(self) -> float: ...

    @follow_speed_m_s.setter
    def follow_speed_m_s(self, arg: float, /) -> None: ...

    @property
    def follow_gain_rad_m(self) -> float: ...

    @follow_gain_rad_m.setter
    def follow_gain_rad_m(self, arg: float, /) -> None: ...

    @property
    def follow_range_m(self) -> float: ...

    @follow_range_m.setter
    def follow_range_m(self, arg: float, /) -> None: ...

    @property
    def leave_margin_m(self) -> float: ...

    @leave_margin_m.setter
    def leave_margin_m(self, arg: float, /) -> None: ...

    @property
    def corridor_half_width_m(self) -> float: ...

    @corridor_half_width_m.setter
    def corridor_half_width_m(self, arg: float, /) -> None: ...

    @property
    def corridor_length_m(self) -> float: ...

    @corridor_length_m.setter
    def corridor_length_m(self, arg: float, /) -> None: ...

    @property
    def escape_timeout_s(self) -> float: ...

    @escape_timeout_s.setter
    def escape_timeout_s(self, arg: float, /) -> None: ...

    @property
    def default_follow_side(self) -> int: ...

    @default_follow_side.setter
    def default_follow_side(self, arg: int, /) -> None: ...

    @property
    def memory_time_s(self) -> float: ...

    @memory_time_s.setter
    def memory_time_s(self, arg: float, /) -> None: ...

    @property
    def memory_max_range_m(self) -> float: ...

    @memory_max_range_m.setter
    def memory_max_range_m(self, arg: float, /) -> None: ...

    @property
    def memory_spacing_m(self) -> float: ...

    @memory_spacing_m.setter
    def memory_spacing_m(self, arg: float, /) -> None: ...

    @property
    def stop_clearance_m(self) -> float: ...

    @stop_clearance_m.setter
    def stop_clearance_m(self, arg: float, /) -> None: ...

    @property
    def slow_clearance_m(self) -> float: ...

    @slow_clearance_m.setter
    def slow_clearance_m(self, arg: float, /) -> None: ...

    @property
    def turn_slowdown(self) -> bool: ...

    @turn_slowdown.setter
    def turn_slowdown(self, arg: bool, /) -> None: ...

    def __repr__(self) -> str: ...

def potential_field_params(variant: FieldVariant) -> PotentialFieldParams:
    """Parameter set of a variant (seed: Table 5 in SI)."""

class FieldCommand:
    def __init__(self) -> None: ...

    @property
    def speed_m_s(self) -> float: ...

    @speed_m_s.setter
    def speed_m_s(self, arg: float, /) -> None: ...

    @property
    def heading_rad(self) -> float: ...

    @heading_rad.setter
    def heading_rad(self, arg: float, /) -> None: ...

    @property
    def mode(self) -> FieldMode: ...

    @mode.setter
    def mode(self, arg: FieldMode, /) -> None: ...

    @property
    def escape_started(self) -> bool: ...

    @escape_started.setter
    def escape_started(self, arg: bool, /) -> None: ...

    @property
    def escape_ended(self) -> bool: ...

    @escape_ended.setter
    def escape_ended(self, arg: bool, /) -> None: ...

    @property
    def reached(self) -> bool: ...

    @reached.setter
    def reached(self, arg: bool, /) -> None: ...

    @property
    def force_m_s(self) -> tuple[float, float]:
        """Total field (fx, fy), world ENU [m/s]."""

    @force_m_s.setter
    def force_m_s(self, arg: tuple[float, float], /) -> None: ...

    @property
    def distance_to_target_m(self) -> float: ...

    @distance_to_target_m.setter
    def distance_to_target_m(self, arg: float, /) -> None: ...

    @property
    def follow_side(self) -> int: ...

    @follow_side.setter
    def follow_side(self, arg: int, /) -> None: ...

    def __repr__(self) -> str: ...

class PotentialField:
    """Potential-field guidance with boundary-following escape."""

    def __init__(self, params: PotentialFieldParams = ...) -> None: ...

    MAX_POINTS: Final[int] = ...
    """(arg: object, /) -> int"""

    MEMORY_SIZE: Final[int] = ...
    """(arg: object, /) -> int"""

    def update(self, position_m: tuple[float, float], yaw_rad: float, target_m: tuple[float, float], points: Sequence[ObstaclePoint], now_us: int) -> FieldCommand:
        """
        One guidance step: pose (x_m, y_m), yaw; target (x_m, y_m); this tick's echoes; clock [us].
        """

    def attraction(self, position_m: tuple[float, float], target_m: tuple[float, float]) -> tuple[float, float]: ...

    def repulsion(self, position_m: tuple[float, float], point: ObstaclePoint) -> tuple[float, float]: ...

    def reset(self) -> None: ...

    def mode(self) -> FieldMode: ...

    def memory_count(self) -> int: ...

    def memory_point(self, i: int) -> tuple[float, float] | None:
        """Remembered point in slot i as (x_m, y_m), or None."""

    def params(self) -> PotentialFieldParams: ...

    def set_params(self, params: PotentialFieldParams) -> None: ...

LINE_LEFT: int = 4

LINE_MIDDLE: int = 2

LINE_RIGHT: int = 1

LINE_STATE_COUNT: int = 13

LINE_COND_CROSS_FLAG: int = 1

LINE_COND_REVERSE_DONE: int = 2

LINE_COND_PIVOT_DONE: int = 4

LINE_COND_TIMEOUT: int = 8

LINE_COND_JUNCTION: int = 16

LINE_NO_ROW: int = 255

class LineVariant(enum.Enum):
    seed = 0

    default = 1

class LineState(enum.Enum):
    straight = 0

    slight_left = 1

    slight_right = 2

    crossing = 3

    fork = 4

    reverse_left = 5

    reverse_right = 6

    pivot_left = 7

    pivot_right = 8

    search_left = 9

    search_right = 10

    end = 11

    lost = 12

class LineSide(enum.Enum):
    right = -1

    left = 1

def line_state_name(state: LineState) -> str: ...

class LineTransition:
    """One row of a line-follower table (read only)."""

    @property
    def from_mask(self) -> int: ...

    @property
    def now_value(self) -> int: ...

    @property
    def now_mask(self) -> int: ...

    @property
    def prev_value(self) -> int: ...

    @property
    def prev_mask(self) -> int: ...

    @property
    def cond_value(self) -> int: ...

    @property
    def cond_mask(self) -> int: ...

    @property
    def next(self) -> LineState: ...

    @property
    def default_side(self) -> bool: ...

    def __repr__(self) -> str: ...

def line_table(variant: LineVariant) -> list[LineTransition]:
    """The rows of a variant's transition table, in evaluation order."""

def line_match(variant: LineVariant, state: LineState, now_bits: int, prev_bits: int, conditions: int) -> int:
    """Index of the first matching row, or LINE_NO_ROW."""

def line_transition(variant: LineVariant, state: LineState, now_bits: int, prev_bits: int, conditions: int, default_side: LineSide) -> LineState: ...

class LineFollowerParams:
    def __init__(self) -> None: ...

    @property
    def variant(self) -> LineVariant: ...

    @variant.setter
    def variant(self, arg: LineVariant, /) -> None: ...

    @property
    def speed_m_s(self) -> float: ...

    @speed_m_s.setter
    def speed_m_s(self, arg: float, /) -> None: ...

    @property
    def turn_speed_m_s(self) -> float: ...

    @turn_speed_m_s.setter
    def turn_speed_m_s(self, arg: float, /) -> None: ...

    @property
    def turn_rate_rad_s(self) -> float: ...

    @turn_rate_rad_s.setter
    def turn_rate_rad_s(self, arg: float, /) -> None: ...

    @property
    def pivot_rate_rad_s(self) -> float: ...

    @pivot_rate_rad_s.setter
    def pivot_rate_rad_s(self, arg: float, /) -> None: ...

    @property
    def reverse_speed_m_s(self) -> float: ...

    @reverse_speed_m_s.setter
    def reverse_speed_m_s(self, arg: float, /) -> None: ...

    @property
    def junction_advance_m(self) -> float: ...

    @junction_advance_m.setter
    def junction_advance_m(self, arg: float, /) -> None: ...

    @property
    def junction_tolerance_m(self) -> float: ...

    @junction_tolerance_m.setter
    def junction_tolerance_m(self, arg: float, /) -> None: ...

    @property
    def pivot_angle_rad(self) -> float: ...

    @pivot_angle_rad.setter
    def pivot_angle_rad(self, arg: float, /) -> None: ...

    @property
    def pivot_early_rad(self) -> float: ...

    @pivot_early_rad.setter
    def pivot_early_rad(self, arg: float, /) -> None: ...

    @property
    def lost_timeout_s(self) -> float: ...

    @lost_timeout_s.setter
    def lost_timeout_s(self, arg: float, /) -> None: ...

    @property
    def search_max_angle_rad(self) -> float: ...

    @search_max_angle_rad.setter
    def search_max_angle_rad(self, arg: float, /) -> None: ...

    @property
    def maneuver_timeout_s(self) -> float: ...

    @maneuver_timeout_s.setter
    def maneuver_timeout_s(self, arg: float, /) -> None: ...

    @property
    def default_side(self) -> LineSide: ...

    @default_side.setter
    def default_side(self, arg: LineSide, /) -> None: ...

    @property
    def fork_preference(self) -> int: ...

    @fork_preference.setter
    def fork_preference(self, arg: int, /) -> None: ...

    def __repr__(self) -> str: ...

def line_follower_params(variant: LineVariant) -> LineFollowerParams: ...

class LineInputs:
    def __init__(self) -> None: ...

    @property
    def line_bits(self) -> int: ...

    @line_bits.setter
    def line_bits(self, arg: int, /) -> None: ...

    @property
    def yaw_rad(self) -> float: ...

    @yaw_rad.setter
    def yaw_rad(self, arg: float, /) -> None: ...

    @property
    def odometer_m(self) -> float: ...

    @odometer_m.setter
    def odometer_m(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

class LineCommand:
    def __init__(self) -> None: ...

    @property
    def speed_m_s(self) -> float: ...

    @speed_m_s.setter
    def speed_m_s(self, arg: float, /) -> None: ...

    @property
    def yaw_rate_rad_s(self) -> float: ...

    @yaw_rate_rad_s.setter
    def yaw_rate_rad_s(self, arg: float, /) -> None: ...

    @property
    def stop(self) -> bool: ...

    @stop.setter
    def stop(self, arg: bool, /) -> None: ...

    @property
    def state(self) -> LineState: ...

    @state.setter
    def state(self, arg: LineState, /) -> None: ...

    @property
    def row(self) -> int: ...

    @row.setter
    def row(self, arg: int, /) -> None: ...

    @property
    def cross_flag(self) -> bool: ...

    @cross_flag.setter
    def cross_flag(self, arg: bool, /) -> None: ...

    @property
    def junction_flag(self) -> bool: ...

    @junction_flag.setter
    def junction_flag(self, arg: bool, /) -> None: ...

    def __repr__(self) -> str: ...

class LineFollower:
    """Three-sensor line follower around the transition table."""

    def __init__(self, params: LineFollowerParams = ...) -> None: ...

    def step(self, inputs: LineInputs, now_us: int) -> LineCommand: ...

    def reset(self) -> None: ...

    def state(self) -> LineState: ...

    def previous_bits(self) -> int: ...

    def params(self) -> LineFollowerParams: ...

    def set_params(self, params: LineFollowerParams) -> None: ...
