// SPDX-License-Identifier: MIT
#pragma once
// Three-sensor line follower (MODEL.md section 14; seed IV, Table 6), as a table of transitions and a
// pure lookup: next = line_transition(variant, state, line bits now, last non-zero bits P, conditions).
// LineFollower::step() computes the conditions (crossing flag, realign done, pivot done, timeouts)
// from time, odometry and yaw, looks the row up, and turns the state into a speed and yaw-rate command
// for the cascade (CascadeMode::kYawRate; stop -> CascadeMode::kStop).
//
// kDefault: every row of MODEL.md 14, including (1,0,1), 90 deg corners (via the search rows), T and X
//   crossings, end of line and a search timeout. At a junction the pivot centre is first brought onto
//   the crossing line (the IR bar is ahead of it; backing up over the braking overshoot is the MODEL's
//   "reverse d_back"), then the robot pivots 90 deg (counted from its heading at the junction) while
//   ignoring (1,1,1). Flag J ("turn not finished") then keeps (1,1,1) from being a new junction or
//   crossing until the robot is centred on the line again, (0,1,0): a pivot that ends beside the new
//   line (the centre rolled on past the corner) re-finds it at an angle, and a bar crossing a 5 cm
//   line more than ~16 deg off square reads (1,1,1) (SITL line-corner-90: reverse -> pivot ->
//   search nine times over).
// kSeed: Table 6 with the IV.B improvement (rule 3a only after (0,1,0)), as the seed ran it: its rows
//   apply in every state, so (1,1,1) after (1,1,1) re-triggers "go backward" (SEED_ERRATA #34), the only
//   turn at a junction is to the right, (1,0,1) has no row, and the search never times out.
#include <stdint.h>

