// SPDX-License-Identifier: MIT
#pragma once
// The motor board's logic (ARCHITECTURE.md "The boards"): one pure step
//   const MotorOutputs& out = board.tick(now_us, inputs)
// from the frames received from the sensor board to PWM + direction per side, the status frame the
// sensor board reads back, the LCD text and events. Per valid sensor frame (the 50 Hz control rate):
// odometry from the encoder tick counts -> the observer the config selects (dead reckoning, KF, EKF,
// GPS locator) -> guidance by mode (potential field towards the target / line follower), seed or
// default variant -> the heading -> wheel speed -> PWM cascade.
// Failsafe: no valid sensor frame for more than failsafe_timeout_us (100 ms) -> both sides brake;
// driving resumes after resume_frames valid frames in a row. A frame failing its length, CRC,
// version, type or value checks is discarded and counted (link()), and nothing in it is used.
#include <stddef.h>
#include <stdint.h>

#include "rover/app/board_clock.h"
#include "rover/app/board_config.h"
#include "rover/control/cascade.h"
#include "rover/estimation/dead_reckoning.h"
#include "rover/estimation/ekf.h"
#include "rover/estimation/gps_locator.h"
#include "rover/estimation/kalman_xy.h"
#include "rover/estimation/observer.h"
#include "rover/guidance/line_follower.h"
#include "rover/guidance/potential_field.h"
#include "rover/link/frame_codec.h"
#include "rover/link/frames.h"
#include "rover/link/link_monitor.h"
#include "rover/math/vec2.h"
#include "rover/sensing/encoder_speed.h"
#include "rover/sensing/geodetic.h"
#include "rover/sensing/sonar.h"

namespace rover {
namespace app {

/// Robot constants and timing of the motor board (module gains come from the config's variants).
struct MotorBoardParams {
  /// No valid sensor frame for longer than this -> failsafe (brake both sides) [us].
  uint32_t failsafe_timeout_us{100000};
  /// Valid sensor frames in a row (each within the timeout of the previous) needed to leave the
  /// failsafe: one intact frame amid a noisy bus is not yet a working link.
  uint8_t resume_frames{2};
  /// Control period assumed for a frame with no usable predecessor [us].
  uint32_t nominal_period_us{20000};
  /// Frames farther apart than this on the sensor clock restart the odometry (sender reset,
  /// long outage): their tick difference is not trusted [ms].
  uint32_t max_frame_gap_ms{250};
  /// A tick difference implying a faster tread than this is discarded (counter restart) [m/s].
  float max_odometry_speed_m_s{3.0f};
  /// Observer prediction every N sensor frames (1 = every frame; the seed's 500 ms is 25).
  uint8_t odometry_every_frames{1};
  /// Encoder geometry, for the tread travel per tick (distance_per_edge_m).
  sensing::EncoderSpeedParams encoder{};
  /// Sonar mounts, to place the echoes in the world.
  sensing::SonarGeometry sonars{};
  /// GPS: receiver range error for sigma = hdop * uere [m]; fixes below this quality, or older
  /// than max_gps_age_ms, are not used.
  float gps_uere_m{2.5f};
  uint8_t min_gps_quality{1};
  uint16_t max_gps_age_ms{1000};
  /// LCD refresh period (an I2C LCD write of 32 characters takes a few ms) [us].
  uint32_t lcd_period_us{250000};
};

/// Frames received since the previous tick, each as delimited by the transport (one I2C transfer,
/// or one COBS packet from link::UartDeframer).
struct MotorInputs {
  /// Frames one tick can carry (a sensor frame and a GPS frame per 20 ms, with slack).
  static constexpr uint8_t kMaxFrames = 4;

  struct Frame {
    uint8_t bytes[link::kMaxFrameSize]{};
    /// Received length; longer than kMaxFrameSize means the transfer was too long (kept as a
    /// length only, and rejected as kBadLength).
    uint16_t size{0};
  };

  Frame frames[kMaxFrames]{};
  uint8_t frame_count{0};

