// SPDX-License-Identifier: MIT
#pragma once
// Artificial potential field guidance (MODEL.md section 13; seed III.C, Table 5 read in SI).
//
// kDefault: conic attraction (quadratic inside d_q), one repulsion law for every sonar with cut-off d0,
//   f_k = K_o (1/d_k - 1/d0) (p - q_k)/d_k^3; speed = min(|f|, v_max, K_t) (repulsion steers, it does
//   not accelerate), scaled down by the free length of the swept corridor ahead and by the heading
//   error. Stagnation (|f| < eps K_t for a while, or no Delta of progress within T_w) starts an escape
//   that follows the obstacle boundary (Bug2-style) and leaves only once the robot is Delta_leave
//   closer to the target than where it got stuck AND a corridor of the robot's width towards the
//   target is free of remembered points.
//   Why this escape: a U pocket, a long wall and a gap narrower than the robot all trap the field at
//   a point whose way out is around the obstacle. Following the boundary gets round any of them; the
//   best-distance rule stops the robot from dropping back into the same minimum; the corridor test
//   is what tells a gap that "looks" open (the middle cone sees through it at close range) from one
//   the robot fits through. A virtual obstacle at the minimum was rejected: a long wall needs many of
//   them and a fixed-size store runs out.
//   Memory: the sonars only look +-45 deg ahead, so echoes are kept (32 points, thinned to 6 cm,
//   forgotten after 10 s, only from within 1.2 m where the cone's bearing error is small). It gives
//   the boundary to follow, the leave corridor, and, outside the sonars' field only, a short-range
//   repulsion and the clearance of edges already passed. Inside the field current echoes win: a
//   remembered cone artefact must not close a passable gap. Points are stored to 1 mm and scanned
//   in fixed point (the AVR has no FPU); points over 30 m from the robot are ignored.
//   Cost on the AVR (the motor board's control step must stay under 5 ms): an update works on this
//   frame's echoes in the body frame and on a summary of the memory made after the previous update
//   (moved to the new pose; the points found keep their exact positions); remembering this frame's
//   echoes and summarising again are left for the idle ticks before the next frame
//   (deferred_step()). While it follows a boundary the field neither steers nor sets the speed, so
//   its repulsions are evaluated only on the step that leaves it; and the boundary is followed from
//   the step after the one that starts the escape.
// kSeed: the seed's laws (side K_LR (p-q)/d^2, middle K_M (p-q)/d^3, no cut-off), its per-sample
//   "local minimum" rule |f| < v_min -> v_esc, phi - sgn(g) K_g |g|, its Table 5 constants in SI.
//   Printing errors that make it unusable (attraction sign, arctan(fx/fy): SEED_ERRATA #28-29) are
//   corrected, so it is the baseline the seed's robot actually ran.
#include <stdint.h>

#include "rover/math/vec2.h"

namespace rover {
namespace guidance {

enum class FieldVariant : uint8_t { kSeed = 0, kDefault = 1 };

/// What the guidance is doing this tick.
enum class FieldMode : uint8_t {
  kAttract = 0,  ///< following the field towards the target
  kEscape = 1,   ///< escaping a local minimum (boundary following; seed: the turn-away rule)
  kReached = 2,  ///< within reach_distance_m of the target: stopped
};

/// Name of a mode for logs ("attract", "escape", "reached").
const char* field_mode_name(FieldMode mode);
/// The same name in flash on the AVR (rover/util/flash.h; equal to field_mode_name on the host).
const char* field_mode_name_flash(FieldMode mode);

/// One sonar echo this tick, already in the world frame.
struct ObstaclePoint {
  /// Echo point q_k, world ENU [m].
  math::Vec2 position_m{};
  /// Beam axis of the sonar that saw it, CCW from the robot's forward axis [rad] (+pi/6 = left).
  float bearing_rad{0.0f};
};

/// One sonar echo this tick relative to the robot, in its body frame: what the motor board has
/// from a range and a mount, before any rotation into the world (the guidance works in this
/// frame and rotates only its sums and the points it remembers: ~0.3 ms less per step on the AVR).
struct BodyEcho {
  /// Echo point minus robot position, body frame (x forward, y left) [m].
  math::Vec2 offset_m{};
  /// Beam axis of the sonar that saw it, CCW from the robot's forward axis [rad] (+pi/6 = left).
  float bearing_rad{0.0f};
};

struct PotentialFieldParams {
  FieldVariant variant{FieldVariant::kDefault};
  /// Attraction K_t: the field speed far from the target [m/s].
  float attraction_gain_m_s{0.6f};
  /// Inside this distance the attraction is quadratic, K_t (p_t - p)/d_q; 0 = conic everywhere [m].
  float quadratic_radius_m{0.6f};
  /// Speed limit v_max (the default variant also caps the field speed at K_t) [m/s].
  float speed_max_m_s{0.8f};
  /// Stop when the target is closer than d_min [m].
  float reach_distance_m{0.30f};
  /// Once reached, stay stopped until the target is farther than d_min + this (hysteresis) [m].
  float reach_release_m{0.20f};

