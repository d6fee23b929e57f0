"""megarover._core.log: the bound SD / serial log record (CSV header, row formatter, parser) and
the 8.3 log file names. Host tools read logs with this parser; these tests drive it from Python."""

from __future__ import annotations

import csv
import io
import math

import pytest

from megarover import _core

G = _core.log

GOLDEN_ROW = (
    "123450,0.412,-0.005,1234,-56,-0.1234,3.1416,-1.5708,1,1,0.050,1.234,4.000,0,2,4,5,"
    "50.3777990,-4.1268230,1,8,0.90,250,2.500,-0.750,0.0000,0.300,0.0500,80,255,1,2,1,2,0,3,"
    "4.000,0.000,3,1\n"
)


def sample() -> G.LogRecord:
    r = G.LogRecord()
    values = dict(
        t_ms=123450,
        v_left_m_s=0.412,
        v_right_m_s=-0.005,
        ticks_left=1234,
        ticks_right=-56,
        yaw_rate_rad_s=-0.1234,
        yaw_rad=3.1416,
        compass_yaw_rad=-1.5708,
        compass_valid=True,
        gyro_valid=True,
        sonar_left_m=0.05,
        sonar_middle_m=1.234,
        sonar_right_m=4.0,
        sonar_left_status=0,
        sonar_middle_status=2,
        sonar_right_status=4,
        line_code=5,
        gps_lat_e7=503777990,
        gps_lon_e7=-41268230,
        gps_quality=1,
        gps_satellites=8,
        gps_hdop=0.9,
        gps_age_ms=250,
        est_x_m=2.5,
        est_y_m=-0.75,
        est_yaw_rad=0.0,
        cmd_v_m_s=0.3,
        cmd_yaw_rate_rad_s=0.05,
        pwm_left=80,
        pwm_right=255,
        dir_left=1,
        dir_right=2,
        mode=1,
        observer=2,
        failsafe=False,
        guidance_state=3,
        target_x_m=4.0,
        target_y_m=0.0,
        link_lost=3,
        link_rejected=1,
    )
    for name, value in values.items():
        setattr(r, name, value)
    return r


def test_header_is_the_column_table():
    header = G.format_header()
    assert header.endswith("\n") and len(header) == G.HEADER_CHARS
    names = [G.column_spec(i).name for i in range(G.COLUMN_COUNT)]
    assert header.rstrip("\n").split(",") == names
    assert names[0] == "t_ms" and names[-1] == "link_rejected" and len(set(names)) == G.COLUMN_COUNT == 40
    assert G.is_header(header) and G.is_header(header.rstrip("\n"))
    assert not G.is_header(GOLDEN_ROW)
    with pytest.raises(IndexError):
        G.column_spec(G.COLUMN_COUNT)


def test_column_specs_carry_units_and_kinds():
    spec = {G.column_spec(i).name: G.column_spec(i) for i in range(G.COLUMN_COUNT)}
    assert spec["gps_lat_deg"].kind == G.ColumnKind.integer and spec["gps_lat_deg"].decimals == 7
    assert spec["yaw_rad"].kind == G.ColumnKind.real and spec["yaw_rad"].decimals == 4
    assert spec["t_ms"].kind == G.ColumnKind.unsigned
    assert "name='gps_hdop'" in repr(spec["gps_hdop"])


def test_golden_row_and_round_trip():
    row = G.format_row(sample())
    assert row == GOLDEN_ROW
    status, r, col = G.parse_row(row)
    assert status == G.ParseStatus.ok and col is None
    assert r.t_ms == 123450 and r.ticks_right == -56
    assert r.v_right_m_s == pytest.approx(-0.005)
    assert (r.gps_lat_e7, r.gps_lon_e7) == (503777990, -41268230)
    assert r.gps_hdop == pytest.approx(0.9)
    assert r.compass_valid and not r.failsafe
    assert G.format_row(r) == row
    assert "LogRecord(t_ms=123450" in repr(r)


