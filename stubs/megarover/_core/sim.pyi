"""Vehicle model and simulator (host only)"""

from collections.abc import Sequence
import enum
from typing import overload


class FrictionModel(enum.Enum):
    none = 0

    full = 1

    table = 2

class PlantParams:
    def __init__(self) -> None: ...

    @property
    def mass_kg(self) -> float:
        """vehicle mass m"""

    @mass_kg.setter
    def mass_kg(self, arg: float, /) -> None: ...

    @property
    def wheel_radius_m(self) -> float:
        """wheel radius r"""

    @wheel_radius_m.setter
    def wheel_radius_m(self, arg: float, /) -> None: ...

    @property
    def track_m(self) -> float:
        """track B, wheel centre to wheel centre"""

    @track_m.setter
    def track_m(self, arg: float, /) -> None: ...

    @property
    def patch_width_m(self) -> float:
        """contact patch (wheel) width b"""

    @patch_width_m.setter
    def patch_width_m(self, arg: float, /) -> None: ...

    @property
    def patch_span_m(self) -> float:
        """outer span L_p of the two patches of one side"""

    @patch_span_m.setter
    def patch_span_m(self, arg: float, /) -> None: ...

    @property
    def patch_gap_m(self) -> float:
        """inner gap C_p between the two patches (< L_p)"""

    @patch_gap_m.setter
    def patch_gap_m(self, arg: float, /) -> None: ...

    @property
    def body_length_m(self) -> float:
        """body length l_v"""

    @body_length_m.setter
    def body_length_m(self, arg: float, /) -> None: ...

    @property
    def yaw_inertia_kg_m2(self) -> float:
        """yaw inertia I about the CG"""

    @yaw_inertia_kg_m2.setter
    def yaw_inertia_kg_m2(self, arg: float, /) -> None: ...

    @property
    def wheel_inertia_kg_m2(self) -> float:
        """wheel + reflected rotor inertia J_w per side"""

    @wheel_inertia_kg_m2.setter
    def wheel_inertia_kg_m2(self, arg: float, /) -> None: ...

    @property
    def stall_torque_n_m_per_v(self) -> float:
        """stall torque per volt k_tau, per motor"""

    @stall_torque_n_m_per_v.setter
    def stall_torque_n_m_per_v(self, arg: float, /) -> None: ...

    @property
    def no_load_speed_rad_s_per_v(self) -> float:
        """no-load speed per volt k_omega"""

    @no_load_speed_rad_s_per_v.setter
    def no_load_speed_rad_s_per_v(self, arg: float, /) -> None: ...

    @property
    def motors_per_side(self) -> float:
        """motors per side n_m"""

    @motors_per_side.setter
    def motors_per_side(self, arg: float, /) -> None: ...

    @property
    def motor_torque_limit_n_m(self) -> float:
        """per-motor torque (current) limit, 0 = none"""

    @motor_torque_limit_n_m.setter
    def motor_torque_limit_n_m(self, arg: float, /) -> None: ...

    @property
    def rolling_resistance_coeff(self) -> float:
        """rolling-resistance coefficient mu_r"""

    @rolling_resistance_coeff.setter
    def rolling_resistance_coeff(self, arg: float, /) -> None: ...

    @property
    def friction_coeff(self) -> float:
        """friction coefficient mu"""

    @friction_coeff.setter
    def friction_coeff(self, arg: float, /) -> None: ...

    @property
    def shear_modulus_m(self) -> float:
        """shear modulus K (a length)"""

    @shear_modulus_m.setter
    def shear_modulus_m(self, arg: float, /) -> None: ...

    @property
    def alpha(self) -> float:
        """kinematic slip parameter alpha"""

    @alpha.setter
    def alpha(self, arg: float, /) -> None: ...

    @property
    def gravity_m_s2(self) -> float:
        """gravity g"""

    @gravity_m_s2.setter
    def gravity_m_s2(self, arg: float, /) -> None: ...

    @property
    def stiction_speed_rad_s(self) -> float:
        """rolling-resistance ramp / stiction band"""

    @stiction_speed_rad_s.setter
    def stiction_speed_rad_s(self, arg: float, /) -> None: ...

    def patch_length_m(self) -> float: ...

    def contact_pressure_pa(self) -> float: ...

    def rolling_force_per_side_n(self) -> float: ...

    def motor_damping_n_m_s(self) -> float: ...

    def __repr__(self) -> str: ...

def param_table() -> list: ...

def validate(params: PlantParams) -> None: ...

class SideCommand:
    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, pwm: float, direction: int = 1, release: bool = False) -> None: ...

    @property
    def pwm(self) -> float: ...

    @pwm.setter
    def pwm(self, arg: float, /) -> None: ...

    @property
    def direction(self) -> int: ...

    @direction.setter
    def direction(self, arg: int, /) -> None: ...

    @property
    def release(self) -> bool: ...

    @release.setter
    def release(self, arg: bool, /) -> None: ...

class PlantState:
    def __init__(self) -> None: ...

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
    def omega_left_rad_s(self) -> float: ...

    @omega_left_rad_s.setter
    def omega_left_rad_s(self, arg: float, /) -> None: ...

    @property
    def omega_right_rad_s(self) -> float: ...

    @omega_right_rad_s.setter
    def omega_right_rad_s(self, arg: float, /) -> None: ...

    def __repr__(self) -> str: ...

class SideForces:
    @property
    def longitudinal_n(self) -> float: ...

    @property
    def lateral_n(self) -> float: ...

    @property
    def yaw_moment_n_m(self) -> float: ...

class ContactForces:
    @property
    def left(self) -> SideForces: ...

    @property
    def right(self) -> SideForces: ...

    def yaw_moment_n_m(self) -> float: ...

class ShearFriction:
    def __init__(self, params: PlantParams, nodes: int = 8) -> None: ...

    def side(self, v_m_s: float, yaw_rate_rad_s: float, omega_rad_s: float, side_sign: int) -> SideForces: ...

    def evaluate(self, omega_left_rad_s: float, omega_right_rad_s: float) -> ContactForces: ...

    def nodes(self) -> int: ...

class SkidSteerPlant:
    def __init__(self, params: PlantParams, friction: FrictionModel) -> None: ...

    def step(self, left: SideCommand, right: SideCommand, dt_s: float) -> None: ...

    def reset(self, state: PlantState) -> None: ...

    @property
    def state(self) -> PlantState: ...

    @property
    def params(self) -> PlantParams: ...

    @property
    def friction_model(self) -> FrictionModel: ...

    def speed_m_s(self) -> float: ...

    def yaw_rate_rad_s(self) -> float: ...

    def voltage(self, command: SideCommand) -> float: ...

    def contact_forces(self) -> ContactForces: ...

    def last_substeps(self) -> int: ...

def simulate_open_loop(params: PlantParams, friction: FrictionModel, left: Sequence[SideCommand], right: Sequence[SideCommand], steps: int, dt_s: float, initial: PlantState) -> dict: ...