  /// Repulsion K_o of the default law (units so that f is in m/s) [m^4/s].
  float repulsion_gain{0.035f};
  /// Cut-off d0: echoes farther than this do not repel [m].
  float influence_distance_m{1.0f};
  /// Cut-off for remembered points outside the sonars' +-45 deg field (same law): short, so that
  /// the edges of a passable gap guard the sides without closing the gap [m].
  float unseen_influence_distance_m{0.4f};

  /// Seed: side-sonar gain K_LR (|f| = K_LR/d) [m^2/s].
  float seed_side_gain{0.04f};
  /// Seed: middle-sonar gain K_M (|f| = K_M/d^2) [m^3/s].
  float seed_middle_gain{0.032f};
  /// Seed: |f| below this is taken as a local minimum, v_min [m/s].
  float seed_local_min_speed_m_s{0.60f};
  /// Seed: escape speed v_esc [m/s].
  float seed_escape_speed_m_s{0.55f};
  /// Seed: escape turn gain K_gamma (turn K_gamma * pi/6 = pi/2 away) [-].
  float seed_escape_gain{3.0f};

  /// Stagnation when |f| < eps K_t for stagnation_hold_s [-].
  float stagnation_force_ratio{0.15f};
  /// ... held this long [s].
  float stagnation_hold_s{0.5f};
  /// Stagnation when the target distance has not dropped by Delta ...  [m]
  float progress_distance_m{0.10f};
  /// ... within T_w [s].
  float progress_window_s{3.0f};

  /// Boundary following: distance kept from the remembered boundary. Cone echoes are placed on the
  /// beam axis, i.e. up to ~0.2 m short of a wall seen obliquely, so the real gap is larger [m].
  float follow_distance_m{0.35f};
  /// Boundary following: extra distance while the followed point is behind the robot (rounding a
  /// convex end the sonars no longer see) [m].
  float follow_corner_margin_m{0.10f};
  /// Boundary following: cruise speed [m/s].
  float follow_speed_m_s{0.30f};
  /// Boundary following: steering per metre of distance error [rad/m], saturated at 1 rad.
  float follow_gain_rad_m{4.0f};
  /// Remembered points farther than this are not followed [m].
  float follow_range_m{1.0f};
  /// Leave the boundary only when this much closer to the target than where the escape began [m].
  float leave_margin_m{0.10f};
  /// Half-width of the free corridor required towards the target (robot half-width + margin) [m].
  float corridor_half_width_m{0.20f};
  /// Length of that corridor (capped at the target distance) [m].
  float corridor_length_m{1.0f};
  /// An escape longer than this switches the side followed [s].
  float escape_timeout_s{60.0f};
  /// Follow side when the obstacle is dead ahead: +1 keeps it on the left (turn right), -1 on the right.
  int8_t default_follow_side{1};

  /// Remembered obstacle points are forgotten after this [s].
  float memory_time_s{10.0f};
  /// Echoes farther than this from the robot are not remembered: a 30 deg cone places a point up
  /// to 0.26 x range sideways of the real reflector [m].
  float memory_max_range_m{1.2f};
  /// A new point closer than this to a remembered one refreshes it instead of taking a slot [m].
  float memory_spacing_m{0.06f};