  /// Append a received frame (copied, at most kMaxFrameSize bytes); false when kMaxFrames are queued.
  bool add_frame(const uint8_t* data, size_t size);
  void clear() { frame_count = 0; }
};

/// One side's H-bridge command.
struct MotorSide {
  /// PWM duty 0..255.
  uint8_t pwm{0};
  /// kForward / kBackward drive at pwm, kBrake shorts the motor (pwm 0), kRelease lets it coast.
  link::MotorDirection direction{link::MotorDirection::kBrake};
};

/// Events of this tick (each true only in the tick it happened).
struct MotorEvents {
  bool failsafe_entered{false};
  bool failsafe_left{false};
  bool escape_started{false};
  bool line_lost{false};
  bool target_reached{false};
};

/// LCD: 2 lines of 16 characters.
constexpr uint8_t kLcdColumns = 16;

struct MotorOutputs {
  MotorSide left{};
  MotorSide right{};
  /// Encoded status frame for the sensor board (latest; rebuilt after each control step).
  uint8_t status_frame[link::kStatusFrameSize]{};
  uint8_t status_frame_size{0};
  bool status_fresh{false};
  /// LCD text, exactly kLcdColumns characters (space padded) and a NUL each.
  char lcd_line1[kLcdColumns + 1]{};
  char lcd_line2[kLcdColumns + 1]{};
  bool lcd_fresh{false};
  MotorEvents events{};
  /// Motors braked by the failsafe.
  bool failsafe{true};
  /// A control step (observer, guidance, cascade) ran this tick.
  bool control_ran{false};
};

/// Two LCD lines for a status frame (either board can show it): line 1 mode, observer, state or
/// FAILSAFE; line 2 the pose estimate and the distance to the target (target mode) or the line
/// sensors (line mode, line_code L<<2|M<<1|R). Each buffer takes kLcdColumns + 1 chars.
void format_lcd(const link::StatusFrame& status, uint8_t line_code, char* line1, char* line2);

/// Name of a guidance state for a mode, as status.guidance_state encodes it ("attract", ...).
const char* guidance_state_name(link::Mode mode, uint8_t guidance_state);
/// The same name in flash on the AVR (rover/util/flash.h; equal to guidance_state_name on the host).
const char* guidance_state_name_flash(link::Mode mode, uint8_t guidance_state);

/// RAM budget of one MotorBoard on the ATmega2560 (8 KB shared with the stack, Wire, Serial, LCD):
/// motor_board.cpp static_asserts it when compiled by avr-g++. Measured (avr-g++ 5.4 -Os): 2086 bytes,
/// of which PotentialField 664 (163 of them its deferred memory work), Cascade 512, the four
/// observers 345, LineFollower 85 [bytes].
constexpr size_t kMotorBoardRamBudget = 2176;

/// The motor board: link checks and failsafe, observer, guidance, cascade, status frame, LCD.
class MotorBoard {
 public:
  explicit MotorBoard(const BoardConfig& config = BoardConfig(), const MotorBoardParams& params = MotorBoardParams());

  /// One step at now_us [us] (micros(), wraps at 2^32) with the frames received since the last one.
  const MotorOutputs& tick(uint32_t now_us, const MotorInputs& inputs);

  /// Apply a configuration and start a new run: module parameters back to the variants' values,
  /// pose and target set again at the next valid frame, failsafe until frames resume.
  void configure(const BoardConfig& config);
  /// Parse and apply one serial command line (board_config.h); reconfigures on kOk.
  CommandResult command(const char* line, size_t len);
  const BoardConfig& config() const { return _config; }
  const MotorBoardParams& params() const { return _params; }
  const MotorOutputs& outputs() const { return _out; }

  /// Override module parameters (after configure(), which restores the variants' values).
  void set_cascade_params(const control::CascadeParams& params) { _cascade.set_params(params); }
  void set_field_params(const guidance::PotentialFieldParams& params) { _field.set_params(params); }
  void set_line_params(const guidance::LineFollowerParams& params) { _line.set_params(params); }

