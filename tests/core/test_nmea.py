"""megarover._core.sensing: the bound NMEA 0183 parser and geodetic <-> local ENU conversion
(firmware/core/src/rover/sensing/{nmea_parser,geodetic}), checked from Python."""

from __future__ import annotations

import math
from functools import reduce

import pytest

from megarover import _core

s = _core.sensing

GGA = "GPGGA,123519.25,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"
RMC = "GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W"


def sentence(body: str, eol: str = "\r\n") -> bytes:
    checksum = reduce(lambda a, c: a ^ ord(c), body, 0)
    return f"${body}*{checksum:02X}{eol}".encode()


def feed_all(parser, data: bytes) -> list:
    return [e for e in (parser.feed(b) for b in data) if e != s.NmeaSentence.none]


def test_enums_and_constants():
    assert s.NmeaSentence.gga != s.NmeaSentence.rmc
    assert {t.name for t in s.NmeaTalker} == {"none", "gp", "gn", "gl", "ga", "bd", "gb"}
    assert s.NmeaParser.BUFFER_SIZE == 96
    assert s.E7_PER_DEG == 10_000_000
    assert s.NmeaParserParams().max_sentence_chars == 96


def test_feed_returns_the_sentence_and_fields_are_si():
    p = s.NmeaParser()
    assert feed_all(p, sentence(GGA) + sentence(RMC)) == [s.NmeaSentence.gga, s.NmeaSentence.rmc]
    g = p.gga()
    assert g.talker == s.NmeaTalker.gp
    assert (g.time.hour, g.time.minute, g.time.second, g.time.millisecond) == (12, 35, 19, 250)
    assert g.has_position and (g.position.lat_e7, g.position.lon_e7) == (481173000, 115166667)
    assert (g.quality, g.satellites) == (1, 8)
    assert g.hdop == pytest.approx(0.9) and g.altitude_m == pytest.approx(545.4)
    r = p.rmc()
    assert r.status_valid and (r.date.year, r.date.month, r.date.day) == (1994, 3, 23)
    assert r.speed_m_s == pytest.approx(22.4 * 1852 / 3600, rel=1e-6)
    assert r.magnetic_variation_deg == pytest.approx(-3.1)
    assert r.mode == "\x00"
    f = p.fix()
    assert f.valid and f.position_updates == 2 and f.source == s.NmeaSentence.rmc
    text = repr(g)
    assert "GgaData(" in text and "talker=NmeaTalker.gp" in text and "GeoPoint(lat_e7=481173000" in text


def test_counters_by_reason():
    p = s.NmeaParser()
    good = sentence(GGA)
    bad_checksum = good.replace(b"4807.038", b"4807.039")
    p.feed_buffer(bad_checksum + b"$" + GGA.encode() + b"\r\n" + sentence("GPGSV,1,1,00")
                  + b"\x00\xff garbage" + good[:20] + good + b"$GPGGA," + b"1" * 200 + b"\n"
                  + sentence("GPGGA,253519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"))
    c = p.counters()
    got = (c.accepted, c.checksum, c.missing_checksum, c.unsupported, c.truncated, c.overlong, c.malformed)
    assert got == (1, 1, 1, 1, 1, 1, 1)
    assert c.noise_bytes == 10
    assert p.rejected() == 6
    p.reset()
    assert p.counters().accepted == 0 and not p.gga().has_position


def test_empty_fields_give_nan_and_no_position():
    p = s.NmeaParser()
    assert p.feed_buffer(sentence("GPGGA,,,,,,0,00,99.99,,,,,,")) == 1
    g = p.gga()
    assert not g.has_position and not g.time.valid and g.quality == 0
    assert math.isnan(g.altitude_m) and g.hdop == pytest.approx(99.99)
    assert not p.fix().valid


def test_byte_values_outside_0_255_are_refused():
    p = s.NmeaParser()
    with pytest.raises(TypeError):
        p.feed(256)


def test_geodetic_defaults_to_the_seed_origin_and_model_equation():
    g = s.GeodeticConverter()
    prm = g.params()
    assert (prm.origin_lat_e7, prm.origin_lon_e7) == (503777990, -41268230)
    assert prm.earth_radius_m == 6371000.0
    o = g.origin()
    lat0 = math.radians(o.lat_e7 / 1e7)
    x, y = g.to_local(s.GeoPoint(o.lat_e7 + 1000, o.lon_e7 + 2000))
    assert y == pytest.approx(6371000 * math.radians(1000e-7), rel=1e-6)
    assert x == pytest.approx(6371000 * math.cos(lat0) * math.radians(2000e-7), rel=1e-6)
    back = g.to_geodetic(x, y)
    assert (back.lat_e7, back.lon_e7) == (o.lat_e7 + 1000, o.lon_e7 + 2000)
    assert g.north_m_per_e7() == pytest.approx(0.0111195, rel=1e-5)


def test_set_origin_and_antimeridian():
    g = s.GeodeticConverter()
    g.set_origin(s.GeoPoint(0, 1_799_999_000))
    x, _ = g.to_local(s.GeoPoint(0, -1_799_999_000))
    assert x == pytest.approx(6371000 * math.radians(0.0002), rel=1e-5)
    assert s.lon_diff_e7(-1_799_999_000, 1_799_999_000) == 2000
    assert g.origin() == s.GeoPoint(0, 1_799_999_000)


def test_real_logs_parse_and_firefly_rejects_its_23_gga(shared):
    folder = shared / "data" / "nmea"
    logs = sorted(folder.glob("*.log"))
    assert len(logs) >= 12
    for log in logs:
        p = s.NmeaParser()
        p.feed_buffer(log.read_bytes())
        p.flush()
        assert p.counters().accepted > 0, log.name
    p = s.NmeaParser()
    p.feed_buffer((folder / "firefly-II.log").read_bytes())
    assert p.counters().checksum == 23
