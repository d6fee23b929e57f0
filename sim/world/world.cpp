// SPDX-License-Identifier: MIT
#include "sim/world/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rover {
namespace sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-12;

struct P2 {
  double x, y;
};

P2 sub(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
double dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }
double cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
// sqrt, not hypot: IEEE 754 rounds sqrt exactly (bit-identical everywhere) and it is much faster.
double norm2(P2 a) { return a.x * a.x + a.y * a.y; }
double norm(P2 a) { return std::sqrt(norm2(a)); }

// Incidence from the cosine between the unit ray and a unit normal, in [0, pi/2].
double incidence_from_cos(double c) { return std::acos(std::min(1.0, std::fabs(c))); }

// Squared distance from p to segment [a, b]; *u gets the clamped parameter of the closest point.
double point_segment_distance2(P2 p, P2 a, P2 b, double* u = nullptr) {
  const P2 e = sub(b, a);
  const double ee = dot(e, e);
  double t = 0.0;
  if (ee > kEps) t = std::clamp(dot(sub(p, a), e) / ee, 0.0, 1.0);
  if (u) *u = t;
  return norm2(sub(p, {a.x + t * e.x, a.y + t * e.y}));
}

double point_segment_distance(P2 p, P2 a, P2 b) { return std::sqrt(point_segment_distance2(p, a, b)); }

// Do segments [a, b] and [c, d] share a point (touching included)?
bool segments_intersect(P2 a, P2 b, P2 c, P2 d) {
  const double d1 = cross(sub(b, a), sub(c, a));
  const double d2 = cross(sub(b, a), sub(d, a));
  const double d3 = cross(sub(d, c), sub(a, c));
  const double d4 = cross(sub(d, c), sub(b, c));
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  // Collinear or touching cases: an endpoint on the other segment.
  auto on = [](P2 p, P2 q, P2 r) {  // r on [p, q], given collinear
    return std::min(p.x, q.x) - 1e-12 <= r.x && r.x <= std::max(p.x, q.x) + 1e-12 &&
           std::min(p.y, q.y) - 1e-12 <= r.y && r.y <= std::max(p.y, q.y) + 1e-12;
  };
  if (d1 == 0 && on(a, b, c)) return true;
  if (d2 == 0 && on(a, b, d)) return true;
  if (d3 == 0 && on(c, d, a)) return true;
  if (d4 == 0 && on(c, d, b)) return true;
  return false;
}

double segment_segment_distance(P2 a, P2 b, P2 c, P2 d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min(std::min(point_segment_distance(a, c, d), point_segment_distance(b, c, d)),
                  std::min(point_segment_distance(c, a, b), point_segment_distance(d, a, b)));
}

// Oriented rectangle: centre, unit axes, half extents; corners CCW.
struct Rect {
  P2 c;
  P2 ux, uy;
  double hx, hy;
  P2 corner[4];
  double radius;  // circumscribed

  Rect(double cx, double cy, double yaw, double len, double wid) {
    c = {cx, cy};
    ux = {std::cos(yaw), std::sin(yaw)};
    uy = {-ux.y, ux.x};
    hx = 0.5 * std::fabs(len);
    hy = 0.5 * std::fabs(wid);
    const double sx[4] = {1, -1, -1, 1};
    const double sy[4] = {1, 1, -1, -1};
    for (int i = 0; i < 4; ++i) {
      corner[i] = {c.x + sx[i] * hx * ux.x + sy[i] * hy * uy.x, c.y + sx[i] * hx * ux.y + sy[i] * hy * uy.y};
    }
    radius = std::sqrt(hx * hx + hy * hy);
  }
  // Local coordinates of a world point.
  P2 local(P2 p) const {
    const P2 d = sub(p, c);
    return {dot(d, ux), dot(d, uy)};
  }
  bool contains(P2 p) const {
    const P2 l = local(p);
    return std::fabs(l.x) <= hx && std::fabs(l.y) <= hy;
  }
  // Distance from a point to the rectangle (0 inside).
  double distance(P2 p) const {
    const P2 l = local(p);
    const double dx = std::max(std::fabs(l.x) - hx, 0.0);
    const double dy = std::max(std::fabs(l.y) - hy, 0.0);
    return std::sqrt(dx * dx + dy * dy);
  }
};

Rect box_rect(const Box& b) { return Rect(b.cx, b.cy, b.yaw_rad, b.sx, b.sy); }

