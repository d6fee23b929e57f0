"""``megarover gps``: decoding NMEA logs with the core parser, the JSON contract, the summary and
the one-line errors."""

from __future__ import annotations

import itertools
import json
import math
import re
from functools import reduce

import pytest

from megarover.cli import main

FIX_KEYS = {"time_utc", "lat_deg", "lon_deg", "quality", "satellites", "hdop", "x_m", "y_m"}
TIME_RE = re.compile(r"(\d{4}-\d\d-\d\dT)?\d\d:\d\d:\d\d\.\d{3}Z?")
REJECTED_KEYS = {"checksum", "malformed", "overlong", "missing_checksum", "unsupported", "truncated"}


def sentence(body: str) -> str:
    checksum = reduce(lambda a, c: a ^ ord(c), body, 0)
    return f"${body}*{checksum:02X}\r\n"


def run_json(capsys, *argv: str) -> dict:
    assert main(["gps", *argv, "--json"]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1
    return json.loads(out)


@pytest.fixture(scope="module")
def nmea_dir(shared):
    return shared / "data" / "nmea"


def test_json_contract_on_a_southern_hemisphere_log(nmea_dir, capsys):
    obj = run_json(capsys, str(nmea_dir / "bu353s4.log"))
    assert set(obj) >= {"fixes", "rejected"}
    assert set(obj["rejected"]) == REJECTED_KEYS
    assert obj["rejected"]["unsupported"] == 15 and obj["rejected"]["checksum"] == 0
    fixes = obj["fixes"]
    assert len(fixes) == 25
    assert all(set(f) >= FIX_KEYS for f in fixes)
    first = fixes[0]
    assert first["time_utc"] == "2014-12-31T03:07:19.000Z"
    assert first["lat_deg"] == pytest.approx(-37.784788333, abs=1e-7)
    assert first["lon_deg"] == pytest.approx(175.314896667, abs=1e-7)
    assert (first["quality"], first["satellites"], first["hdop"]) == (1, 8, 1.1)
    assert (first["x_m"], first["y_m"]) == (0.0, 0.0)  # origin = the first fix
    # A receiver standing still: every fix within a few metres of the first.
    assert max(math.hypot(f["x_m"], f["y_m"]) for f in fixes) < 3.0


def test_origin_option_gives_model_enu(nmea_dir, capsys):
    obj = run_json(capsys, str(nmea_dir / "bu353s4.log"), "--origin=-37.78,175.31")
    f = obj["fixes"][0]
    lat0 = math.radians(-37.78)
    x = 6371000 * math.cos(lat0) * math.radians(f["lon_deg"] - 175.31)
    y = 6371000 * math.radians(f["lat_deg"] + 37.78)
    assert f["x_m"] == pytest.approx(x, abs=0.01)
    assert f["y_m"] == pytest.approx(y, abs=0.01)
    assert obj["origin"] == {"lat_deg": -37.78, "lon_deg": 175.31}


def test_firefly_bad_checksum_ggas_leave_rmc_fixes(nmea_dir, capsys):
    obj = run_json(capsys, str(nmea_dir / "firefly-II.log"))
    assert obj["rejected"]["checksum"] == 23
    assert len(obj["fixes"]) == 23
    assert {f["source"] for f in obj["fixes"]} == {"RMC"}
    assert obj["fixes"][0]["time_utc"] == "2010-07-08T00:59:47.000Z"
    assert obj["fixes"][0]["satellites"] is None


def test_holux_truncated_gga_and_no_fix(nmea_dir, capsys):
    obj = run_json(capsys, str(nmea_dir / "holux-gm-210.log"))
    assert obj["rejected"]["missing_checksum"] == 1
    assert obj["fixes"] == []  # quality 0 and RMC status V throughout
    assert obj["origin"] is None and obj["spread"] is None


def test_every_shared_log_decodes(nmea_dir, capsys):
    logs = sorted(nmea_dir.glob("*.log"))
    assert len(logs) >= 12
    for log in logs:
        obj = run_json(capsys, str(log))
        assert obj["accepted"] > 0, log.name
        for f in obj["fixes"]:
            assert -90 <= f["lat_deg"] <= 90 and -180 < f["lon_deg"] <= 180
            assert f["quality"] > 0
            assert f["time_utc"] is None or TIME_RE.fullmatch(f["time_utc"])


def test_rtk_log_keeps_centimetres(nmea_dir, capsys):
    obj = run_json(capsys, str(nmea_dir / "nmea-rtk.log"))
    rtk = [f for f in obj["fixes"] if f["quality"] == 4]
    assert len(rtk) == 18
    # Consecutive RTK fixes 0.1 s apart differ by centimetres, not by float-degree steps (~0.5 m).
    steps = [math.hypot(b["x_m"] - a["x_m"], b["y_m"] - a["y_m"]) for a, b in itertools.pairwise(rtk)]
    assert 0 < min(s for s in steps if s > 0) < 0.05


def test_table_and_spread_summary(nmea_dir, capsys):
    assert main(["gps", str(nmea_dir / "garmin-10x.log")]) == 0
    out = capsys.readouterr().out
    assert "fixes: 10" in out and "ignored (unsupported types): 42" in out
    assert "rejected by reason: checksum 0" in out
    assert re.search(r"std x \d+\.\d{3} m, std y \d+\.\d{3} m", out)
    assert "max " in out and "estimated 1" in out


def test_synthetic_dates_epochs_and_midnight(tmp_path, capsys):
    log = tmp_path / "own.nmea"
    log.write_text(
        "# my receiver, on the roof\n"
        + sentence("GPGGA,235959.00,5022.66794,N,00407.60938,W,1,07,1.2,40.0,M,50.0,M,,")
        + sentence("GPRMC,235959.00,A,5022.66794,N,00407.60938,W,0.0,,311224,,,A")
        + sentence("GPGGA,000000.00,5022.66800,N,00407.60938,W,2,07,1.2,40.0,M,50.0,M,,")
        + sentence("GPGGA,000001.00,,,,,0,00,,,,,,,")
        + "$GPGGA,000002.00,5022.6,N*00\r\n",
        encoding="ascii")
    obj = run_json(capsys, str(log), "--origin", "50.377799,-4.126823")
    fixes = obj["fixes"]
    assert [f["time_utc"] for f in fixes] == ["2024-12-31T23:59:59.000Z", "00:00:00.000"]
    assert fixes[1]["quality"] == 2
    assert fixes[1]["y_m"] - fixes[0]["y_m"] == pytest.approx(6371000 * math.radians(0.00006 / 60), abs=0.002)
    assert obj["rejected"]["checksum"] == 1


def test_empty_file_has_no_fixes(tmp_path, capsys):
    empty = tmp_path / "empty.log"
    empty.write_bytes(b"")
    obj = run_json(capsys, str(empty))
    assert obj["fixes"] == [] and sum(obj["rejected"].values()) == 0


@pytest.mark.parametrize(
    ("extra", "fragment"),
    [
        (["--origin", "abc"], "--origin 'abc': expected LAT,LON"),
        (["--origin", "91,0"], "--origin '91,0': latitude must be within [-90, 90]"),
        (["--origin", "1,2,3"], "--origin '1,2,3'"),
        (["--origin=0,181"], "longitude must be within [-180, 180]"),
        (["--origin", "nan,0"], "latitude must be within"),
    ],
)
def test_bad_origin_is_one_line_and_exit_code_2(tmp_path, extra, fragment, capsys):
    log = tmp_path / "x.log"
    log.write_text(sentence("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"))
    assert main(["gps", str(log), *extra]) == 2
    err = capsys.readouterr().err
    assert fragment in err and err.count("\n") == 1 and "Traceback" not in err


def test_missing_file_is_one_line_naming_it(tmp_path, capsys):
    missing = tmp_path / "nope.log"
    assert main(["gps", str(missing)]) == 2
    err = capsys.readouterr().err
    assert str(missing) in err and "No such file" in err and err.count("\n") == 1
    assert main(["gps", str(tmp_path)]) == 2
    assert str(tmp_path) in capsys.readouterr().err
