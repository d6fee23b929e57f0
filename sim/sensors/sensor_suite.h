// SPDX-License-Identifier: MIT
#pragma once
// Sensor synthesis (issue 5): from the plant truth and the world to exactly the raw readings the
// sensor board's tick consumes (rover::app::SensorInputs): encoder edge timestamps, MPU6050 gyro z
// LSB, magnetometer x/y/z LSB, HC-SR04 echo widths, active-low IR pin levels and NMEA bytes. Each
// sensor misbehaves the way the seed's cheap parts do (noise, bias drift, quantisation, bounce,
// specular misses, cross-talk, non-Gaussian GPS error) plus scheduled fault windows.
// Deterministic: one explicit RNG (sim/util/rng.h) per suite, split into one stream per sensor, so
// the same seed gives the same bytes bit for bit.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "rover/app/sensor_board.h"
#include "rover/sensing/compass.h"
#include "rover/sensing/gyro.h"
#include "rover/sensing/sonar.h"
#include "sim/plant/skid_steer_plant.h"
#include "sim/util/rng.h"
#include "sim/world/world.h"

namespace rover {
namespace sim {

/// Noise and geometry of the synthetic sensors; defaults are the seed's cheap parts and the HAL's
/// settings (firmware/hal_avr); sources in the comment at the top of sensor_suite.cpp.
struct SensorNoise {
  // ---- encoders (FC-02 slotted opto switch, 20-slot disc, ISR on CHANGE) ----
  /// Slots of the disc and edges per slot (2 = both edges, 40 edges/rev).
  int encoder_slots{20};
  int encoder_edges_per_slot{2};
  /// Fraction of a slot period the beam is open (0.5 = symmetric disc; cheap discs ~0.4-0.6).
  double encoder_duty{0.5};
  /// Edge time jitter, standard deviation (ISR latency, comparator noise, disc run-out) [us].
  double encoder_jitter_us{30.0};
  /// Probability that an edge is followed by a contact-bounce edge (the slow comparator output
  /// chatters at the slot edge) [-]; the bounce comes within encoder_bounce_max_us (< 1 ms, which
  /// the firmware debounces). LM393 boards without hysteresis chatter now and then.
  double encoder_bounce_prob{0.02};
  double encoder_bounce_max_us{400.0};
  /// Timestamp resolution of micros() (4 us on a 16 MHz ATmega2560) [us].
  uint32_t encoder_time_resolution_us{4};

  // ---- gyro (MPU6050 z) ----
  /// Sample rate the HAL reads the gyro at [Hz].
  double gyro_rate_hz{100.0};
  /// Full scale and mounting sign (rover::sensing::GyroParams defaults: +-250 deg/s, z up).
  rover::sensing::GyroRange gyro_range{rover::sensing::GyroRange::k250Dps};
  int gyro_z_sign{1};
  /// Initial zero-rate offset, robot frame [rad/s] (MPU6050: +-20 deg/s max; typical ~1 deg/s).
  double gyro_bias_rad_s{0.01};
  /// Bias random walk, sigma of the bias change per sqrt(second) [rad/s/sqrt(s)] (warm-up drift:
  /// the ZRO moves ~0.16 deg/s per degC; 2e-4 gives ~0.1 deg/s after a minute).
  double gyro_bias_walk_rad_s_sqrt_s{2.0e-4};
  /// White noise per sample, standard deviation [rad/s] (MPU6050 datasheet: total RMS noise
  /// 0.05 deg/s at the 100 Hz DLPF setting).
  double gyro_noise_rad_s{0.000873};
  /// Scale-factor error (MPU6050: +-3 %) [-].
  double gyro_scale_error{0.0};

  // ---- compass (HMC5883L on a GY-271) ----
  /// Sample rate [Hz] (HMC5883L default output rate 15 Hz; 75 Hz max).
  double compass_rate_hz{15.0};
  /// Declination, east positive [rad] (rover::sensing::CompassParams default, Plymouth).
  double declination_rad{-0.0261799};
  /// Earth field at the site: horizontal and vertical (up positive; Plymouth ~ -44 uT) [uT].
  double field_horizontal_ut{19.7};
  double field_up_ut{-44.0};
  /// Gain [LSB/uT] (CompassParams default 10.9 = HMC5883L +-1.3 Ga).
  double compass_lsb_per_ut{10.9};
  /// Sensor axes along the robot's forward, left and up axes (CompassParams defaults: +X, +Y, +Z).
  rover::sensing::MagAxis mag_forward_axis{rover::sensing::MagAxis::kPlusX};
  rover::sensing::MagAxis mag_left_axis{rover::sensing::MagAxis::kPlusY};
  rover::sensing::MagAxis mag_up_axis{rover::sensing::MagAxis::kPlusZ};
  /// ADC range per axis and the value reported on overflow (HMC5883L: -2048..2047, -4096) [LSB].
  int mag_adc_min{-2048};
  int mag_adc_max{2047};
  int mag_overflow_raw{-4096};
  /// Hard-iron offset in robot axes (forward, left, up) the firmware must calibrate away [uT].
  double hard_iron_forward_ut{0.0};
  double hard_iron_left_ut{0.0};
  double hard_iron_up_ut{0.0};
  /// Noise per axis, standard deviation [uT] (HMC5883L: ~2 mG = 0.2 uT).
  double compass_noise_ut{0.2};

