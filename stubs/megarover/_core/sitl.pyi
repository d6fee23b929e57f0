"""Software in the loop: link transport, world, sensor synthesis, stepper"""

from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import overload

import megarover._core.app
import megarover._core.sensing
import megarover._core.sim


class LinkWindow:
    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, start_s: float = 0.0, end_s: float = 0.0) -> None: ...

    @property
    def start_s(self) -> float: ...

    @start_s.setter
    def start_s(self, arg: float, /) -> None: ...

    @property
    def end_s(self) -> float: ...

    @end_s.setter
    def end_s(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

    def contains(self, t_s: float) -> bool: ...

class LinkWindowList:
    @overload
    def __init__(self) -> None:
        """Default constructor"""

    @overload
    def __init__(self, arg: LinkWindowList, /) -> None:
        """Copy constructor"""

    @overload
    def __init__(self, arg: Iterable[LinkWindow], /) -> None:
        """Construct from an iterable object"""

    def __len__(self) -> int: ...

    def __bool__(self) -> bool:
        """Check whether the vector is nonempty"""

    def __repr__(self) -> str: ...

    def __iter__(self) -> Iterator[LinkWindow]: ...

    @overload
    def __getitem__(self, arg: int, /) -> LinkWindow: ...

    @overload
    def __getitem__(self, arg: slice, /) -> LinkWindowList: ...

    def clear(self) -> None:
        """Remove all items from list."""

    def append(self, arg: LinkWindow, /) -> None:
        """Append ``arg`` to the end of the list."""

    def insert(self, arg0: int, arg1: LinkWindow, /) -> None:
        """Insert object ``arg1`` before index ``arg0``."""

    def pop(self, index: int = -1) -> LinkWindow:
        """Remove and return item at ``index`` (default last)."""

    def extend(self, arg: LinkWindowList, /) -> None:
        """Extend ``self`` by appending elements from ``arg``."""

    @overload
    def __setitem__(self, arg0: int, arg1: LinkWindow, /) -> None: ...

    @overload
    def __setitem__(self, arg0: slice, arg1: LinkWindowList, /) -> None: ...

    @overload
    def __delitem__(self, arg: int, /) -> None: ...

    @overload
    def __delitem__(self, arg: slice, /) -> None: ...

class LinkParams:
    def __init__(self) -> None: ...

    @property
    def latency_us(self) -> int: ...

    @latency_us.setter
    def latency_us(self, arg: int, /) -> None: ...

    @property
    def frame_loss_rate(self) -> float: ...

    @frame_loss_rate.setter
    def frame_loss_rate(self, arg: float, /) -> None: ...

    @property
    def byte_error_rate(self) -> float: ...

    @byte_error_rate.setter
    def byte_error_rate(self, arg: float, /) -> None: ...

    @property
    def byte_error_start_s(self) -> float: ...

    @byte_error_start_s.setter
    def byte_error_start_s(self, arg: float, /) -> None: ...

    @property
    def byte_error_end_s(self) -> float: ...

    @byte_error_end_s.setter
    def byte_error_end_s(self, arg: float, /) -> None: ...

    @property
    def blackouts(self) -> LinkWindowList: ...

    @blackouts.setter
    def blackouts(self, arg: LinkWindowList, /) -> None: ...

    def __repr__(self) -> str: ...

class LinkStats:
    @property
    def sent(self) -> int: ...

    @property
    def lost(self) -> int: ...

    @property
    def blacked_out(self) -> int: ...

    @property
    def overflowed(self) -> int: ...

    @property
    def corrupted(self) -> int: ...

    @property
    def bytes_corrupted(self) -> int: ...

    @property
    def delivered(self) -> int: ...

    def dropped(self) -> int: ...

    def __repr__(self) -> str: ...

def validate_link(params: LinkParams) -> None:
    """Raise ValueError naming the first bad LinkParams field."""

class Box:
    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, cx: float = 0.0, cy: float = 0.0, sx: float = 0.0, sy: float = 0.0, yaw_rad: float = 0.0) -> None: ...

    @property
    def cx(self) -> float: ...

    @cx.setter
    def cx(self, arg: float, /) -> None: ...

    @property
    def cy(self) -> float: ...

    @cy.setter
    def cy(self, arg: float, /) -> None: ...

    @property
    def sx(self) -> float: ...

    @sx.setter
    def sx(self, arg: float, /) -> None: ...

    @property
    def sy(self) -> float: ...

    @sy.setter
    def sy(self, arg: float, /) -> None: ...

    @property
    def yaw_rad(self) -> float: ...

    @yaw_rad.setter
    def yaw_rad(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

class Circle:
    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, cx: float = 0.0, cy: float = 0.0, r: float = 0.0) -> None: ...

    @property
    def cx(self) -> float: ...

    @cx.setter
    def cx(self, arg: float, /) -> None: ...

    @property
    def cy(self) -> float: ...

    @cy.setter
    def cy(self, arg: float, /) -> None: ...

    @property
    def r(self) -> float: ...

    @r.setter
    def r(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

class Wall:
    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, x0: float = 0.0, y0: float = 0.0, x1: float = 0.0, y1: float = 0.0) -> None: ...

    @property
    def x0(self) -> float: ...

    @x0.setter
    def x0(self, arg: float, /) -> None: ...

    @property
    def y0(self) -> float: ...

    @y0.setter
    def y0(self, arg: float, /) -> None: ...

    @property
    def x1(self) -> float: ...

    @x1.setter
    def x1(self, arg: float, /) -> None: ...

    @property
    def y1(self) -> float: ...

    @y1.setter
    def y1(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

class TapePath:
    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, points: Sequence[tuple[float, float]] = []) -> None: ...

    @property
    def points(self) -> list[tuple[float, float]]: ...

    @points.setter
    def points(self, arg: Sequence[tuple[float, float]], /) -> None: ...

    def __repr__(self) -> str: ...

