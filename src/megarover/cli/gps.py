"""``megarover gps``: decode an NMEA 0183 log with the firmware's own parser.

Prints the fixes, the counts of rejected sentences and, for a stationary receiver, the spread of
its positions in local ENU metres (MODEL.md section 12). The parsing and the geodetic conversion
are the bound C++ of ``firmware/core`` (``megarover._core.sensing``); this module only feeds bytes
and formats. A *fix* is an accepted GGA with fix quality > 0 and a position, or an RMC with status
A for an epoch that has no accepted GGA (docs/gps.md).
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from megarover.cli import UsageError

PROG = "megarover gps"

# Rejection counters of NmeaCounters, in the order they are printed.
REJECTED_KEYS = ("checksum", "malformed", "overlong", "missing_checksum", "unsupported", "truncated")

QUALITY_NAMES = {1: "GPS", 2: "DGPS", 3: "PPS", 4: "RTK fixed", 5: "RTK float", 6: "estimated",
                 7: "manual", 8: "simulated"}


@dataclass
class Fix:
    """One GGA fix; x_m/y_m are local ENU (East, North) from the origin [m]."""

    time_utc: str | None
    lat_deg: float
    lon_deg: float
    quality: int
    satellites: int | None
    hdop: float | None
    source: str = "GGA"
    x_m: float = 0.0
    y_m: float = 0.0
    lat_e7: int = 0
    lon_e7: int = 0

    def as_json(self) -> dict[str, Any]:
        return {"time_utc": self.time_utc, "lat_deg": self.lat_deg, "lon_deg": self.lon_deg,
                "quality": self.quality, "satellites": self.satellites, "hdop": self.hdop,
                "x_m": round(self.x_m, 4), "y_m": round(self.y_m, 4), "source": self.source}


@dataclass
class GpsLog:
    """What the parser made of a log: fixes, accepted sentences and rejections by reason."""

    fixes: list[Fix] = field(default_factory=list)
    rejected: dict[str, int] = field(default_factory=dict)
    accepted: int = 0
    noise_bytes: int = 0
    origin_lat_e7: int | None = None
    origin_lon_e7: int | None = None


def _core_sensing():
    from megarover import _core

    return _core.sensing


def _finite_or_none(v: float, digits: int) -> float | None:
    return round(float(v), digits) if math.isfinite(v) else None


def _time_key(t) -> tuple[int, int, int, int]:
    return (t.hour, t.minute, t.second, t.millisecond)


def _format_time(t, date) -> str | None:
    if not t.valid:
        return None
    hms = f"{t.hour:02d}:{t.minute:02d}:{t.second:02d}.{t.millisecond:03d}"
    if date is None:
        return hms
    return f"{date[0]:04d}-{date[1]:02d}-{date[2]:02d}T{hms}Z"


def strip_comments(data: bytes) -> bytes:
    """Drop lines starting with '#' (gpsd's test logs carry a commented header; receivers never do)."""
    return b"".join(line for line in data.splitlines(keepends=True) if not line.startswith(b"#"))


# RMC mode letter -> the GGA quality scale, for epochs that only an RMC reports.
_RMC_MODE_QUALITY = {"D": 2, "P": 3, "R": 4, "F": 5, "E": 6, "M": 7, "S": 8}
# How far (in accepted sentences) a GGA and an RMC of the same epoch may be apart.
_EPOCH_WINDOW = 30


def decode(data: bytes, origin_deg: tuple[float, float] | None = None) -> GpsLog:
    """Decode NMEA bytes with the core parser; x/y relative to ``origin_deg`` or the first fix.

    Fixes: every accepted GGA with quality > 0 and a position; an RMC with status A makes a fix
    only for an epoch (UTC time) without any accepted GGA, e.g. when the GGAs fail their checksum.
    """
    s = _core_sensing()
    parser = s.NmeaParser()
    gga, rmc, zda = s.NmeaSentence.gga, s.NmeaSentence.rmc, s.NmeaSentence.zda
    # (index, message copy) of the sentences that matter here, in arrival order.
    ggas: list[tuple[int, Any]] = []
    rmcs: list[tuple[int, Any]] = []
    dates: list[tuple[int, tuple[int, int, int, int] | None, tuple[int, int, int]]] = []
    index = 0
    for byte in strip_comments(data):
        event = parser.feed(byte)
        if event == s.NmeaSentence.none:
            continue
        index += 1
        if event == gga:
            ggas.append((index, parser.gga()))
        elif event in (rmc, zda):
            msg = parser.rmc() if event == rmc else parser.zda()
            if event == rmc:
                rmcs.append((index, msg))
            if msg.date.valid:
                key = _time_key(msg.time) if msg.time.valid else None
                dates.append((index, key, (msg.date.year, msg.date.month, msg.date.day)))
    parser.flush()

    gga_epochs: dict[tuple[int, int, int, int], list[int]] = {}
    for idx, g in ggas:
        if g.time.valid:
            gga_epochs.setdefault(_time_key(g.time), []).append(idx)
    candidates: list[tuple[int, Any, Fix]] = []
    for idx, g in ggas:
        if g.quality > 0 and g.has_position:
            candidates.append((idx, g.time, Fix(
                time_utc=None, lat_deg=g.position.lat_e7 / 1e7, lon_deg=g.position.lon_e7 / 1e7,
                quality=int(g.quality), satellites=int(g.satellites), hdop=_finite_or_none(g.hdop, 2),
                source="GGA", lat_e7=int(g.position.lat_e7), lon_e7=int(g.position.lon_e7))))
    for idx, r in rmcs:
        if not (r.status_valid and r.has_position and r.time.valid):
            continue
        near = gga_epochs.get(_time_key(r.time), [])
        if any(abs(i - idx) <= _EPOCH_WINDOW for i in near):
            continue  # the GGA of this epoch decides (and carries quality, satellites, HDOP)
        candidates.append((idx, r.time, Fix(
            time_utc=None, lat_deg=r.position.lat_e7 / 1e7, lon_deg=r.position.lon_e7 / 1e7,
            quality=_RMC_MODE_QUALITY.get(r.mode, 1), satellites=None, hdop=None, source="RMC",
            lat_e7=int(r.position.lat_e7), lon_e7=int(r.position.lon_e7))))
    candidates.sort(key=lambda item: item[0])

    dated: dict[tuple[int, int, int, int], list[tuple[int, tuple[int, int, int]]]] = {}
    for idx, key, date in dates:
        if key is not None:
            dated.setdefault(key, []).append((idx, date))
    out = GpsLog()
    d = 0
    latest: tuple[tuple[int, int, int, int] | None, tuple[int, int, int]] | None = None
    for idx, t, fix in candidates:
        while d < len(dates) and dates[d][0] < idx:
            latest = (dates[d][1], dates[d][2])
            d += 1
        date = None
        if t.valid:
            key = _time_key(t)
            same_epoch = [item for item in dated.get(key, []) if abs(item[0] - idx) <= _EPOCH_WINDOW]
            if same_epoch:
                # The RMC/ZDA of the same epoch (a GGA often comes before it in the cycle).
                date = min(same_epoch, key=lambda item: abs(item[0] - idx))[1]
            elif latest is not None and latest[0] is not None and latest[0] <= key:
                date = latest[1]  # the last date seen, unless midnight has passed since
        fix.time_utc = _format_time(t, date)
        out.fixes.append(fix)

    counters = parser.counters()
    out.rejected = {k: int(getattr(counters, k)) for k in REJECTED_KEYS}
    out.accepted = int(counters.accepted)
    out.noise_bytes = int(counters.noise_bytes)

    if origin_deg is not None:
        out.origin_lat_e7, out.origin_lon_e7 = (round(origin_deg[0] * 1e7), round(origin_deg[1] * 1e7))
    elif out.fixes:
        out.origin_lat_e7, out.origin_lon_e7 = out.fixes[0].lat_e7, out.fixes[0].lon_e7
    if out.origin_lat_e7 is not None:
        params = s.GeodeticParams()
        params.origin_lat_e7, params.origin_lon_e7 = out.origin_lat_e7, out.origin_lon_e7
        geo = s.GeodeticConverter(params)
        for fix in out.fixes:
            fix.x_m, fix.y_m = geo.to_local(s.GeoPoint(fix.lat_e7, fix.lon_e7))
    return out


def spread(fixes: list[Fix]) -> dict[str, float] | None:
    """Scatter of the fixes about their mean, in metres (what a stationary test is about)."""
    n = len(fixes)
    if n == 0:
        return None
    mx = sum(f.x_m for f in fixes) / n
    my = sum(f.y_m for f in fixes) / n
    sx = math.sqrt(sum((f.x_m - mx) ** 2 for f in fixes) / n)
    sy = math.sqrt(sum((f.y_m - my) ** 2 for f in fixes) / n)
    d = sorted(math.hypot(f.x_m - mx, f.y_m - my) for f in fixes)
    return {"mean_x_m": mx, "mean_y_m": my, "std_x_m": sx, "std_y_m": sy, "drms_m": math.hypot(sx, sy),
            "cep50_m": d[(n - 1) // 2] if n % 2 else 0.5 * (d[n // 2 - 1] + d[n // 2]),
            "r95_m": d[min(n - 1, math.ceil(0.95 * n) - 1)], "max_m": d[-1]}


def parse_origin(text: str) -> tuple[float, float]:
    """``LAT,LON`` in decimal degrees -> (lat, lon); UsageError naming --origin otherwise."""
    parts = text.split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        lat, lon = float(parts[0]), float(parts[1])
    except ValueError:
        raise UsageError(f"{PROG}: error: --origin {text!r}: expected LAT,LON in decimal degrees, "
                         "e.g. 50.377799,-4.126823") from None
    if not (math.isfinite(lat) and -90.0 <= lat <= 90.0):
        raise UsageError(f"{PROG}: error: --origin {text!r}: latitude must be within [-90, 90]")
    if not (math.isfinite(lon) and -180.0 <= lon <= 180.0):
        raise UsageError(f"{PROG}: error: --origin {text!r}: longitude must be within [-180, 180]")
    return lat, lon


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("gps", help="decode an NMEA log: fixes, rejected sentences, position spread",
                       description="Decode an NMEA 0183 log with the firmware's parser and print the "
                                   "fixes (GGA with quality > 0; RMC with status A for epochs without a "
                                   "GGA), the rejected sentences by reason and the spread of the "
                                   "positions in local ENU metres.")
    p.add_argument("file", metavar="FILE",
                   help="NMEA log: raw receiver bytes ('#' comment lines are skipped)")
    p.add_argument("--origin", metavar="LAT,LON",
                   help="origin of the local x (East), y (North) metres, decimal degrees "
                        "(default: the first fix); a negative latitude needs '=': --origin=-37.78,175.31")
    p.add_argument("--json", action="store_true",
                   help='print one JSON object {"fixes": [...], "rejected": {...}, ...}')
    p.set_defaults(run=run)


def _print_table(log: GpsLog, path: str) -> None:
    print(f"{PROG}: {path}")
    if log.fixes:
        print(f"  {'#':>4}  {'time (UTC)':<24} {'lat (deg)':>12} {'lon (deg)':>13} {'q':>2} {'sat':>3} "
              f"{'hdop':>5} {'x (m)':>9} {'y (m)':>9}")
        for i, f in enumerate(log.fixes, start=1):
            hdop = "-" if f.hdop is None else f"{f.hdop:.2f}"
            sats = "-" if f.satellites is None else str(f.satellites)
            print(f"  {i:>4}  {f.time_utc or '-':<24} {f.lat_deg:>12.7f} {f.lon_deg:>13.7f} {f.quality:>2} "
                  f"{sats:>3} {hdop:>5} {f.x_m:>9.3f} {f.y_m:>9.3f}"
                  + ("  (RMC)" if f.source == "RMC" else ""))
    errors = sum(v for k, v in log.rejected.items() if k != "unsupported")
    print(f"  fixes: {len(log.fixes)}   sentences accepted: {log.accepted}   rejected: {errors}   "
          f"ignored (unsupported types): {log.rejected['unsupported']}"
          + (f"   noise bytes: {log.noise_bytes}" if log.noise_bytes else ""))
    reasons = ", ".join(f"{k} {v}" for k, v in log.rejected.items() if k != "unsupported")
    print(f"  rejected by reason: {reasons}")
    if log.fixes:
        qualities: dict[int, int] = {}
        for f in log.fixes:
            qualities[f.quality] = qualities.get(f.quality, 0) + 1
        print("  fix quality: " + ", ".join(f"{QUALITY_NAMES.get(q, str(q))} {n}"
                                            for q, n in sorted(qualities.items())))
        assert log.origin_lat_e7 is not None and log.origin_lon_e7 is not None
        print(f"  origin: {log.origin_lat_e7 / 1e7:.7f}, {log.origin_lon_e7 / 1e7:.7f} "
              "(x East, y North in m)")
        sp = spread(log.fixes)
        assert sp is not None
        print(f"  mean position: x {sp['mean_x_m']:.3f} m, y {sp['mean_y_m']:.3f} m from the origin")
        print(f"  spread about the mean: std x {sp['std_x_m']:.3f} m, std y {sp['std_y_m']:.3f} m, "
              f"DRMS {sp['drms_m']:.3f} m; distance from the mean: median (CEP50) {sp['cep50_m']:.3f} m, "
              f"95 % {sp['r95_m']:.3f} m, max {sp['max_m']:.3f} m")


def run(args: argparse.Namespace) -> int:
    origin = parse_origin(args.origin) if args.origin is not None else None
    path = Path(args.file)
    try:
        data = path.read_bytes()
    except OSError as exc:
        reason = exc.strerror or exc.__class__.__name__
        raise UsageError(f"{PROG}: error: {args.file}: {reason}") from None
    log = decode(data, origin)
    if args.json:
        obj = {"fixes": [f.as_json() for f in log.fixes], "rejected": log.rejected, "accepted": log.accepted,
               "noise_bytes": log.noise_bytes,
               "origin": None if log.origin_lat_e7 is None else {"lat_deg": log.origin_lat_e7 / 1e7,
                                                                  "lon_deg": log.origin_lon_e7 / 1e7},
               "spread": spread(log.fixes)}
        print(json.dumps(obj))
        return 0
    _print_table(log, args.file)
    return 0
