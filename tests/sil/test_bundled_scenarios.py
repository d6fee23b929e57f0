"""End to end: every bundled scenario run by the boards' own code meets the outcome it expects
(its ``expect:`` block), plus the checks of issue 5 that need more than one run."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from megarover.scenario import bundled_scenarios, load_scenario
from megarover.sitl import RunResult, Simulation, check_expectations

_core = pytest.importorskip("megarover._core")
if getattr(_core, "sitl", None) is None:
    pytest.skip("megarover._core was built without the simulator", allow_module_level=True)

NAMES = sorted(bundled_scenarios())

# Known defects outside this package, as of this writing (non-strict xfail markers: the C++ side is
# moving; an XPASS in the report means the marker can go). line-corner-90's reverse -> pivot -> search
# loop is fixed (the line follower's flag J), so there is none at present.
KNOWN: dict[str, pytest.MarkDecorator] = {}
PARAMS = [pytest.param(n, marks=KNOWN[n]) if n in KNOWN else n for n in NAMES]


@functools.cache
def run(name: str, seed: int | None = None) -> RunResult:
    return Simulation(load_scenario(bundled_scenarios()[name]), seed=seed).run()


@pytest.mark.parametrize("name", PARAMS, ids=NAMES)
def test_bundled_scenario_meets_its_expected_outcome(name):
    result = run(name)
    failures = check_expectations(result.summary, result.scenario)
    assert failures == [], f"{name}: {failures}"
    s = result.summary
    assert s["expectations_met"] is True
    assert s["sim_time_s"] > 0 and len(result.log_lines) > 1


@pytest.mark.parametrize("name", NAMES, ids=NAMES)
def test_no_bundled_scenario_collides(name):
    # Issue 5: no single fault of the bundled fault scenarios may make the robot collide.
    assert run(name).summary["collisions"] == 0


def test_default_reaches_the_target_round_the_boxes_without_touching_them():
    s = run("default").summary
    assert s["outcome"] == "reached" and s["reached_target"] is True
    assert s["min_clearance_m"] > 0.0
    assert s["path_length_m"] > 4.0  # it went round, not through


# The report's annex: where the rover really stopped after 2, 6, 12 s at 70 cm/s, and the dead
# reckoning's error there (|dx|, |dy|) [m].
ANNEX = {
    "dr-straight-2s": (1.176, 0.018, 0.001),
    "dr-straight-6s": (3.91, 0.09, 0.04),
    "dr-straight-12s": (8.05, 0.15, 0.058),
}


@pytest.mark.parametrize(
    "name", [pytest.param(n, marks=KNOWN[n]) if n in KNOWN else n for n in ANNEX], ids=list(ANNEX)
)
def test_dead_reckoning_annex_runs_travel_like_the_seed_and_estimate_as_well(name):
    # Started from rest by the same (seed) guidance, our rover covers a distance comparable to the
    # seed's, and the default dead reckoning errs no more than the seed's did (+ 5 cm).
    seed_x, seed_dx, seed_dy = ANNEX[name]
    s = run(name).summary
    assert s["final_x_m"] == pytest.approx(seed_x, rel=0.25)
    assert s["localisation_error_final_m"] <= math.hypot(seed_dx, seed_dy) + 0.05


def test_dead_reckoning_through_a_heading_change():
    s = run("dr-straight-then-turn").summary
    heading = math.degrees(math.atan2(s["final_y_m"], s["final_x_m"]))
    assert 20.0 < heading < 40.0  # it turned by about pi/6
    assert s["localisation_error_final_m"] < 0.2


def test_traps_need_an_escape():
    assert run("u-trap").summary["escapes"] >= 1
    assert run("wall-between").summary["escapes"] >= 1


def test_stationary_gps_locator_against_kalman():
    # The report's outdoor test: both observers on the same GPS bytes (same seed), robot still.
    loc, kf = run("gps-stationary-locator"), run("gps-stationary-kalman")
    assert np.array_equal(loc["x_m"], kf["x_m"])  # the same truth
    for r in (loc, kf):
        assert r.summary["path_length_m"] < 0.05
        err = np.hypot(r["est_x_m"] - r["x_m"], r["est_y_m"] - r["y_m"])
        late = r["t_s"] > 500.0
        # The receiver's slow error has a 1.5 m sigma: after 8 minutes both estimates sit within it.
        assert np.sqrt(np.mean(err[late] ** 2)) < 1.5
        assert r.summary["localisation_error_final_m"] < 3.0
    # Different observers, different estimates from the same fixes.
    assert not np.array_equal(loc["est_x_m"], kf["est_x_m"])


def test_line_runs_follow_the_tape():
    # rms distance of the IR bar from the tape centre; it swings off the tape in a junction's pivot.
    for name, rms in (
        ("line-straight", 0.03),
        ("line-curve", 0.04),
        ("line-x-crossing", 0.03),
        ("line-corner-90", 0.12),
        ("line-t-crossing", 0.12),
    ):
        s = run(name).summary
        assert s["line_progress"] > 0.95, name
        assert s["line_cross_track_rms_m"] < rms, name
    end = run("line-end").summary
    assert end["outcome"] == "completed" and 1.1 < end["final_x_m"] < 1.9


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_line_corner_is_one_junction_turn_for_every_seed(seed):
    # The follower used to loop reverse -> pivot -> search ~9 times at this corner (35 s) for 3 of
    # these 5 seeds: the pivot ended beside the new leg and re-finding it at an angle read (1,1,1).
    r = run("line-corner-90", seed)
    assert check_expectations(r.summary, r.scenario) == [], seed
    state = r["guidance_state"].astype(int)
    reverse = np.isin(state, (5, 6))  # LineState kReverseLeft, kReverseRight
    assert int(np.sum(reverse[1:] & ~reverse[:-1])) == 1, seed


def test_default_escape_starts_within_a_second_of_stopping_at_the_box():
    # The robot reaches the first box at ~3 s and wiggles in front of it (the field points left,
    # then right: |f| stays large but little of it pulls towards the target). The stagnation test
    # on the field's pull towards the target starts the escape ~0.5 s later; a test on |f| alone
    # waited for the 3 s progress window (escape at 7.8 s, target at 16.6 s).
    r = run("default")
    starts = [e.t_s for e in r.events if e.kind == "escape_started"]
    assert starts and starts[0] < 4.5, starts
    assert r.summary["outcome"] == "reached" and r.summary["time_s"] < 14.0


def test_link_blackout_failsafe_stops_within_100_ms_and_resumes():
    r = run("fault-link-blackout")
    s = r.summary
    assert s["failsafe_events"] >= 2 and s["max_failsafe_latency_s"] <= 0.1
    kinds = [e.kind for e in r.events]
    assert kinds.count("failsafe_left") >= 2  # it drove on each time the link came back
    assert s["outcome"] == "reached"
    # While braked by the failsafe the PWM is zero.
    fs = r["failsafe"].astype(bool)
    assert np.all(r["pwm_left"][fs] == 0) and np.all(r["pwm_right"][fs] == 0)


def test_corrupted_link_frames_are_rejected():
    s = run("fault-link-corruption").summary
    assert s["frames_corrupted"] > 100
    # Every damaged frame that arrived was rejected by one of the boards, or counted as accepted.
    assert (
        s["rejected_frames"] + s["status_frames_rejected"] + s["corrupted_frames_accepted"]
        == s["frames_corrupted"]
    )
    assert s["rejected_by_reason"]["bad_crc"] > 0
    # CRC-16: ~1.4e-6 of corrupted frames pass at 1 % byte errors, ~5e-4 expected in this run.
    assert s["corrupted_frames_accepted"] == 0


def test_same_seed_same_run_bit_for_bit_other_seed_differs():
    a = Simulation(load_scenario(bundled_scenarios()["default"]), seed=11).run()
    b = Simulation(load_scenario(bundled_scenarios()["default"]), seed=11).run()
    c = Simulation(load_scenario(bundled_scenarios()["default"]), seed=12).run()
    for key in a.arrays:
        assert np.array_equal(a[key], b[key], equal_nan=True), key
    assert a.log_lines == b.log_lines and a.events == b.events
    assert not np.array_equal(a["x_m"], c["x_m"])
