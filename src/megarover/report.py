"""report.html of a SITL run: one self-contained page (inline SVG and CSS, no script, no external
URL), so it opens offline in any browser.

Sections: the summary table, the map (obstacles, magnetic regions, tape, truth and estimated paths,
target, start and final poses, events), then time charts sharing the time axis: speeds, heading and
heading error, PWM commands, link health, and per mode the distance to the target and the clearance
or the line cross-track error; finally the events list.

``render_report(data)`` takes plain arrays (a :class:`ReportData`), so it can be tested without the
simulator; ``write_report(result, path)`` builds that from a ``megarover.sitl.RunResult``.
"""

from __future__ import annotations

import html
import itertools
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["ReportData", "render_report", "report_data", "write_report"]

# Colours (colour-blind safe, Okabe-Ito).
BLUE, ORANGE, GREEN, RED, PURPLE, SKY, GREY, BLACK = (
    "#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#888888", "#222222")
MAX_POINTS = 1500  # per series; longer series are reduced to min/max per bucket


@dataclass
class ReportData:
    """What the report shows. Arrays share ``t_s``; positions are world ENU metres."""

    name: str
    mode: str
    summary: Mapping[str, Any]
    arrays: Mapping[str, np.ndarray]
    events: Sequence[tuple[float, str, str]] = ()
    boxes: Sequence[tuple[float, float, float, float, float]] = ()  # cx, cy, sx, sy, yaw_rad
    circles: Sequence[tuple[float, float, float]] = ()  # cx, cy, r
    walls: Sequence[tuple[float, float, float, float]] = ()  # x0, y0, x1, y1
    magnetic: Sequence[tuple[float, float, float, float]] = ()  # cx, cy, r, deflection_deg
    tapes: Sequence[Sequence[tuple[float, float]]] = ()
    tape_width_m: float = 0.05
    target: tuple[float, float] | None = None
    target_tolerance_m: float = 0.35
    robot_length_m: float = 0.25
    robot_width_m: float = 0.16
    description: str = ""
    windows: Sequence[tuple[float, float, str]] = ()  # fault windows: start_s, end_s, kind
    extra: Mapping[str, Any] = field(default_factory=dict)  # e.g. the scenario, for the footer


# ---- small SVG helpers ---------------------------------------------------------------------------

