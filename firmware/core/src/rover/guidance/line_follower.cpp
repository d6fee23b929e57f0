// SPDX-License-Identifier: MIT
#include "rover/guidance/line_follower.h"

#include "rover/math/angle.h"
#include "rover/util/flash.h"
#include "rover/util/scalar.h"

namespace rover {
namespace guidance {

namespace {

constexpr uint16_t bit(LineState s) { return static_cast<uint16_t>(1u << static_cast<uint8_t>(s)); }

// State groups.
constexpr uint16_t kTracking = bit(LineState::kStraight) | bit(LineState::kSlightLeft) |
                               bit(LineState::kSlightRight) | bit(LineState::kCrossing) | bit(LineState::kFork);
constexpr uint16_t kSearching = bit(LineState::kSearchLeft) | bit(LineState::kSearchRight);
constexpr uint16_t kPivoting = bit(LineState::kPivotLeft) | bit(LineState::kPivotRight);
// The seed has no terminal state and no "ignore while turning": its rows apply everywhere.
constexpr uint16_t kAll = static_cast<uint16_t>((1u << kLineStateCount) - 1u);

// Bit patterns: value / mask over L M R.
constexpr uint8_t kAny = 0;
constexpr uint8_t kAll3 = 7;
constexpr uint8_t kOuter = kLineLeft | kLineRight;  // mask ignoring the middle sensor

constexpr uint8_t kXLeft = kLineLeft;    // (1,x,0) with mask kOuter
constexpr uint8_t kXRight = kLineRight;  // (0,x,1) with mask kOuter

// MODEL.md 14, in evaluation order (first match wins). Both tables are in flash on the AVR: rows
// are read with util::flash_read.
const LineTransition kDefaultTable[] ROVER_PROGMEM = {
    // 0: (0,1,0) -> straight.
    {kTracking | kSearching, kLineMiddle, kAll3, 0, kAny, 0, 0, LineState::kStraight, false},
    // 1: (1,0,0), (1,1,0) -> slight left.
    {kTracking | kSearching, kXLeft, kOuter, 0, kAny, 0, 0, LineState::kSlightLeft, false},
    // 2: (0,0,1), (0,1,1) -> slight right.
    {kTracking | kSearching, kXRight, kOuter, 0, kAny, 0, 0, LineState::kSlightRight, false},
    // 3: still on the crossing: (1,1,1) is ignored until it ends.
    {bit(LineState::kCrossing), kAll3, kAll3, 0, kAny, 0, 0, LineState::kCrossing, false},
    // 4-7 need flag J clear: until the robot is centred on the line after a junction turn, (1,1,1)
    // is the bar crossing the new line at an angle, not another junction (no row: state kept).
    // 4: (1,1,1) after (0,1,0): a crossing ahead, keep straight, flag X.
    {kTracking | kSearching, kAll3, kAll3, kLineMiddle, kAll3, 0, kLineCondJunction, LineState::kCrossing, false},
    // 5: (1,1,1) after (1,x,0): junction, turn left.
    {kTracking | kSearching, kAll3, kAll3, kXLeft, kOuter, 0, kLineCondJunction, LineState::kReverseLeft, false},
    // 6: (1,1,1) after (0,x,1): junction, turn right.
    {kTracking | kSearching, kAll3, kAll3, kXRight, kOuter, 0, kLineCondJunction, LineState::kReverseRight, false},
    // 7: (1,1,1) after anything else ((1,1,1), (1,0,1), nothing): junction, default side.
    {kTracking | kSearching, kAll3, kAll3, 0, kAny, 0, kLineCondJunction, LineState::kReverseLeft, true},
    // 8: (1,0,1): fork or wide line.
    {kTracking | kSearching, kOuter, kAll3, 0, kAny, 0, 0, LineState::kFork, false},
    // 9: (0,0,0) after (1,x,0): hard left until found.
    {kTracking, 0, kAll3, kXLeft, kOuter, 0, 0, LineState::kSearchLeft, false},
    // 10: (0,0,0) after (0,x,1): hard right until found.
    {kTracking, 0, kAll3, kXRight, kOuter, 0, 0, LineState::kSearchRight, false},
    // 11: (0,0,0) after (0,1,0): end of line.
    {kTracking, 0, kAll3, kLineMiddle, kAll3, 0, 0, LineState::kEnd, false},
    // 12: (0,0,0) after (1,1,1) with flag X: passed a T, back onto it and turn to the default side.
    {kTracking, 0, kAll3, kAll3, kAll3, kLineCondCrossFlag, kLineCondCrossFlag, LineState::kReverseLeft, true},
    // 13: (0,0,0) after anything else: search on the default side.
    {kTracking, 0, kAll3, 0, kAny, 0, 0, LineState::kSearchLeft, true},
    // 14-15: centre on the junction: pivot.
    {bit(LineState::kReverseLeft), 0, kAny, 0, kAny, kLineCondReverseDone, kLineCondReverseDone,
     LineState::kPivotLeft, false},
    {bit(LineState::kReverseRight), 0, kAny, 0, kAny, kLineCondReverseDone, kLineCondReverseDone,
     LineState::kPivotRight, false},
    // 16: a pivot that does not turn (stalled, no yaw): lost.
    {kPivoting, 0, kAny, 0, kAny, kLineCondTimeout, kLineCondTimeout, LineState::kLost, false},
    // 17-18: pivot done but no line under the sensors: keep searching the same way.
    {bit(LineState::kPivotLeft), 0, kAll3, 0, kAny, kLineCondPivotDone, kLineCondPivotDone, LineState::kSearchLeft,
     false},
    {bit(LineState::kPivotRight), 0, kAll3, 0, kAny, kLineCondPivotDone, kLineCondPivotDone,
     LineState::kSearchRight, false},
    // 19: pivot done on the line: follow it.
    {kPivoting, 0, kAny, 0, kAny, kLineCondPivotDone, kLineCondPivotDone, LineState::kStraight, false},
    // 20: searched too long or more than a full turn: lost.
    {kSearching, 0, kAll3, 0, kAny, kLineCondTimeout, kLineCondTimeout, LineState::kLost, false},
};

// Seed Table 6 (IV.B version). Its "go backward and rotate 90 degrees" (right only) is a manoeuvre:
// its two steps come first, then the table's rows in the table's order, which apply in every state
// (the seed had nothing that ignored (1,1,1) while turning).
const LineTransition kSeedTable[] ROVER_PROGMEM = {
    // 0-1: the manoeuvre: backed up -> rotate; rotated 90 degrees -> drive on.
    {bit(LineState::kReverseRight), 0, kAny, 0, kAny, kLineCondReverseDone, kLineCondReverseDone,
     LineState::kPivotRight, false},
    {bit(LineState::kPivotRight), 0, kAny, 0, kAny, kLineCondPivotDone, kLineCondPivotDone, LineState::kStraight,
     false},
    // 2: (1) (0,x,1) -> slightly turn right.
    {kAll, kXRight, kOuter, 0, kAny, 0, 0, LineState::kSlightRight, false},
    // 3: (2) (0,1,0) -> keep driving.
    {kAll, kLineMiddle, kAll3, 0, kAny, 0, 0, LineState::kStraight, false},
    // 4: (1) (1,x,0) -> slightly turn left.
    {kAll, kXLeft, kOuter, 0, kAny, 0, 0, LineState::kSlightLeft, false},
    // 5: (3a) (1,1,1) after (0,1,0) -> keep driving.
    {kAll, kAll3, kAll3, kLineMiddle, kAll3, 0, 0, LineState::kStraight, false},
    // 6-8: (3b) (1,1,1) after (1,x,0), (0,x,1) or (1,1,1) -> go backward and rotate 90 degrees.
    {kAll, kAll3, kAll3, kXLeft, kOuter, 0, 0, LineState::kReverseRight, false},
    {kAll, kAll3, kAll3, kXRight, kOuter, 0, 0, LineState::kReverseRight, false},
    {kAll, kAll3, kAll3, kAll3, kAll3, 0, 0, LineState::kReverseRight, false},
    // 9: (4a) (0,0,0) after (1,x,0) -> turn at extreme left.
    {kAll, 0, kAll3, kXLeft, kOuter, 0, 0, LineState::kSearchLeft, false},
    // 10: (4a) (0,0,0) after (0,x,1) -> turn at extreme right.
    {kAll, 0, kAll3, kXRight, kOuter, 0, 0, LineState::kSearchRight, false},
    // 11: (4b) (0,0,0) after (0,1,0) -> stop.
    {kAll, 0, kAll3, kLineMiddle, kAll3, 0, 0, LineState::kEnd, false},
    // 12: (4c) (0,0,0) after (1,1,1) -> go backward and rotate 90 degrees.
    {kAll, 0, kAll3, kAll3, kAll3, 0, 0, LineState::kReverseRight, false},
};

LineState mirrored(LineState s) {
  switch (s) {
    case LineState::kReverseLeft: return LineState::kReverseRight;
    case LineState::kPivotLeft: return LineState::kPivotRight;
    case LineState::kSearchLeft: return LineState::kSearchRight;
    default: return s;
  }
}

float elapsed_s(uint32_t now_us, uint32_t since_us) { return static_cast<float>(now_us - since_us) * 1e-6f; }

bool is_reverse(LineState s) { return s == LineState::kReverseLeft || s == LineState::kReverseRight; }
bool is_pivot(LineState s) { return s == LineState::kPivotLeft || s == LineState::kPivotRight; }
bool is_search(LineState s) { return s == LineState::kSearchLeft || s == LineState::kSearchRight; }
bool is_tracking(LineState s) {
  return s == LineState::kStraight || s == LineState::kSlightLeft || s == LineState::kSlightRight ||
         s == LineState::kCrossing || s == LineState::kFork;
}
bool turns_left(LineState s) {
  return s == LineState::kPivotLeft || s == LineState::kSearchLeft || s == LineState::kReverseLeft;
}

}  // namespace

#define ROVER_LINE_STATE_NAMES(X)              \
  X(LineState::kStraight, "straight")          \
  X(LineState::kSlightLeft, "slight_left")     \
  X(LineState::kSlightRight, "slight_right")   \
  X(LineState::kCrossing, "crossing")          \
  X(LineState::kFork, "fork")                  \
  X(LineState::kReverseLeft, "reverse_left")   \
  X(LineState::kReverseRight, "reverse_right") \
  X(LineState::kPivotLeft, "pivot_left")       \
  X(LineState::kPivotRight, "pivot_right")     \
  X(LineState::kSearchLeft, "search_left")     \
  X(LineState::kSearchRight, "search_right")   \
  X(LineState::kEnd, "end")                    \
  X(LineState::kLost, "lost")
ROVER_NAME_FUNCTIONS(line_state_name, LineState, ROVER_LINE_STATE_NAMES, "?")

const LineTransition* line_table(LineVariant variant, uint8_t* count) {
  if (variant == LineVariant::kSeed) {
    if (count != nullptr) *count = static_cast<uint8_t>(sizeof(kSeedTable) / sizeof(kSeedTable[0]));
    return kSeedTable;
  }
  if (count != nullptr) *count = static_cast<uint8_t>(sizeof(kDefaultTable) / sizeof(kDefaultTable[0]));
  return kDefaultTable;
}

uint8_t line_match(LineVariant variant, LineState state, uint8_t now_bits, uint8_t prev_bits, uint8_t conditions) {
  if (static_cast<uint8_t>(state) >= kLineStateCount) return kLineNoRow;
  uint8_t n = 0;
  const LineTransition* table = line_table(variant, &n);
  const uint16_t s = bit(state);
  // Field by field from flash, so that a row stops costing reads at its first mismatch.
  for (uint8_t i = 0; i < n; ++i) {
    const LineTransition* r = &table[i];
    if ((util::flash_read(&r->from_mask) & s) == 0) continue;
    if ((now_bits & util::flash_read(&r->now_mask)) != util::flash_read(&r->now_value)) continue;
    if ((prev_bits & util::flash_read(&r->prev_mask)) != util::flash_read(&r->prev_value)) continue;
    if ((conditions & util::flash_read(&r->cond_mask)) != util::flash_read(&r->cond_value)) continue;
    return i;
  }
  return kLineNoRow;
}

LineState line_transition(LineVariant variant, LineState state, uint8_t now_bits, uint8_t prev_bits,
                          uint8_t conditions, LineSide default_side) {
  const uint8_t row = line_match(variant, state, now_bits, prev_bits, conditions);
  if (row == kLineNoRow) return state;
  const LineTransition r = util::flash_read(&line_table(variant, nullptr)[row]);
  return (r.default_side && default_side == LineSide::kRight) ? mirrored(r.next) : r.next;
}

LineFollowerParams line_follower_params(LineVariant variant) {
  LineFollowerParams p = util::flash_default<LineFollowerParams>();
  p.variant = variant;
  if (variant == LineVariant::kSeed) p.default_side = LineSide::kRight;  // "only T-crossing with a right turn"
  return p;
}

LineFollower::LineFollower(const LineFollowerParams& params) : _params(params) { reset(); }

void LineFollower::reset() {
  _state = LineState::kStraight;
  _prev_bits = 0;
  _last_bits = 0;
  _cross_flag = false;
  _junction_flag = false;
  _started = false;
  _state_since_us = 0;
  _lost_since_us = 0;
  _last_yaw_rad = 0.0f;
  _turned_rad = 0.0f;
  _junction_odometer_m = 0.0f;
  _last_odometer_m = 0.0f;
  _realign_sign = 1.0f;
}

uint8_t LineFollower::conditions(uint8_t bits, uint32_t now_us, float odometer_m) const {
  const LineFollowerParams& P = _params;
  uint8_t c = 0;
  if (_cross_flag) c |= kLineCondCrossFlag;
  if (_junction_flag) c |= kLineCondJunction;
  const float in_state_s = elapsed_s(now_us, _state_since_us);
  if (is_reverse(_state)) {
    const float error = odometer_m - (_junction_odometer_m + P.junction_advance_m);
    // Without odometry the creep would never end: the time bound lets the pivot start anyway.
    if (util::abs_of(error) <= P.junction_tolerance_m || in_state_s >= P.maneuver_timeout_s) {
      c |= kLineCondReverseDone;
    }
  }
  if (is_pivot(_state)) {
    const float turned = turns_left(_state) ? _turned_rad : -_turned_rad;
    const bool middle = (bits & kLineMiddle) != 0;
    if (turned >= P.pivot_angle_rad || (middle && turned >= P.pivot_angle_rad - P.pivot_early_rad)) {
      c |= kLineCondPivotDone;
    }
    if (in_state_s >= P.maneuver_timeout_s) c |= kLineCondTimeout;
  }
  if (is_search(_state)) {
    const bool too_long = bits == 0 && elapsed_s(now_us, _lost_since_us) > P.lost_timeout_s;
    if (too_long || util::abs_of(_turned_rad) > P.search_max_angle_rad) c |= kLineCondTimeout;
  }
  return c;
}

void LineFollower::enter(LineState next, uint32_t now_us) {
  const bool was_turning = is_pivot(_state) || is_search(_state);
  const bool still_turning_same_way =
      was_turning && (is_pivot(next) || is_search(next)) && turns_left(next) == turns_left(_state);
  // The yaw change while realigning (braking out of a slight turn, creeping) belongs to the turn:
  // the pivot's 90 deg count from the heading the robot reached the junction with.
  const bool junction_pivot = is_reverse(_state) && is_pivot(next);
  if (next == LineState::kCrossing && _state != LineState::kCrossing) _cross_flag = true;
  if (!is_tracking(next) && !is_reverse(next)) _cross_flag = false;  // the T manoeuvre has consumed it
  if (is_reverse(next)) _junction_flag = true;
  if (next == LineState::kEnd || next == LineState::kLost) _junction_flag = false;
  // A pivot that finds nothing hands over to a search the same way: the 360 deg bound counts both.
  if (!still_turning_same_way && !junction_pivot) _turned_rad = 0.0f;
  _state = next;
  _state_since_us = now_us;
}

LineCommand LineFollower::command() const {
  const LineFollowerParams& P = _params;
  LineCommand c;
  c.state = _state;
  c.cross_flag = _cross_flag;
  c.junction_flag = _junction_flag;
  switch (_state) {
    case LineState::kStraight:
    case LineState::kCrossing:
      c.speed_m_s = P.speed_m_s;
      break;
    case LineState::kSlightLeft:
      c.speed_m_s = P.turn_speed_m_s;
      c.yaw_rate_rad_s = P.turn_rate_rad_s;
      break;
    case LineState::kSlightRight:
      c.speed_m_s = P.turn_speed_m_s;
      c.yaw_rate_rad_s = -P.turn_rate_rad_s;
      break;
    case LineState::kFork:
      c.speed_m_s = P.fork_preference == 0 ? P.speed_m_s : P.turn_speed_m_s;
      c.yaw_rate_rad_s = static_cast<float>(util::clamp<int8_t>(P.fork_preference, -1, 1)) * P.turn_rate_rad_s;
      break;
    case LineState::kReverseLeft:
    case LineState::kReverseRight:
      c.speed_m_s = _realign_sign * P.reverse_speed_m_s;
      break;
    case LineState::kPivotLeft:
    case LineState::kSearchLeft:
      c.yaw_rate_rad_s = P.pivot_rate_rad_s;
      break;
    case LineState::kPivotRight:
    case LineState::kSearchRight:
      c.yaw_rate_rad_s = -P.pivot_rate_rad_s;
      break;
    case LineState::kEnd:
    case LineState::kLost:
      c.stop = true;
      break;
  }
  return c;
}

LineCommand LineFollower::step(const LineInputs& in, uint32_t now_us) {
  const uint8_t bits = static_cast<uint8_t>(in.line_bits & 7u);
  const float yaw = util::is_finite(in.yaw_rad) ? in.yaw_rad : _last_yaw_rad;
  const float odo = util::is_finite(in.odometer_m) ? in.odometer_m : _last_odometer_m;
  if (!_started) {
    _started = true;
    _state_since_us = now_us;
    _lost_since_us = now_us;
    _last_yaw_rad = yaw;
    _last_odometer_m = odo;
    _junction_odometer_m = odo;
  }
  _turned_rad += math::angle_diff_rad(yaw, _last_yaw_rad);
  _last_yaw_rad = yaw;
  _last_odometer_m = odo;
  if (bits == 0 && _last_bits != 0) _lost_since_us = now_us;  // t0 starts when the line disappears
  // Where the IR bar reached the last perpendicular line: a junction's or a T's position.
  if (bits == kAll3 && _last_bits != kAll3) _junction_odometer_m = odo;

  const uint8_t cond = conditions(bits, now_us, odo);
  const uint8_t row = line_match(_params.variant, _state, bits, _prev_bits, cond);
  if (row != kLineNoRow) {
    const LineState next = line_transition(_params.variant, _state, bits, _prev_bits, cond, _params.default_side);
    if (next != _state) enter(next, now_us);
  }
  // Seeing the line again after a crossing means it went on: the crossing was an X, not a T.
  if (bits != 0 && bits != kAll3 && _state != LineState::kCrossing && !is_reverse(_state)) _cross_flag = false;
  // Centred on the line again after a junction turn: the turn is over, (1,1,1) means a junction again.
  if (bits == kLineMiddle && is_tracking(_state)) _junction_flag = false;
  if (bits != 0) _prev_bits = bits;  // P is not updated while nothing is seen
  _last_bits = bits;

  if (is_reverse(_state)) {
    const float error = odo - (_junction_odometer_m + _params.junction_advance_m);
    _realign_sign = error > 0.0f ? -1.0f : 1.0f;
  }
  LineCommand c = command();
  c.row = row;
  return c;
}

}  // namespace guidance
}  // namespace rover