  // ---- sonars (3 x HC-SR04) ----
  /// Mounts (rover::sensing::SonarGeometry defaults).
  rover::sensing::SonarGeometry sonar_geometry{};
  /// Speed of sound of the synthetic air [m/s].
  double speed_of_sound_m_s{343.0};
  /// Beam cone half angle [rad] (HC-SR04 datasheet: 15 deg) and rays cast across it.
  double sonar_cone_half_angle_rad{0.2617993877991494};
  int sonar_rays{7};
  /// Range limits [m]: below min the module reports min; beyond max no echo.
  double sonar_min_range_m{0.02};
  double sonar_max_range_m{4.0};
  /// Range noise, standard deviation [m].
  double sonar_range_noise_m{0.005};
  /// Beyond this incidence angle a ray's echo is specular (misses the receiver) with the given
  /// probability [rad], [-].
  double sonar_specular_incidence_rad{0.8726646259971648};
  double sonar_specular_miss_prob{0.9};
  /// Echo pulse the module emits when nothing returns (the HC-SR04 holds ~38 ms) [us].
  uint32_t sonar_no_echo_us{38000};
  /// The HAL's capture (hal::EchoTimerParams): a pulse still high after max_pulse_us is reported
  /// at that length (kTimeout; 0 = wait for the whole pulse), and no rising edge within
  /// rise_timeout_us of the trigger is reported as 0 us (kNoEcho) [us].
  uint32_t sonar_max_pulse_us{30000};
  uint32_t sonar_rise_timeout_us{10000};
  /// Probability that a ping still in the air from the previously fired sonar is heard by the
  /// sonar fired now (if it arrives before the own echo) [-].
  double sonar_crosstalk_prob{0.0};
  /// Delay from the trigger to the echo line rising (8-cycle burst) [us].
  uint32_t sonar_trigger_delay_us{450};

  // ---- IR line sensors (3 x TCRT5000 modules, LM393 comparator, active low) ----
  /// Sensor bar position in the robot frame: forward of the centre [m], lateral offset of L/R [m]
  /// (MODEL.md section 14: bar 0.11 m ahead, L/R at +-0.03 m; the middle on the axis).
  double ir_forward_m{0.11};
  double ir_lateral_m{0.03};
  /// Radius of the floor spot each sensor sees [m].
  double ir_footprint_radius_m{0.004};
  /// Pin goes LOW when the black fraction of the spot (plus ambient offset) exceeds this [-].
  double ir_threshold{0.5};
  /// Ambient light drift: random walk of the comparator offset per sqrt(second), and its bound [-].
  double ir_ambient_walk_per_sqrt_s{0.01};
  double ir_ambient_max{0.2};
  /// Sample (read) rate of the IR pins [Hz]; the levels are refreshed at this rate.
  double ir_rate_hz{1000.0};

