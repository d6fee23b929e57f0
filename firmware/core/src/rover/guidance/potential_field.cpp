// SPDX-License-Identifier: MIT
#include "rover/guidance/potential_field.h"

#include <float.h>

#include "rover/math/angle.h"
#include "rover/util/scalar.h"

namespace rover {
namespace guidance {

using math::Vec2;

namespace {

float elapsed_s(uint32_t now_us, uint32_t since_us) {
  return static_cast<float>(now_us - since_us) * 1e-6f;  // unsigned difference survives the wrap
}

bool finite_vec(const Vec2& v) { return util::is_finite(v.x) && util::is_finite(v.y); }

// Closer echoes than the HC-SR04's 2 cm are not real; clamping keeps the laws finite.
constexpr float kMinObstacleDistanceM = 0.02f;
// Points this far on the wrong side of the robot's axis still count as "ahead" when following [m].
constexpr float kFollowSideToleranceM = 0.10f;
// Weight of the push away from an echo ahead on the side not followed, at zero distance [-].
constexpr float kOtherSidePush = 2.0f;
// The three sonars cover +-45 deg (+-30 deg axes, 15 deg half-cones); beyond, only memory sees.
constexpr float kSonarHalfFieldRad = 0.785398163f;
constexpr float kTanSonarHalfField = 1.0f;

}  // namespace

const char* field_mode_name(FieldMode mode) {
  switch (mode) {
    case FieldMode::kAttract: return "attract";
    case FieldMode::kEscape: return "escape";
    case FieldMode::kReached: return "reached";
  }
  return "?";
}

PotentialFieldParams potential_field_params(FieldVariant variant) {
  PotentialFieldParams p;
  p.variant = variant;
  if (variant == FieldVariant::kSeed) {
    // Table 5 in SI (MODEL.md 13): distances in m, speeds in m/s.
    p.attraction_gain_m_s = 0.72f;
    p.quadratic_radius_m = 0.0f;
    p.speed_max_m_s = 1.0f;
    p.reach_distance_m = 0.30f;
    p.reach_release_m = FLT_MAX;  // "while the target is unchanged the decision will be this last"
    p.turn_slowdown = false;
  }
  return p;
}

PotentialField::PotentialField(const PotentialFieldParams& params) : _params(params) { reset(); }

void PotentialField::reset() {
  _mode = FieldMode::kAttract;
  _has_target = false;
  _progress_ref_m = 0.0f;
  _progress_ref_us = 0;
  _weak = false;
  _weak_since_us = 0;
  _hit_distance_m = 0.0f;
  _escape_start_us = 0;
  _side = _params.default_follow_side >= 0 ? 1 : -1;
  for (uint8_t i = 0; i < kMemorySize; ++i) _memory[i].used = false;
}

uint8_t PotentialField::memory_count() const {
  uint8_t n = 0;
  for (uint8_t i = 0; i < kMemorySize; ++i) n = static_cast<uint8_t>(n + (_memory[i].used ? 1 : 0));
  return n;
}

bool PotentialField::memory_point(uint8_t i, Vec2* out) const {
  if (i >= kMemorySize || !_memory[i].used || out == nullptr) return false;
  *out = _memory[i].position_m;
  return true;
}

Vec2 PotentialField::attraction(const Vec2& position_m, const Vec2& target_m) const {
  const Vec2 e = target_m - position_m;
  const float d = e.norm();
  if (!(d > 1e-6f)) return Vec2();
  const float k = _params.attraction_gain_m_s;
  const float dq = _params.quadratic_radius_m;
  if (_params.variant == FieldVariant::kDefault && dq > 0.0f && d < dq) return e * (k / dq);
  return e * (k / d);
}

Vec2 PotentialField::repulsion(const Vec2& position_m, const ObstaclePoint& point) const {
  const Vec2 r = position_m - point.position_m;
  const float raw = r.norm();
  if (!(raw > 0.0f) || !util::is_finite(raw)) return Vec2();
  const float d = util::max_of(raw, kMinObstacleDistanceM);
  const Vec2 u = r / raw;
  if (_params.variant == FieldVariant::kSeed) {
    // Side sonars V = -K ln d (|f| = K/d); middle V = K/d (|f| = K/d^2); no cut-off.
    const bool middle = util::abs_of(point.bearing_rad) < 0.01f;
    const float mag = middle ? _params.seed_middle_gain / (d * d) : _params.seed_side_gain / d;
    return u * mag;
  }
  const float d0 = _params.influence_distance_m;
  if (!(d < d0)) return Vec2();
  // V = K_o (1/d - 1/d0)^2 / 2  ->  |f| = K_o (1/d - 1/d0) / d^2.
  return u * (_params.repulsion_gain * (1.0f / d - 1.0f / d0) / (d * d));
}

void PotentialField::remember(const Vec2& q, uint32_t now_us) {
  const float spacing_sq = _params.memory_spacing_m * _params.memory_spacing_m;
  uint8_t free_slot = kMemorySize;
  uint8_t oldest = 0;
  uint32_t oldest_age = 0;
  for (uint8_t i = 0; i < kMemorySize; ++i) {
    Remembered& m = _memory[i];
    if (!m.used) {
      if (free_slot == kMemorySize) free_slot = i;
      continue;
    }
    if ((m.position_m - q).norm_sq() < spacing_sq) {
      m.seen_us = now_us;  // the same bit of wall seen again
      return;
    }
    const uint32_t age = now_us - m.seen_us;
    if (age >= oldest_age) {
      oldest_age = age;
      oldest = i;
    }
  }
  const uint8_t slot = free_slot != kMemorySize ? free_slot : oldest;
  _memory[slot].position_m = q;
  _memory[slot].seen_us = now_us;
  _memory[slot].used = true;
}

void PotentialField::forget_old(uint32_t now_us) {
  for (uint8_t i = 0; i < kMemorySize; ++i) {
    if (_memory[i].used && elapsed_s(now_us, _memory[i].seen_us) > _params.memory_time_s) {
      _memory[i].used = false;
    }
  }
}

bool PotentialField::nearest_remembered(const Vec2& p, Vec2* q, float* d) const {
  float best = FLT_MAX;
  for (uint8_t i = 0; i < kMemorySize; ++i) {
    if (!_memory[i].used) continue;
    const float dd = (_memory[i].position_m - p).norm_sq();
    if (dd < best) {
      best = dd;
      *q = _memory[i].position_m;
    }
  }
  if (best == FLT_MAX) return false;
  *d = sqrtf(best);
  return true;
}

bool PotentialField::corridor_free(const Vec2& p, const Vec2& target_m, float distance_m) const {
  if (!(distance_m > 1e-6f)) return true;
  const Vec2 dir = (target_m - p) / distance_m;
  const float length = util::min_of(distance_m, _params.corridor_length_m);
  for (uint8_t i = 0; i < kMemorySize; ++i) {
    if (!_memory[i].used) continue;
    const Vec2 v = _memory[i].position_m - p;
    const float along = v.dot(dir);
    if (along <= 0.0f || along > length) continue;
    if (util::abs_of(dir.cross(v)) < _params.corridor_half_width_m) return false;
  }
  return true;
}

void PotentialField::start_escape(const Vec2& p, float yaw_rad, const ObstaclePoint* points, uint8_t count,
                                  float distance_m, uint32_t now_us) {
  _mode = FieldMode::kEscape;
  _hit_distance_m = distance_m;
  _escape_start_us = now_us;
  // Keep the nearest obstacle on the side it is already on (turn away from it). Dead ahead, keep the
  // nearer of the left/right echoes on its side; symmetric, use the configured default.
  Vec2 q;
  float d = 0.0f;
  int8_t side = _params.default_follow_side >= 0 ? 1 : -1;
  if (nearest_remembered(p, &q, &d)) {
    const float bearing = math::angle_diff_rad((q - p).angle_rad(), yaw_rad);
    if (util::abs_of(bearing) > 0.15f) {
      side = bearing > 0.0f ? 1 : -1;
    } else {
      float left = FLT_MAX, right = FLT_MAX;
      for (uint8_t i = 0; i < count; ++i) {
        const float dk = (points[i].position_m - p).norm();
        if (points[i].bearing_rad > 0.01f) left = util::min_of(left, dk);
        if (points[i].bearing_rad < -0.01f) right = util::min_of(right, dk);
      }
      if (left < right - 0.02f) side = 1;
      if (right < left - 0.02f) side = -1;
    }
  }
  _side = side;
}

float PotentialField::follow_heading(const Vec2& p, float yaw_rad) const {
  // The boundary is the nearest remembered point on the followed side (or just across the axis).
  // The other side only pushes: in a passage narrower than twice the follow distance the far wall
  // is as near as the followed one, and adopting it as the boundary would turn the robot round.
  const float side = static_cast<float>(_side);
  const float df = _params.follow_distance_m;
  float best_follow = FLT_MAX, best_other = FLT_MAX;
  Vec2 qf, qo;
  for (uint8_t i = 0; i < kMemorySize; ++i) {
    if (!_memory[i].used) continue;
    const Vec2 v = _memory[i].position_m - p;
    const Vec2 b = v.rotated(-yaw_rad);  // body frame: x forward, y left
    const float dd = v.norm_sq();
    if (side * b.y >= -kFollowSideToleranceM) {
      if (dd < best_follow) {
        best_follow = dd;
        qf = _memory[i].position_m;
      }
    } else if (b.x > 0.0f && dd < best_other) {
      best_other = dd;
      qo = _memory[i].position_m;
    }
  }
  Vec2 dir;
  const float d = best_follow < FLT_MAX ? sqrtf(best_follow) : FLT_MAX;
  if (d > _params.follow_range_m || !(d > 1e-4f)) {
    // Lost the boundary (e.g. round a thin end faster than the memory refreshed): arc back towards it.
    dir = Vec2::from_polar(1.0f, yaw_rad + side * 0.5f);
  } else {
    const Vec2 n = (p - qf) / d;  // from the obstacle to the robot
    const Vec2 tangent = n.rotated(side * (math::kPi * 0.5f));
    // Rounding a convex end the boundary point falls behind, unseen, and the real end may reach past
    // the last remembered point by a cone's width: widen the berth as the point moves from abeam
    // (no margin, a straight wall) to straight behind (full margin).
    const float behind = util::clamp(-(qf - p).dot(Vec2::from_polar(1.0f, yaw_rad)) / d, 0.0f, 1.0f);
    const float target = df + _params.follow_corner_margin_m * behind;
    // theta > 0 steers towards the obstacle (too far), < 0 away (too close).
    const float theta = util::clamp(_params.follow_gain_rad_m * (d - target), -1.0f, 1.0f);
    dir = tangent * cosf(theta) - n * sinf(theta);
  }
  if (best_other < df * df && best_other > 1e-8f) {
    const float dother = sqrtf(best_other);
    dir += (p - qo) * (kOtherSidePush * (df - dother) / (df * dother));
  }
  return dir.norm_sq() > 1e-12f ? dir.angle_rad() : yaw_rad;
}

float PotentialField::clearance_ahead(const Vec2& p, float yaw_rad, const ObstaclePoint* points,
                                      uint8_t count) const {
  // Free length of the robot's swept corridor, from this tick's echoes and, outside the sonars'
  // field, from the remembered points (an edge passed a moment ago is beside the robot, where no
  // sonar looks any more). Inside the field the sonars are trusted: a remembered point there may be
  // a cone artefact, e.g. a wide gap seen as closed from far away.
  float best = FLT_MAX;
  const float half = _params.corridor_half_width_m;
  for (uint8_t i = 0; i < count; ++i) {
    const Vec2 b = (points[i].position_m - p).rotated(-yaw_rad);  // body frame
    if (b.x > 0.0f && util::abs_of(b.y) < half) best = util::min_of(best, b.x);
  }
  if (_params.variant == FieldVariant::kDefault) {
    for (uint8_t i = 0; i < kMemorySize; ++i) {
      if (!_memory[i].used) continue;
      const Vec2 b = (_memory[i].position_m - p).rotated(-yaw_rad);
      if (b.x > 0.0f && util::abs_of(b.y) < half && util::abs_of(b.y) > b.x * kTanSonarHalfField) {
        best = util::min_of(best, b.x);
      }
    }
  }
  return best;
}

Vec2 PotentialField::unseen_repulsion(const Vec2& p, float yaw_rad) const {
  // The nearest remembered point on each side outside the sonar cones repels like an echo would.
  float best[2] = {FLT_MAX, FLT_MAX};
  Vec2 q[2];
  // Bearings by rotating into the body frame once, not atan2 per point: on the AVR each atan2f or
  // sinf costs about 0.2 ms and the memory holds 32 points (this loop dominated the control step).
  // Inside the field |bearing| <= pi/4, i.e. ahead and |left| <= forward (tan(pi/4) = 1).
  static_assert(kSonarHalfFieldRad > 0.7853f && kSonarHalfFieldRad < 0.7854f, "the test below assumes pi/4");
  const float c = cosf(yaw_rad), sn = sinf(yaw_rad);
  for (uint8_t i = 0; i < kMemorySize; ++i) {
    if (!_memory[i].used) continue;
    const Vec2 v = _memory[i].position_m - p;
    const float ahead = v.x * c + v.y * sn, left = v.y * c - v.x * sn;
    if (ahead > 0.0f && util::abs_of(left) <= ahead) continue;
    const uint8_t s = left > 0.0f ? 0 : 1;
    const float dd = v.norm_sq();
    if (dd < best[s]) {
      best[s] = dd;
      q[s] = _memory[i].position_m;
    }
  }
  Vec2 f;
  const float d0 = _params.unseen_influence_distance_m;
  for (uint8_t s = 0; s < 2; ++s) {
    if (best[s] == FLT_MAX) continue;
    const float d = util::max_of(static_cast<float>(sqrtf(best[s])), kMinObstacleDistanceM);
    if (!(d < d0)) continue;
    f += (p - q[s]) * (_params.repulsion_gain * (1.0f / d - 1.0f / d0) / (d * d * d));
  }
  return f;
}

FieldCommand PotentialField::seed_step(const Vec2& p, float yaw_rad, const ObstaclePoint* points, uint8_t count,
                                       FieldCommand cmd) {
  const PotentialFieldParams& P = _params;
  const float fnorm = cmd.force_m_s.norm();
  const FieldMode before = _mode;
  if (fnorm < P.seed_local_min_speed_m_s) {
    // Turn away from the sonar with the nearest echo: phi - sgn(g) K_g |g|, |g| = pi/6.
    float best = FLT_MAX, bearing = 0.0f, left = FLT_MAX, right = FLT_MAX;
    for (uint8_t i = 0; i < count; ++i) {
      const float dk = (points[i].position_m - p).norm();
      if (dk < best) {
        best = dk;
        bearing = points[i].bearing_rad;
      }
      if (points[i].bearing_rad > 0.01f) left = util::min_of(left, dk);
      if (points[i].bearing_rad < -0.01f) right = util::min_of(right, dk);
    }
    float s = util::sign_of(bearing);
    if (s == 0.0f) s = right < left ? -1.0f : 1.0f;  // middle nearest: away from the nearer side; else right
    const float gamma = util::abs_of(bearing) > 0.01f ? util::abs_of(bearing) : math::kPi / 6.0f;
    cmd.heading_rad = math::wrap_angle_rad(yaw_rad - s * P.seed_escape_gain * gamma);
    cmd.speed_m_s = P.seed_escape_speed_m_s;
    _mode = FieldMode::kEscape;
  } else {
    cmd.heading_rad = cmd.force_m_s.angle_rad();
    cmd.speed_m_s = util::min_of(fnorm, P.speed_max_m_s);
    _mode = FieldMode::kAttract;
  }
  cmd.mode = _mode;
  cmd.escape_started = _mode == FieldMode::kEscape && before != FieldMode::kEscape;
  cmd.escape_ended = _mode != FieldMode::kEscape && before == FieldMode::kEscape;
  return cmd;
}

FieldCommand PotentialField::update(const Vec2& position_m, float yaw_rad, const Vec2& target_m,
                                    const ObstaclePoint* points, uint8_t count, uint32_t now_us) {
  const PotentialFieldParams& P = _params;
  FieldCommand cmd;
  cmd.mode = _mode;
  if (!finite_vec(position_m) || !util::is_finite(yaw_rad) || !finite_vec(target_m)) {
    cmd.heading_rad = util::is_finite(yaw_rad) ? yaw_rad : 0.0f;
    return cmd;  // no trustworthy pose: stand still
  }
  cmd.heading_rad = yaw_rad;
  const Vec2 p = position_m;
  const float d = (target_m - p).norm();
  cmd.distance_to_target_m = d;

  if (!_has_target || (target_m - _target).norm_sq() > 1e-4f) {
    // A new target: fresh stagnation and escape bookkeeping (the obstacles are still where they were).
    _has_target = true;
    _target = target_m;
    _mode = FieldMode::kAttract;
    _progress_ref_m = d;
    _progress_ref_us = now_us;
    _weak = false;
  }

  // Copy the usable echoes (finite, at most kMaxPoints).
  ObstaclePoint pts[kMaxPoints];
  uint8_t n = 0;
  for (uint8_t i = 0; points != nullptr && i < count && n < kMaxPoints; ++i) {
    if (finite_vec(points[i].position_m) && util::is_finite(points[i].bearing_rad)) pts[n++] = points[i];
  }

  if (P.variant == FieldVariant::kDefault) {
    forget_old(now_us);
    const float max_sq = P.memory_max_range_m * P.memory_max_range_m;
    for (uint8_t i = 0; i < n; ++i) {
      if ((pts[i].position_m - p).norm_sq() <= max_sq) remember(pts[i].position_m, now_us);
    }
  }

  Vec2 f = attraction(p, target_m);
  for (uint8_t i = 0; i < n; ++i) f += repulsion(p, pts[i]);
  if (P.variant == FieldVariant::kDefault) f += unseen_repulsion(p, yaw_rad);
  cmd.force_m_s = f;

  const float stop_radius = _mode == FieldMode::kReached ? P.reach_distance_m + P.reach_release_m : P.reach_distance_m;
  if (d < stop_radius) {
    cmd.reached = _mode != FieldMode::kReached;
    cmd.escape_ended = _mode == FieldMode::kEscape;
    _mode = FieldMode::kReached;
    cmd.mode = _mode;
    cmd.speed_m_s = 0.0f;
    cmd.heading_rad = yaw_rad;  // phi_d = phi: stop where we are
    return cmd;
  }
  if (_mode == FieldMode::kReached) {
    _mode = FieldMode::kAttract;
    _progress_ref_m = d;
    _progress_ref_us = now_us;
    _weak = false;
  }

  if (P.variant == FieldVariant::kSeed) return seed_step(p, yaw_rad, pts, n, cmd);

  const float fnorm = f.norm();
  if (_mode == FieldMode::kAttract) {
    bool stagnant = false;
    if (fnorm < P.stagnation_force_ratio * P.attraction_gain_m_s) {
      if (!_weak) {
        _weak = true;
        _weak_since_us = now_us;
      }
      stagnant = elapsed_s(now_us, _weak_since_us) >= P.stagnation_hold_s;
    } else {
      _weak = false;
    }
    if (d < _progress_ref_m - P.progress_distance_m) {
      _progress_ref_m = d;
      _progress_ref_us = now_us;
    } else if (elapsed_s(now_us, _progress_ref_us) > P.progress_window_s) {
      stagnant = true;
    }
    if (stagnant) {
      Vec2 q;
      float dq = 0.0f;
      if (nearest_remembered(p, &q, &dq) && dq <= P.follow_range_m) {
        start_escape(p, yaw_rad, pts, n, d, now_us);
        cmd.escape_started = true;
      } else {
        // Slow but nothing to go round (e.g. the quadratic zone): just restart the window.
        _progress_ref_m = d;
        _progress_ref_us = now_us;
        _weak = false;
      }
    }
  } else if (_mode == FieldMode::kEscape) {
    if (d < _hit_distance_m - P.leave_margin_m && corridor_free(p, target_m, d)) {
      _mode = FieldMode::kAttract;
      cmd.escape_ended = true;
      _progress_ref_m = d;
      _progress_ref_us = now_us;
      _weak = false;
    } else if (elapsed_s(now_us, _escape_start_us) > P.escape_timeout_s) {
      _side = static_cast<int8_t>(-_side);  // this way round is not working: try the other
      _escape_start_us = now_us;
    }
  }

  float speed;
  if (_mode == FieldMode::kEscape) {
    cmd.heading_rad = follow_heading(p, yaw_rad);
    cmd.follow_side = _side;
    speed = P.follow_speed_m_s;
  } else {
    cmd.heading_rad = fnorm > 1e-6f ? f.angle_rad() : yaw_rad;
    // Repulsion steers; it must not drive the robot away from one wall faster than it cruises, into
    // the next one (a gap mouth full of near echoes).
    speed = util::min_of(fnorm, util::min_of(P.speed_max_m_s, P.attraction_gain_m_s));
  }
  const float clearance = clearance_ahead(p, yaw_rad, pts, n);
  const float span = P.slow_clearance_m - P.stop_clearance_m;
  if (span > 0.0f && clearance < P.slow_clearance_m) {
    speed *= util::max_of(0.0f, (clearance - P.stop_clearance_m) / span);
  }
  if (P.turn_slowdown) {
    const float turn = static_cast<float>(cosf(math::angle_diff_rad(cmd.heading_rad, yaw_rad)));
    speed *= util::max_of(0.0f, turn);
  }
  cmd.speed_m_s = speed;
  cmd.mode = _mode;
  return cmd;
}

}  // namespace guidance
}  // namespace rover