namespace rover {
namespace guidance {

/// Line bits, as sensing::LineState::code(): bit 2 = left, bit 1 = middle, bit 0 = right (1 = line).
constexpr uint8_t kLineLeft = 4;
constexpr uint8_t kLineMiddle = 2;
constexpr uint8_t kLineRight = 1;

enum class LineVariant : uint8_t { kSeed = 0, kDefault = 1 };

enum class LineState : uint8_t {
  kStraight = 0,      ///< (0,1,0): straight at speed_m_s
  kSlightLeft = 1,    ///< (1,x,0): slight left turn
  kSlightRight = 2,   ///< (0,x,1): slight right turn
  kCrossing = 3,      ///< (1,1,1) while aligned: straight over a crossing, flag X set
  kFork = 4,          ///< (1,0,1): fork or wide line: straight or the preferred branch
  kReverseLeft = 5,   ///< junction: bring the pivot centre onto the crossing line, then pivot left
  kReverseRight = 6,  ///< same, then pivot right
  kPivotLeft = 7,     ///< 90 deg pivot left; (1,1,1) ignored
  kPivotRight = 8,    ///< 90 deg pivot right
  kSearchLeft = 9,    ///< line lost to the left: pivot left until it is seen
  kSearchRight = 10,  ///< line lost to the right: pivot right until it is seen
  kEnd = 11,          ///< end of line: stopped (until reset)
  kLost = 12,         ///< search or pivot timed out: stopped (until reset)
};
constexpr uint8_t kLineStateCount = 13;

/// Name of a state for logs and plots ("straight", "slight_left", ...).
const char* line_state_name(LineState state);
/// The same name in flash on the AVR (rover/util/flash.h; equal to line_state_name on the host).
const char* line_state_name_flash(LineState state);

/// Condition bits for the transition table besides the line bits.
constexpr uint8_t kLineCondCrossFlag = 1;    ///< flag X: a crossing was entered while aligned
constexpr uint8_t kLineCondReverseDone = 2;  ///< the pivot centre is on the junction
constexpr uint8_t kLineCondPivotDone = 4;    ///< the 90 deg pivot is complete
constexpr uint8_t kLineCondTimeout = 8;      ///< search > t_lost or > 360 deg; manoeuvre too long
constexpr uint8_t kLineCondJunction = 16;    ///< flag J: a junction turn started, not yet centred on the line

/// One row: it matches when the state is in `from_mask`, (now & now_mask) == now_value,
/// (P & prev_mask) == prev_value and (conditions & cond_mask) == cond_value.
struct LineTransition {
  uint16_t from_mask;  ///< bit (1 << state) for each state the row applies in
  uint8_t now_value;
  uint8_t now_mask;
  uint8_t prev_value;
  uint8_t prev_mask;
  uint8_t cond_value;
  uint8_t cond_mask;
  LineState next;
  /// next is a *Left state standing for "the default side": mirrored to *Right when that is right.
  bool default_side;
};

/// Turn side.
enum class LineSide : int8_t { kRight = -1, kLeft = 1 };

/// The transition table of a variant; *count receives the number of rows. On the AVR the rows are
/// in flash: read them with util::flash_read (rover/util/flash.h).
const LineTransition* line_table(LineVariant variant, uint8_t* count);

/// No row matched (the state is kept).
constexpr uint8_t kLineNoRow = 0xFF;

/// Index of the first row matching (state, now_bits, prev_bits, conditions), or kLineNoRow.
uint8_t line_match(LineVariant variant, LineState state, uint8_t now_bits, uint8_t prev_bits, uint8_t conditions);

/// Next state for those inputs (the state itself when no row matches).
LineState line_transition(LineVariant variant, LineState state, uint8_t now_bits, uint8_t prev_bits,
                          uint8_t conditions, LineSide default_side);

struct LineFollowerParams {
  LineVariant variant{LineVariant::kDefault};
  /// Speed on the line, v_line. MODEL.md 14: t_s <= w/(v + d_s |yaw rate|) = 0.05/(0.35 + 0.11 * 2.5)
  /// = 80 ms, so a 20 ms tick samples the 5 cm line safely [m/s].
  float speed_m_s{0.35f};
  /// Speed during a slight turn [m/s].
  float turn_speed_m_s{0.30f};
  /// Slight-turn yaw rate phi_s (CCW positive) [rad/s].
  float turn_rate_rad_s{1.2f};
  /// Pivot / search yaw rate [rad/s].
  float pivot_rate_rad_s{2.5f};
  /// Creep speed while realigning on a junction [m/s].
  float reverse_speed_m_s{0.15f};
  /// The pivot centre is brought this far past the point where the IR bar first saw the crossing
  /// line (backing up over any braking overshoot) before the pivot: the bar's 0.11 m lead plus half
  /// the 5 cm line width puts the centre on the middle of the crossing line [m].
  float junction_advance_m{0.135f};
  /// Realignment tolerance on that distance [m].
  float junction_tolerance_m{0.015f};
  /// Pivot angle at a junction [rad].
  float pivot_angle_rad{1.5707963f};
  /// The pivot may end this much early once the middle sensor sees the line [rad].
  float pivot_early_rad{0.5235988f};
  /// Lost when searching longer than t_lost since the line disappeared [s] ...
  float lost_timeout_s{4.0f};
  /// ... or when the search has turned more than this [rad].
  float search_max_angle_rad{6.2831853f};
  /// A realignment or pivot taking longer than this ends (realign) or is lost (pivot) [s].
  float maneuver_timeout_s{3.0f};
  /// Side for a T reached straight on (P = (1,1,1)) and for an unexplained loss of the line.
  LineSide default_side{LineSide::kRight};
  /// At (1,0,1): 0 straight, +1 take the left branch, -1 the right one.
  int8_t fork_preference{0};
};

/// Parameter set of a variant (the seed's junction side is right; speeds are the same).
LineFollowerParams line_follower_params(LineVariant variant);

/// Raw inputs of one step.
struct LineInputs {
  /// Line bits L<<2 | M<<1 | R (1 = line seen), e.g. sensing::LineState::code().
  uint8_t line_bits{0};
  /// Yaw estimate, CCW [rad] (any continuous or wrapped yaw; only differences are used).
  float yaw_rad{0.0f};
  /// Signed distance travelled along the body x axis since any fixed origin [m].
  float odometer_m{0.0f};
};

/// Command for the cascade.
struct LineCommand {
  /// Desired forward speed (negative while backing onto a junction) [m/s].
  float speed_m_s{0.0f};
  /// Desired CCW yaw rate [rad/s].
  float yaw_rate_rad_s{0.0f};
  /// Stop (brake): end of line or lost.
  bool stop{false};
  LineState state{LineState::kStraight};
  /// Row of the table that fired this step, or kLineNoRow.
  uint8_t row{kLineNoRow};
  /// Flag X (crossing entered while aligned).
  bool cross_flag{false};
  /// Flag J (a junction turn started and the robot has not been centred on the line since).
  bool junction_flag{false};
};

/// Stateful follower around the pure table.
class LineFollower {
 public:
  explicit LineFollower(const LineFollowerParams& params = LineFollowerParams());

  /// One step at time now_us [us].
  LineCommand step(const LineInputs& inputs, uint32_t now_us);
  /// Back to kStraight with no memory.
  void reset();

  LineState state() const { return _state; }
  /// P: the last line bits different from (0,0,0).
  uint8_t previous_bits() const { return _prev_bits; }
  const LineFollowerParams& params() const { return _params; }
  void set_params(const LineFollowerParams& params) { _params = params; }

 private:
  uint8_t conditions(uint8_t bits, uint32_t now_us, float odometer_m) const;
  void enter(LineState next, uint32_t now_us);
  LineCommand command() const;

  LineFollowerParams _params;
  LineState _state{LineState::kStraight};
  uint8_t _prev_bits{0};
  uint8_t _last_bits{0};
  bool _cross_flag{false};
  bool _junction_flag{false};
  bool _started{false};
  uint32_t _state_since_us{0};
  uint32_t _lost_since_us{0};
  float _last_yaw_rad{0.0f};
  float _turned_rad{0.0f};        // signed yaw change since the state (or the junction turn) began
  float _junction_odometer_m{0.0f};  // odometer when the junction was detected
  float _last_odometer_m{0.0f};
  float _realign_sign{1.0f};       // direction of the realignment creep this tick
};

}  // namespace guidance
}  // namespace rover