// Separating-axis test; touching counts as overlap.
bool rects_overlap(const Rect& a, const Rect& b) {
  const double dx = a.c.x - b.c.x, dy = a.c.y - b.c.y;
  if (dx * dx + dy * dy > (a.radius + b.radius) * (a.radius + b.radius)) return false;
  const P2 axes[4] = {a.ux, a.uy, b.ux, b.uy};
  for (const P2& ax : axes) {
    double amin = kInf, amax = -kInf, bmin = kInf, bmax = -kInf;
    for (int i = 0; i < 4; ++i) {
      const double pa = dot(a.corner[i], ax), pb = dot(b.corner[i], ax);
      amin = std::min(amin, pa);
      amax = std::max(amax, pa);
      bmin = std::min(bmin, pb);
      bmax = std::max(bmax, pb);
    }
    if (amax < bmin || bmax < amin) return false;
  }
  return true;
}

double rects_distance(const Rect& a, const Rect& b) {
  if (rects_overlap(a, b)) return 0.0;
  double best = kInf;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      best = std::min(best, segment_segment_distance(a.corner[i], a.corner[(i + 1) % 4], b.corner[j],
                                                     b.corner[(j + 1) % 4]));
    }
  }
  return best;
}

bool rect_segment_overlap(const Rect& r, P2 a, P2 b) {
  if (r.contains(a) || r.contains(b)) return true;
  if (point_segment_distance(r.c, a, b) > r.radius) return false;
  for (int i = 0; i < 4; ++i) {
    if (segments_intersect(r.corner[i], r.corner[(i + 1) % 4], a, b)) return true;
  }
  return false;
}

double rect_segment_distance(const Rect& r, P2 a, P2 b) {
  if (rect_segment_overlap(r, a, b)) return 0.0;
  double best = kInf;
  for (int i = 0; i < 4; ++i) {
    best = std::min(best, segment_segment_distance(r.corner[i], r.corner[(i + 1) % 4], a, b));
  }
  return best;
}

// Ray (origin o, unit direction d) against primitives: distance t >= 0 and the incidence, or false.
bool ray_box(P2 o, P2 d, const Box& b, double* t_out, double* inc_out) {
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  const P2 rel = sub(o, {b.cx, b.cy});
  const double p[2] = {c * rel.x + s * rel.y, -s * rel.x + c * rel.y};
  const double v[2] = {c * d.x + s * d.y, -s * d.x + c * d.y};
  const double h[2] = {0.5 * std::fabs(b.sx), 0.5 * std::fabs(b.sy)};
  if (std::fabs(p[0]) <= h[0] && std::fabs(p[1]) <= h[1]) {
    *t_out = 0.0;
    *inc_out = 0.0;
    return true;
  }
  double t_near = -kInf, t_far = kInf;
  int axis = -1;
  for (int i = 0; i < 2; ++i) {
    if (std::fabs(v[i]) < kEps) {
      if (std::fabs(p[i]) > h[i]) return false;
      continue;
    }
    double t1 = (-h[i] - p[i]) / v[i], t2 = (h[i] - p[i]) / v[i];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_near) {
      t_near = t1;
      axis = i;
    }
    t_far = std::min(t_far, t2);
    if (t_near > t_far) return false;
  }
  if (axis < 0 || t_near < 0.0) return false;
  *t_out = t_near;
  *inc_out = incidence_from_cos(v[axis]);
  return true;
}

bool ray_circle(P2 o, P2 d, const Circle& c, double* t_out, double* inc_out) {
  const P2 f = sub(o, {c.cx, c.cy});
  const double b = dot(f, d);
  const double cc = dot(f, f) - c.r * c.r;
  if (cc <= 0.0) {
    *t_out = 0.0;
    *inc_out = 0.0;
    return true;
  }
  const double disc = b * b - cc;
  if (disc < 0.0 || b > 0.0) return false;
  const double t = -b - std::sqrt(disc);
  if (t < 0.0 || c.r <= 0.0) return false;
  const P2 n = {(f.x + t * d.x) / c.r, (f.y + t * d.y) / c.r};
  *t_out = t;
  *inc_out = incidence_from_cos(dot(n, d));
  return true;
}

bool ray_wall(P2 o, P2 d, const Wall& w, double* t_out, double* inc_out) {
  const P2 a = {w.x0, w.y0};
  const P2 e = {w.x1 - w.x0, w.y1 - w.y0};
  const double len = norm(e);
  if (len < kEps) return false;
  const double denom = cross(d, e);
  if (std::fabs(denom) < kEps * len) return false;  // parallel: grazing, no echo surface
  const P2 ao = sub(a, o);
  const double t = cross(ao, e) / denom;
  const double u = cross(ao, d) / denom;
  if (t < 0.0 || u < 0.0 || u > 1.0) return false;
  const P2 n = {-e.y / len, e.x / len};
  *t_out = t;
  *inc_out = incidence_from_cos(dot(n, d));
  return true;
}

}  // namespace