  /// Speed is zero when the nearest echo within +-45 deg ahead is closer than this [m] ...
  float stop_clearance_m{0.20f};
  /// ... and unrestricted beyond this [m].
  float slow_clearance_m{0.60f};
  /// Multiply the speed by max(0, cos(heading error)): turn on the spot before driving off.
  bool turn_slowdown{true};
};

/// Parameter set of a variant (kSeed: Table 5 in SI, K_t 0.72, v_max 1.0, d_min 0.30).
PotentialFieldParams potential_field_params(FieldVariant variant);

/// Guidance output for the controller (CascadeMode::kHeading).
struct FieldCommand {
  /// Desired speed v_d [m/s] (>= 0).
  float speed_m_s{0.0f};
  /// Desired heading phi_d, world ENU, CCW from East [rad].
  float heading_rad{0.0f};
  FieldMode mode{FieldMode::kAttract};
  /// Event: an escape began this tick.
  bool escape_started{false};
  /// Event: an escape ended this tick (back to attraction).
  bool escape_ended{false};
  /// Event: the target was reached this tick.
  bool reached{false};
  /// Total field f = f_t + sum f_k, world ENU [m/s]. While following a boundary (kEscape, default
  /// variant) the repulsions are not evaluated (the field does not steer then): the attraction alone.
  math::Vec2 force_m_s{};
  /// Distance to the target [m].
  float distance_to_target_m{0.0f};
  /// Side kept towards the obstacle while escaping: +1 left, -1 right, 0 not following.
  int8_t follow_side{0};
};

/// Potential-field guidance with escape. State: mode, escape bookkeeping, obstacle memory.
class PotentialField {
 public:
  /// Obstacle points used per update() (more are ignored).
  static constexpr uint8_t kMaxPoints = 8;
  /// Remembered obstacle points (default variant).
  static constexpr uint8_t kMemorySize = 32;

  explicit PotentialField(const PotentialFieldParams& params = PotentialFieldParams());

  /// One guidance step. position_m/yaw_rad: robot pose estimate (world ENU); target_m: world ENU;
  /// points: this tick's sonar echoes in the world frame (count <= kMaxPoints used); now_us: clock.
  FieldCommand update(const math::Vec2& position_m, float yaw_rad, const math::Vec2& target_m,
                      const ObstaclePoint* points, uint8_t count, uint32_t now_us);
  /// The same with cos(yaw_rad), sin(yaw_rad) supplied by a caller that has them already: saves
  /// two transcendental calls (~0.2 ms on the AVR).
  FieldCommand update(const math::Vec2& position_m, float yaw_rad, float cos_yaw, float sin_yaw,
                      const math::Vec2& target_m, const ObstaclePoint* points, uint8_t count, uint32_t now_us);
  /// The same with the echoes in the body frame (the form the others are converted to).
  FieldCommand update_body(const math::Vec2& position_m, float yaw_rad, float cos_yaw, float sin_yaw,
                           const math::Vec2& target_m, const BodyEcho* echoes, uint8_t count, uint32_t now_us);

  /// Attraction f_t at p for target p_t [m/s].
  math::Vec2 attraction(const math::Vec2& position_m, const math::Vec2& target_m) const;
  /// Repulsion of one echo at p, with the variant's law (0 beyond the cut-off) [m/s].
  math::Vec2 repulsion(const math::Vec2& position_m, const ObstaclePoint& point) const;

  /// Forget everything (mode, escape, memory).
  void reset();
  FieldMode mode() const { return _mode; }

  /// The memory work of the last update (remembering its echoes and forgetting old points, then
  /// summarising the memory for the next update) is left for the idle time between sensor frames,
  /// like the EKF's covariance: ~1.4 ms of the AVR's worst control step. One piece per call; true
  /// if it did one. The next update finishes whatever is left first, so the results never depend
  /// on how many idle calls there were.
  bool deferred_step();
  bool deferred_pending() const { return _pending.upkeep || _pending.scan; }

  /// Number of remembered obstacle points (the last update's echoes included).
  uint8_t memory_count() const;
  /// Remembered point in slot i (< kMemorySize), world ENU [m] (kept to 1 mm); false if the slot is empty.
  bool memory_point(uint8_t i, math::Vec2* out) const;
  const PotentialFieldParams& params() const { return _params; }
  void set_params(const PotentialFieldParams& params);