  // ---- GPS (NEO-6M class, NMEA 9600 baud) ----
  /// Fix rate, 1..10 [Hz].
  double gps_rate_hz{1.0};
  /// UART speed; 0 = deliver each epoch's sentences at once [baud].
  uint32_t gps_baud{9600};
  /// Delay from the epoch to the first byte [ms].
  double gps_latency_ms{50.0};
  /// Slow error: first-order Gauss-Markov random walk per axis, stationary sigma and time
  /// constant [m], [s].
  double gps_walk_sigma_m{1.5};
  double gps_walk_tau_s{120.0};
  /// White noise per axis per fix [m].
  double gps_white_sigma_m{0.3};
  /// Multipath: per fix probability of a jump, its size (exponential mean) and how long it lasts
  /// (exponential mean) [-], [m], [s].
  double gps_multipath_prob{0.01};
  double gps_multipath_jump_m{4.0};
  double gps_multipath_duration_s{5.0};
  /// During an outage (and always when World::has_gps_origin is false: no sky indoors): true =
  /// sentences with quality 0 / status V and empty position, false = silence.
  bool gps_outage_sends_invalid{true};
  /// Speed-over-ground noise of the RMC (Doppler) [m/s].
  double gps_speed_sigma_m_s{0.05};
  /// Reported satellites, HDOP, altitude [m] and geoid separation [m].
  int gps_satellites{7};
  double gps_hdop{1.2};
  double gps_altitude_m{30.0};
  double gps_geoid_m{52.0};
  /// UTC at simulation time 0: seconds of day and date (day, month, year).
  double gps_utc_start_s{12.0 * 3600.0};
  int gps_day{15};
  int gps_month{6};
  int gps_year{2016};
};

/// Time window [start_s, end_s) of simulation time [s].
struct FaultWindow {
  double start_s{0.0};
  double end_s{0.0};
  bool contains(double t_s) const { return t_s >= start_s && t_s < end_s; }
};

/// GPS jump fault: every fix in the window is offset by (dx_m, dy_m) East/North [m].
struct GpsJumpWindow {
  double start_s{0.0};
  double end_s{0.0};
  double dx_m{0.0};
  double dy_m{0.0};
};

/// Sonar dropout: sonar `sonar` (0 left, 1 middle, 2 right, -1 all) gives no pulse (echo 0 us).
struct SonarDropoutWindow {
  double start_s{0.0};
  double end_s{0.0};
  int sonar{-1};
};

/// Scheduled sensor faults (simulation time). Compass disturbances are World::magnetic.
struct SensorFaults {
  /// Gyro stuck at its last raw value (the seed's I2C lock-up).
  std::vector<FaultWindow> gyro_freeze;
  /// GPS gives no fix (see SensorNoise::gps_outage_sends_invalid).
  std::vector<FaultWindow> gps_outage;
  std::vector<GpsJumpWindow> gps_jump;
  std::vector<SonarDropoutWindow> sonar_dropout;
};

/// Truth-side view of the suite's hidden states (for tests and reports).
struct SensorTruth {
  /// Wheel angles integrated from omega [rad].
  double wheel_angle_left_rad{0.0};
  double wheel_angle_right_rad{0.0};
  /// Current gyro bias (robot frame) [rad/s].
  double gyro_bias_rad_s{0.0};
  /// Error of the last GPS fix, East/North [m]; gps_valid = the last epoch had a fix.
  double gps_error_x_m{0.0};
  double gps_error_y_m{0.0};
  bool gps_valid{false};
  /// Ambient offset of each IR comparator (left, middle, right) [-].
  double ir_ambient[3]{0.0, 0.0, 0.0};
  /// Edges generated / bounce edges added / edges carried over because kMaxEdges were queued.
  uint64_t edges_generated{0};
  uint64_t bounce_edges{0};
  uint64_t edges_deferred{0};
  /// GPS epochs computed / dropped because the UART was still busy with the previous one.
  uint64_t gps_epochs{0};
  uint64_t gps_epochs_dropped{0};
  /// Sonar measurements / specular misses (all rays lost) / cross-talk echoes taken.
  uint64_t sonar_pings{0};
  uint64_t sonar_specular_misses{0};
  uint64_t sonar_crosstalk{0};
};

class SensorSuite {
 public:
  /// The world must outlive the suite. Throws std::invalid_argument on bad parameters.
  SensorSuite(const World& world, const SensorNoise& noise, const SensorFaults& faults, uint64_t seed);

  /// Advance the synthetic sensors over (t_prev, now_us] given the plant truth at now_us and the
  /// wheel speeds (omega_l, omega_r [rad/s], integrated inside), and fill the raw readings the
  /// sensor board reads this tick (calls out->clear() first, so set status_bytes afterwards; the
  /// IR levels are written every call, the direction overrides are left alone): encoder edges in (t_prev, now_us] (plus carried-over ones), gyro/compass samples
  /// at their rates, the echo of a completed sonar measurement (fire_sonar/sonar_to_fire are the
  /// board's last outputs: the sonar fires at t_prev), IR pin levels, GPS NMEA bytes received in the
  /// interval. out->gps_bytes points into an internal buffer valid until the next call.
  /// now_us counts from simulation start; the SensorInputs timestamps are its low 32 bits (micros()).
  void sample(uint64_t now_us, const PlantState& truth, double omega_l, double omega_r, bool fire_sonar,
              int sonar_to_fire, rover::app::SensorInputs* out);

  const SensorNoise& noise() const { return _noise; }
  const SensorFaults& faults() const { return _faults; }
  const SensorTruth& truth() const { return _truth; }
  /// Every GPS byte produced so far (for logs and tests).
  const std::string& gps_log() const { return _gps_log; }