class MagneticRegion:
    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, cx: float = 0.0, cy: float = 0.0, radius_m: float = 0.0, deflection_rad: float = 0.0, field_scale: float = 1.0) -> None: ...

    @property
    def cx(self) -> float: ...

    @cx.setter
    def cx(self, arg: float, /) -> None: ...

    @property
    def cy(self) -> float: ...

    @cy.setter
    def cy(self, arg: float, /) -> None: ...

    @property
    def radius_m(self) -> float: ...

    @radius_m.setter
    def radius_m(self, arg: float, /) -> None: ...

    @property
    def deflection_rad(self) -> float: ...

    @deflection_rad.setter
    def deflection_rad(self, arg: float, /) -> None: ...

    @property
    def field_scale(self) -> float: ...

    @field_scale.setter
    def field_scale(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

class BoxList:
    @overload
    def __init__(self) -> None:
        """Default constructor"""

    @overload
    def __init__(self, arg: BoxList, /) -> None:
        """Copy constructor"""

    @overload
    def __init__(self, arg: Iterable[Box], /) -> None:
        """Construct from an iterable object"""

    def __len__(self) -> int: ...

    def __bool__(self) -> bool:
        """Check whether the vector is nonempty"""

    def __repr__(self) -> str: ...

    def __iter__(self) -> Iterator[Box]: ...

    @overload
    def __getitem__(self, arg: int, /) -> Box: ...

    @overload
    def __getitem__(self, arg: slice, /) -> BoxList: ...

    def clear(self) -> None:
        """Remove all items from list."""

    def append(self, arg: Box, /) -> None:
        """Append ``arg`` to the end of the list."""

    def insert(self, arg0: int, arg1: Box, /) -> None:
        """Insert object ``arg1`` before index ``arg0``."""

    def pop(self, index: int = -1) -> Box:
        """Remove and return item at ``index`` (default last)."""

    def extend(self, arg: BoxList, /) -> None:
        """Extend ``self`` by appending elements from ``arg``."""

    @overload
    def __setitem__(self, arg0: int, arg1: Box, /) -> None: ...

    @overload
    def __setitem__(self, arg0: slice, arg1: BoxList, /) -> None: ...

    @overload
    def __delitem__(self, arg: int, /) -> None: ...

    @overload
    def __delitem__(self, arg: slice, /) -> None: ...

class CircleList:
    @overload
    def __init__(self) -> None:
        """Default constructor"""

    @overload
    def __init__(self, arg: CircleList, /) -> None:
        """Copy constructor"""

    @overload
    def __init__(self, arg: Iterable[Circle], /) -> None:
        """Construct from an iterable object"""

    def __len__(self) -> int: ...

    def __bool__(self) -> bool:
        """Check whether the vector is nonempty"""

    def __repr__(self) -> str: ...

    def __iter__(self) -> Iterator[Circle]: ...

    @overload
    def __getitem__(self, arg: int, /) -> Circle: ...

    @overload
    def __getitem__(self, arg: slice, /) -> CircleList: ...

    def clear(self) -> None:
        """Remove all items from list."""

    def append(self, arg: Circle, /) -> None:
        """Append ``arg`` to the end of the list."""

    def insert(self, arg0: int, arg1: Circle, /) -> None:
        """Insert object ``arg1`` before index ``arg0``."""

    def pop(self, index: int = -1) -> Circle:
        """Remove and return item at ``index`` (default last)."""

    def extend(self, arg: CircleList, /) -> None:
        """Extend ``self`` by appending elements from ``arg``."""

    @overload
    def __setitem__(self, arg0: int, arg1: Circle, /) -> None: ...

    @overload
    def __setitem__(self, arg0: slice, arg1: CircleList, /) -> None: ...

    @overload
    def __delitem__(self, arg: int, /) -> None: ...

    @overload
    def __delitem__(self, arg: slice, /) -> None: ...

class WallList:
    @overload
    def __init__(self) -> None:
        """Default constructor"""

    @overload
    def __init__(self, arg: WallList, /) -> None:
        """Copy constructor"""

    @overload
    def __init__(self, arg: Iterable[Wall], /) -> None:
        """Construct from an iterable object"""

    def __len__(self) -> int: ...

    def __bool__(self) -> bool:
        """Check whether the vector is nonempty"""

    def __repr__(self) -> str: ...

    def __iter__(self) -> Iterator[Wall]: ...

    @overload
    def __getitem__(self, arg: int, /) -> Wall: ...

    @overload
    def __getitem__(self, arg: slice, /) -> WallList: ...

    def clear(self) -> None:
        """Remove all items from list."""

    def append(self, arg: Wall, /) -> None:
        """Append ``arg`` to the end of the list."""

    def insert(self, arg0: int, arg1: Wall, /) -> None:
        """Insert object ``arg1`` before index ``arg0``."""

    def pop(self, index: int = -1) -> Wall:
        """Remove and return item at ``index`` (default last)."""

    def extend(self, arg: WallList, /) -> None:
        """Extend ``self`` by appending elements from ``arg``."""

    @overload
    def __setitem__(self, arg0: int, arg1: Wall, /) -> None: ...

    @overload
    def __setitem__(self, arg0: slice, arg1: WallList, /) -> None: ...

    @overload
    def __delitem__(self, arg: int, /) -> None: ...

    @overload
    def __delitem__(self, arg: slice, /) -> None: ...

class TapePathList:
    @overload
    def __init__(self) -> None:
        """Default constructor"""

    @overload
    def __init__(self, arg: TapePathList, /) -> None:
        """Copy constructor"""

    @overload
    def __init__(self, arg: Iterable[TapePath], /) -> None:
        """Construct from an iterable object"""

    def __len__(self) -> int: ...

    def __bool__(self) -> bool:
        """Check whether the vector is nonempty"""

    def __repr__(self) -> str: ...

    def __iter__(self) -> Iterator[TapePath]: ...

    @overload
    def __getitem__(self, arg: int, /) -> TapePath: ...

    @overload
    def __getitem__(self, arg: slice, /) -> TapePathList: ...

    def clear(self) -> None:
        """Remove all items from list."""

    def append(self, arg: TapePath, /) -> None:
        """Append ``arg`` to the end of the list."""

    def insert(self, arg0: int, arg1: TapePath, /) -> None:
        """Insert object ``arg1`` before index ``arg0``."""

    def pop(self, index: int = -1) -> TapePath:
        """Remove and return item at ``index`` (default last)."""

    def extend(self, arg: TapePathList, /) -> None:
        """Extend ``self`` by appending elements from ``arg``."""

    @overload
    def __setitem__(self, arg0: int, arg1: TapePath, /) -> None: ...

    @overload
    def __setitem__(self, arg0: slice, arg1: TapePathList, /) -> None: ...

    @overload
    def __delitem__(self, arg: int, /) -> None: ...

    @overload
    def __delitem__(self, arg: slice, /) -> None: ...

class MagneticRegionList:
    @overload
    def __init__(self) -> None:
        """Default constructor"""

    @overload
    def __init__(self, arg: MagneticRegionList, /) -> None:
        """Copy constructor"""

    @overload
    def __init__(self, arg: Iterable[MagneticRegion], /) -> None:
        """Construct from an iterable object"""

    def __len__(self) -> int: ...

    def __bool__(self) -> bool:
        """Check whether the vector is nonempty"""

    def __repr__(self) -> str: ...

    def __iter__(self) -> Iterator[MagneticRegion]: ...

    @overload
    def __getitem__(self, arg: int, /) -> MagneticRegion: ...

    @overload
    def __getitem__(self, arg: slice, /) -> MagneticRegionList: ...

    def clear(self) -> None:
        """Remove all items from list."""

    def append(self, arg: MagneticRegion, /) -> None:
        """Append ``arg`` to the end of the list."""

    def insert(self, arg0: int, arg1: MagneticRegion, /) -> None:
        """Insert object ``arg1`` before index ``arg0``."""

    def pop(self, index: int = -1) -> MagneticRegion:
        """Remove and return item at ``index`` (default last)."""

    def extend(self, arg: MagneticRegionList, /) -> None:
        """Extend ``self`` by appending elements from ``arg``."""

    @overload
    def __setitem__(self, arg0: int, arg1: MagneticRegion, /) -> None: ...

    @overload
    def __setitem__(self, arg0: slice, arg1: MagneticRegionList, /) -> None: ...

    @overload
    def __delitem__(self, arg: int, /) -> None: ...

    @overload
    def __delitem__(self, arg: slice, /) -> None: ...

class World:
    def __init__(self) -> None: ...

    @property
    def boxes(self) -> BoxList: ...

    @boxes.setter
    def boxes(self, arg: BoxList, /) -> None: ...

    @property
    def circles(self) -> CircleList: ...

    @circles.setter
    def circles(self, arg: CircleList, /) -> None: ...

    @property
    def walls(self) -> WallList: ...

    @walls.setter
    def walls(self, arg: WallList, /) -> None: ...

    @property
    def tape_width_m(self) -> float: ...

    @tape_width_m.setter
    def tape_width_m(self, arg: float, /) -> None: ...

    @property
    def tapes(self) -> TapePathList: ...

    @tapes.setter
    def tapes(self, arg: TapePathList, /) -> None: ...

    @property
    def magnetic(self) -> MagneticRegionList: ...

    @magnetic.setter
    def magnetic(self, arg: MagneticRegionList, /) -> None: ...

    @property
    def has_gps_origin(self) -> bool: ...

    @has_gps_origin.setter
    def has_gps_origin(self, arg: bool, /) -> None: ...

    @property
    def origin_lat_deg(self) -> float: ...

    @origin_lat_deg.setter
    def origin_lat_deg(self, arg: float, /) -> None: ...

    @property
    def origin_lon_deg(self) -> float: ...

    @origin_lon_deg.setter
    def origin_lon_deg(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

    def raycast(self, x: float, y: float, angle_rad: float, max_range_m: float) -> tuple[bool, float, float]:
        """-> (hit, range_m, incidence_rad): nearest obstacle along the ray."""

    def on_tape(self, x: float, y: float) -> bool: ...

    def tape_distance_m(self, x: float, y: float) -> tuple[float, float]:
        """
        -> (distance_m to the nearest tape centreline, progress 0..1 on the first)
        """

    def collides(self, x: float, y: float, yaw: float, length_m: float, width_m: float) -> bool: ...

    def clearance_m(self, x: float, y: float, yaw: float, length_m: float, width_m: float) -> float: ...

    def magnetic_deflection_rad(self, x: float, y: float) -> float: ...

class SensorNoise:
    def __init__(self) -> None: ...

    @property
    def encoder_slots(self) -> int: ...

    @encoder_slots.setter
    def encoder_slots(self, arg: int, /) -> None: ...

    @property
    def encoder_edges_per_slot(self) -> int: ...

    @encoder_edges_per_slot.setter
    def encoder_edges_per_slot(self, arg: int, /) -> None: ...

    @property
    def encoder_duty(self) -> float: ...

    @encoder_duty.setter
    def encoder_duty(self, arg: float, /) -> None: ...

    @property
    def encoder_jitter_us(self) -> float: ...

    @encoder_jitter_us.setter
    def encoder_jitter_us(self, arg: float, /) -> None: ...

    @property
    def encoder_bounce_prob(self) -> float: ...

    @encoder_bounce_prob.setter
    def encoder_bounce_prob(self, arg: float, /) -> None: ...

    @property
    def encoder_bounce_max_us(self) -> float: ...

    @encoder_bounce_max_us.setter
    def encoder_bounce_max_us(self, arg: float, /) -> None: ...

    @property
    def encoder_time_resolution_us(self) -> int: ...

    @encoder_time_resolution_us.setter
    def encoder_time_resolution_us(self, arg: int, /) -> None: ...

    @property
    def gyro_rate_hz(self) -> float: ...

    @gyro_rate_hz.setter
    def gyro_rate_hz(self, arg: float, /) -> None: ...

    @property
    def gyro_range(self) -> megarover._core.sensing.GyroRange: ...

    @gyro_range.setter
    def gyro_range(self, arg: megarover._core.sensing.GyroRange, /) -> None: ...

    @property
    def gyro_z_sign(self) -> int: ...

    @gyro_z_sign.setter
    def gyro_z_sign(self, arg: int, /) -> None: ...

    @property
    def gyro_bias_rad_s(self) -> float: ...

    @gyro_bias_rad_s.setter
    def gyro_bias_rad_s(self, arg: float, /) -> None: ...

    @property
    def gyro_bias_walk_rad_s_sqrt_s(self) -> float: ...

    @gyro_bias_walk_rad_s_sqrt_s.setter
    def gyro_bias_walk_rad_s_sqrt_s(self, arg: float, /) -> None: ...

    @property
    def gyro_noise_rad_s(self) -> float: ...

    @gyro_noise_rad_s.setter
    def gyro_noise_rad_s(self, arg: float, /) -> None: ...

    @property
    def gyro_scale_error(self) -> float: ...

    @gyro_scale_error.setter
    def gyro_scale_error(self, arg: float, /) -> None: ...

    @property
    def compass_rate_hz(self) -> float: ...

    @compass_rate_hz.setter
    def compass_rate_hz(self, arg: float, /) -> None: ...

    @property
    def declination_rad(self) -> float: ...

    @declination_rad.setter
    def declination_rad(self, arg: float, /) -> None: ...

    @property
    def field_horizontal_ut(self) -> float: ...

    @field_horizontal_ut.setter
    def field_horizontal_ut(self, arg: float, /) -> None: ...

    @property
    def field_up_ut(self) -> float: ...

    @field_up_ut.setter
    def field_up_ut(self, arg: float, /) -> None: ...

    @property
    def compass_lsb_per_ut(self) -> float: ...

    @compass_lsb_per_ut.setter
    def compass_lsb_per_ut(self, arg: float, /) -> None: ...

    @property
    def mag_forward_axis(self) -> megarover._core.sensing.MagAxis: ...

    @mag_forward_axis.setter
    def mag_forward_axis(self, arg: megarover._core.sensing.MagAxis, /) -> None: ...

    @property
    def mag_left_axis(self) -> megarover._core.sensing.MagAxis: ...

    @mag_left_axis.setter
    def mag_left_axis(self, arg: megarover._core.sensing.MagAxis, /) -> None: ...

    @property
    def mag_up_axis(self) -> megarover._core.sensing.MagAxis: ...

    @mag_up_axis.setter
    def mag_up_axis(self, arg: megarover._core.sensing.MagAxis, /) -> None: ...

    @property
    def mag_adc_min(self) -> int: ...

    @mag_adc_min.setter
    def mag_adc_min(self, arg: int, /) -> None: ...

    @property
    def mag_adc_max(self) -> int: ...

    @mag_adc_max.setter
    def mag_adc_max(self, arg: int, /) -> None: ...

    @property
    def mag_overflow_raw(self) -> int: ...

    @mag_overflow_raw.setter
    def mag_overflow_raw(self, arg: int, /) -> None: ...

    @property
    def hard_iron_forward_ut(self) -> float: ...

    @hard_iron_forward_ut.setter
    def hard_iron_forward_ut(self, arg: float, /) -> None: ...

    @property
    def hard_iron_left_ut(self) -> float: ...

    @hard_iron_left_ut.setter
    def hard_iron_left_ut(self, arg: float, /) -> None: ...

    @property
    def hard_iron_up_ut(self) -> float: ...

    @hard_iron_up_ut.setter
    def hard_iron_up_ut(self, arg: float, /) -> None: ...

    @property
    def compass_noise_ut(self) -> float: ...

    @compass_noise_ut.setter
    def compass_noise_ut(self, arg: float, /) -> None: ...

    @property
    def sonar_geometry(self) -> megarover._core.sensing.SonarGeometry: ...

    @sonar_geometry.setter
    def sonar_geometry(self, arg: megarover._core.sensing.SonarGeometry, /) -> None: ...

    @property
    def speed_of_sound_m_s(self) -> float: ...

    @speed_of_sound_m_s.setter
    def speed_of_sound_m_s(self, arg: float, /) -> None: ...

    @property
    def sonar_cone_half_angle_rad(self) -> float: ...

    @sonar_cone_half_angle_rad.setter
    def sonar_cone_half_angle_rad(self, arg: float, /) -> None: ...

    @property
    def sonar_rays(self) -> int: ...

    @sonar_rays.setter
    def sonar_rays(self, arg: int, /) -> None: ...

    @property
    def sonar_min_range_m(self) -> float: ...

    @sonar_min_range_m.setter
    def sonar_min_range_m(self, arg: float, /) -> None: ...

    @property
    def sonar_max_range_m(self) -> float: ...

    @sonar_max_range_m.setter
    def sonar_max_range_m(self, arg: float, /) -> None: ...

    @property
    def sonar_range_noise_m(self) -> float: ...

    @sonar_range_noise_m.setter
    def sonar_range_noise_m(self, arg: float, /) -> None: ...

    @property
    def sonar_specular_incidence_rad(self) -> float: ...

    @sonar_specular_incidence_rad.setter
    def sonar_specular_incidence_rad(self, arg: float, /) -> None: ...

    @property
    def sonar_specular_miss_prob(self) -> float: ...

    @sonar_specular_miss_prob.setter
    def sonar_specular_miss_prob(self, arg: float, /) -> None: ...

    @property
    def sonar_no_echo_us(self) -> int: ...

    @sonar_no_echo_us.setter
    def sonar_no_echo_us(self, arg: int, /) -> None: ...

    @property
    def sonar_max_pulse_us(self) -> int: ...

    @sonar_max_pulse_us.setter
    def sonar_max_pulse_us(self, arg: int, /) -> None: ...

    @property
    def sonar_rise_timeout_us(self) -> int: ...

    @sonar_rise_timeout_us.setter
    def sonar_rise_timeout_us(self, arg: int, /) -> None: ...

    @property
    def sonar_crosstalk_prob(self) -> float: ...

    @sonar_crosstalk_prob.setter
    def sonar_crosstalk_prob(self, arg: float, /) -> None: ...

    @property
    def sonar_trigger_delay_us(self) -> int: ...

    @sonar_trigger_delay_us.setter
    def sonar_trigger_delay_us(self, arg: int, /) -> None: ...

    @property
    def ir_forward_m(self) -> float: ...

    @ir_forward_m.setter
    def ir_forward_m(self, arg: float, /) -> None: ...

    @property
    def ir_lateral_m(self) -> float: ...

    @ir_lateral_m.setter
    def ir_lateral_m(self, arg: float, /) -> None: ...

    @property
    def ir_footprint_radius_m(self) -> float: ...

    @ir_footprint_radius_m.setter
    def ir_footprint_radius_m(self, arg: float, /) -> None: ...

    @property
    def ir_threshold(self) -> float: ...

    @ir_threshold.setter
    def ir_threshold(self, arg: float, /) -> None: ...

    @property
    def ir_ambient_walk_per_sqrt_s(self) -> float: ...

    @ir_ambient_walk_per_sqrt_s.setter
    def ir_ambient_walk_per_sqrt_s(self, arg: float, /) -> None: ...

    @property
    def ir_ambient_max(self) -> float: ...

    @ir_ambient_max.setter
    def ir_ambient_max(self, arg: float, /) -> None: ...

    @property
    def ir_rate_hz(self) -> float: ...

    @ir_rate_hz.setter
    def ir_rate_hz(self, arg: float, /) -> None: ...

    @property
    def gps_rate_hz(self) -> float: ...

    @gps_rate_hz.setter
    def gps_rate_hz(self, arg: float, /) -> None: ...

    @property
    def gps_baud(self) -> int: ...

    @gps_baud.setter
    def gps_baud(self, arg: int, /) -> None: ...

    @property
    def gps_latency_ms(self) -> float: ...

    @gps_latency_ms.setter
    def gps_latency_ms(self, arg: float, /) -> None: ...

    @property
    def gps_walk_sigma_m(self) -> float: ...

    @gps_walk_sigma_m.setter
    def gps_walk_sigma_m(self, arg: float, /) -> None: ...

    @property
    def gps_walk_tau_s(self) -> float: ...

    @gps_walk_tau_s.setter
    def gps_walk_tau_s(self, arg: float, /) -> None: ...

    @property
    def gps_white_sigma_m(self) -> float: ...

    @gps_white_sigma_m.setter
    def gps_white_sigma_m(self, arg: float, /) -> None: ...

    @property
    def gps_multipath_prob(self) -> float: ...

    @gps_multipath_prob.setter
    def gps_multipath_prob(self, arg: float, /) -> None: ...

    @property
    def gps_multipath_jump_m(self) -> float: ...

    @gps_multipath_jump_m.setter
    def gps_multipath_jump_m(self, arg: float, /) -> None: ...

    @property
    def gps_multipath_duration_s(self) -> float: ...

    @gps_multipath_duration_s.setter
    def gps_multipath_duration_s(self, arg: float, /) -> None: ...

    @property
    def gps_outage_sends_invalid(self) -> bool: ...

    @gps_outage_sends_invalid.setter
    def gps_outage_sends_invalid(self, arg: bool, /) -> None: ...

    @property
    def gps_speed_sigma_m_s(self) -> float: ...

    @gps_speed_sigma_m_s.setter
    def gps_speed_sigma_m_s(self, arg: float, /) -> None: ...

    @property
    def gps_satellites(self) -> int: ...

    @gps_satellites.setter
    def gps_satellites(self, arg: int, /) -> None: ...

    @property
    def gps_hdop(self) -> float: ...

    @gps_hdop.setter
    def gps_hdop(self, arg: float, /) -> None: ...

    @property
    def gps_altitude_m(self) -> float: ...

    @gps_altitude_m.setter
    def gps_altitude_m(self, arg: float, /) -> None: ...

    @property
    def gps_geoid_m(self) -> float: ...

    @gps_geoid_m.setter
    def gps_geoid_m(self, arg: float, /) -> None: ...

    @property
    def gps_utc_start_s(self) -> float: ...

    @gps_utc_start_s.setter
    def gps_utc_start_s(self, arg: float, /) -> None: ...

    @property
    def gps_day(self) -> int: ...

    @gps_day.setter
    def gps_day(self, arg: int, /) -> None: ...

    @property
    def gps_month(self) -> int: ...

    @gps_month.setter
    def gps_month(self, arg: int, /) -> None: ...

    @property
    def gps_year(self) -> int: ...

    @gps_year.setter
    def gps_year(self, arg: int, /) -> None: ...

    def __repr__(self) -> str: ...

class FaultWindow:
    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, start_s: float = 0.0, end_s: float = 0.0) -> None: ...

    @property
    def start_s(self) -> float: ...

    @start_s.setter
    def start_s(self, arg: float, /) -> None: ...

    @property
    def end_s(self) -> float: ...

    @end_s.setter
    def end_s(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

    def contains(self, t_s: float) -> bool: ...

class GpsJumpWindow:
    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, start_s: float = 0.0, end_s: float = 0.0, dx_m: float = 0.0, dy_m: float = 0.0) -> None: ...

    @property
    def start_s(self) -> float: ...

    @start_s.setter
    def start_s(self, arg: float, /) -> None: ...

    @property
    def end_s(self) -> float: ...

    @end_s.setter
    def end_s(self, arg: float, /) -> None: ...

    @property
    def dx_m(self) -> float: ...

    @dx_m.setter
    def dx_m(self, arg: float, /) -> None: ...

    @property
    def dy_m(self) -> float: ...

    @dy_m.setter
    def dy_m(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

class SonarDropoutWindow:
    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, start_s: float = 0.0, end_s: float = 0.0, sonar: int = -1) -> None: ...

    @property
    def start_s(self) -> float: ...

    @start_s.setter
    def start_s(self, arg: float, /) -> None: ...

    @property
    def end_s(self) -> float: ...

    @end_s.setter
    def end_s(self, arg: float, /) -> None: ...

    @property
    def sonar(self) -> int: ...

    @sonar.setter
    def sonar(self, arg: int, /) -> None: ...

    def __repr__(self) -> str: ...

class FaultWindowList:
    @overload
    def __init__(self) -> None:
        """Default constructor"""

    @overload
    def __init__(self, arg: FaultWindowList, /) -> None:
        """Copy constructor"""

    @overload
    def __init__(self, arg: Iterable[FaultWindow], /) -> None:
        """Construct from an iterable object"""

    def __len__(self) -> int: ...

    def __bool__(self) -> bool:
        """Check whether the vector is nonempty"""

    def __repr__(self) -> str: ...

    def __iter__(self) -> Iterator[FaultWindow]: ...

    @overload
    def __getitem__(self, arg: int, /) -> FaultWindow: ...

    @overload
    def __getitem__(self, arg: slice, /) -> FaultWindowList: ...

    def clear(self) -> None:
        """Remove all items from list."""

    def append(self, arg: FaultWindow, /) -> None:
        """Append ``arg`` to the end of the list."""

    def insert(self, arg0: int, arg1: FaultWindow, /) -> None:
        """Insert object ``arg1`` before index ``arg0``."""

    def pop(self, index: int = -1) -> FaultWindow:
        """Remove and return item at ``index`` (default last)."""

    def extend(self, arg: FaultWindowList, /) -> None:
        """Extend ``self`` by appending elements from ``arg``."""

    @overload
    def __setitem__(self, arg0: int, arg1: FaultWindow, /) -> None: ...

    @overload
    def __setitem__(self, arg0: slice, arg1: FaultWindowList, /) -> None: ...

    @overload
    def __delitem__(self, arg: int, /) -> None: ...

    @overload
    def __delitem__(self, arg: slice, /) -> None: ...

class GpsJumpWindowList:
    @overload
    def __init__(self) -> None:
        """Default constructor"""

    @overload
    def __init__(self, arg: GpsJumpWindowList, /) -> None:
        """Copy constructor"""

    @overload
    def __init__(self, arg: Iterable[GpsJumpWindow], /) -> None:
        """Construct from an iterable object"""

    def __len__(self) -> int: ...

    def __bool__(self) -> bool:
        """Check whether the vector is nonempty"""

    def __repr__(self) -> str: ...

    def __iter__(self) -> Iterator[GpsJumpWindow]: ...

    @overload
    def __getitem__(self, arg: int, /) -> GpsJumpWindow: ...

    @overload
    def __getitem__(self, arg: slice, /) -> GpsJumpWindowList: ...

    def clear(self) -> None:
        """Remove all items from list."""

    def append(self, arg: GpsJumpWindow, /) -> None:
        """Append ``arg`` to the end of the list."""

    def insert(self, arg0: int, arg1: GpsJumpWindow, /) -> None:
        """Insert object ``arg1`` before index ``arg0``."""

    def pop(self, index: int = -1) -> GpsJumpWindow:
        """Remove and return item at ``index`` (default last)."""

    def extend(self, arg: GpsJumpWindowList, /) -> None:
        """Extend ``self`` by appending elements from ``arg``."""

    @overload
    def __setitem__(self, arg0: int, arg1: GpsJumpWindow, /) -> None: ...

    @overload
    def __setitem__(self, arg0: slice, arg1: GpsJumpWindowList, /) -> None: ...

    @overload
    def __delitem__(self, arg: int, /) -> None: ...

    @overload
    def __delitem__(self, arg: slice, /) -> None: ...

class SonarDropoutWindowList:
    @overload
    def __init__(self) -> None:
        """Default constructor"""

    @overload
    def __init__(self, arg: SonarDropoutWindowList, /) -> None:
        """Copy constructor"""

    @overload
    def __init__(self, arg: Iterable[SonarDropoutWindow], /) -> None:
        """Construct from an iterable object"""

    def __len__(self) -> int: ...

    def __bool__(self) -> bool:
        """Check whether the vector is nonempty"""

    def __repr__(self) -> str: ...

    def __iter__(self) -> Iterator[SonarDropoutWindow]: ...

    @overload
    def __getitem__(self, arg: int, /) -> SonarDropoutWindow: ...

    @overload
    def __getitem__(self, arg: slice, /) -> SonarDropoutWindowList: ...

    def clear(self) -> None:
        """Remove all items from list."""

    def append(self, arg: SonarDropoutWindow, /) -> None:
        """Append ``arg`` to the end of the list."""

    def insert(self, arg0: int, arg1: SonarDropoutWindow, /) -> None:
        """Insert object ``arg1`` before index ``arg0``."""

    def pop(self, index: int = -1) -> SonarDropoutWindow:
        """Remove and return item at ``index`` (default last)."""

    def extend(self, arg: SonarDropoutWindowList, /) -> None:
        """Extend ``self`` by appending elements from ``arg``."""

    @overload
    def __setitem__(self, arg0: int, arg1: SonarDropoutWindow, /) -> None: ...

    @overload
    def __setitem__(self, arg0: slice, arg1: SonarDropoutWindowList, /) -> None: ...

    @overload
    def __delitem__(self, arg: int, /) -> None: ...

    @overload
    def __delitem__(self, arg: slice, /) -> None: ...

class SensorFaults:
    def __init__(self) -> None: ...

    @property
    def gyro_freeze(self) -> FaultWindowList: ...

    @gyro_freeze.setter
    def gyro_freeze(self, arg: FaultWindowList, /) -> None: ...

    @property
    def gps_outage(self) -> FaultWindowList: ...

    @gps_outage.setter
    def gps_outage(self, arg: FaultWindowList, /) -> None: ...

    @property
    def gps_jump(self) -> GpsJumpWindowList: ...

    @gps_jump.setter
    def gps_jump(self, arg: GpsJumpWindowList, /) -> None: ...

    @property
    def sonar_dropout(self) -> SonarDropoutWindowList: ...

    @sonar_dropout.setter
    def sonar_dropout(self, arg: SonarDropoutWindowList, /) -> None: ...

    def __repr__(self) -> str: ...

class SimConfig:
    def __init__(self) -> None: ...

    @property
    def duration_s(self) -> float: ...

    @duration_s.setter
    def duration_s(self, arg: float, /) -> None: ...

    @property
    def physics_dt_s(self) -> float: ...

    @physics_dt_s.setter
    def physics_dt_s(self, arg: float, /) -> None: ...

    @property
    def board_period_s(self) -> float: ...

    @board_period_s.setter
    def board_period_s(self, arg: float, /) -> None: ...

    @property
    def seed(self) -> int: ...

    @seed.setter
    def seed(self, arg: int, /) -> None: ...

    @property
    def plant(self) -> megarover._core.sim.PlantParams: ...

    @plant.setter
    def plant(self, arg: megarover._core.sim.PlantParams, /) -> None: ...

    @property
    def friction(self) -> megarover._core.sim.FrictionModel: ...

    @friction.setter
    def friction(self, arg: megarover._core.sim.FrictionModel, /) -> None: ...

    @property
    def initial(self) -> megarover._core.sim.PlantState: ...

    @initial.setter
    def initial(self, arg: megarover._core.sim.PlantState, /) -> None: ...

    @property
    def board(self) -> megarover._core.app.BoardConfig: ...

    @board.setter
    def board(self, arg: megarover._core.app.BoardConfig, /) -> None: ...

    @property
    def sensor_board(self) -> megarover._core.app.SensorBoardParams: ...

    @sensor_board.setter
    def sensor_board(self, arg: megarover._core.app.SensorBoardParams, /) -> None: ...

    @property
    def motor_board(self) -> megarover._core.app.MotorBoardParams: ...

    @motor_board.setter
    def motor_board(self, arg: megarover._core.app.MotorBoardParams, /) -> None: ...

    @property
    def world(self) -> World: ...

    @world.setter
    def world(self, arg: World, /) -> None: ...

    @property
    def noise(self) -> SensorNoise: ...

    @noise.setter
    def noise(self, arg: SensorNoise, /) -> None: ...

    @property
    def sensor_faults(self) -> SensorFaults: ...

    @sensor_faults.setter
    def sensor_faults(self, arg: SensorFaults, /) -> None: ...

    @property
    def link(self) -> LinkParams: ...

    @link.setter
    def link(self, arg: LinkParams, /) -> None: ...

    @property
    def record_period_s(self) -> float: ...

    @record_period_s.setter
    def record_period_s(self, arg: float, /) -> None: ...

    @property
    def record_log(self) -> bool: ...

    @record_log.setter
    def record_log(self, arg: bool, /) -> None: ...

    @property
    def robot_length_m(self) -> float: ...

    @robot_length_m.setter
    def robot_length_m(self, arg: float, /) -> None: ...

    @property
    def robot_width_m(self) -> float: ...

    @robot_width_m.setter
    def robot_width_m(self, arg: float, /) -> None: ...

    @property
    def target_tolerance_m(self) -> float: ...

    @target_tolerance_m.setter
    def target_tolerance_m(self, arg: float, /) -> None: ...

    @property
    def stop_on_collision(self) -> bool: ...

    @stop_on_collision.setter
    def stop_on_collision(self, arg: bool, /) -> None: ...

    @property
    def stop_after_reached_s(self) -> float: ...

    @stop_after_reached_s.setter
    def stop_after_reached_s(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

def validate(config: SimConfig) -> None:
    """Raise ValueError naming the first bad SimConfig field."""

def world_target_m(config: SimConfig) -> tuple[float, float]:
    """
    -> (x_m, y_m): the target in the world frame, as the motor board places it.
    """

def run(config: SimConfig, progress: Callable[[float, float], None] | None = None, progress_period_s: float = 1.0) -> dict:
    """
    run(config, progress=None, progress_period_s=1.0) -> dict

    One closed-loop SITL run of the real boards. progress(t_s, duration_s) is called every
    progress_period_s of simulated time (the GIL is released in between). Keys:
      arrays (numpy, one sample per record_period_s, final state last): t_s, x_m, y_m, yaw_rad,
        v_left_m_s, v_right_m_s (truth), est_x_m, est_y_m, est_yaw_rad (motor board, world frame),
        pwm_left, pwm_right, dir_left, dir_right (uint8; dir 0 release 1 forward 2 backward 3 brake),
        failsafe, line_bits (L<<2|M<<1|R), guidance_state, clearance_m, tape_distance_m (at the IR bar),
        tape_progress, target_distance_m, gyro_rate_rad_s, fused_yaw_rad, sonar_left_m,
        sonar_middle_m, sonar_right_m (NaN unless ok)
      events: list of (t_s, kind, detail); log_lines: the SD log (header first)
      counters (int): collisions, failsafe_events, escapes, line_lost_events, frames_sent,
        frames_lost, frames_corrupted, frames_rejected, frames_accepted, status_rejected,
        corrupted_accepted, control_steps, log_rows; frames_rejected_by_reason (dict);
        link_to_motor, link_to_sensor (dict of LinkStats fields + dropped)
      outcome: reached, reached_time_s, collided, collision_time_s, line_result ('end'|'lost'|''),
        end_time_s, end_reason ('duration'|'collision'|'reached'|'line_end'|'line_lost'),
        target_x_m, target_y_m, est_offset_x_m, est_offset_y_m, wall_time_s, real_time_factor,
        cpu_time_s (CPU time of the running thread)
    """

class Stepper:
    """Step-by-step run: advance(until_s) in chunks, then result()."""

    def __init__(self, config: SimConfig) -> None: ...

    def advance(self, until_s: float) -> bool:
        """
        Run until simulated time until_s or the end; True while the run goes on.
        """

    @property
    def finished(self) -> bool: ...

    @property
    def time_s(self) -> float: ...

    @property
    def config(self) -> SimConfig: ...

    def result(self) -> dict:
        """The result so far (same keys as run(); complete once finished)."""
