"""Software in the loop: a scenario run by the boards' own code against the simulated rover.

``Simulation(scenario).run()`` builds a ``megarover._core.sitl.SimConfig`` from the scenario, runs
it in C++ (both boards' ``tick``, the plant, sensors, link) and returns a :class:`RunResult`: the
recorded arrays, events, SD log rows, counters and the summary (summary.json). Nothing of the
robot's behaviour is computed here: Python only translates the scenario and measures the result.

Frames: every array is world ENU; the simulator already maps the motor board's estimate into the
world frame (indoor runs start the estimate at the start pose; GPS observers use the GPS origin).
"""

from __future__ import annotations

import json
import math
import shutil
import tempfile
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from megarover.scenario import OUTCOMES, SUMMARY_KEYS, Scenario

__all__ = ["OUTCOMES", "Event", "RunResult", "Simulation", "build_config", "check_expectations",
           "run_scenario", "summarize", "write_trajectory_csv"]

#: Arrays of a run, in the order trajectory.csv lists them (present ones only).
ARRAY_ORDER = (
    "t_s", "x_m", "y_m", "yaw_rad", "est_x_m", "est_y_m", "est_yaw_rad", "v_left_m_s", "v_right_m_s",
    "pwm_left", "pwm_right", "dir_left", "dir_right", "failsafe", "line_bits", "guidance_state",
    "clearance_m", "tape_distance_m", "tape_progress", "target_distance_m", "gyro_rate_rad_s",
    "fused_yaw_rad", "sonar_left_m", "sonar_middle_m", "sonar_right_m",
)

#: Integer counters of a run (megarover._core.sitl.run keys).
COUNTER_NAMES = (
    "collisions", "failsafe_events", "escapes", "line_lost_events", "frames_sent", "frames_lost",
    "frames_corrupted", "frames_rejected", "frames_accepted", "status_rejected", "corrupted_accepted",
    "control_steps", "log_rows",
)

_SONAR_INDEX = {"left": 0, "middle": 1, "right": 2, "all": -1}


def _core_sitl() -> Any:
    from megarover import _core

    sitl = getattr(_core, "sitl", None)
    if sitl is None:
        raise RuntimeError("megarover._core was built without the simulator (no megarover._core.sitl)")
    return sitl


@dataclass(frozen=True)
class Event:
    """Something that happened during a run (failsafe, escape, line lost, fault window, ...)."""

    t_s: float
    kind: str
    detail: str = ""


@dataclass
class RunResult:
    """Everything a run produced. Arrays are numpy, one sample per record period."""

    scenario: Scenario
    seed: int
    arrays: dict[str, np.ndarray]
    events: list[Event]
    log_lines: list[str]
    counters: dict[str, int]
    link: dict[str, dict[str, int]]
    info: dict[str, Any]
    summary: dict[str, Any] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.arrays[name]

    def save(self, directory: str | Path) -> Path:
        """Write summary.json, trajectory.csv, events.csv, sdlog/LOG00001.CSV and report.html.

        Everything is written into a temporary folder beside ``directory`` and renamed into place
        at the end, so an interrupted or failed save never leaves a half-written run folder. An
        existing run folder (one holding summary.json, or empty) is replaced; any other existing
        path raises FileExistsError.
        """
        directory = Path(directory)
        if directory.exists() and not _replaceable(directory):
            raise FileExistsError(f"{directory} exists and is not a megarover run folder "
                                  "(no summary.json); choose another --out")
        parent = directory.parent
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{directory.name}.", suffix=".partial", dir=parent))
        try:
            tmp.chmod(0o755)
            self._write_files(tmp)
            if directory.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{directory.name}.", suffix=".old", dir=parent))
                old.rmdir()
                directory.rename(old)
                tmp.rename(directory)
                shutil.rmtree(old, ignore_errors=True)
            else:
                tmp.rename(directory)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        return directory

    def _write_files(self, folder: Path) -> None:
        from megarover import _core
        from megarover.report import write_report

        (folder / "summary.json").write_text(json.dumps(self.summary, indent=2) + "\n", encoding="utf-8")
        write_trajectory_csv(self.arrays, folder / "trajectory.csv")
        with open(folder / "events.csv", "w", encoding="utf-8", newline="") as f:
            f.write("t_s,kind,detail\n")
            for e in self.events:
                detail = e.detail.replace('"', "'")
                if "," in detail:
                    detail = f'"{detail}"'
                f.write(f"{e.t_s:.6f},{e.kind},{detail}\n")
        sdlog = folder / "sdlog"
        sdlog.mkdir()
        name = _core.log.format_log_name(_core.log.FIRST_LOG_NUMBER)
        with open(sdlog / name, "w", encoding="ascii", newline="") as f:
            for line in self.log_lines:
                f.write(line if line.endswith("\n") else line + "\n")
        write_report(self, folder / "report.html")