def _esc(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _num(v: float, step: float = 0.01) -> str:
    """A tick label with as many decimals as the tick step needs."""
    if abs(v) >= 1e6:
        return f"{v:.4g}"
    decimals = 0
    while decimals < 6 and abs(step * 10**decimals - round(step * 10**decimals)) > 1e-6:
        decimals += 1
    return f"{v:.{decimals}f}"


def _nice_step(span: float, target_ticks: int = 5) -> float:
    if not math.isfinite(span) or span <= 0:
        return 1.0
    raw = span / target_ticks
    mag = 10 ** math.floor(math.log10(raw))
    for m in (1, 2, 2.5, 5, 10):
        if raw <= m * mag:
            return m * mag
    return 10 * mag


def _ticks(lo: float, hi: float, target: int = 5, step: float | None = None) -> list[float]:
    """Round tick values covering [lo, hi] (every `step` when given)."""
    step = step or _nice_step(hi - lo, target)
    first = math.ceil(lo / step - 1e-9) * step
    out = []
    v = first
    while v <= hi + 1e-9 * step and len(out) < 50:
        out.append(0.0 if abs(v) < step * 1e-9 else v)
        v += step
    return out


def _reduce(x: np.ndarray, y: np.ndarray, max_points: int = MAX_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """Keep the shape of a long series: per bucket its first, min and max points, in time order."""
    n = len(x)
    if n <= max_points:
        return x, y
    buckets = max_points // 3
    edges = np.linspace(0, n, buckets + 1).astype(int)
    keep: list[int] = []
    for a, b in itertools.pairwise(edges):
        if b <= a:
            continue
        seg = y[a:b]
        finite = np.isfinite(seg)
        idx = {a, b - 1}
        if finite.any():
            idx.add(a + int(np.nanargmin(np.where(finite, seg, np.nan))))
            idx.add(a + int(np.nanargmax(np.where(finite, seg, np.nan))))
        keep.extend(sorted(idx))
    k = np.asarray(keep)
    return x[k], y[k]


def _polyline_segments(px: np.ndarray, py: np.ndarray) -> list[str]:
    """SVG point lists, split where a value is NaN/infinite."""
    ok = np.isfinite(px) & np.isfinite(py)
    out, cur = [], []
    for good, a, b in zip(ok, px, py, strict=True):
        if good:
            cur.append(f"{a:.1f},{b:.1f}")
        elif cur:
            out.append(" ".join(cur))
            cur = []
    if cur:
        out.append(" ".join(cur))
    return out


@dataclass
class Series:
    label: str
    y: np.ndarray
    color: str
    dash: str = ""
    width: float = 1.4
    step: bool = False
    break_jumps: float | None = None  # split the line where |dy| exceeds this (wrapped angles)


class Chart:
    """A time chart: series over a shared time axis, with shaded bands (failsafe, fault windows)."""

    def __init__(self, title: str, unit: str, t: np.ndarray, width: int = 920, height: int = 190) -> None:
        self.title, self.unit, self.t = title, unit, np.asarray(t, dtype=float)
        self.width, self.height = width, height
        self.series: list[Series] = []
        self.bands: list[tuple[float, float, str, str]] = []
        self.ylim: tuple[float, float] | None = None

    def add(self, series: Series) -> Chart:
        self.series.append(series)
        return self

    def band(self, t0: float, t1: float, color: str, label: str) -> Chart:
        self.bands.append((t0, t1, color, label))
        return self

    def svg(self) -> str:
        left, right, top, bottom = 62, 16, 36, 28
        w, h = self.width, self.height
        pw, ph = w - left - right, h - top - bottom
        t = self.t
        t0, t1 = (float(t[0]), float(t[-1])) if len(t) else (0.0, 1.0)
        if t1 <= t0:
            t1 = t0 + 1.0
        values = [s.y[np.isfinite(s.y)] for s in self.series]
        values = [v for v in values if len(v)]
        if self.ylim is not None:
            y0, y1 = self.ylim
        elif values:
            y0 = float(min(np.min(v) for v in values))
            y1 = float(max(np.max(v) for v in values))
        else:
            y0, y1 = 0.0, 1.0
        if y1 - y0 < 1e-9:
            pad = max(abs(y0) * 0.1, 0.5)
            y0, y1 = y0 - pad, y1 + pad
        else:
            pad = 0.06 * (y1 - y0)
            y0, y1 = y0 - pad, y1 + pad

        def sx(v: np.ndarray | float) -> Any:
            return left + (np.asarray(v, dtype=float) - t0) / (t1 - t0) * pw

        def sy(v: np.ndarray | float) -> Any:
            return top + (1.0 - (np.asarray(v, dtype=float) - y0) / (y1 - y0)) * ph

        parts = [f'<svg class="chart" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {h}" '
                 f'width="{w}" height="{h}" role="img" aria-label="{_esc(self.title)}">',
                 f'<text x="{left}" y="14" class="ctitle">{_esc(self.title)}</text>',
                 f'<rect x="{left}" y="{top}" width="{pw}" height="{ph}" class="plotbg"/>']
        for b0, b1, color, label in self.bands:
            a, b = float(sx(max(b0, t0))), float(sx(min(b1, t1)))
            if b > a:
                parts.append(f'<rect x="{a:.1f}" y="{top}" width="{max(b - a, 0.8):.1f}" height="{ph}" '
                             f'fill="{color}" opacity="0.18"><title>{_esc(label)}</title></rect>')
        yticks = _ticks(y0, y1, 4)
        ystep = yticks[1] - yticks[0] if len(yticks) > 1 else 1.0
        for v in yticks:
            yy = float(sy(v))
            parts.append(f'<line x1="{left}" x2="{left + pw}" y1="{yy:.1f}" y2="{yy:.1f}" class="grid"/>'
                         f'<text x="{left - 6}" y="{yy + 4:.1f}" class="tick" text-anchor="end">'
                         f'{_num(v, ystep)}</text>')
        xticks = _ticks(t0, t1, 8)
        xstep = xticks[1] - xticks[0] if len(xticks) > 1 else 1.0
        for v in xticks:
            xx = float(sx(v))
            parts.append(f'<line x1="{xx:.1f}" x2="{xx:.1f}" y1="{top}" y2="{top + ph}" class="grid"/>'
                         f'<text x="{xx:.1f}" y="{top + ph + 16}" class="tick" text-anchor="middle">'
                         f'{_num(v, xstep)}</text>')
        parts.append(f'<text x="14" y="{top + ph / 2:.0f}" class="tick" text-anchor="middle" '
                     f'transform="rotate(-90 14 {top + ph / 2:.0f})">{_esc(self.unit)}</text>')
        parts.append(f'<text x="{left + pw}" y="{h - 2}" class="tick" text-anchor="end">time [s]</text>')
        parts.append(f'<clipPath id="c{id(self)}"><rect x="{left}" y="{top}" width="{pw}" height="{ph}"/>'
                     f'</clipPath><g clip-path="url(#c{id(self)})">')
        for s in self.series:
            x, y = t, np.asarray(s.y, dtype=float)
            if len(x) != len(y) or not len(x):
                continue
            if s.break_jumps is not None:
                y = y.copy()
                jump = np.abs(np.diff(y)) > s.break_jumps
                if jump.any():  # insert NaN breaks at the wraps
                    idx = np.nonzero(jump)[0] + 1
                    x = np.insert(x, idx, np.nan)
                    y = np.insert(y, idx, np.nan)
            if s.step and len(x) > 1:
                x = np.repeat(x, 2)[1:]
                y = np.repeat(y, 2)[:-1]
            xr, yr = _reduce(x, y)
            for pts in _polyline_segments(sx(xr), sy(yr)):
                dash = f' stroke-dasharray="{s.dash}"' if s.dash else ""
                parts.append(f'<polyline points="{pts}" fill="none" stroke="{s.color}" '
                             f'stroke-width="{s.width}"{dash}/>')
        parts.append("</g>")
        lx = left + 8
        for s in self.series:  # legend under the title
            dash = f' stroke-dasharray="{s.dash}"' if s.dash else ""
            parts.append(f'<line x1="{lx}" x2="{lx + 18}" y1="{top - 9}" y2="{top - 9}" stroke="{s.color}" '
                         f'stroke-width="2.5"{dash}/>'
                         f'<text x="{lx + 22}" y="{top - 5}" class="legend">{_esc(s.label)}</text>')
            lx += 34 + 6 * len(s.label)
        parts.append("</svg>")
        return "".join(parts)


# ---- the map -------------------------------------------------------------------------------------

def _box_corners(cx: float, cy: float, sx: float, sy: float, yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]]) * 0.5
    return np.array([[cx + c * u - s * v, cy + s * u + c * v] for u, v in local])