 private:
  // The memory is kept in integer millimetres and scanned in fixed point: on the AVR a float
  // operation costs about 8 us, a 16-bit integer one a fraction of a microsecond, and every update
  // visits all kMemorySize points (1 mm is the sonars' own resolution on the link). Points are
  // int16 offsets from an anchor that follows the robot (re-based when it is kRebaseMm away).
  struct Remembered {
    /// Point minus _anchor, world ENU [mm].
    int16_t x_mm{0};
    int16_t y_mm{0};
    uint32_t seen_us{0};
    bool used{false};
  };
  /// A remembered point relative to the robot, found by scan_memory().
  struct Nearest {
    static constexpr int32_t kNone = 0x7FFFFFFF;
    /// Squared distance [mm^2]; kNone when nothing was found.
    int32_t dd_mm2{kNone};
    /// Point minus robot, world ENU [mm].
    int16_t dx_mm{0};
    int16_t dy_mm{0};
    /// Body frame (x forward, y left) [mm * 2^14].
    int32_t ahead_q{0};
    int32_t left_q{0};
    bool found() const { return dd_mm2 != kNone; }
  };
  /// What one pass over the memory finds for the consumers of one update().
  struct MemoryScan {
    Nearest nearest;    ///< any point (stagnation, escape side)
    Nearest unseen[2];  ///< nearest outside the sonars' field, on the left [0] / right [1]
    Nearest follow[2];  ///< boundary for follow side +1 [0] / -1 [1]
    Nearest other[2];   ///< nearest ahead on the side not followed, for side +1 [0] / -1 [1]
    /// Nearest inside the swept corridor but outside the field (its ahead_q is the clearance).
    Nearest clearance;
    /// A point lies in the leave corridor (when the scan was given one).
    bool corridor_blocked{false};
  };
  /// The leave corridor towards the target, tested during the scan (escape only).
  struct Corridor {
    int16_t ux_q{0};  ///< unit direction to the target, Q14
    int16_t uy_q{0};
    int32_t length_q{0};  ///< [mm * 2^14]
    int16_t radius_mm{0};  ///< points beyond (per axis) cannot be in it
  };
  /// Robot pose in the memory's fixed point.
  struct ScanFrame {
    int16_t x_mm{0};  ///< robot minus _anchor [mm]
    int16_t y_mm{0};
    int16_t cos_q{0};  ///< cos(yaw) * 2^14
    int16_t sin_q{0};
    float c{1.0f};  ///< cos(yaw), sin(yaw)
    float s{0.0f};
    bool valid{false};  ///< position within the fixed point's range (else the memory idles)
  };
  /// Parameter-derived constants of the update, computed when the parameters are set.
  struct Derived {
    uint32_t forget_after_us{0};
    bool forget_never{false};
    bool forget_all{false};
    float memory_range_sq_m2{0.0f};  ///< echoes within this are remembered [m^2]
    int16_t spacing_mm{0};           ///< a new point within this (per axis, then squared) refreshes an old one
    int32_t spacing_mm2{0};
    int16_t scan_radius_mm{0};  ///< points farther (per axis) concern no consumer of the scan
    int32_t half_width_q{0};    ///< corridor half-width [mm * 2^14]
    float influence_sq_m2{0.0f};       ///< influence_distance_m^2 [m^2]
    bool influence_tiny{false};        ///< influence_distance_m <= 2 cm (or NaN): no repulsion
    float inv_influence{0.0f};         ///< 1 / influence_distance_m [1/m]
    float inv_unseen_influence{0.0f};  ///< 1 / unseen_influence_distance_m [1/m]
    int32_t other_sq_mm2{0};           ///< follow_distance_m^2 [mm^2]
    int32_t unseen_sq_mm2{0};          ///< unseen_influence_distance_m^2 [mm^2]
    int32_t follow_range_sq_mm2{0};    ///< follow_range_m^2 [mm^2]
    float clearance_span_m{0.0f};      ///< slow_clearance_m - stop_clearance_m [m]
    float inv_clearance_span{0.0f};    ///< its reciprocal [1/m]
  };

