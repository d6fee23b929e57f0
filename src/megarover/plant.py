"""The vehicle model: the corrected Yu et al. skid-steer dynamics of MODEL.md, in C++.

``Plant`` steps one rover; ``simulate_open_loop`` runs a whole command sequence in C++ and returns
numpy arrays. Units are SI and carried in the names; yaw is CCW from East (continuous, not wrapped).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from megarover import _core

_sim = _core.sim
PlantParams = _sim.PlantParams
PlantState = _sim.PlantState

#: Friction models: rolling resistance only (the seed as listed), the full shear-stress
#: quadrature, or its precomputed table.
FRICTION_MODELS = ("none", "full", "table")

PWM_RANGE = (0.0, 255.0)


def friction_model(name: str) -> Any:
    """The C++ enum for a friction model name; ValueError for an unknown one."""
    if name not in FRICTION_MODELS:
        raise ValueError(f"friction = {name!r} is not one of {', '.join(FRICTION_MODELS)}")
    return getattr(_sim.FrictionModel, name)


def param_table() -> list[dict[str, Any]]:
    """Every vehicle parameter: name, unit, allowed range, default and meaning."""
    return list(_sim.param_table())


def make_params(**overrides: float) -> PlantParams:
    """Seed parameters with overrides by name; ValueError names an unknown or out-of-range one."""
    params = PlantParams()
    known = {row["name"]: row for row in param_table()}
    for name, value in overrides.items():
        if name not in known:
            raise ValueError(f"unknown vehicle parameter {name!r} (known: {', '.join(sorted(known))})")
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{name} = {value!r} is not a number ({known[name]['range']})") from None
        setattr(params, name, value)
    _sim.validate(params)
    return params


def _check_pwm(name: str, value: float) -> float:
    try:
        pwm = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} is not a number (allowed range [0, 255])") from None
    if not (PWM_RANGE[0] <= pwm <= PWM_RANGE[1]):  # also rejects NaN
        raise ValueError(f"{name} = {value!r} is outside the allowed range [0, 255]")
    return pwm


def _check_direction(name: str, value: int) -> int:
    if value not in (1, -1):
        raise ValueError(f"{name} = {value!r} must be +1 (forward) or -1 (reverse)")
    return int(value)


def _check_positive(name: str, value: float) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} is not a number (must be > 0)") from None
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"{name} = {value!r} must be a finite number > 0")
    return x


class Plant:
    """One simulated rover (ground truth): wheel speeds and pose under PWM commands.

    Args:
        params: vehicle parameters (seed values when omitted).
        friction: ``"full"`` (default), ``"table"`` or ``"none"``.
        state: initial state (at rest at the origin facing East when omitted).
    """

    def __init__(self, params: PlantParams | None = None, friction: str = "full",
                 state: PlantState | None = None) -> None:
        self._plant = _sim.SkidSteerPlant(params if params is not None else PlantParams(),
                                          friction_model(friction))
        self.friction = friction
        if state is not None:
            self._plant.reset(state)

    def step(self, pwm_left: float, pwm_right: float, dt_s: float = 1e-3, *, dir_left: int = 1,
             dir_right: int = 1, release_left: bool = False, release_right: bool = False) -> PlantState:
        """Advance by dt_s with the commands held; returns the new state."""
        left = _sim.SideCommand(_check_pwm("pwm_left", pwm_left), _check_direction("dir_left", dir_left),
                                bool(release_left))
        right = _sim.SideCommand(_check_pwm("pwm_right", pwm_right), _check_direction("dir_right", dir_right),
                                 bool(release_right))
        self._plant.step(left, right, _check_positive("dt_s", dt_s))
        return self._plant.state

    @property
    def state(self) -> PlantState:
        return self._plant.state

    def reset(self, state: PlantState) -> None:
        self._plant.reset(state)

    @property
    def params(self) -> PlantParams:
        return self._plant.params

    def speed_m_s(self) -> float:
        return self._plant.speed_m_s()

    def yaw_rate_rad_s(self) -> float:
        return self._plant.yaw_rate_rad_s()

    def contact_forces(self) -> Any:
        """Shear forces at the current state (full quadrature), per side: longitudinal, lateral, M_z."""
        return self._plant.contact_forces()


@dataclass(frozen=True)
class OpenLoopResult:
    """Trace of an open-loop run: n + 1 samples from the initial state, SI units."""

    time_s: np.ndarray
    omega_left_rad_s: np.ndarray
    omega_right_rad_s: np.ndarray
    v_left_m_s: np.ndarray
    v_right_m_s: np.ndarray
    speed_m_s: np.ndarray
    yaw_rate_rad_s: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    yaw_rad: np.ndarray
    substeps: np.ndarray
    friction: str

    @property
    def t95_s(self) -> float | None:
        """Time to reach 95 % of the final speed (linear interpolation); None if it ends at rest."""
        speed = np.abs(self.speed_m_s)
        final = speed[-1]
        if final < 1e-6:
            return None
        above = np.nonzero(speed >= 0.95 * final)[0]
        k = int(above[0])
        if k == 0:
            return 0.0
        a, b = speed[k - 1], speed[k]
        t0, t1 = self.time_s[k - 1], self.time_s[k]
        return float(t0 + (0.95 * final - a) / (b - a) * (t1 - t0))

    def final(self) -> dict[str, float | None]:
        """The final state, as ``megarover model --json`` prints it."""
        yaw = float(self.yaw_rad[-1])
        return {
            "v_left_m_s": float(self.v_left_m_s[-1]),
            "v_right_m_s": float(self.v_right_m_s[-1]),
            "speed_m_s": float(self.speed_m_s[-1]),
            "yaw_rate_rad_s": float(self.yaw_rate_rad_s[-1]),
            "x_m": float(self.x_m[-1]),
            "y_m": float(self.y_m[-1]),
            "yaw_rad": math.atan2(math.sin(yaw), math.cos(yaw)),
            "yaw_total_rad": yaw,
            "t95_s": self.t95_s,
        }


def _commands(name: str, pwm: float | Sequence[float] | np.ndarray, direction: int, release: bool,
              steps: int) -> list[Any]:
    values = np.atleast_1d(np.asarray(pwm, dtype=object))
    if values.ndim != 1 or len(values) not in (1, steps):
        raise ValueError(f"{name} must be one PWM value or one per step ({steps} values), got {len(values)}")
    d = _check_direction(f"dir_{name.split('_')[-1]}", direction)
    return [_sim.SideCommand(_check_pwm(name, v), d, bool(release)) for v in values]


def simulate_open_loop(pwm_left: float | Sequence[float] | np.ndarray,
                       pwm_right: float | Sequence[float] | np.ndarray,
                       duration_s: float, dt_s: float = 1e-3, friction: str = "full",
                       params: PlantParams | None = None, *, dir_left: int = 1, dir_right: int = 1,
                       release: bool = False, initial: PlantState | None = None) -> OpenLoopResult:
    """Run the vehicle model with PWM commands (held, or one per step) and return its trace.

    Args:
        pwm_left, pwm_right: PWM 0..255, a number or an array of ``round(duration_s / dt_s)`` values.
        duration_s: simulated time [s]; dt_s: physics step [s].
        friction: ``"full"``, ``"table"`` or ``"none"``.
        dir_left, dir_right: +1 forward, -1 reverse. release: coast instead of braking at 0 V.
    """
    model = friction_model(friction)
    duration_s = _check_positive("duration_s", duration_s)
    dt_s = _check_positive("dt_s", dt_s)
    steps = round(duration_s / dt_s)
    if steps < 1:
        raise ValueError(f"duration_s = {duration_s} is shorter than one step dt_s = {dt_s}")
    if steps > 50_000_000:
        raise ValueError(f"duration_s / dt_s = {steps} steps is more than 50 million")
    params = params if params is not None else PlantParams()
    trace = _sim.simulate_open_loop(params, model, _commands("pwm_left", pwm_left, dir_left, release, steps),
                                    _commands("pwm_right", pwm_right, dir_right, release, steps), steps,
                                    dt_s, initial if initial is not None else PlantState())
    r = params.wheel_radius_m
    wl, wr = trace["omega_left_rad_s"], trace["omega_right_rad_s"]
    return OpenLoopResult(
        time_s=trace["time_s"], omega_left_rad_s=wl, omega_right_rad_s=wr,
        v_left_m_s=r * wl, v_right_m_s=r * wr, speed_m_s=0.5 * r * (wl + wr),
        yaw_rate_rad_s=r * (wr - wl) / (params.alpha * params.track_m),
        x_m=trace["x_m"], y_m=trace["y_m"], yaw_rad=trace["yaw_rad"], substeps=trace["substeps"],
        friction=friction,
    )