def map_svg(d: ReportData, width: int = 920, max_height: int = 640) -> str:
    """The world map with both paths, equal scale on both axes."""
    a = d.arrays
    xs: list[np.ndarray] = [np.asarray(a["x_m"], float), np.asarray(a["est_x_m"], float)]
    ys: list[np.ndarray] = [np.asarray(a["y_m"], float), np.asarray(a["est_y_m"], float)]
    for cx, cy, sx_, sy_, yaw in d.boxes:
        corners = _box_corners(cx, cy, sx_, sy_, yaw)
        xs.append(corners[:, 0])
        ys.append(corners[:, 1])
    for cx, cy, r in d.circles:
        xs.append(np.array([cx - r, cx + r]))
        ys.append(np.array([cy - r, cy + r]))
    for x0, y0, x1, y1 in d.walls:
        xs.append(np.array([x0, x1]))
        ys.append(np.array([y0, y1]))
    for path in d.tapes:
        p = np.asarray(path, float)
        xs.append(p[:, 0])
        ys.append(p[:, 1])
    if d.target is not None:
        r = d.target_tolerance_m
        xs.append(np.array([d.target[0] - r, d.target[0] + r]))
        ys.append(np.array([d.target[1] - r, d.target[1] + r]))
    allx = np.concatenate([v[np.isfinite(v)] for v in xs])
    ally = np.concatenate([v[np.isfinite(v)] for v in ys])
    # Estimates that wander far off (a GPS locator's first fix) should not shrink the map to nothing.
    x0, x1 = float(np.min(allx)), float(np.max(allx))
    y0, y1 = float(np.min(ally)), float(np.max(ally))
    span = max(x1 - x0, y1 - y0, 1.0)
    margin = 0.08 * span + 0.3
    x0, x1, y0, y1 = x0 - margin, x1 + margin, y0 - margin, y1 + margin
    scale = min((width - 70) / (x1 - x0), (max_height - 50) / (y1 - y0))
    pw, ph = (x1 - x0) * scale, (y1 - y0) * scale
    left, top = 52, 12
    w, h = int(pw + left + 16), int(ph + top + 36)

    def px(x: Any) -> Any:
        return left + (np.asarray(x, float) - x0) * scale

    def py(y: Any) -> Any:
        return top + (y1 - np.asarray(y, float)) * scale

    def pts(x: Iterable[float], y: Iterable[float]) -> str:
        coords = zip(px(list(x)), py(list(y)), strict=True)
        return " ".join(f"{float(u):.1f},{float(v):.1f}" for u, v in coords)

    out = [f'<svg id="map" class="map" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {h}" width="{w}" '
           f'height="{h}" role="img" aria-label="map of the run">',
           f'<rect x="{left}" y="{top}" width="{pw:.1f}" height="{ph:.1f}" class="plotbg"/>']
    step = _nice_step(max(x1 - x0, y1 - y0), 10)  # one grid for both axes: squares on the floor
    for v in _ticks(x0, x1, step=step):
        xx = float(px(v))
        out.append(f'<line x1="{xx:.1f}" x2="{xx:.1f}" y1="{top}" y2="{top + ph:.1f}" class="grid"/>'
                   f'<text x="{xx:.1f}" y="{top + ph + 15:.1f}" class="tick" text-anchor="middle">'
                   f'{_num(v, step)}</text>')
    for v in _ticks(y0, y1, step=step):
        yy = float(py(v))
        out.append(f'<line x1="{left}" x2="{left + pw:.1f}" y1="{yy:.1f}" y2="{yy:.1f}" class="grid"/>'
                   f'<text x="{left - 6}" y="{yy + 4:.1f}" class="tick" text-anchor="end">'
                   f'{_num(v, step)}</text>')
    out.append(f'<text x="{left + pw:.1f}" y="{h - 4}" class="tick" text-anchor="end">x (East) [m]</text>'
               f'<text x="12" y="{top + ph / 2:.0f}" class="tick" text-anchor="middle" '
               f'transform="rotate(-90 12 {top + ph / 2:.0f})">y (North) [m]</text>')
    out.append(f'<g clip-path="url(#mapclip)"><clipPath id="mapclip"><rect x="{left}" y="{top}" '
               f'width="{pw:.1f}" height="{ph:.1f}"/></clipPath>')
    for cx, cy, r, deg in d.magnetic:
        out.append(f'<circle cx="{float(px(cx)):.1f}" cy="{float(py(cy)):.1f}" r="{r * scale:.1f}" '
                   f'class="magnetic"><title>compass disturbance {deg:g} deg</title></circle>')
    for path in d.tapes:
        p = np.asarray(path, float)
        out.append(f'<polyline points="{pts(p[:, 0], p[:, 1])}" class="tape" '
                   f'stroke-width="{max(d.tape_width_m * scale, 1.5):.1f}"><title>tape</title></polyline>')
    for cx, cy, sx_, sy_, yaw in d.boxes:
        c = _box_corners(cx, cy, sx_, sy_, yaw)
        out.append(f'<polygon points="{pts(c[:, 0], c[:, 1])}" class="obstacle"><title>box</title></polygon>')
    for cx, cy, r in d.circles:
        out.append(f'<circle cx="{float(px(cx)):.1f}" cy="{float(py(cy)):.1f}" r="{r * scale:.1f}" '
                   f'class="obstacle"><title>circle</title></circle>')
    for wx0, wy0, wx1, wy1 in d.walls:
        out.append(f'<line x1="{float(px(wx0)):.1f}" y1="{float(py(wy0)):.1f}" x2="{float(px(wx1)):.1f}" '
                   f'y2="{float(py(wy1)):.1f}" class="wall"><title>wall</title></line>')
    if d.target is not None:
        tx, ty = float(px(d.target[0])), float(py(d.target[1]))
        out.append(f'<circle cx="{tx:.1f}" cy="{ty:.1f}" r="{d.target_tolerance_m * scale:.1f}" class="tol"/>'
                   f'<path d="M{tx - 7:.1f},{ty - 7:.1f}L{tx + 7:.1f},{ty + 7:.1f}M{tx - 7:.1f},{ty + 7:.1f}'
                   f'L{tx + 7:.1f},{ty - 7:.1f}" class="target"><title>target</title></path>')
    ex, ey = _reduce(np.asarray(a["est_x_m"], float), np.asarray(a["est_y_m"], float))
    tx_, ty_ = np.asarray(a["x_m"], float), np.asarray(a["y_m"], float)
    for seg in _polyline_segments(px(ex), py(ey)):
        out.append(f'<polyline points="{seg}" fill="none" stroke="{ORANGE}" stroke-width="1.8" '
                   f'stroke-dasharray="5 3"><title>estimate (motor board)</title></polyline>')
    stride = len(tx_) // (4 * MAX_POINTS) + 1
    rx, ry = np.append(tx_[::stride], tx_[-1:]), np.append(ty_[::stride], ty_[-1:])
    for seg in _polyline_segments(px(rx), py(ry)):
        out.append(f'<polyline id="truth-path" points="{seg}" fill="none" stroke="{BLUE}" stroke-width="2">'
                   f'<title>truth</title></polyline>')
    if len(tx_):
        yaw = np.asarray(a["yaw_rad"], float)
        for i, cls in ((0, "start"), (len(tx_) - 1, "final")):
            c = _box_corners(tx_[i], ty_[i], d.robot_length_m, d.robot_width_m, yaw[i])
            nose = (tx_[i] + 0.5 * d.robot_length_m * math.cos(yaw[i]),
                    ty_[i] + 0.5 * d.robot_length_m * math.sin(yaw[i]))
            out.append(f'<polygon points="{pts(c[:, 0], c[:, 1])}" class="robot {cls}">'
                       f'<title>{cls} pose</title></polygon>'
                       f'<line x1="{float(px(tx_[i])):.1f}" y1="{float(py(ty_[i])):.1f}" '
                       f'x2="{float(px(nose[0])):.1f}" y2="{float(py(nose[1])):.1f}" class="nose"/>')
        t = np.asarray(a["t_s"], float)
        marks = {"failsafe_entered": RED, "escape_started": PURPLE, "line_lost": ORANGE, "collision": BLACK,
                 "target_reached": GREEN}
        for et, kind, detail in d.events:
            color = marks.get(kind)
            if color is None or not len(t):
                continue
            i = int(np.clip(np.searchsorted(t, et), 0, len(t) - 1))
            out.append(f'<circle cx="{float(px(tx_[i])):.1f}" cy="{float(py(ty_[i])):.1f}" r="4.5" '
                       f'fill="{color}" stroke="white" stroke-width="1"><title>{_esc(kind)} at {et:.2f} s '
                       f'{_esc(detail)}</title></circle>')
    out.append("</g>")
    legend = [(BLUE, "truth", ""), (ORANGE, "estimate", "5 3")]
    lx = left + 8
    for color, label, dash in legend:
        dash_attr = f' stroke-dasharray="{dash}"' if dash else ""
        out.append(f'<line x1="{lx}" x2="{lx + 20}" y1="{top + 12}" y2="{top + 12}" stroke="{color}" '
                   f'stroke-width="2.5"{dash_attr}/><text x="{lx + 24}" y="{top + 16}" class="legend">'
                   f'{label}</text>')
        lx += 90
    out.append("</svg>")
    return "".join(out)