def _replaceable(directory: Path) -> bool:
    return directory.is_dir() and ((directory / "summary.json").is_file() or not any(directory.iterdir()))


def write_trajectory_csv(arrays: Mapping[str, np.ndarray], path: str | Path) -> Path:
    """trajectory.csv: one row per record period, truth then estimate then board outputs (SI units)."""
    names = [n for n in ARRAY_ORDER if n in arrays]
    columns = []
    for n in names:
        v = np.asarray(arrays[n])
        if np.issubdtype(v.dtype, np.integer) or v.dtype == bool:
            columns.append(v.astype(np.int64).astype(str))
        else:
            columns.append(np.char.mod("%.9g", v.astype(float)))
    path = Path(path)
    with open(path, "w", encoding="ascii", newline="") as f:
        f.write(",".join(names) + "\n")
        if columns:
            rows = columns[0]
            for c in columns[1:]:
                rows = np.char.add(np.char.add(rows, ","), c)
            f.write("\n".join(rows.tolist()))
            f.write("\n")
    return path


# ---- scenario -> SimConfig -------------------------------------------------------------------------

def _world_to_start_frame(scenario: Scenario) -> tuple[float, float]:
    """The world target as the boards take it: x ahead, y left of the start pose [m]."""
    assert scenario.target is not None and scenario.target.x_m is not None and scenario.target.y_m is not None
    pose = scenario.robot.pose
    dx, dy = scenario.target.x_m - pose.x_m, scenario.target.y_m - pose.y_m
    yaw = math.radians(pose.yaw_deg)
    c, s = math.cos(yaw), math.sin(yaw)
    return c * dx + s * dy, -s * dx + c * dy


def _set_fields(obj: Any, values: Mapping[str, Any]) -> Any:
    for name, value in values.items():
        setattr(obj, name, value)
    return obj