  // ---- building blocks, public for tests and tools ----
  /// NMEA checksum (XOR of the bytes between '$' and '*').
  static uint8_t nmea_checksum(const std::string& body);
  /// $GPGGA and $GPRMC sentences (CR LF terminated) for a fix at lat/lon [deg] and UTC time of day
  /// [s]; valid = false gives quality 0 / status V with empty position fields.
  static std::string nmea_sentences(double lat_deg, double lon_deg, bool valid, double utc_s, double speed_m_s,
                                    double course_deg, const SensorNoise& noise);
  /// ENU (x East, y North) [m] -> latitude/longitude [deg] about an origin (MODEL.md section 12
  /// inverse, R_E = 6371000 m).
  static void enu_to_geodetic(double x_m, double y_m, double origin_lat_deg, double origin_lon_deg,
                              double* lat_deg, double* lon_deg);
  /// Ideal (noise-free) raw magnetometer sample for a yaw [rad] and deflection [rad].
  static void ideal_mag_raw(double yaw_rad, double deflection_rad, const SensorNoise& noise, double* x_lsb,
                            double* y_lsb, double* z_lsb);
  /// Noise-free echo width for the nearest target of sonar `id` at a pose, before specular and
  /// cross-talk effects; 0 when nothing within max range [us]. range_m gets the range (or -1).
  uint32_t ideal_echo_us(int id, double x_m, double y_m, double yaw_rad, double* range_m = nullptr) const;

 private:
  struct PendingEcho {
    bool active{false};
    uint64_t done_us{0};
    uint32_t echo_us{0};
  };
  struct Ping {
    bool valid{false};
    uint64_t fire_us{0};
    double path_m{0.0};    // emitter -> reflecting point [m]
    double target_x{0.0};  // reflecting point, world [m]
    double target_y{0.0};
  };

  void sample_encoders(uint64_t t0_us, uint64_t t1_us, double omega_l, double omega_r,
                       rover::app::SensorInputs* out);
  void wheel_edges(int side, double t0_us, double t1_us, double a0, double a1);
  void sample_gyro(uint64_t now_us, const PlantState& truth, rover::app::SensorInputs* out);
  void sample_compass(uint64_t now_us, const PlantState& truth, rover::app::SensorInputs* out);
  void fire(int id, uint64_t fire_us, const PlantState& truth);
  void sample_sonar(uint64_t now_us, const PlantState& truth, bool fire_sonar, int id,
                    rover::app::SensorInputs* out);
  void sample_ir(uint64_t now_us, const PlantState& truth, rover::app::SensorInputs* out);
  void sample_gps(uint64_t now_us, const PlantState& truth, rover::app::SensorInputs* out);
  void sonar_pose(int id, double x, double y, double yaw, double* sx, double* sy, double* axis) const;
  /// Nearest echo surface of a sonar at (sx, sy) looking along axis: rays across the cone, plus
  /// circles (posts) whose near side is inside the cone (a thin post between two rays still
  /// echoes). specular = this ping's roughness draw said grazing rays miss. Range < 0 = nothing.
  double nearest_echo(double sx, double sy, double axis, bool specular, double* angle, bool* lost_grazing) const;
  bool sonar_dropped(int id, double t_s) const;

  const World& _world;
  SensorNoise _noise;
  SensorFaults _faults;
  SensorTruth _truth;
  Rng _rng_enc, _rng_gyro, _rng_mag, _rng_sonar, _rng_ir, _rng_gps;

  bool _started{false};
  uint64_t _prev_us{0};
  double _prev_omega[2]{0.0, 0.0};
  // Encoders: pending edge times (sorted) and the last released one per side [us].
  std::deque<uint64_t> _edge_queue[2];
  uint64_t _last_edge_us[2]{0, 0};
  double _edge_pitch_rad{0.0};
  // Gyro: schedule, yaw at the previous sample (the sample is the mean rate since), freeze memory.
  uint64_t _gyro_period_us{10000};
  uint64_t _next_gyro_us{0};
  uint64_t _last_gyro_us{0};
  double _last_gyro_yaw{0.0};
  bool _gyro_have_sample{false};
  int16_t _gyro_last_raw{0};
  // Compass.
  uint64_t _mag_period_us{66667};
  uint64_t _next_mag_us{0};
  // Sonars.
  PendingEcho _pending[rover::sensing::kSonarCount]{};
  Ping _pings[rover::sensing::kSonarCount]{};
  // IR.
  uint64_t _ir_period_us{1000};
  uint64_t _next_ir_us{0};
  uint64_t _last_ir_us{0};
  bool _ir_high[3]{true, true, true};
  // GPS.
  uint64_t _gps_period_us{1000000};
  uint64_t _next_gps_epoch_us{0};
  double _gps_walk[2]{0.0, 0.0};
  double _gps_mp[2]{0.0, 0.0};
  double _gps_mp_until_s{-1.0};
  std::deque<std::pair<uint64_t, uint8_t>> _gps_pending;  // (arrival time [us], byte)
  std::vector<uint8_t> _gps_out;
  std::string _gps_log;
  double _gps_last_x{0.0}, _gps_last_y{0.0};
  bool _gps_have_last{false};
  double _gps_course_deg{0.0};
};

}  // namespace sim
}  // namespace rover