  void derive();
  bool frame_for(const math::Vec2& p, float c, float s, ScanFrame* fr);
  void remember(int16_t x_mm, int16_t y_mm, uint32_t now_us) const;
  void forget_old(uint32_t now_us) const;
  void scan_memory(const ScanFrame& fr, const Corridor* corridor, MemoryScan* out) const;
  void upkeep(const ScanFrame& fr, const BodyEcho* echoes, uint8_t n, uint32_t now_us) const;
  /// The slots of a MemoryScan in Summary's order.
  static void summary_slots(MemoryScan* scan, Nearest** slots);
  void rescan() const;
  void settle() const;
  bool current_scan(const ScanFrame& fr, MemoryScan* out) const;
  bool corridor_for(const math::Vec2& to_target, float distance_m, Corridor* out) const;
  void start_escape(const MemoryScan& scan, const BodyEcho* echoes, const float* echo_sq, uint8_t count,
                    float distance_m, uint32_t now_us);
  /// Direction to steer while escaping; *unit: it is a unit vector (no normalising needed).
  math::Vec2 follow_direction(const MemoryScan& scan, const ScanFrame& fr, bool* unit) const;
  math::Vec2 unseen_repulsion(const MemoryScan& scan) const;
  void absorb_echoes(const BodyEcho* echoes, uint8_t n, const ScanFrame& fr, math::Vec2* f, float* clearance,
                     float* echo_sq) const;
  math::Vec2 attraction_of(const math::Vec2& to_target, float distance_m) const;
  /// Repulsion of an echo at r = robot - echo (any frame: the laws only rotate with r).
  math::Vec2 repulsion_of(const math::Vec2& r, float bearing_rad) const;
  math::Vec2 repulsion_default(const math::Vec2& r, float norm_sq) const;
  bool reached_check(float distance_m, float yaw_rad, uint32_t now_us, FieldCommand* cmd);
  FieldCommand step(const math::Vec2& position_m, float yaw_rad, float cos_yaw, float sin_yaw,
                    const math::Vec2& target_m, const BodyEcho* echoes, uint8_t count, uint32_t now_us);
  FieldCommand from_world(const math::Vec2& position_m, float yaw_rad, float cos_yaw, float sin_yaw,
                          const math::Vec2& target_m, const ObstaclePoint* points, uint8_t count, uint32_t now_us);
  FieldCommand seed_step(float yaw_rad, const BodyEcho* echoes, uint8_t count, FieldCommand cmd);

  PotentialFieldParams _params;
  Derived _derived;
  FieldMode _mode{FieldMode::kAttract};
  math::Vec2 _target{};
  bool _has_target{false};
  // Stagnation bookkeeping.
  float _progress_ref_m{0.0f};
  uint32_t _progress_ref_us{0};
  uint32_t _weak_since_us{0};
  bool _weak{false};
  // Escape bookkeeping.
  float _hit_distance_m{0.0f};
  uint32_t _escape_start_us{0};
  int8_t _side{1};
  /// World position of the memory's origin [mm].
  int32_t _anchor_x_mm{0};
  int32_t _anchor_y_mm{0};
  // The memory and its deferred work are mutable: the const accessors finish the upkeep first
  // (Ekf::settle() does the same for its covariance).
  mutable Remembered _memory[kMemorySize];
  /// Work left by the last update (deferred_step()).
  struct Pending {
    BodyEcho echoes[kMaxPoints];
    uint8_t count{0};
    ScanFrame frame;  ///< the update's pose in the memory's fixed point
    uint32_t now_us{0};
    bool upkeep{false};  ///< echoes to remember, old points to forget
    bool scan{false};    ///< the memory to summarise for the next update
  };
  mutable Pending _pending;
  /// The last summary: the points a MemoryScan found, relative to the robot where it was then
  /// (the next update moves them to its own pose and recomputes the rest).
  struct Summary {
    static constexpr uint8_t kSlots = 8;  ///< nearest, unseen[2], follow[2], other[2], clearance
    int16_t dx_mm[kSlots];
    int16_t dy_mm[kSlots];
    uint8_t found_mask{0};
    bool corridor_blocked{false};
    bool valid{false};
    int32_t robot_x_mm{0};  ///< robot position of the summary, world [mm]
    int32_t robot_y_mm{0};
  };
  mutable Summary _summary;
};

}  // namespace guidance
}  // namespace rover