def build_config(scenario: Scenario, seed: int) -> Any:
    """The ``megarover._core.sitl.SimConfig`` of a scenario (C++ seed given explicitly)."""
    from megarover import _core
    from megarover.plant import friction_model, make_params

    sitl = _core_sitl()
    app, link = _core.app, _core.link
    cfg = sitl.SimConfig()
    cfg.duration_s = float(scenario.duration_s)
    cfg.physics_dt_s = float(scenario.sim.physics_dt_s)
    cfg.record_period_s = float(scenario.sim.record_period_s)
    cfg.seed = int(seed)
    cfg.plant = make_params(**scenario.robot.params)
    cfg.friction = friction_model(scenario.friction)
    cfg.target_tolerance_m = float(scenario.sim.target_tolerance_m)
    cfg.stop_on_collision = bool(scenario.sim.stop_on_collision)
    after = scenario.sim.stop_after_reached_s
    cfg.stop_after_reached_s = float(scenario.duration_s + 1.0 if after is None else after)

    initial = _core.sim.PlantState()
    pose = scenario.robot.pose
    initial.x_m, initial.y_m, initial.yaw_rad = float(pose.x_m), float(pose.y_m), math.radians(pose.yaw_deg)
    cfg.initial = initial

    board = app.BoardConfig()
    board.mode = getattr(link.Mode, scenario.mode)
    board.observer = getattr(link.ObserverKind, scenario.observer)
    board.guidance = getattr(app.Variant, scenario.guidance)
    for name in ("speed", "heading", "estimator", "control"):
        setattr(board, name, getattr(app.Variant, getattr(scenario.variants, name)))
    board.environment = app.Environment.indoor if scenario.indoor else app.Environment.outdoor
    if scenario.gps is not None:
        board.origin_lat_e7 = round(scenario.gps.origin.lat_deg * 1e7)
        board.origin_lon_e7 = round(scenario.gps.origin.lon_deg * 1e7)
    target = scenario.target
    if target is not None and target.is_gps:
        board.target_kind = app.TargetKind.gps
        board.target_lat_e7 = round(float(target.lat_deg) * 1e7)  # type: ignore[arg-type]
        board.target_lon_e7 = round(float(target.lon_deg) * 1e7)  # type: ignore[arg-type]
    elif target is not None:
        board.target_kind = app.TargetKind.relative
        board.target_x_m, board.target_y_m = _world_to_start_frame(scenario)
    else:  # line mode: the target is unused; keep the defaults
        board.target_kind = app.TargetKind.relative
    cfg.board = board

    cfg.world = _world(sitl, scenario)
    cfg.noise = _noise(sitl, scenario)
    cfg.sensor_faults = _sensor_faults(sitl, scenario)
    cfg.link = _link(sitl, scenario)
    return cfg


def _world(sitl: Any, scenario: Scenario) -> Any:
    world = sitl.World()
    boxes, circles, walls, regions = [], [], [], []
    for obstacle in scenario.world.obstacles:
        spec = obstacle.spec
        if obstacle.kind == "box":
            boxes.append(_set_fields(sitl.Box(), {
                "cx": spec.center_m[0], "cy": spec.center_m[1], "sx": spec.size_m[0], "sy": spec.size_m[1],
                "yaw_rad": math.radians(spec.yaw_deg)}))
        elif obstacle.kind == "circle":
            circles.append(_set_fields(sitl.Circle(), {
                "cx": spec.center_m[0], "cy": spec.center_m[1], "r": spec.radius_m}))
        else:
            walls.append(_set_fields(sitl.Wall(), {
                "x0": spec.from_m[0], "y0": spec.from_m[1], "x1": spec.to_m[0], "y1": spec.to_m[1]}))
    for fault in scenario.faults:
        if fault.kind == "compass_disturbance":
            spec = fault.spec
            regions.append(_set_fields(sitl.MagneticRegion(), {
                "cx": spec.center_m[0], "cy": spec.center_m[1], "radius_m": spec.radius_m,
                "deflection_rad": math.radians(spec.deflection_deg), "field_scale": spec.field_scale}))
    world.boxes, world.circles, world.walls, world.magnetic = boxes, circles, walls, regions
    line = scenario.world.line
    if line is not None:
        world.tape_width_m = float(line.width_m)
        tapes = []
        for path in line.paths_m:
            tape = sitl.TapePath()
            tape.points = [(float(x), float(y)) for x, y in path]
            tapes.append(tape)
        world.tapes = tapes
    if scenario.gps is not None:
        world.has_gps_origin = True
        world.origin_lat_deg = float(scenario.gps.origin.lat_deg)
        world.origin_lon_deg = float(scenario.gps.origin.lon_deg)
    return world


def _noise(sitl: Any, scenario: Scenario) -> Any:
    noise = sitl.SensorNoise()
    for name, value in scenario.noise.items():
        default = getattr(noise, name)
        if isinstance(default, bool):
            value = bool(value)
        elif isinstance(default, int):
            value = int(value)
        else:
            value = float(value)
        setattr(noise, name, value)
    return noise