def test_nan_and_clamping():
    r = sample()
    r.gps_hdop = math.nan
    r.v_left_m_s = 1e9
    r.sonar_left_m = -1.0
    row = G.format_row(r)
    cells = row.rstrip("\n").split(",")
    names = [G.column_spec(i).name for i in range(G.COLUMN_COUNT)]
    assert cells[names.index("gps_hdop")] == "nan"
    assert cells[names.index("v_left_m_s")] == "99.999"
    assert cells[names.index("sonar_left_m")] == "0.000"
    status, back, _ = G.parse_row(row)
    assert status == G.ParseStatus.ok and math.isnan(back.gps_hdop)


def test_small_buffer_gives_empty_string_never_a_cut_row():
    row = G.format_row(sample())
    assert G.format_row(sample(), capacity=len(row)) == ""  # no room for the NUL
    assert G.format_row(sample(), capacity=len(row) + 1) == row
    assert G.format_row(sample(), capacity=0) == ""
    assert len(G.format_row(sample())) <= G.MAX_ROW_CHARS


def test_parse_errors_name_the_column():
    names = [G.column_spec(i).name for i in range(G.COLUMN_COUNT)]
    cells = GOLDEN_ROW.rstrip("\n").split(",")
    bad = list(cells)
    bad[names.index("pwm_left")] = "256"
    assert G.parse_row(",".join(bad)) == (G.ParseStatus.bad_field, None, names.index("pwm_left"))
    bad = list(cells)
    bad[1] = "fast"
    assert G.parse_row(",".join(bad))[::2] == (G.ParseStatus.bad_field, 1)
    assert G.parse_row(",".join(cells[:-1]))[::2] == (G.ParseStatus.too_few_columns, 39)
    assert G.parse_row(",".join([*cells, "1"]))[0] == G.ParseStatus.too_many_columns
    assert G.parse_row("") == (G.ParseStatus.empty, None, None)
    assert G.parse_row(G.format_header())[::2] == (G.ParseStatus.bad_field, 0)
    assert G.parse_row(GOLDEN_ROW.replace("\n", "\r\n"))[0] == G.ParseStatus.ok


def test_a_written_log_reads_back_with_the_csv_module():
    """What a user's spreadsheet sees: the header names and one value per column."""
    text = G.format_header() + "".join(G.format_row(sample()) for _ in range(3))
    rows = list(csv.DictReader(io.StringIO(text)))
    assert len(rows) == 3
    assert rows[0]["gps_lat_deg"] == "50.3777990"
    assert float(rows[2]["v_right_m_s"]) == pytest.approx(-0.005)
    assert all(G.parse_row(line)[0] == G.ParseStatus.ok for line in text.splitlines()[1:])


def test_log_names():
    assert G.format_log_name(42) == "LOG00042.CSV"
    assert G.format_log_name(99999) == "LOG99999.CSV"
    assert G.format_log_name(100000) is None
    assert G.parse_log_name("LOG00042.CSV") == 42
    assert G.parse_log_name("log00042.csv") == 42
    for bad in (
        "LOG0042.CSV",
        "LOG000042.CSV",
        "LOG00042.TXT",
        "LOGABCDE.CSV",
        "DATA.CSV",
        "",
        "LOG00042.CSV\x00",
    ):
        assert G.parse_log_name(bad) is None, bad
    assert G.next_log_number(False, 0) == G.FIRST_LOG_NUMBER == 1
    assert G.next_log_number(True, 41) == 42
    assert G.next_log_number(True, G.MAX_LOG_NUMBER) is None


def test_scanner_picks_the_next_free_name():
    s = G.LogNameScanner()
    assert s.next_name() == "LOG00001.CSV"
    for entry in ("CONFIG.TXT", "LOG00007.CSV", "LOG00041.CSV", "LOG0099.CSV", "log00003.csv"):
        s.add(entry)
    assert s.any() and s.highest() == 41
    assert s.next_number() == 42 and s.next_name() == "LOG00042.CSV"
    s.add("LOG99999.CSV")
    assert s.next_name() is None and s.next_number() is None