# ---- page ----------------------------------------------------------------------------------------

_CSS = """
body{font:14px/1.4 system-ui,-apple-system,Segoe UI,Roboto,Helvetica,Arial,sans-serif;margin:0;color:#222;
background:#fafafa}
main{max-width:960px;margin:0 auto;padding:16px 20px 40px}
h1{font-size:22px;margin:8px 0 2px}h2{font-size:17px;margin:26px 0 8px;border-bottom:1px solid #ddd}
.badge{display:inline-block;padding:2px 10px;border-radius:10px;color:#fff;font-weight:600;margin-left:8px}
.reached,.completed{background:#009E73}.collision,.lost{background:#D55E00}.timeout,.stopped{background:#E69F00}
table{border-collapse:collapse;font-size:13px}
td,th{padding:3px 10px;border-bottom:1px solid #e5e5e5;text-align:left}
td.v{font-family:ui-monospace,Menlo,Consolas,monospace}
.cols{columns:2;column-gap:30px}
svg{display:block;margin:6px 0;background:#fff;border:1px solid #e2e2e2}
.plotbg{fill:#fff}.grid{stroke:#eee;stroke-width:1}.tick{font-size:11px;fill:#555}
.ctitle{font-size:13px;font-weight:600;fill:#333}.legend{font-size:11px;fill:#333}
.obstacle{fill:#b9a27a;stroke:#6b5a3a;stroke-width:1.2}.wall{stroke:#444;stroke-width:4;stroke-linecap:round}
.tape{fill:none;stroke:#111;stroke-linejoin:round;stroke-linecap:butt;opacity:.85}
.magnetic{fill:#CC79A7;fill-opacity:.12;stroke:#CC79A7;stroke-dasharray:4 3}
.tol{fill:none;stroke:#009E73;stroke-dasharray:3 3}.target{stroke:#D55E00;stroke-width:3}
.robot{fill:none;stroke:#0072B2;stroke-width:1.5}.robot.start{stroke:#555}.nose{stroke:#D55E00;stroke-width:2}
.note{color:#666;font-size:12px}
"""