  /// True once the first valid frame started the run (pose and target are set).
  bool started() const { return _started; }
  /// Pose estimate of the selected observer, world ENU (origin: start or GPS origin).
  estimation::Pose pose() const;
  /// Target in the same frame [m] (meaningful once started()).
  math::Vec2 target_m() const { return _target; }
  bool failsafe() const { return _failsafe; }
  /// Receive-side link health (every frame offered, by outcome).
  const link::LinkMonitor& link() const { return _link; }
  /// Sensor frames used for control, GPS fixes given to the observer.
  uint32_t control_steps() const { return _control_steps; }
  uint32_t gps_fixes_used() const { return _gps_used; }
  /// Last valid sensor frame.
  const link::SensorFrame& last_sensor_frame() const { return _frame; }
  /// Controller output of the last control step.
  const control::CascadeOutput& last_control() const { return _control; }
  /// Signed distance travelled since the run started, mean of both treads [m].
  float odometer_m() const { return _odometer_m; }
  /// Guidance state code as sent in the status frame (FieldMode or LineFollower state).
  uint8_t guidance_state() const { return _guidance_state; }
  const control::Cascade& cascade() const { return _cascade; }
  const guidance::PotentialField& field() const { return _field; }
  const guidance::LineFollower& line_follower() const { return _line; }
  const estimation::DeadReckoning& dead_reckoning() const { return _dr; }
  const estimation::KalmanXy& kalman() const { return _kf; }
  const estimation::Ekf& ekf() const { return _ekf; }
  const estimation::GpsLocator& locator() const { return _locator; }

 private:
  void handle_frame(uint32_t now_us, const uint8_t* bytes, uint16_t size);
  void on_sensor_frame(uint32_t now_us, const link::SensorFrame& f);
  void on_gps_frame(const link::GpsFrame& g);
  void start_run(const link::SensorFrame& f);
  void odometry(const link::SensorFrame& f);
  void control_step(uint32_t now_us, const link::SensorFrame& f, float dt_s);
  control::CascadeSetpoint target_guidance(uint32_t now_us, const link::SensorFrame& f);
  control::CascadeSetpoint line_guidance(uint32_t now_us, const link::SensorFrame& f);
  void enter_failsafe();
  void brake();
  void encode_status();
  void update_lcd(uint32_t now_us);

  void observer_reset(const estimation::Pose& pose);
  void observer_predict(float v_m_s, float yaw_rate_rad_s, float dt_s);
  void observer_heading(const link::SensorFrame& f);
  /// Observer work deferred past a control step (EKF covariance, compass, GPS fix) is waiting.
  bool observer_pending() const;
  /// Do the next piece of deferred work (the observer's, then the guidance memory's); false when
  /// there was none.
  bool deferred_step();
  void finish_deferred();
  bool observer_gps(float x_m, float y_m, float sigma_m);

  BoardConfig _config;
  MotorBoardParams _params;
  float _dist_per_edge_m{0.0f};
  /// cos / sin of each sonar's beam axis (params.sonars), for target_guidance().
  float _sonar_cos[sensing::kSonarCount]{};
  float _sonar_sin[sensing::kSonarCount]{};

  estimation::DeadReckoning _dr;
  estimation::KalmanXy _kf;
  estimation::Ekf _ekf;
  estimation::GpsLocator _locator;
  guidance::PotentialField _field;
  guidance::LineFollower _line;
  control::Cascade _cascade;
  sensing::GeodeticConverter _geo;
  link::LinkMonitor _link;

  link::SensorFrame _frame{};
  control::CascadeOutput _control{};
  MotorOutputs _out{};

  math::Vec2 _target{};
  bool _started{false};
  bool _failsafe{true};
  uint8_t _valid_run{0};
  bool _have_valid{false};
  uint32_t _last_valid_us{0};
  bool _have_prev{false};
  uint32_t _prev_t_ms{0};
  int16_t _prev_ticks_left{0};
  int16_t _prev_ticks_right{0};
  // Odometry accumulated since the last prediction (odometry_every_frames > 1).
  float _acc_left_m{0.0f};
  float _acc_right_m{0.0f};
  float _acc_yaw_rad{0.0f};
  float _acc_dt_s{0.0f};
  uint8_t _acc_frames{0};
  /// Signed tread distance along the body axis since the run started (line follower) [m].
  float _odometer_m{0.0f};

  uint8_t _guidance_state{0};
  uint8_t _status_seq{0};
  MsClock _clock;
  bool _lcd_started{false};
  uint32_t _next_lcd_us{0};
  uint32_t _control_steps{0};
  uint32_t _gps_used{0};
  /// Observer updates deferred past the control step (see observer_heading()): a GPS fix and the
  /// EKF's compass reading, applied by deferred_step() in the next ticks.
  link::GpsFrame _pending_gps{};
  bool _gps_pending{false};
  float _pending_compass_yaw_rad{0.0f};
  bool _compass_pending{false};
};

}  // namespace app
}  // namespace rover