def _sensor_faults(sitl: Any, scenario: Scenario) -> Any:
    faults = sitl.SensorFaults()
    freeze, outage, jump, dropout = [], [], [], []
    for fault in scenario.faults:
        spec = fault.spec
        if fault.kind in ("gyro_freeze", "gps_outage"):
            window = _set_fields(sitl.FaultWindow(), {"start_s": spec.start_s,
                                                      "end_s": spec.start_s + spec.duration_s})
            (freeze if fault.kind == "gyro_freeze" else outage).append(window)
        elif fault.kind == "gps_jump":
            jump.append(_set_fields(sitl.GpsJumpWindow(), {
                "start_s": spec.start_s, "end_s": spec.start_s + spec.duration_s,
                "dx_m": spec.offset_m[0], "dy_m": spec.offset_m[1]}))
        elif fault.kind == "sonar_dropout":
            dropout.append(_set_fields(sitl.SonarDropoutWindow(), {
                "start_s": spec.start_s, "end_s": spec.start_s + spec.duration_s,
                "sonar": _SONAR_INDEX[spec.sensor]}))
    faults.gyro_freeze, faults.gps_outage = freeze, outage
    faults.gps_jump, faults.sonar_dropout = jump, dropout
    return faults


def _link(sitl: Any, scenario: Scenario) -> Any:
    params = sitl.LinkParams()
    params.latency_us = int(scenario.link.latency_us)
    params.frame_loss_rate = float(scenario.link.frame_loss_rate)
    blackouts = []
    for fault in scenario.faults:
        spec = fault.spec
        if fault.kind == "link_blackout":
            blackouts.append(_set_fields(sitl.LinkWindow(), {"start_s": spec.start_s,
                                                             "end_s": spec.start_s + spec.duration_s}))
        elif fault.kind == "link_corruption":
            params.byte_error_rate = float(spec.byte_error_rate)
            params.byte_error_start_s = float(spec.start_s)
            params.byte_error_end_s = (math.inf if spec.duration_s is None
                                       else float(spec.start_s + spec.duration_s))
    params.blackouts = blackouts
    return params


# ---- running ---------------------------------------------------------------------------------------

class Simulation:
    """One scenario, ready to run. Owns its random generator: no global state.

    The C++ run draws every random stream (sensors, link) from one 64-bit seed, which is drawn
    from this object's ``numpy.random.Generator`` seeded with ``seed`` (the scenario's ``seed``
    unless given): the same scenario and seed give the same run, bit for bit.

    Args:
        scenario: a validated scenario (``megarover.scenario.load_scenario``).
        seed: overrides ``scenario.seed``.
    """

    def __init__(self, scenario: Scenario, seed: int | None = None) -> None:
        self.scenario = scenario
        self.seed = int(scenario.seed if seed is None else seed)
        if not 0 <= self.seed < 2**63:
            raise ValueError(f"seed = {self.seed} is outside [0, 2**63)")
        self.rng = np.random.default_rng(self.seed)
        self.sim_seed = int(self.rng.integers(0, 2**63 - 1, dtype=np.int64))
        self.config = build_config(scenario, self.sim_seed)
        _core_sitl().validate(self.config)  # ValueError naming the first bad field

    def run(self, progress: Callable[[float, float], None] | None = None,
            progress_period_s: float = 2.0) -> RunResult:
        """Run to the end in C++; ``progress(sim_time_s, duration_s)`` is called every
        ``progress_period_s`` of simulated time when given."""
        sitl = _core_sitl()
        start = time.perf_counter()
        if progress is None:
            raw = sitl.run(self.config)
        else:
            raw = sitl.run(self.config, progress, progress_period_s)
            # A run that ended early (target reached, collision) is complete too.
            progress(float(self.scenario.duration_s), float(self.scenario.duration_s))
        wall = time.perf_counter() - start
        result = _result_from_raw(self.scenario, self.seed, raw, wall)
        result.summary = summarize(result)
        return result


def run_scenario(scenario: Scenario, seed: int | None = None,
                 progress: Callable[[float, float], None] | None = None) -> RunResult:
    """``Simulation(scenario, seed).run(progress)``."""
    return Simulation(scenario, seed).run(progress)