def _fmt(value: Any) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if abs(value) < 1e-9:
            return "0"
        return f"{value:.4g}" if abs(value) < 1e5 else f"{value:.6g}"
    if isinstance(value, Mapping):
        return ", ".join(f"{k} {v}" for k, v in value.items()) or "—"
    if isinstance(value, list | tuple):
        return "; ".join(map(str, value)) or "—"
    return str(value)


def _summary_table(summary: Mapping[str, Any]) -> str:
    rows = "".join(f"<tr><th>{_esc(k)}</th><td class=v>{_esc(_fmt(v))}</td></tr>" for k, v in summary.items())
    return f'<div class="cols"><table id="summary">{rows}</table></div>'


def _events_table(events: Sequence[tuple[float, str, str]]) -> str:
    if not events:
        return '<p class="note">No events.</p>'
    rows = "".join(f"<tr><td class=v>{t:.3f}</td><td>{_esc(kind)}</td><td>{_esc(detail)}</td></tr>"
                   for t, kind, detail in events)
    return f'<table id="events"><tr><th>t [s]</th><th>event</th><th>detail</th></tr>{rows}</table>'


def _intervals(t: np.ndarray, flag: np.ndarray) -> list[tuple[float, float]]:
    """[start, end) times where flag is non-zero."""
    if not len(t):
        return []
    f = np.asarray(flag).astype(bool)
    edges = np.diff(np.concatenate([[False], f, [False]]).astype(int))
    starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    return [(float(t[s]), float(t[e - 1]) + dt) for s, e in zip(starts, ends, strict=True)]


