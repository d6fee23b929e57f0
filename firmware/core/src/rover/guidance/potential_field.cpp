// SPDX-License-Identifier: MIT
#include "rover/guidance/potential_field.h"

#include <float.h>

#include "rover/math/angle.h"
#include "rover/util/flash.h"
#include "rover/util/float_bits.h"
#include "rover/util/quantize.h"
#include "rover/util/scalar.h"

namespace rover {
namespace guidance {

using math::Vec2;

namespace {

float elapsed_s(uint32_t now_us, uint32_t since_us) {
  return static_cast<float>(now_us - since_us) * 1e-6f;  // unsigned difference survives the wrap
}

bool finite_vec(const Vec2& v) { return util::is_finite_bits(v.x) && util::is_finite_bits(v.y); }

// Closer echoes than the HC-SR04's 2 cm are not real; clamping keeps the laws finite.
constexpr float kMinObstacleDistanceM = 0.02f;
constexpr float kInvMinObstacleDistance = 50.0f;  // 1 / kMinObstacleDistanceM [1/m]
// Points this far on the wrong side of the robot's axis still count as "ahead" when following:
// 0.10 m in the scan's mm * 2^14.
constexpr int32_t kFollowSideToleranceQ = 1638400;
// An escape keeps the nearer side's echo on its side only if it is nearer by this [m].
constexpr float kSideMarginM = 0.02f;
// Nearest point within +-0.15 rad of the axis: "dead ahead" when an escape picks its side; tan(0.15).
constexpr float kTanEscapeAxis = 0.151135218f;
// Weight of the push away from an echo ahead on the side not followed, at zero distance [-].
constexpr float kOtherSidePush = 2.0f;
// Arc back towards a lost boundary: 0.5 rad off the heading, as cos/sin constants.
constexpr float kCosLostTurn = 0.877582562f;
constexpr float kSinLostTurn = 0.479425539f;

// Fixed point of the memory: lengths in mm, body-frame coordinates in mm * 2^14 (Q14 cos/sin).
constexpr float kMmPerM = 1000.0f;
constexpr float kMPerMm = 1e-3f;
constexpr float kQ14 = 16384.0f;
constexpr float kMPerQ = 1e-3f / 16384.0f;  // [m] per [mm * 2^14]
// A robot farther than this from the origin has no memory (int32 mm with room to spare) [m].
constexpr float kMaxWorldM = 1.0e6f;
// The anchor jumps to the robot when the robot is this far from it on an axis [mm] ...
constexpr int16_t kRebaseMm = 8000;
// ... dropping points then farther than this from it (over 10 m from the robot: a memory of
// 10 s does not reach that far at the robot's speeds) [mm]. Offsets robot - point stay in int16.
constexpr int32_t kKeepMm = 20000;
// Largest remembering range and scan radius those bounds leave (kKeepMm - kRebaseMm) [mm].
constexpr float kMaxRangeMm = 12000.0f;

// Body-frame echo offsets for the memory in 1/8 mm; rotated by Q14 cos/sin, >> 17 gives mm.
constexpr float kEighthMmPerM = 8000.0f;
constexpr uint8_t kWorldShift = 17;

/// v / 2^bits rounded to nearest (ties away from zero), without relying on signed shifts.
int32_t shift_round(int32_t v, uint8_t bits) {
  const uint32_t half = 1ul << (bits - 1u);
  if (v >= 0) return static_cast<int32_t>((static_cast<uint32_t>(v) + half) >> bits);
  return -static_cast<int32_t>((static_cast<uint32_t>(-v) + half) >> bits);
}

/// A cosine or sine in Q14 (clamped to [-1, 1]).
int16_t to_q14(float x) { return static_cast<int16_t>(util::round_to_i32(util::clamp(x, -1.0f, 1.0f) * kQ14)); }

/// A length [m] in mm * 2^14, clamped to [0, 2e9].
int32_t to_q(float length_m) {
  const float q = length_m * (kMmPerM * kQ14);
  if (!(q > 0.0f)) return 0;
  return q < 2.0e9f ? static_cast<int32_t>(q) : 2000000000;
}

/// The square of a length [m] in mm^2, rounded up, clamped to [0, 2e9].
int32_t squared_mm2(float length_m) {
  const float mm = length_m * kMmPerM;
  if (!(mm > 0.0f)) return 0;
  const float sq = ceilf(mm * mm);
  return sq < 2.0e9f ? static_cast<int32_t>(sq) : 2000000000;
}

/// A length [m] in whole mm, clamped to [-1, kMaxRangeMm] (-1: nothing is within it).
int16_t to_range_mm(float length_m) {
  const float mm = util::min_of(length_m * kMmPerM, kMaxRangeMm);
  return mm >= 0.0f ? static_cast<int16_t>(mm) : static_cast<int16_t>(-1);
}

/// 16 x 16 -> 32 bit product.
int32_t mul(int16_t a, int16_t b) { return static_cast<int32_t>(a) * b; }

/// a - b for offsets whose difference fits int16 (kRebaseMm / kKeepMm bounds).
int16_t sub16(int16_t a, int16_t b) { return static_cast<int16_t>(a - b); }

bool within(int16_t v, int16_t limit) { return v <= limit && v >= -limit; }

/// The robot-relative vector of a scanned point [m].
Vec2 offset_m(int16_t dx_mm, int16_t dy_mm) {
  return Vec2(static_cast<float>(dx_mm) * kMPerMm, static_cast<float>(dy_mm) * kMPerMm);
}

/// Distance of a scanned point [m].
float distance_m(int32_t dd_mm2) { return sqrtf(static_cast<float>(dd_mm2)) * kMPerMm; }

/// sin and cos of |t| <= 1 rad by their Taylor series to t^9 / t^10 (truncation below 3e-8, under
/// float resolution): ~3060 cycles on the AVR against ~3690 for sinf + cosf (bench/bench_avr.py).
void sin_cos_small(float t, float* s, float* c) {
  const float t2 = t * t;
  *s = t * (1.0f + t2 * (-1.0f / 6.0f + t2 * (1.0f / 120.0f + t2 * (-1.0f / 5040.0f + t2 * (1.0f / 362880.0f)))));
  *c = 1.0f +
       t2 * (-0.5f + t2 * (1.0f / 24.0f + t2 * (-1.0f / 720.0f + t2 * (1.0f / 40320.0f + t2 * (-1.0f / 3628800.0f)))));
}

}  // namespace

#define ROVER_FIELD_MODE_NAMES(X) \
  X(FieldMode::kAttract, "attract") X(FieldMode::kEscape, "escape") X(FieldMode::kReached, "reached")
ROVER_NAME_FUNCTIONS(field_mode_name, FieldMode, ROVER_FIELD_MODE_NAMES, "?")

PotentialFieldParams potential_field_params(FieldVariant variant) {
  PotentialFieldParams p = util::flash_default<PotentialFieldParams>();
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

PotentialField::PotentialField(const PotentialFieldParams& params) : _params(params) {
  derive();
  reset();
}

void PotentialField::set_params(const PotentialFieldParams& params) {
  _params = params;
  derive();
}

void PotentialField::derive() {
  const PotentialFieldParams& P = _params;
  Derived& d = _derived;
  const float t = P.memory_time_s;
  d.forget_never = !(t < 4294.0f);  // the clock difference tops out at 4294.97 s; NaN never forgets
  d.forget_all = t < 0.0f;
  d.forget_after_us = t > 0.0f && !d.forget_never ? static_cast<uint32_t>(t * 1e6f) : 0u;
  // Echo offsets must fit the int16 memory: at most kMaxRangeMm (the sonars reach 4 m).
  const float range_m = util::min_of(P.memory_max_range_m, kMaxRangeMm * kMPerMm);
  d.memory_range_sq_m2 = range_m * range_m;
  const float spacing_mm = util::min_of(util::abs_of(P.memory_spacing_m) * kMmPerM, 30000.0f);
  d.spacing_mm = spacing_mm > 0.0f ? static_cast<int16_t>(static_cast<int16_t>(spacing_mm) + 1) : int16_t{0};
  d.spacing_mm2 = spacing_mm > 0.0f ? static_cast<int32_t>(ceilf(spacing_mm * spacing_mm)) : 0;
  // Every consumer of the scan looks within one of these distances.
  float reach = util::max_of(P.follow_range_m, P.follow_distance_m);
  reach = util::max_of(reach, P.unseen_influence_distance_m);
  reach = util::max_of(reach, 1.415f * P.corridor_half_width_m);
  // + 1 mm for the truncation to whole mm; NaN parameters: scan everything.
  const int16_t radius = to_range_mm(reach);
  d.scan_radius_mm = !(reach == reach) ? static_cast<int16_t>(kMaxRangeMm)
                                       : (radius >= 0 && radius < static_cast<int16_t>(kMaxRangeMm)
                                              ? static_cast<int16_t>(radius + 1)
                                              : radius);
  d.half_width_q = to_q(P.corridor_half_width_m);
  d.influence_sq_m2 = P.influence_distance_m * P.influence_distance_m;
  d.influence_tiny = !(P.influence_distance_m > kMinObstacleDistanceM);
  d.inv_influence = 1.0f / P.influence_distance_m;
  d.inv_unseen_influence = 1.0f / P.unseen_influence_distance_m;
  // Squared distances in mm^2 for integer comparisons with the scan (a float one is ~70 cycles
  // plus the conversion); NaN or negative lengths compare below every point.
  d.other_sq_mm2 = squared_mm2(P.follow_distance_m);
  d.unseen_sq_mm2 = squared_mm2(P.unseen_influence_distance_m);
  d.follow_range_sq_mm2 = squared_mm2(P.follow_range_m);
  d.clearance_span_m = P.slow_clearance_m - P.stop_clearance_m;
  d.inv_clearance_span = 1.0f / d.clearance_span_m;
}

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
  _anchor_x_mm = 0;
  _anchor_y_mm = 0;
  for (uint8_t i = 0; i < kMemorySize; ++i) _memory[i].used = false;
  _pending.upkeep = false;
  _pending.scan = false;
  _summary.valid = false;
}

bool PotentialField::deferred_step() {
  if (_pending.upkeep) {
    settle();
    return true;
  }
  if (_pending.scan) {
    _pending.scan = false;
    rescan();
    return true;
  }
  return false;
}

void PotentialField::settle() const {
  if (!_pending.upkeep) return;
  _pending.upkeep = false;
  upkeep(_pending.frame, _pending.echoes, _pending.count, _pending.now_us);
}

uint8_t PotentialField::memory_count() const {
  settle();
  uint8_t n = 0;
  for (uint8_t i = 0; i < kMemorySize; ++i) n = static_cast<uint8_t>(n + (_memory[i].used ? 1 : 0));
  return n;
}

bool PotentialField::memory_point(uint8_t i, Vec2* out) const {
  settle();
  if (i >= kMemorySize || !_memory[i].used || out == nullptr) return false;
  *out = Vec2(static_cast<float>(_anchor_x_mm + _memory[i].x_mm) * kMPerMm,
              static_cast<float>(_anchor_y_mm + _memory[i].y_mm) * kMPerMm);
  return true;
}

Vec2 PotentialField::attraction(const Vec2& position_m, const Vec2& target_m) const {
  const Vec2 e = target_m - position_m;
  return attraction_of(e, e.norm());
}

Vec2 PotentialField::attraction_of(const Vec2& e, float d) const {
  if (!(d > 1e-6f)) return Vec2();
  const float k = _params.attraction_gain_m_s;
  const float dq = _params.quadratic_radius_m;
  if (_params.variant == FieldVariant::kDefault && dq > 0.0f && d < dq) return e * (k / dq);
  return e * (k / d);
}

Vec2 PotentialField::repulsion(const Vec2& position_m, const ObstaclePoint& point) const {
  return repulsion_of(position_m - point.position_m, point.bearing_rad);
}

Vec2 PotentialField::repulsion_of(const Vec2& r, float bearing_rad) const {
  if (_params.variant == FieldVariant::kSeed) {
    const float raw = r.norm();
    if (!(raw > 0.0f) || !util::is_finite_bits(raw)) return Vec2();
    const float d = util::max_of(raw, kMinObstacleDistanceM);
    const Vec2 u = r / raw;
    // Side sonars V = -K ln d (|f| = K/d); middle V = K/d (|f| = K/d^2); no cut-off.
    const bool middle = util::abs_of(bearing_rad) < 0.01f;
    const float mag = middle ? _params.seed_middle_gain / (d * d) : _params.seed_side_gain / d;
    return u * mag;
  }
  return repulsion_default(r, r.norm_sq());
}

Vec2 PotentialField::repulsion_default(const Vec2& r, float norm_sq) const {
  // V = K_o (1/d - 1/d0)^2 / 2  ->  f = K_o (1/d - 1/d0) / d^2 along r/|r|. Beyond d0 no square
  // root; reciprocals instead of divisions (a float division costs four multiplications on the AVR).
  // norm_sq < d0^2 makes it finite and raw < d0; then only d0 <= 2 cm (d clamped up to 2 cm,
  // not below d0) leaves no repulsion. Zero is tested on the bits (a sum of squares is >= +0).
  if (!(norm_sq < _derived.influence_sq_m2) || _derived.influence_tiny || util::float_bits(norm_sq) == 0) {
    return Vec2();
  }
  const float raw = sqrtf(norm_sq);
  const float inv_raw = 1.0f / raw;
  const float inv_d = norm_sq < kMinObstacleDistanceM * kMinObstacleDistanceM ? kInvMinObstacleDistance : inv_raw;
  return r * (inv_raw * (_params.repulsion_gain * (inv_d - _derived.inv_influence) * inv_d * inv_d));
}

bool PotentialField::frame_for(const Vec2& p, float c, float s, ScanFrame* fr) {
  fr->c = c;
  fr->s = s;
  fr->cos_q = to_q14(c);
  fr->sin_q = to_q14(s);
  fr->valid = false;
  if (!(util::abs_of(p.x) < kMaxWorldM && util::abs_of(p.y) < kMaxWorldM)) return false;
  const int32_t px = util::round_to_i32(p.x * kMmPerM), py = util::round_to_i32(p.y * kMmPerM);
  int32_t rx = px - _anchor_x_mm, ry = py - _anchor_y_mm;
  if (rx > kRebaseMm || rx < -kRebaseMm || ry > kRebaseMm || ry < -kRebaseMm) {
    // Re-base on the robot (rare: every 8 m of travel); exact, the points move by whole mm.
    for (uint8_t i = 0; i < kMemorySize; ++i) {
      Remembered& m = _memory[i];
      if (!m.used) continue;
      const int32_t nx = m.x_mm - rx, ny = m.y_mm - ry;
      if (nx > kKeepMm || nx < -kKeepMm || ny > kKeepMm || ny < -kKeepMm) {
        m.used = false;
      } else {
        m.x_mm = static_cast<int16_t>(nx);
        m.y_mm = static_cast<int16_t>(ny);
      }
    }
    _anchor_x_mm = px;
    _anchor_y_mm = py;
    rx = ry = 0;
  }
  fr->x_mm = static_cast<int16_t>(rx);
  fr->y_mm = static_cast<int16_t>(ry);
  fr->valid = true;
  return true;
}

// The memory loops are kept out of line (noinline): inlined into step() they would share its
// large stack frame, where avr-gcc reaches every variable through a 4-instruction offset (the
// update was ~10 % slower on the AVR).
__attribute__((noinline)) void PotentialField::remember(int16_t x_mm, int16_t y_mm, uint32_t now_us) const {
  const int16_t lim = _derived.spacing_mm;
  uint8_t free_slot = kMemorySize;
  uint8_t oldest = 0;
  uint32_t oldest_age = 0;
  for (uint8_t i = 0; i < kMemorySize; ++i) {
    Remembered& m = _memory[i];
    if (!m.used) {
      if (free_slot == kMemorySize) free_slot = i;
      continue;
    }
    const int16_t dx = sub16(m.x_mm, x_mm), dy = sub16(m.y_mm, y_mm);
    if (dx < lim && dx > -lim && dy < lim && dy > -lim && mul(dx, dx) + mul(dy, dy) < _derived.spacing_mm2) {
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
  _memory[slot].x_mm = x_mm;
  _memory[slot].y_mm = y_mm;
  _memory[slot].seen_us = now_us;
  _memory[slot].used = true;
}

__attribute__((noinline)) void PotentialField::forget_old(uint32_t now_us) const {
  const Derived& d = _derived;
  if (d.forget_never) return;
  for (uint8_t i = 0; i < kMemorySize; ++i) {
    Remembered& m = _memory[i];
    if (m.used && (d.forget_all || now_us - m.seen_us > d.forget_after_us)) m.used = false;
  }
}

__attribute__((noinline)) void PotentialField::scan_memory(const ScanFrame& fr, const Corridor* corridor, MemoryScan* out) const {
  // One pass for every consumer; body frame by the Q14 rotation, no float or trig per point.
  // The sonars' field is |bearing| <= pi/4 ahead, i.e. ahead > 0 and |left| <= ahead.
  const int32_t half_q = _derived.half_width_q;
  int16_t radius = _derived.scan_radius_mm;
  if (corridor != nullptr && corridor->radius_mm > radius) radius = corridor->radius_mm;
  for (uint8_t i = 0; i < kMemorySize; ++i) {
    const Remembered& m = _memory[i];
    if (!m.used) continue;
    Nearest c;
    c.dx_mm = sub16(m.x_mm, fr.x_mm);
    c.dy_mm = sub16(m.y_mm, fr.y_mm);
    if (!within(c.dx_mm, radius) || !within(c.dy_mm, radius)) continue;
    if (corridor != nullptr && !out->corridor_blocked) {
      const int32_t along = mul(c.dx_mm, corridor->ux_q) + mul(c.dy_mm, corridor->uy_q);
      if (along > 0 && along <= corridor->length_q) {
        const int32_t across = mul(c.dy_mm, corridor->ux_q) - mul(c.dx_mm, corridor->uy_q);
        if (across < half_q && across > -half_q) out->corridor_blocked = true;
      }
    }
    c.dd_mm2 = mul(c.dx_mm, c.dx_mm) + mul(c.dy_mm, c.dy_mm);
    c.ahead_q = mul(c.dx_mm, fr.cos_q) + mul(c.dy_mm, fr.sin_q);
    c.left_q = mul(c.dy_mm, fr.cos_q) - mul(c.dx_mm, fr.sin_q);
    const int32_t abs_left = c.left_q < 0 ? -c.left_q : c.left_q;
    const bool ahead = c.ahead_q > 0;
    if (c.dd_mm2 < out->nearest.dd_mm2) out->nearest = c;
    if (!ahead || abs_left > c.ahead_q) {
      Nearest& u = out->unseen[c.left_q > 0 ? 0 : 1];
      if (c.dd_mm2 < u.dd_mm2) u = c;
      if (ahead && abs_left < half_q && (!out->clearance.found() || c.ahead_q < out->clearance.ahead_q)) {
        out->clearance = c;
      }
    }
    // Side +1 follows what is left of (or just across) the axis, side -1 the mirror image; the
    // rest, if ahead, is the other side's.
    if (c.left_q >= -kFollowSideToleranceQ) {
      if (c.dd_mm2 < out->follow[0].dd_mm2) out->follow[0] = c;
    } else if (ahead && c.dd_mm2 < out->other[0].dd_mm2) {
      out->other[0] = c;
    }
    if (c.left_q <= kFollowSideToleranceQ) {
      if (c.dd_mm2 < out->follow[1].dd_mm2) out->follow[1] = c;
    } else if (ahead && c.dd_mm2 < out->other[1].dd_mm2) {
      out->other[1] = c;
    }
  }
}

void PotentialField::upkeep(const ScanFrame& fr, const BodyEcho* echoes, uint8_t n, uint32_t now_us) const {
  forget_old(now_us);
  if (!fr.valid) return;
  for (uint8_t i = 0; i < n; ++i) {
    const Vec2& b = echoes[i].offset_m;
    if (!(b.norm_sq() <= _derived.memory_range_sq_m2)) continue;
    // The world offset by the frame's Q14 rotation, from 1/8 mm: with |b| <= 12 m
    // (Derived::memory_range_sq_m2) each product stays below 2^31.
    const int32_t bx = util::round_to_i32(b.x * kEighthMmPerM), by = util::round_to_i32(b.y * kEighthMmPerM);
    const int32_t wx = bx * fr.cos_q - by * fr.sin_q, wy = bx * fr.sin_q + by * fr.cos_q;
    remember(static_cast<int16_t>(fr.x_mm + shift_round(wx, kWorldShift)),
             static_cast<int16_t>(fr.y_mm + shift_round(wy, kWorldShift)), now_us);
  }
}

namespace {
// A summary older than this much motion is dropped rather than moved (a GPS jump) [mm].
constexpr int32_t kMaxSummaryShiftMm = 2000;
}  // namespace

void PotentialField::summary_slots(MemoryScan* scan, Nearest** slots) {
  // The one order of Summary's slots, which current_scan()'s kAheadUsed bits also follow.
  Nearest* const order[Summary::kSlots] = {&scan->nearest,   &scan->unseen[0], &scan->unseen[1], &scan->follow[0],
                                           &scan->follow[1], &scan->other[0],  &scan->other[1],  &scan->clearance};
  for (uint8_t k = 0; k < Summary::kSlots; ++k) slots[k] = order[k];
}

void PotentialField::rescan() const {
  const ScanFrame& fr = _pending.frame;
  Summary& sum = _summary;
  sum.valid = false;
  if (!fr.valid) return;
  // An escape's leave test needs the corridor to the target: tested in the same pass.
  Corridor corridor;
  bool with_corridor = false;
  const int32_t rx = _anchor_x_mm + fr.x_mm, ry = _anchor_y_mm + fr.y_mm;
  if (_mode == FieldMode::kEscape && _has_target) {
    const Vec2 to_target = _target - Vec2(static_cast<float>(rx) * kMPerMm, static_cast<float>(ry) * kMPerMm);
    with_corridor = corridor_for(to_target, to_target.norm(), &corridor);
  }
  MemoryScan scan;
  scan_memory(fr, with_corridor ? &corridor : nullptr, &scan);
  Nearest* found[Summary::kSlots];
  summary_slots(&scan, found);
  sum.found_mask = 0;
  for (uint8_t k = 0; k < Summary::kSlots; ++k) {
    if (!found[k]->found()) continue;
    sum.found_mask = static_cast<uint8_t>(sum.found_mask | (1u << k));
    sum.dx_mm[k] = found[k]->dx_mm;
    sum.dy_mm[k] = found[k]->dy_mm;
  }
  sum.corridor_blocked = scan.corridor_blocked;
  sum.robot_x_mm = rx;
  sum.robot_y_mm = ry;
  sum.valid = true;
}

bool PotentialField::current_scan(const ScanFrame& fr, MemoryScan* out) const {
  *out = MemoryScan();
  const Summary& sum = _summary;
  if (!sum.valid || !fr.valid) return false;
  // The robot's motion since the summary (a frame: a few mm). The points found keep their
  // world position exactly; which points they are is the last pose's choice.
  const int32_t mx = _anchor_x_mm + fr.x_mm - sum.robot_x_mm, my = _anchor_y_mm + fr.y_mm - sum.robot_y_mm;
  if (mx > kMaxSummaryShiftMm || mx < -kMaxSummaryShiftMm || my > kMaxSummaryShiftMm || my < -kMaxSummaryShiftMm) {
    return false;
  }
  out->corridor_blocked = sum.corridor_blocked;
  Nearest* found[Summary::kSlots];
  summary_slots(out, found);
  // The body coordinates only where a consumer reads them (each product is a library call on
  // the AVR): ahead for the nearest, the boundaries and the clearance, left for the nearest.
  constexpr uint8_t kAheadUsed = (1u << 0) | (1u << 3) | (1u << 4) | (1u << 7);
  for (uint8_t k = 0; k < Summary::kSlots; ++k) {
    const uint8_t bit = static_cast<uint8_t>(1u << k);
    if ((sum.found_mask & bit) == 0) continue;
    Nearest& q = *found[k];
    q.dx_mm = static_cast<int16_t>(sum.dx_mm[k] - mx);
    q.dy_mm = static_cast<int16_t>(sum.dy_mm[k] - my);
    q.dd_mm2 = mul(q.dx_mm, q.dx_mm) + mul(q.dy_mm, q.dy_mm);
    if ((kAheadUsed & bit) != 0) q.ahead_q = mul(q.dx_mm, fr.cos_q) + mul(q.dy_mm, fr.sin_q);
    if (k == 0) q.left_q = mul(q.dy_mm, fr.cos_q) - mul(q.dx_mm, fr.sin_q);
  }
  return true;
}

bool PotentialField::corridor_for(const Vec2& to_target, float distance_m, Corridor* out) const {
  if (!(distance_m > 1e-6f)) return false;  // at the target: nothing can be in the way
  const Vec2 dir = to_target * (1.0f / distance_m);
  out->ux_q = to_q14(dir.x);
  out->uy_q = to_q14(dir.y);
  const float length_m = util::min_of(distance_m, _params.corridor_length_m);
  out->length_q = to_q(length_m);
  const int16_t radius = to_range_mm(length_m + _params.corridor_half_width_m);
  out->radius_mm = radius < static_cast<int16_t>(kMaxRangeMm) ? static_cast<int16_t>(radius + 1) : radius;
  return true;
}

void PotentialField::start_escape(const MemoryScan& scan, const BodyEcho* echoes, const float* echo_sq, uint8_t count,
                                  float distance_m, uint32_t now_us) {
  _mode = FieldMode::kEscape;
  _hit_distance_m = distance_m;
  _escape_start_us = now_us;
  // Keep the nearest obstacle on the side it is already on (turn away from it). Dead ahead, keep the
  // nearer of the left/right echoes on its side; symmetric, use the configured default.
  int8_t side = _params.default_follow_side >= 0 ? 1 : -1;
  if (scan.nearest.found()) {
    // |bearing| > 0.15 rad without atan2 (~0.2 ms on the AVR): |left| > tan(0.15) ahead, or behind.
    const float across = static_cast<float>(scan.nearest.left_q), along = static_cast<float>(scan.nearest.ahead_q);
    const bool off_axis = along > 0.0f ? util::abs_of(across) > kTanEscapeAxis * along : (across != 0.0f || along < 0.0f);
    if (off_axis) {
      side = across > 0.0f || (across == 0.0f && along < 0.0f) ? 1 : -1;  // the sign of atan2(across, along)
    } else {
      float left_sq = FLT_MAX, right_sq = FLT_MAX;
      for (uint8_t i = 0; i < count; ++i) {
        if (echoes[i].bearing_rad > 0.01f) left_sq = util::min_of(left_sq, echo_sq[i]);
        if (echoes[i].bearing_rad < -0.01f) right_sq = util::min_of(right_sq, echo_sq[i]);
      }
      // The nearer side if it is nearer by kSideMarginM: near + margin < far, squared (one root).
      const bool left_nearer = left_sq < right_sq;
      const float near_sq = left_nearer ? left_sq : right_sq, far_sq = left_nearer ? right_sq : left_sq;
      if (near_sq < FLT_MAX) {
        const float near_plus = sqrtf(near_sq) + kSideMarginM;
        if (far_sq == FLT_MAX || near_plus * near_plus < far_sq) side = left_nearer ? 1 : -1;
      }
    }
  }
  _side = side;
}

Vec2 PotentialField::follow_direction(const MemoryScan& scan, const ScanFrame& fr, bool* unit) const {
  // The boundary is the nearest remembered point on the followed side (or just across the axis).
  // The other side only pushes: in a passage narrower than twice the follow distance the far wall
  // is as near as the followed one, and adopting it as the boundary would turn the robot round.
  const float side = static_cast<float>(_side);
  const uint8_t k = _side > 0 ? 0 : 1;
  const Nearest& nf = scan.follow[k];
  const Nearest& no = scan.other[k];
  const float df = _params.follow_distance_m;
  Vec2 dir;
  const float d = nf.found() ? distance_m(nf.dd_mm2) : FLT_MAX;
  if (d > _params.follow_range_m || !(d > 1e-4f)) {
    // Lost the boundary (e.g. round a thin end faster than the memory refreshed): arc back towards
    // it, heading yaw + side * 0.5 rad.
    dir = Vec2(fr.c, fr.s).rotated(kCosLostTurn, side * kSinLostTurn);
  } else {
    const float inv_d = 1.0f / d;
    const float to_unit = -kMPerMm * inv_d;  // mm offset -> unit vector, one product for both
    const Vec2 n(static_cast<float>(nf.dx_mm) * to_unit, static_cast<float>(nf.dy_mm) * to_unit);  // obstacle -> robot
    const Vec2 tangent = _side > 0 ? Vec2(-n.y, n.x) : Vec2(n.y, -n.x);  // n turned by side * 90 deg
    // Rounding a convex end the boundary point falls behind, unseen, and the real end may reach past
    // the last remembered point by a cone's width: widen the berth as the point moves from abeam
    // (no margin, a straight wall) to straight behind (full margin).
    const float behind = util::clamp(-static_cast<float>(nf.ahead_q) * kMPerQ * inv_d, 0.0f, 1.0f);
    const float target = df + _params.follow_corner_margin_m * behind;
    // theta > 0 steers towards the obstacle (too far), < 0 away (too close).
    const float theta = util::clamp(_params.follow_gain_rad_m * (d - target), -1.0f, 1.0f);
    float sin_t, cos_t;
    sin_cos_small(theta, &sin_t, &cos_t);
    dir = tangent * cos_t - n * sin_t;
  }
  // Both directions above are unit vectors (rotations of unit vectors): the caller need not
  // normalise them (a square root and a division) unless the push below is added.
  *unit = true;
  if (no.found() && no.dd_mm2 < _derived.other_sq_mm2) {
    const float dother = distance_m(no.dd_mm2);  // > 0: a point on the robot is not "ahead"
    dir -= offset_m(no.dx_mm, no.dy_mm) * (kOtherSidePush * (df - dother) / (df * dother));
    *unit = false;
  }
  return dir;
}

Vec2 PotentialField::unseen_repulsion(const MemoryScan& scan) const {
  // The nearest remembered point on each side outside the sonar cones repels like an echo would.
  Vec2 f;
  const float d0 = _params.unseen_influence_distance_m;
  for (uint8_t s = 0; s < 2; ++s) {
    const Nearest& q = scan.unseen[s];
    if (!q.found() || q.dd_mm2 >= _derived.unseen_sq_mm2) continue;  // beyond d0: no sqrt needed
    const float d = util::max_of(distance_m(q.dd_mm2), kMinObstacleDistanceM);
    if (!(d < d0)) continue;
    const float inv_d = 1.0f / d;
    // (p - q) K_o (1/d - 1/d0) / d^3
    const float k = _params.repulsion_gain * (inv_d - _derived.inv_unseen_influence) * inv_d * inv_d * inv_d;
    f -= offset_m(q.dx_mm, q.dy_mm) * k;
  }
  return f;
}

FieldCommand PotentialField::seed_step(float yaw_rad, const BodyEcho* echoes, uint8_t count, FieldCommand cmd) {
  const PotentialFieldParams& P = _params;
  const float fnorm = cmd.force_m_s.norm();
  const FieldMode before = _mode;
  if (fnorm < P.seed_local_min_speed_m_s) {
    // Turn away from the sonar with the nearest echo: phi - sgn(g) K_g |g|, |g| = pi/6.
    float best = FLT_MAX, bearing = 0.0f, left = FLT_MAX, right = FLT_MAX;
    for (uint8_t i = 0; i < count; ++i) {
      const float dk = echoes[i].offset_m.norm();
      if (dk < best) {
        best = dk;
        bearing = echoes[i].bearing_rad;
      }
      if (echoes[i].bearing_rad > 0.01f) left = util::min_of(left, dk);
      if (echoes[i].bearing_rad < -0.01f) right = util::min_of(right, dk);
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
  const bool trig_ok = util::is_finite_bits(yaw_rad);
  return from_world(position_m, yaw_rad, trig_ok ? cosf(yaw_rad) : 1.0f, trig_ok ? sinf(yaw_rad) : 0.0f, target_m,
                    points, count, now_us);
}

FieldCommand PotentialField::update(const Vec2& position_m, float yaw_rad, float cos_yaw, float sin_yaw,
                                    const Vec2& target_m, const ObstaclePoint* points, uint8_t count,
                                    uint32_t now_us) {
  return from_world(position_m, yaw_rad, cos_yaw, sin_yaw, target_m, points, count, now_us);
}

FieldCommand PotentialField::update_body(const Vec2& position_m, float yaw_rad, float cos_yaw, float sin_yaw,
                                         const Vec2& target_m, const BodyEcho* echoes, uint8_t count,
                                         uint32_t now_us) {
  return step(position_m, yaw_rad, cos_yaw, sin_yaw, target_m, echoes, count, now_us);
}

FieldCommand PotentialField::from_world(const Vec2& position_m, float yaw_rad, float cos_yaw, float sin_yaw,
                                        const Vec2& target_m, const ObstaclePoint* points, uint8_t count,
                                        uint32_t now_us) {
  // World echoes into the body frame, R(yaw)^T (q - p); the finite ones, at most kMaxPoints.
  BodyEcho echoes[kMaxPoints];
  uint8_t n = 0;
  for (uint8_t i = 0; points != nullptr && i < count && n < kMaxPoints; ++i) {
    if (!finite_vec(points[i].position_m) || !util::is_finite_bits(points[i].bearing_rad)) continue;
    const Vec2 d = points[i].position_m - position_m;
    echoes[n].offset_m = d.rotated(cos_yaw, -sin_yaw);
    echoes[n].bearing_rad = points[i].bearing_rad;
    ++n;
  }
  return step(position_m, yaw_rad, cos_yaw, sin_yaw, target_m, echoes, n, now_us);
}

FieldCommand PotentialField::step(const Vec2& position_m, float yaw_rad, float cos_yaw, float sin_yaw,
                                  const Vec2& target_m, const BodyEcho* echoes, uint8_t count, uint32_t now_us) {
  const PotentialFieldParams& P = _params;
  FieldCommand cmd;
  cmd.mode = _mode;
  if (!finite_vec(position_m) || !util::is_finite_bits(yaw_rad) || !finite_vec(target_m)) {
    cmd.heading_rad = util::is_finite_bits(yaw_rad) ? yaw_rad : 0.0f;
    return cmd;  // no trustworthy pose: stand still
  }
  cmd.heading_rad = yaw_rad;
  const Vec2 p = position_m;
  const Vec2 to_target = target_m - p;
  const float d = to_target.norm();
  cmd.distance_to_target_m = d;

  const bool same_target = _has_target && target_m.x == _target.x && target_m.y == _target.y;
  if (!same_target && (!_has_target || (target_m - _target).norm_sq() > 1e-4f)) {
    // A new target: fresh stagnation and escape bookkeeping (the obstacles are still where they were).
    _has_target = true;
    _target = target_m;
    _mode = FieldMode::kAttract;
    _progress_ref_m = d;
    _progress_ref_us = now_us;
    _weak = false;
  }

  // Copy the usable echoes (finite, at most kMaxPoints).
  BodyEcho pts[kMaxPoints];
  uint8_t n = 0;
  for (uint8_t i = 0; echoes != nullptr && i < count && n < kMaxPoints; ++i) {
    if (finite_vec(echoes[i].offset_m) && util::is_finite_bits(echoes[i].bearing_rad)) pts[n++] = echoes[i];
  }

  Vec2 f = attraction_of(to_target, d);
  if (P.variant == FieldVariant::kSeed) {
    Vec2 fb;  // body frame, rotated into the world once
    for (uint8_t i = 0; i < n; ++i) fb += repulsion_of(-pts[i].offset_m, pts[i].bearing_rad);
    f += fb.rotated(cos_yaw, sin_yaw);
    cmd.force_m_s = f;
    if (reached_check(d, yaw_rad, now_us, &cmd)) return cmd;
    return seed_step(yaw_rad, pts, n, cmd);
  }

  // The default variant: this update's echoes at once, each visited once; the memory as
  // summarised after the last update, moved to this pose; this update's memory work deferred.
  while (deferred_step()) {
  }
  ScanFrame fr;
  frame_for(p, cos_yaw, sin_yaw, &fr);
  MemoryScan scan;
  current_scan(fr, &scan);
  const bool leave_check = _mode == FieldMode::kEscape && d < _hit_distance_m - P.leave_margin_m;
  const bool leaving = leave_check && !scan.corridor_blocked;
  // While it follows a boundary the field neither steers nor sets the speed: its repulsions (most
  // of a step on the AVR, ~0.5 ms) are evaluated only on the step that leaves the boundary.
  const bool field_used = _mode != FieldMode::kEscape || leaving;
  float clearance = FLT_MAX;
  float echo_sq[kMaxPoints];
  absorb_echoes(pts, n, fr, field_used ? &f : nullptr, &clearance, echo_sq);
  for (uint8_t i = 0; i < n; ++i) _pending.echoes[i] = pts[i];
  _pending.count = n;
  _pending.frame = fr;
  _pending.now_us = now_us;
  _pending.upkeep = true;
  _pending.scan = true;
  if (field_used) f += unseen_repulsion(scan);
  cmd.force_m_s = f;
  if (reached_check(d, yaw_rad, now_us, &cmd)) return cmd;

  const float fnorm = field_used ? f.norm() : 0.0f;
  if (_mode == FieldMode::kAttract) {
    bool stagnant = false;
    // Weak: little of the field pulls towards the target. At a minimum in front of an obstacle it
    // can keep a sideways |f| (pointing left, then right: the robot wiggles on the spot) that a
    // test on |f| alone never calls weak.
    // (f . e) / d < threshold, multiplied out: no division (~500 cycles on the AVR).
    const float weak_pull = P.stagnation_force_ratio * P.attraction_gain_m_s;
    const bool weak = d > 1e-6f ? f.x * to_target.x + f.y * to_target.y < weak_pull * d : fnorm < weak_pull;
    if (weak) {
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
      if (scan.nearest.found() && scan.nearest.dd_mm2 <= _derived.follow_range_sq_mm2) {
        start_escape(scan, pts, echo_sq, n, d, now_us);
        cmd.escape_started = true;
      } else {
        // Slow but nothing to go round (e.g. the quadratic zone): just restart the window.
        _progress_ref_m = d;
        _progress_ref_us = now_us;
        _weak = false;
      }
    }
  } else if (_mode == FieldMode::kEscape) {
    if (leaving) {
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

  // cos(heading error) without trig: the heading is the angle of h, so it is h.(c, s) / |h|.
  // The step that starts an escape still steers by the field: the boundary is followed from the
  // next one (a frame later), which keeps that step no longer than an attracting one.
  float speed, turn = 1.0f;
  if (_mode == FieldMode::kEscape && !cmd.escape_started) {
    bool unit = false;
    const Vec2 dir = follow_direction(scan, fr, &unit);
    const float dir_sq = unit ? 1.0f : dir.norm_sq();
    if (dir_sq > 1e-12f) {
      cmd.heading_rad = dir.angle_rad();
      if (P.turn_slowdown) turn = (dir.x * fr.c + dir.y * fr.s) / (unit ? 1.0f : sqrtf(dir_sq));
    }
    cmd.follow_side = _side;
    speed = P.follow_speed_m_s;
  } else {
    if (fnorm > 1e-6f) {
      cmd.heading_rad = f.angle_rad();
      if (P.turn_slowdown) turn = (f.x * fr.c + f.y * fr.s) / fnorm;
    }
    // Repulsion steers; it must not drive the robot away from one wall faster than it cruises, into
    // the next one (a gap mouth full of near echoes).
    speed = util::min_of(fnorm, util::min_of(P.speed_max_m_s, P.attraction_gain_m_s));
  }
  // Free length of the robot's swept corridor: this tick's echoes (above) and, outside the sonars'
  // field, the remembered points (an edge passed a moment ago is beside the robot, where no sonar
  // looks any more). Inside the field the sonars are trusted: a remembered point there may be a
  // cone artefact, e.g. a wide gap seen as closed from far away.
  if (scan.clearance.found() && scan.clearance.ahead_q > 0) {
    clearance = util::min_of(clearance, static_cast<float>(scan.clearance.ahead_q) * kMPerQ);
  }
  if (_derived.clearance_span_m > 0.0f && clearance < P.slow_clearance_m) {
    speed *= util::max_of(0.0f, (clearance - P.stop_clearance_m) * _derived.inv_clearance_span);
  }
  if (P.turn_slowdown) speed *= util::max_of(0.0f, turn);
  cmd.speed_m_s = speed;
  cmd.mode = _mode;
  return cmd;
}

__attribute__((noinline)) void PotentialField::absorb_echoes(const BodyEcho* echoes, uint8_t n, const ScanFrame& fr,
                                                            Vec2* f, float* clearance, float* echo_sq) const {
  // Each echo once: its repulsion (unless f is null) and the swept corridor ahead, in the body
  // frame (x forward, y left); the repulsions are rotated into the world once, as a sum; the
  // squared distances go to echo_sq. Out of line for the same reason as the memory loops.
  const float half = _params.corridor_half_width_m;
  // Echoes farther than this cannot be in the corridor closer than slow_clearance_m.
  const float clear_sq = 1.01f * (util::square(_params.slow_clearance_m) + util::square(half));
  Vec2 fb;
  for (uint8_t i = 0; i < n; ++i) {
    const Vec2& b = echoes[i].offset_m;
    const float b_sq = b.norm_sq();
    echo_sq[i] = b_sq;
    if (f != nullptr) fb -= repulsion_default(b, b_sq);  // the law at r = -b
    if (b.x > 0.0f && b_sq < clear_sq && util::abs_of(b.y) < half) *clearance = util::min_of(*clearance, b.x);
  }
  if (f != nullptr) *f += fb.rotated(fr.c, fr.s);
}

bool PotentialField::reached_check(float d, float yaw_rad, uint32_t now_us, FieldCommand* cmd) {
  const PotentialFieldParams& P = _params;
  const float stop_radius = _mode == FieldMode::kReached ? P.reach_distance_m + P.reach_release_m : P.reach_distance_m;
  if (d < stop_radius) {
    cmd->reached = _mode != FieldMode::kReached;
    cmd->escape_ended = _mode == FieldMode::kEscape;
    _mode = FieldMode::kReached;
    cmd->mode = _mode;
    cmd->speed_m_s = 0.0f;
    cmd->heading_rad = yaw_rad;  // phi_d = phi: stop where we are
    return true;
  }
  if (_mode == FieldMode::kReached) {
    _mode = FieldMode::kAttract;
    _progress_ref_m = d;
    _progress_ref_us = now_us;
    _weak = false;
  }
  return false;
}

}  // namespace guidance
}  // namespace rover