def _get(raw: Any, name: str, default: Any = None) -> Any:
    if isinstance(raw, Mapping):
        return raw.get(name, default)
    return getattr(raw, name, default)


def _as_dict(obj: Any) -> dict[str, Any]:
    if obj is None:
        return {}
    if isinstance(obj, Mapping):
        return dict(obj)
    return {n: getattr(obj, n) for n in dir(obj) if not n.startswith("_") and not callable(getattr(obj, n))}


def _result_from_raw(scenario: Scenario, seed: int, raw: Any, wall_s: float) -> RunResult:
    arrays: dict[str, np.ndarray] = {}
    for name in ARRAY_ORDER:
        value = _get(raw, name)
        if value is not None:
            arrays[name] = np.asarray(value)
    events = []
    for e in _get(raw, "events", []) or []:
        if isinstance(e, Mapping):
            events.append(Event(float(e["t_s"]), str(e["kind"]), str(e.get("detail", ""))))
        elif isinstance(e, tuple | list):
            events.append(Event(float(e[0]), str(e[1]), str(e[2]) if len(e) > 2 else ""))
        else:
            events.append(Event(float(e.t_s), str(e.kind), str(getattr(e, "detail", ""))))
    log_lines = [str(line) for line in (_get(raw, "log_lines", []) or [])]
    counters = {name: int(_get(raw, name) or 0) for name in COUNTER_NAMES}
    for reason, count in (_get(raw, "frames_rejected_by_reason") or {}).items():
        counters[f"rejected_{reason}"] = int(count)
    link = {direction: {k: int(v) for k, v in _as_dict(_get(raw, direction)).items()
                        if isinstance(v, int | np.integer)}
            for direction in ("link_to_motor", "link_to_sensor")}
    info_names = ("reached", "reached_time_s", "collided", "collision_time_s", "line_result", "end_time_s",
                  "end_reason", "target_x_m", "target_y_m", "est_offset_x_m", "est_offset_y_m", "wall_time_s",
                  "real_time_factor")
    info = {name: _get(raw, name) for name in info_names}
    if not info.get("wall_time_s"):
        info["wall_time_s"] = wall_s
    return RunResult(scenario=scenario, seed=seed, arrays=arrays, events=events, log_lines=log_lines,
                     counters=counters, link=link, info=info)


# ---- the summary -----------------------------------------------------------------------------------

def _f(x: Any) -> float | None:
    """A JSON-safe float: None for None, NaN or infinity."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _wrap(a: np.ndarray) -> np.ndarray:
    return np.arctan2(np.sin(a), np.cos(a))


def truth_reached_time(result: RunResult) -> float | None:
    """When the true CG first came within the target tolerance (None if never; target runs only)."""
    if result.scenario.mode != "target":
        return None
    for e in result.events:
        if e.kind == "truth_reached":
            return e.t_s
    d = result.arrays.get("target_distance_m")
    if d is not None and len(d):
        close = np.nonzero(d <= result.scenario.sim.target_tolerance_m)[0]
        if len(close):
            return float(result.arrays["t_s"][close[0]])
    return None


def outcome_of(result: RunResult) -> str:
    """reached | completed | collision | timeout | lost | stopped (see docs/user-guide.md).

    Target runs: ``reached`` when the TRUE position came within the target tolerance; ``stopped``
    when the robot was braked short of it (the motor board believed it had arrived, or its
    failsafe held it at the end); ``timeout`` otherwise. Line runs: ``completed`` when the follower
    stopped at the end of the line (or was still on the tape when the time was up), ``lost`` when
    it gave up searching or ended off the tape, ``stopped`` when the failsafe held it.
    """
    from megarover import _core

    guidance = _core.guidance  # the states' numbers as the firmware core defines them
    info, a, sc = result.info, result.arrays, result.scenario
    if info.get("collided"):
        return "collision"
    failsafe_at_end = bool(len(a.get("failsafe", ())) and a["failsafe"][-1])
    state = a.get("guidance_state")
    final_state = int(state[-1]) if state is not None and len(state) else None
    if sc.mode == "target":
        if truth_reached_time(result) is not None:
            return "reached"
        board_arrived = any(e.kind == "target_reached" for e in result.events)
        if failsafe_at_end or board_arrived or final_state == guidance.FieldMode.reached.value:
            return "stopped"
        return "timeout"
    line_result = info.get("line_result") or ""
    if line_result == "end" or final_state == guidance.LineState.end.value:
        return "completed"
    if line_result == "lost" or final_state == guidance.LineState.lost.value:
        return "lost"
    if failsafe_at_end:
        return "stopped"
    tape = a.get("tape_distance_m")
    if tape is not None and len(tape) and float(tape[-1]) > 0.15:
        return "lost"
    return "completed"


def _failsafe_latencies(events: list[Event]) -> list[float]:
    """For each link blackout: the time from its start to the motor board's failsafe."""
    out = []
    for i, e in enumerate(events):
        if e.kind != "link_blackout_start":
            continue
        later = [x.t_s for x in events[i:] if x.kind == "failsafe_entered" and x.t_s >= e.t_s]
        if later:
            out.append(later[0] - e.t_s)
    return out