def _signed_pwm(pwm: np.ndarray, direction: np.ndarray) -> np.ndarray:
    # link::MotorDirection: 0 release, 1 forward, 2 backward, 3 brake.
    sign = np.where(direction == 2, -1.0, np.where(direction == 1, 1.0, 0.0))
    return np.asarray(pwm, float) * sign


def charts(d: ReportData) -> list[Chart]:
    a = d.arrays
    t = np.asarray(a["t_s"], float)
    bands: list[tuple[float, float, str, str]] = []
    if "failsafe" in a:
        bands += [(s, e, RED, "failsafe (motors braked)") for s, e in _intervals(t, a["failsafe"])]
    for s, e, kind in d.windows:
        bands.append((s, e, PURPLE, kind))
    out: list[Chart] = []

    def chart(title: str, unit: str) -> Chart:
        c = Chart(title, unit, t)
        for b in bands:
            c.band(*b)
        out.append(c)
        return c

    c = chart("tread speeds (truth)", "m/s")
    c.add(Series("left", np.asarray(a["v_left_m_s"], float), BLUE))
    c.add(Series("right", np.asarray(a["v_right_m_s"], float), ORANGE))
    c.add(Series("mean", 0.5 * (np.asarray(a["v_left_m_s"], float) + np.asarray(a["v_right_m_s"], float)),
                 GREY, dash="4 3"))

    deg = 180.0 / math.pi
    c = chart("heading", "deg")
    c.add(Series("truth", np.asarray(a["yaw_rad"], float) * deg, BLUE, break_jumps=180))
    c.add(Series("estimate", np.asarray(a["est_yaw_rad"], float) * deg, ORANGE, dash="5 3", break_jumps=180))
    if "fused_yaw_rad" in a:
        c.add(Series("fused (sensor board)", np.asarray(a["fused_yaw_rad"], float) * deg, GREEN, width=1.0,
                     break_jumps=180))
    c = chart("heading error (estimate − truth)", "deg")
    truth = np.asarray(a["yaw_rad"], float)
    err = np.arctan2(np.sin(np.asarray(a["est_yaw_rad"], float) - truth),
                     np.cos(np.asarray(a["est_yaw_rad"], float) - truth)) * deg
    c.add(Series("estimate", err, ORANGE))
    if "fused_yaw_rad" in a:
        fe = np.asarray(a["fused_yaw_rad"], float) - truth
        c.add(Series("fused", np.arctan2(np.sin(fe), np.cos(fe)) * deg, GREEN, width=1.0))

    c = chart("PWM commands (signed by direction; brake and release = 0)", "PWM")
    c.add(Series("left", _signed_pwm(a["pwm_left"], a["dir_left"]), BLUE, step=True))
    c.add(Series("right", _signed_pwm(a["pwm_right"], a["dir_right"]), ORANGE, step=True))

    c = chart("localisation error |estimate − truth|", "m")
    c.add(Series("position", np.hypot(np.asarray(a["est_x_m"], float) - a["x_m"],
                                      np.asarray(a["est_y_m"], float) - a["y_m"]), PURPLE))

    c = chart("link health: motor board failsafe (shaded: failsafe, purple: fault windows)", "0/1")
    c.ylim = (0.0, 1.0)
    if "failsafe" in a:
        c.add(Series("failsafe", np.asarray(a["failsafe"], float), RED, step=True))
    for name, color in (("link_rejected", BLUE), ("link_lost", ORANGE)):
        if name in d.extra:
            lt, lv = d.extra[name]
            if len(lt) and np.max(lv) > 0:
                c.ylim = None
                c.add(Series(f"{name} (status frames, cumulative)", np.interp(t, lt, lv), color))

    if d.mode == "target":
        c = chart("distance to the target and clearance to obstacles (truth)", "m")
        if "target_distance_m" in a:
            c.add(Series("target distance", np.asarray(a["target_distance_m"], float), GREEN))
        if "clearance_m" in a:
            clear = np.asarray(a["clearance_m"], float)
            if np.isfinite(clear).any():
                c.add(Series("clearance", np.minimum(clear, 3.0), RED))
    else:
        c = chart("line: distance to the tape centreline (truth) and line bits L·4+M·2+R", "m / bits×0.01")
        if "tape_distance_m" in a:
            c.add(Series("cross-track", np.asarray(a["tape_distance_m"], float), BLUE))
        if "line_bits" in a:
            bits = np.asarray(a["line_bits"], float) * 0.01
            c.add(Series("line bits ×0.01", bits, GREY, step=True, width=1.0))
    return out


