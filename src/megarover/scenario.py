"""Scenario files: what one closed-loop SITL run simulates (ARCHITECTURE.md "Contracts").

A scenario is a YAML (or JSON) mapping validated by the pydantic models below. ``load_scenario``
reads a file and raises :class:`ScenarioError`, whose message is ONE line naming the file, the key
path (``world.obstacles[1].box.size_m``) and the reason. ``scenario_json_schema`` gives the JSON
schema that ``megarover schema`` prints.

Coordinates are world ENU metres (x East, y North); yaw is CCW from East in degrees in the file.
The target ``{x_m, y_m}`` is a point of the world map (not of the robot frame); the run hands the
boards the equivalent relative target (x ahead, y left of the start pose).

Unknown keys are errors everywhere, so that a typo never silently falls back to a default. Keys
beyond the contract's minimum are documented in docs/user-guide.md: ``description``, ``seed``,
``friction``, ``variants``, ``noise``, ``link``, ``sim``, ``expect``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, Literal, get_args, get_origin

import yaml
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

__all__ = [
    "FAULT_KINDS",
    "OBSTACLE_KINDS",
    "OUTCOMES",
    "SUMMARY_KEYS",
    "Scenario",
    "ScenarioError",
    "bundled_scenario",
    "bundled_scenarios",
    "load_scenario",
    "parse_scenario",
    "scenario_json_schema",
]

#: Outcomes a run can end with (summary.json "outcome").
OUTCOMES = ("reached", "completed", "collision", "timeout", "lost", "stopped")

#: The keys of summary.json, in order (ARCHITECTURE.md "Contracts"); sitl.py adds extra keys after them.
SUMMARY_KEYS = (
    "scenario", "mode", "outcome", "reached_target", "collisions", "time_s", "final_distance_m",
    "path_length_m", "min_clearance_m", "localisation_error_rms_m", "localisation_error_final_m",
    "line_cross_track_rms_m", "line_cross_track_max_m", "line_lost_s", "line_progress", "sim_time_s",
    "wall_time_s", "real_time_factor",
)
#: Extra summary keys (after SUMMARY_KEYS) that ``expect`` may also bound.
SUMMARY_EXTRA_KEYS = (
    "seed", "observer", "guidance", "failsafe_events", "failsafe_time_s", "max_failsafe_latency_s",
    "rejected_frames", "rejected_by_reason", "status_frames_rejected", "corrupted_frames_accepted",
    "frames_sent", "frames_lost", "frames_corrupted", "escapes", "line_lost_events",
    "localisation_error_max_m", "final_x_m", "final_y_m", "final_yaw_deg", "final_est_x_m", "final_est_y_m",
    "final_speed_m_s", "end_reason", "board_reached_s", "log_rows", "expectations_met",
    "expectation_failures",
)

OBSTACLE_KINDS = ("box", "circle", "wall")
FAULT_KINDS = ("link_blackout", "link_corruption", "gyro_freeze", "compass_disturbance", "gps_outage",
               "gps_jump", "sonar_dropout")

_SCENARIO_DIR = Path(__file__).with_name("scenarios")


class ScenarioError(ValueError):
    """An unreadable or invalid scenario file: ``str()`` is one line, ``file: key: reason``."""

    def __init__(self, file: str | Path | None, key: str, reason: str) -> None:
        self.file = str(file) if file is not None else "<scenario>"
        self.key = key
        self.reason = " ".join(reason.split())  # one line, whatever the reason text held
        where = f"{self.file}: {key}: " if key else f"{self.file}: "
        super().__init__(where + self.reason)


# ---- building blocks ---------------------------------------------------------------------------

class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)


def _a_number(value: Any) -> Any:
    # YAML turns `yes` into True and `"3"` stays a string: neither is a number a user meant.
    if isinstance(value, bool | str):
        raise PydanticCustomError("megarover", f"must be a number, not {value!r}")
    return value


Num = Annotated[float, BeforeValidator(_a_number)]
Vec2 = tuple[Num, Num]
NonNegative = Annotated[Num, Field(ge=0.0)]
Positive = Annotated[Num, Field(gt=0.0)]


def _custom(key: str, message: str) -> PydanticCustomError:
    """A validation error reported at <field path>.<key> (the error formatter appends ``key``)."""
    return PydanticCustomError("megarover", message, {"key": key})


class Pose(_Model):
    """Start pose of the robot, world ENU."""

    x_m: Num = 0.0
    y_m: Num = 0.0
    yaw_deg: Num = Field(0.0, description="CCW from East (0 = facing East, 90 = North)")


def _param_rows() -> dict[str, dict[str, Any]]:
    from megarover.plant import param_table

    return {row["name"]: row for row in param_table()}


class Robot(_Model):
    """The rover: start pose and vehicle-parameter overrides (megarover.param_table() names)."""

    pose: Pose = Pose()
    params: dict[str, float] = Field(default_factory=dict,
                                     description="vehicle parameter overrides, e.g. {mass_kg: 0.6}")

    @field_validator("params", mode="before")
    @classmethod
    def _check_params(cls, value: Any) -> Any:
        if not isinstance(value, Mapping):
            return value  # pydantic reports the type
        rows = _param_rows()
        for name, v in value.items():
            row = rows.get(name)
            if row is None:
                raise _custom(str(name), f"unknown vehicle parameter (known: {', '.join(sorted(rows))})")
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise _custom(name, f"{v!r} is not a finite number ({row['range']})")
            low_ok = v > row["min"] if row["min_exclusive"] else v >= row["min"]
            if not (low_ok and v <= row["max"]):
                raise _custom(name, f"{v!r} is outside the allowed range {row['range']}")
        return value

    @model_validator(mode="after")
    def _check_together(self) -> Robot:
        if self.params:
            from megarover.plant import make_params

            try:  # relations between parameters (e.g. patch gap < patch span)
                make_params(**self.params)
            except ValueError as exc:
                raise _custom("params", str(exc)) from None
        return self


class Target(_Model):
    """Goal of a target run: a world point ``{x_m, y_m}`` or a GPS position ``{lat_deg, lon_deg}``."""

    x_m: Num | None = None
    y_m: Num | None = None
    lat_deg: Num | None = Field(None, ge=-90.0, le=90.0)
    lon_deg: Num | None = Field(None, ge=-180.0, le=180.0)

    @model_validator(mode="after")
    def _one_form(self) -> Target:
        local = (self.x_m is not None, self.y_m is not None)
        geo = (self.lat_deg is not None, self.lon_deg is not None)
        if any(local) and any(geo):
            raise ValueError("give either {x_m, y_m} or {lat_deg, lon_deg}, not both")
        if any(local) and not all(local):
            raise ValueError("x_m and y_m go together")
        if any(geo) and not all(geo):
            raise ValueError("lat_deg and lon_deg go together")
        if not any(local) and not any(geo):
            raise ValueError("give {x_m, y_m} or {lat_deg, lon_deg}")
        return self

    @property
    def is_gps(self) -> bool:
        return self.lat_deg is not None


class GeoPoint(_Model):
    lat_deg: Num = Field(ge=-90.0, le=90.0)
    lon_deg: Num = Field(ge=-180.0, le=180.0)


class Gps(_Model):
    """Outdoor run: the GPS origin is the world point (0, 0). Absent = indoor (no GPS)."""

    origin: GeoPoint = GeoPoint(lat_deg=50.377799, lon_deg=-4.126823)


# ---- world -------------------------------------------------------------------------------------

class Box(_Model):
    center_m: Vec2
    size_m: tuple[Positive, Positive] = Field(description="length along its x axis, width [m]")
    yaw_deg: Num = 0.0


class Circle(_Model):
    center_m: Vec2
    radius_m: Positive


class Wall(_Model):
    from_m: Vec2
    to_m: Vec2

    @model_validator(mode="after")
    def _not_a_point(self) -> Wall:
        if math.dist(self.from_m, self.to_m) < 1e-6:
            raise _custom("to_m", "a wall needs two distinct end points")
        return self


def _single_key(value: Any, kinds: tuple[str, ...], what: str) -> Any:
    if not isinstance(value, Mapping):
        raise PydanticCustomError("megarover", f"{what} must be a mapping with one key: {', '.join(kinds)}")
    if len(value) != 1:
        got = ", ".join(map(str, value)) or "none"
        raise PydanticCustomError("megarover", f"{what} must have exactly one key ({', '.join(kinds)}); "
                                               f"got {got}")
    return value


class Obstacle(_Model):
    """One obstacle: ``{box: ...}``, ``{circle: ...}`` or ``{wall: ...}``."""

    model_config = ConfigDict(json_schema_extra={"minProperties": 1, "maxProperties": 1})
    box: Box | None = None
    circle: Circle | None = None
    wall: Wall | None = None

    @model_validator(mode="before")
    @classmethod
    def _one(cls, value: Any) -> Any:
        return _single_key(value, OBSTACLE_KINDS, "an obstacle")

    @property
    def kind(self) -> str:
        return next(k for k in OBSTACLE_KINDS if getattr(self, k) is not None)

    @property
    def spec(self) -> Box | Circle | Wall:
        return getattr(self, self.kind)


class Line(_Model):
    """Black tape on the floor: polylines of (x, y) points [m]."""

    width_m: Num = Field(0.05, gt=0.0, le=0.5)
    paths_m: list[Annotated[list[Vec2], Field(min_length=2)]] = Field(min_length=1)


class World(_Model):
    obstacles: list[Obstacle] = Field(default_factory=list)
    line: Line | None = None


# ---- faults ------------------------------------------------------------------------------------

class _Window(_Model):
    start_s: NonNegative
    duration_s: Positive


class LinkBlackout(_Window):
    """No frame crosses the link in either direction."""


class LinkCorruption(_Model):
    """Bytes flipped in transit (the CRC is never fixed), for the whole run or one window."""

    byte_error_rate: Num = Field(ge=0.0, le=1.0)
    start_s: NonNegative = 0.0
    duration_s: Positive | None = Field(None, description="absent = until the end of the run")


class GyroFreeze(_Window):
    """The gyro keeps answering with its last sample."""


class CompassDisturbance(_Model):
    """A region of abnormal magnetic field (the seed's room), deflecting the compass."""

    center_m: Vec2
    radius_m: Positive
    deflection_deg: Num = Field(ge=-180.0, le=180.0)
    field_scale: Num = Field(1.0, gt=0.0, le=10.0, description="horizontal field magnitude factor")


class GpsOutage(_Window):
    """The receiver reports no fix."""


class GpsJump(_Window):
    """The fixes jump by offset_m (multipath) for the window."""

    offset_m: Vec2


class SonarDropout(_Window):
    """One sonar (or all three) returns no echo."""

    sensor: Literal["left", "middle", "right", "all"]


class Fault(_Model):
    """One fault: a mapping with one key naming its kind."""

    model_config = ConfigDict(json_schema_extra={"minProperties": 1, "maxProperties": 1})
    link_blackout: LinkBlackout | None = None
    link_corruption: LinkCorruption | None = None
    gyro_freeze: GyroFreeze | None = None
    compass_disturbance: CompassDisturbance | None = None
    gps_outage: GpsOutage | None = None
    gps_jump: GpsJump | None = None
    sonar_dropout: SonarDropout | None = None

    @model_validator(mode="before")
    @classmethod
    def _one(cls, value: Any) -> Any:
        return _single_key(value, FAULT_KINDS, "a fault")

    @property
    def kind(self) -> str:
        return next(k for k in FAULT_KINDS if getattr(self, k) is not None)

    @property
    def spec(self) -> Any:
        return getattr(self, self.kind)


# ---- documented extras ---------------------------------------------------------------------------

VariantName = Literal["default", "seed"]


class Variants(_Model):
    """Seed or default algorithm of the other modules (``guidance`` is a top-level key)."""

    speed: VariantName = Field("default", description="wheel speed: seed = edges counted per 500 ms")
    heading: VariantName = Field("default", description="heading fusion: seed rule or complementary filter")
    estimator: VariantName = Field("default", description="observer: seed Euler / default exact arc")
    control: VariantName = Field("default", description="controller gains")


class Link(_Model):
    """Board-to-board transport, whole run (faults add blackouts and corruption)."""

    latency_us: int = Field(500, ge=0, le=100_000)
    frame_loss_rate: Num = Field(0.0, ge=0.0, le=1.0, description="probability a frame is lost whole")


class SimOptions(_Model):
    """How the simulator steps and records, and when a run ends early."""

    physics_dt_s: Num = Field(0.001, gt=0.0, le=0.001, description="plant step, at most the 1 ms board loop")
    record_period_s: Num = Field(0.02, gt=0.0, le=1.0)
    # The motor board stops d_min = 0.30 m short of the target by design; 0.20 m more is the
    # dead-reckoning error the seed measured after a few metres (annex "Observer").
    target_tolerance_m: Num = Field(0.5, gt=0.0, le=5.0,
                                    description="true CG within this of the target = reached [m]")
    stop_on_collision: bool = True
    stop_after_reached_s: Num | None = Field(
        2.0, ge=0.0, description="end the run this long after the target is reached (by the truth or "
                                 "by the board's own estimate); null = run on")


class Expect(_Model):
    """Expected result, checked by ``megarover run`` (summary ``expectations_met``) and the tests."""

    # One outcome or a list of them in the file; always a list after validation.
    outcome: list[Literal[OUTCOMES]] | Literal[OUTCOMES] | None = Field(  # type: ignore[valid-type]
        None, description="allowed outcomes: one, or a list")
    min: dict[str, float] = Field(default_factory=dict, description="summary key -> lower bound")
    max: dict[str, float] = Field(default_factory=dict, description="summary key -> upper bound")

    @field_validator("outcome", mode="before")
    @classmethod
    def _listify(cls, value: Any) -> Any:
        return [value] if isinstance(value, str) else value

    @field_validator("min", "max", mode="before")
    @classmethod
    def _known(cls, value: Any) -> Any:
        if isinstance(value, Mapping):
            known = SUMMARY_KEYS + SUMMARY_EXTRA_KEYS
            for key in value:
                if key not in known:
                    raise _custom(str(key), "not a summary.json key")
        return value


def sensor_noise_defaults() -> dict[str, bool | int | float] | None:
    """Settable fields of the simulator's SensorNoise and their defaults (numbers and flags only),
    or None while the simulator is not built into megarover._core."""
    try:
        from megarover import _core

        noise = _core.sitl.SensorNoise()
    except (ImportError, AttributeError):
        return None
    out: dict[str, bool | int | float] = {}
    for name in dir(noise):
        if name.startswith("_"):
            continue
        value = getattr(noise, name)
        if isinstance(value, bool | int | float):
            out[name] = value
    return out


def _check_noise_value(name: str, value: Any, default: bool | int | float) -> None:
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise _custom(name, f"{value!r} is not true/false")
        return
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise _custom(name, f"{value!r} is not a finite number")
    if isinstance(default, int) and value != int(value):
        raise _custom(name, f"{value!r} is not a whole number")
    # Ranges are the simulator's to check (it names the field when the run starts).


# ---- the scenario --------------------------------------------------------------------------------

class Scenario(_Model):
    """One closed-loop run: robot, task, world, faults (see docs/user-guide.md)."""

    model_config = ConfigDict(title="megarover scenario")

    name: str = Field(min_length=1, max_length=80, pattern=r"^[A-Za-z0-9][A-Za-z0-9_. -]*$")
    description: str = ""
    mode: Literal["target", "line"]
    duration_s: Num = Field(gt=0.0, le=7200.0)
    seed: int = Field(1, ge=0, lt=2**63, description="random seed of the sensors and the link")
    friction: Literal["full", "table", "none"] = "full"
    robot: Robot = Robot()
    observer: Literal["dead_reckoning", "kalman", "ekf", "locator"] = "dead_reckoning"
    guidance: VariantName = "default"
    variants: Variants = Variants()
    target: Target | None = None
    gps: Gps | None = None
    world: World = World()
    faults: list[Fault] = Field(default_factory=list)
    noise: dict[str, float | bool] = Field(default_factory=dict,
                                           description="sensor-model overrides by SensorNoise field name")
    link: Link = Link()
    sim: SimOptions = SimOptions()
    expect: Expect | None = None

    @field_validator("noise", mode="before")
    @classmethod
    def _check_noise(cls, value: Any) -> Any:
        if isinstance(value, Mapping):
            defaults = sensor_noise_defaults()
            if defaults is not None:
                for key, v in value.items():
                    if key not in defaults:
                        known = ", ".join(sorted(defaults))
                        raise _custom(str(key), f"unknown sensor-noise setting (known: {known})")
                    _check_noise_value(key, v, defaults[key])
        return value

    @model_validator(mode="after")
    def _check_task(self) -> Scenario:
        if self.mode == "target" and self.target is None:
            raise _custom("target", "a target run needs a target: {x_m, y_m} or {lat_deg, lon_deg}")
        if self.mode == "line" and self.world.line is None:
            raise _custom("world.line", "a line run needs world.line with at least one path")
        if self.target is not None and self.target.is_gps and self.gps is None:
            raise _custom("target", "a GPS target needs gps.origin (an outdoor run)")
        if self.observer in ("locator",) and self.gps is None:
            raise _custom("observer", "the GPS locator needs gps.origin (an outdoor run)")
        corruptions = [i for i, f in enumerate(self.faults) if f.kind == "link_corruption"]
        if len(corruptions) > 1:
            raise _custom(f"faults[{corruptions[1]}].link_corruption",
                          "only one link_corruption entry per scenario (one rate and window)")
        for i, fault in enumerate(self.faults):
            start = getattr(fault.spec, "start_s", None)
            if start is not None and start >= self.duration_s:
                raise _custom(f"faults[{i}].{fault.kind}.start_s",
                              f"starts at {start:g} s, after the run ends ({self.duration_s:g} s)")
        return self

    @property
    def indoor(self) -> bool:
        return self.gps is None


# ---- loading and errors --------------------------------------------------------------------------

class _UniqueKeyLoader(yaml.SafeLoader):
    """YAML loader that refuses a key given twice in one mapping (PyYAML keeps the last silently)."""


def _construct_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    loader.flatten_mapping(node)
    seen: dict[Any, Any] = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            mark = key_node.start_mark
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", mark)
        seen[key] = loader.construct_object(value_node, deep=deep)
    return seen


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def _key_path(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part:
            out += ("." if out else "") + str(part)
    return out


def _unwrap(annotation: Any) -> Any:
    """The model class inside Optional[...] / list[...] / dict[...] / Annotated[...], if any."""
    while True:
        origin = get_origin(annotation)
        if origin is None:
            return annotation
        args = [a for a in get_args(annotation) if a is not type(None)]
        if origin is Annotated:
            annotation = args[0]
            continue
        models = [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)]
        if models:
            return models[0]
        nested = [a for a in args if get_origin(a) is not None]
        if not nested:
            return None
        annotation = nested[-1]


def _model_at(loc: tuple[Any, ...]) -> type[BaseModel] | None:
    model: Any = Scenario
    for part in loc:
        if isinstance(part, int):
            continue
        if not (isinstance(model, type) and issubclass(model, BaseModel)) or part not in model.model_fields:
            return None
        model = _unwrap(model.model_fields[part].annotation)
    return model if isinstance(model, type) and issubclass(model, BaseModel) else None


def _reason(error: Mapping[str, Any]) -> str:
    kind = error["type"]
    msg = str(error["msg"])
    if kind == "extra_forbidden":
        parent = _model_at(tuple(error["loc"])[:-1])
        if parent is not None:
            return f"unknown key (allowed here: {', '.join(parent.model_fields)})"
        return "unknown key"
    if kind == "missing":
        return "required key is missing"
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if "input" in error and kind not in ("megarover",) and not isinstance(error["input"], Mapping | list):
        msg += f" (got {error['input']!r})"
    return msg


def _error_from_validation(exc: ValidationError, file: str | Path | None) -> ScenarioError:
    errors = exc.errors(include_url=False)
    # A missing or mistyped key inside a mapping is more telling than the mapping-level complaint.
    error = errors[0]
    loc = tuple(error["loc"])
    extra_key = (error.get("ctx") or {}).get("key")
    if extra_key:
        loc = (*loc, *extra_key.split("."))
    reason = _reason(error)
    if len(errors) > 1:
        reason += f" (and {len(errors) - 1} more error{'s' if len(errors) > 2 else ''})"
    return ScenarioError(file, _key_path(loc), reason)


def parse_scenario(data: Any, file: str | Path | None = None) -> Scenario:
    """Validate a mapping (already read from YAML/JSON); ScenarioError on invalid content."""
    if not isinstance(data, Mapping):
        kind = "empty" if data is None else f"a {type(data).__name__}"
        raise ScenarioError(file, "", f"a scenario must be a mapping of keys, this file is {kind}")
    try:
        return Scenario.model_validate(dict(data))
    except ValidationError as exc:
        raise _error_from_validation(exc, file) from None


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file (YAML or JSON).

    Raises:
        ScenarioError: unreadable file, YAML syntax error, or invalid content; its message is one
            line naming the file, the key path and the reason.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(path, "", "no such file") from None
    except IsADirectoryError:
        raise ScenarioError(path, "", "is a directory, not a scenario file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(path, "", f"cannot read: {exc}") from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        where = f"line {mark.line + 1} column {mark.column + 1}: " if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        if not problem.startswith("duplicate key"):
            problem = f"invalid YAML: {problem}"
        raise ScenarioError(path, "", where + problem) from None
    return parse_scenario(data, path)


def scenario_json_schema() -> dict[str, Any]:
    """JSON schema of a scenario file (draft 2020-12, as pydantic generates it)."""
    schema = Scenario.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return schema


def bundled_scenarios() -> dict[str, Path]:
    """The scenarios shipped with the package: name (file stem) -> path."""
    return {p.stem: p for p in sorted(_SCENARIO_DIR.glob("*.yaml"))}


def bundled_scenario(name: str) -> Path:
    """Path of a bundled scenario by name (e.g. ``"default"``); ValueError if there is none."""
    found = bundled_scenarios()
    if name not in found:
        raise ValueError(f"no bundled scenario {name!r} (bundled: {', '.join(found)})")
    return found[name]