def summarize(result: RunResult) -> dict[str, Any]:
    """summary.json: the ARCHITECTURE.md keys in order (null where they do not apply), then extras."""
    sc, a, info, counters = result.scenario, result.arrays, result.info, result.counters
    t = a["t_s"]
    x, y = a["x_m"], a["y_m"]
    n = len(t)
    outcome = outcome_of(result)
    target_mode = sc.mode == "target"
    end_time = _f(info.get("end_time_s")) or (float(t[-1]) if n else 0.0)

    def first(kind: str) -> float | None:
        return next((e.t_s for e in result.events if e.kind == kind), None)

    # When the outcome happened: target reached, collision, the board's stop, the end of the line.
    time_s: float | None = end_time
    if outcome == "reached":
        time_s = truth_reached_time(result)
    elif outcome == "collision":
        time_s = _f(info.get("collision_time_s"))
    elif outcome == "stopped" and first("target_reached") is not None:
        time_s = first("target_reached")
    elif outcome == "completed" and first("line_end") is not None:
        time_s = first("line_end")
    elif outcome == "lost":
        lost = [e.t_s for e in result.events if e.kind == "line_lost"]
        time_s = lost[-1] if lost else end_time

    path_length = float(np.sum(np.hypot(np.diff(x), np.diff(y)))) if n > 1 else 0.0
    clearance = a.get("clearance_m")
    min_clearance = _f(np.min(clearance)) if clearance is not None and n else None

    loc_err = np.hypot(a["est_x_m"] - x, a["est_y_m"] - y) if n else np.zeros(0)
    final_distance = None
    if target_mode:
        tx, ty = _f(info.get("target_x_m")), _f(info.get("target_y_m"))
        if tx is not None and ty is not None and n:
            final_distance = float(math.hypot(x[-1] - tx, y[-1] - ty))

    line = {"line_cross_track_rms_m": None, "line_cross_track_max_m": None, "line_lost_s": None,
            "line_progress": None}
    if not target_mode and n:
        # While following: up to the follower's "end of line" (its bar then rolls off the tape end).
        end_of_line = first("line_end")
        following = t <= end_of_line if end_of_line is not None else np.ones(n, dtype=bool)
        tape = a["tape_distance_m"][following]
        finite = tape[np.isfinite(tape)]
        if len(finite):
            line["line_cross_track_rms_m"] = float(np.sqrt(np.mean(finite**2)))
            line["line_cross_track_max_m"] = float(np.max(finite))
        dt = np.diff(t, append=t[-1] + (t[-1] - t[-2] if n > 1 else 0.0))
        if "line_bits" in a:
            line["line_lost_s"] = float(np.sum(dt[following & (a["line_bits"] == 0)]))
        line["line_progress"] = _f(np.clip(a["tape_progress"][-1], 0.0, 1.0))

    wall = _f(info.get("wall_time_s")) or 0.0
    summary: dict[str, Any] = {
        "scenario": sc.name,
        "mode": sc.mode,
        "outcome": outcome,
        "reached_target": truth_reached_time(result) is not None if target_mode else None,
        "collisions": int(counters.get("collisions", 0)),
        "time_s": time_s,
        "final_distance_m": final_distance,
        "path_length_m": path_length,
        "min_clearance_m": min_clearance,
        "localisation_error_rms_m": _f(np.sqrt(np.mean(loc_err**2))) if n else None,
        "localisation_error_final_m": _f(loc_err[-1]) if n else None,
        **line,
        "sim_time_s": end_time,
        "wall_time_s": wall,
        "real_time_factor": _f(end_time / wall) if wall > 0 else None,
    }
    assert tuple(summary) == SUMMARY_KEYS
    failsafe = a.get("failsafe")
    dt_rec = float(sc.sim.record_period_s)
    latencies = _failsafe_latencies(result.events)
    speed = 0.5 * (a["v_left_m_s"] + a["v_right_m_s"]) if n else np.zeros(0)
    summary.update({
        "seed": result.seed,
        "observer": sc.observer,
        "guidance": sc.guidance,
        "failsafe_events": int(counters.get("failsafe_events", 0)),
        "failsafe_time_s": float(np.count_nonzero(failsafe[1:]) * dt_rec) if failsafe is not None else None,
        "max_failsafe_latency_s": max(latencies) if latencies else None,
        "rejected_frames": int(counters.get("frames_rejected", 0)),
        "rejected_by_reason": {k[len("rejected_"):]: int(v) for k, v in counters.items()
                               if k.startswith("rejected_")},
        "status_frames_rejected": int(counters.get("status_rejected", 0)),
        "corrupted_frames_accepted": int(counters.get("corrupted_accepted", 0)),
        "frames_sent": int(counters.get("frames_sent", 0)),
        "frames_lost": int(counters.get("frames_lost", 0)),
        "frames_corrupted": int(counters.get("frames_corrupted", 0)),
        "escapes": int(counters.get("escapes", 0)),
        "line_lost_events": int(counters.get("line_lost_events", 0)),
        "localisation_error_max_m": _f(np.max(loc_err)) if n else None,
        "final_x_m": _f(x[-1]) if n else None,
        "final_y_m": _f(y[-1]) if n else None,
        "final_yaw_deg": _f(math.degrees(float(_wrap(a["yaw_rad"][-1:])[0]))) if n else None,
        "final_est_x_m": _f(a["est_x_m"][-1]) if n else None,
        "final_est_y_m": _f(a["est_y_m"][-1]) if n else None,
        "final_speed_m_s": _f(speed[-1]) if n else None,
        "end_reason": info.get("end_reason"),
        "board_reached_s": first("target_reached"),
        "log_rows": max(0, len(result.log_lines) - 1),
    })
    if sc.expect is not None:
        failures = check_expectations(summary, sc)
        summary["expectations_met"] = not failures
        summary["expectation_failures"] = failures
    return summary


def check_expectations(summary: Mapping[str, Any], scenario: Scenario) -> list[str]:
    """What of the scenario's ``expect`` the summary does not meet (empty list: all met)."""
    expect = scenario.expect
    if expect is None:
        return []
    failures = []
    if expect.outcome is not None and summary["outcome"] not in expect.outcome:
        failures.append(f"outcome {summary['outcome']!r} not in {list(expect.outcome)}")
    for key, bound in expect.min.items():
        value = summary.get(key)
        if value is None or value < bound:
            failures.append(f"{key} = {value} < {bound}")
    for key, bound in expect.max.items():
        value = summary.get(key)
        if value is None or value > bound:
            failures.append(f"{key} = {value} > {bound}")
    return failures