def render_report(d: ReportData) -> str:
    """The whole page as a string."""
    s = d.summary
    outcome = str(s.get("outcome", ""))
    head = (f"<h1>{_esc(d.name)}<span class='badge {_esc(outcome)}' id='outcome'>{_esc(outcome)}</span></h1>"
            f"<p class=note>{_esc(d.description)}</p>" if d.description else
            f"<h1>{_esc(d.name)}<span class='badge {_esc(outcome)}' id='outcome'>{_esc(outcome)}</span></h1>")
    facts = (f"<p>{_esc(d.mode)} run, observer {_esc(s.get('observer', '?'))}, guidance "
             f"{_esc(s.get('guidance', '?'))}, seed {_esc(s.get('seed', '?'))}: simulated "
             f"{_fmt(s.get('sim_time_s'))} s in {_fmt(s.get('wall_time_s'))} s "
             f"({_fmt(s.get('real_time_factor'))}× real time).</p>")
    body = [head, facts, "<h2>Map</h2>", map_svg(d),
            "<p class=note>Blue: true path; orange dashed: the motor board's estimate; brown: obstacles; "
            "black: tape; pink dashed: compass disturbance; green circle: target tolerance. Dots: red "
            "failsafe, purple escape, orange line lost, green target reached (hover for details).</p>",
            "<h2>Summary</h2>", _summary_table(s), "<h2>Time histories</h2>"]
    body += [c.svg() for c in charts(d)]
    body += ["<h2>Events</h2>", _events_table(d.events)]
    scenario = d.extra.get("scenario_yaml")
    if scenario:
        body += ["<h2>Scenario</h2>", f"<pre>{_esc(scenario)}</pre>"]
    return ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            "<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>megarover run: {_esc(d.name)}</title><style>{_CSS}</style></head>"
            f"<body><main>{''.join(body)}</main></body></html>\n")