bool World::raycast(double x, double y, double angle_rad, double max_range_m, double* range_m,
                    double* incidence_rad) const {
  const P2 o = {x, y};
  const P2 d = {std::cos(angle_rad), std::sin(angle_rad)};
  double best = kInf, best_inc = 0.0;
  double t = 0.0, inc = 0.0;
  for (const Box& b : boxes) {
    if (ray_box(o, d, b, &t, &inc) && t < best) {
      best = t;
      best_inc = inc;
    }
  }
  for (const Circle& c : circles) {
    if (ray_circle(o, d, c, &t, &inc) && t < best) {
      best = t;
      best_inc = inc;
    }
  }
  for (const Wall& w : walls) {
    if (ray_wall(o, d, w, &t, &inc) && t < best) {
      best = t;
      best_inc = inc;
    }
  }
  if (!(best <= max_range_m)) return false;
  if (range_m) *range_m = best;
  if (incidence_rad) *incidence_rad = best_inc;
  return true;
}

bool World::on_tape(double x, double y) const { return tape_distance_m(x, y) <= 0.5 * tape_width_m; }

double World::tape_distance_m(double x, double y, double* progress) const {
  const P2 p = {x, y};
  double best2 = kInf;
  for (std::size_t k = 0; k < tapes.size(); ++k) {
    const auto& pts = tapes[k].points;
    if (pts.empty()) continue;
    if (k == 0 && progress) {
      // Progress needs the arc length up to the closest point of the first path.
      double path2 = pts.size() == 1 ? norm2(sub(p, {pts[0].first, pts[0].second})) : kInf;
      double best_s = 0.0, total = 0.0;
      for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
        const P2 a = {pts[i].first, pts[i].second};
        const P2 b = {pts[i + 1].first, pts[i + 1].second};
        double u = 0.0;
        const double d2 = point_segment_distance2(p, a, b, &u);
        const double seg = norm(sub(b, a));
        if (d2 < path2) {
          path2 = d2;
          best_s = total + u * seg;
        }
        total += seg;
      }
      best2 = std::min(best2, path2);
      *progress = total > 0.0 ? best_s / total : 0.0;
      continue;
    }
    if (pts.size() == 1) best2 = std::min(best2, norm2(sub(p, {pts[0].first, pts[0].second})));
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      best2 = std::min(best2, point_segment_distance2(p, {pts[i].first, pts[i].second},
                                                      {pts[i + 1].first, pts[i + 1].second}));
    }
  }
  if (progress && (tapes.empty() || tapes[0].points.empty())) *progress = 0.0;
  return std::sqrt(best2);
}

bool World::collides(double x, double y, double yaw, double length_m, double width_m) const {
  const Rect r(x, y, yaw, length_m, width_m);
  for (const Box& b : boxes) {
    if (rects_overlap(r, box_rect(b))) return true;
  }
  for (const Circle& c : circles) {
    if (r.distance({c.cx, c.cy}) <= c.r) return true;
  }
  for (const Wall& w : walls) {
    if (rect_segment_overlap(r, {w.x0, w.y0}, {w.x1, w.y1})) return true;
  }
  return false;
}

double World::clearance_m(double x, double y, double yaw, double length_m, double width_m) const {
  const Rect r(x, y, yaw, length_m, width_m);
  double best = kInf;
  for (const Box& b : boxes) best = std::min(best, rects_distance(r, box_rect(b)));
  for (const Circle& c : circles) best = std::min(best, std::max(0.0, r.distance({c.cx, c.cy}) - c.r));
  for (const Wall& w : walls) best = std::min(best, rect_segment_distance(r, {w.x0, w.y0}, {w.x1, w.y1}));
  return best;
}

double World::magnetic_deflection_rad(double x, double y) const {
  double sum = 0.0;
  for (const MagneticRegion& m : magnetic) {
    if ((x - m.cx) * (x - m.cx) + (y - m.cy) * (y - m.cy) <= m.radius_m * m.radius_m) sum += m.deflection_rad;
  }
  return sum;
}

double World::magnetic_field_scale(double x, double y) const {
  double scale = 1.0;
  for (const MagneticRegion& m : magnetic) {
    if ((x - m.cx) * (x - m.cx) + (y - m.cy) * (y - m.cy) <= m.radius_m * m.radius_m) scale *= m.field_scale;
  }
  return scale;
}

}  // namespace sim
}  // namespace rover