# ---- from a run ----------------------------------------------------------------------------------

def _log_series(log_lines: Sequence[str], names: Sequence[str]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Columns of the SD log rows (board clock from the first row), via the bound log parser."""
    if len(log_lines) < 2:
        return {}
    from megarover import _core

    t, cols = [], {n: [] for n in names}  # type: ignore[var-annotated]
    for line in log_lines[1:]:
        _status, record, _ = _core.log.parse_row(line)
        if record is None:
            continue
        t.append(record.t_ms * 1e-3)
        for n in names:
            cols[n].append(float(getattr(record, n)))
    if not t:
        return {}
    tt = np.asarray(t) - t[0]
    return {n: (tt, np.asarray(v)) for n, v in cols.items()}


def report_data(result: Any) -> ReportData:
    """A ReportData from a megarover.sitl.RunResult."""
    import yaml

    sc = result.scenario
    boxes, circles, walls, magnetic, windows = [], [], [], [], []
    for ob in sc.world.obstacles:
        s = ob.spec
        if ob.kind == "box":
            boxes.append((s.center_m[0], s.center_m[1], s.size_m[0], s.size_m[1], math.radians(s.yaw_deg)))
        elif ob.kind == "circle":
            circles.append((s.center_m[0], s.center_m[1], s.radius_m))
        else:
            walls.append((s.from_m[0], s.from_m[1], s.to_m[0], s.to_m[1]))
    for f in sc.faults:
        s = f.spec
        if f.kind == "compass_disturbance":
            magnetic.append((s.center_m[0], s.center_m[1], s.radius_m, s.deflection_deg))
        elif getattr(s, "start_s", None) is not None:
            end = sc.duration_s if getattr(s, "duration_s", None) is None else s.start_s + s.duration_s
            windows.append((float(s.start_s), float(end), f.kind.replace("_", " ")))
    tx, ty = result.info.get("target_x_m"), result.info.get("target_y_m")
    target = (float(tx), float(ty)) if tx is not None and ty is not None and math.isfinite(tx) and \
        math.isfinite(ty) and sc.mode == "target" else None
    line = sc.world.line
    extra: dict[str, Any] = {"scenario_yaml": yaml.safe_dump(
        json.loads(sc.model_dump_json(exclude_defaults=True)), sort_keys=False)}
    extra.update(_log_series(result.log_lines, ("link_rejected", "link_lost")))
    return ReportData(
        name=sc.name, mode=sc.mode, summary=result.summary, arrays=result.arrays,
        events=[(e.t_s, e.kind, e.detail) for e in result.events], boxes=boxes, circles=circles, walls=walls,
        magnetic=magnetic, tapes=[list(p) for p in line.paths_m] if line else [],
        tape_width_m=line.width_m if line else 0.05, target=target,
        target_tolerance_m=sc.sim.target_tolerance_m, description=sc.description, windows=windows,
        extra=extra)


def write_report(result: Any, path: str | Path) -> Path:
    """Write report.html for a RunResult; returns the path."""
    path = Path(path)
    path.write_text(render_report(report_data(result)), encoding="utf-8")
    return path
