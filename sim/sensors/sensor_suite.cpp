// SPDX-License-Identifier: MIT
// Sources of the SensorNoise defaults (datasheets of the seed's parts, the HAL's configuration):
// - Encoders: FC-02 + 20-slot disc, ISR on CHANGE (seed I.B.3; hal_avr/encoders.h); micros() ticks
//   in 4 us on a 16 MHz AVR. Jitter 30 us: ISR latency behind the timer/UART/TWI interrupts plus
//   the LM393's slow edges on a wobbling disc (assumed; 0.2 % of a 15 ms edge period).
// - Gyro: MPU6050 at 100 Hz, DLPF 44 Hz, +-250 deg/s (hal_avr/mpu6050.h, GyroParams defaults);
//   total RMS noise 0.05 deg/s (datasheet PS-MPU-6000A); zero-rate offset typically ~1 deg/s
//   (datasheet tolerance +-20 deg/s), 0.01 rad/s used; warm-up drift as a random walk.
// - Compass: HMC5883L at 15 Hz, +-1.3 Ga = 1090 LSB/G, ADC -2048..2047, -4096 on overflow, noise
//   floor 2 mG = 0.2 uT (datasheet; hal_avr/magnetometer.h). Field at Plymouth 2016 (WMM):
//   horizontal ~19.7 uT (CompassParams::expected_field_ut), vertical ~44 uT down, declination
//   -1.5 deg (CompassParams::declination_rad).
// - Sonars: HC-SR04, 15 deg measuring angle (the 30 deg cone), 2 cm - 4 m, 3 mm resolution, echo
//   ~0.5 ms after the trigger, ~38 ms no-target pulse; the HAL's capture limits (hal_avr/echo_timer.h).
// - IR: TCRT5000 spot a few mm across at its 2.5 mm optimum height; MODEL.md section 14 wants
//   footprint < 2 (s_p - w/2) = 1 cm for the 3 cm spacing on a 5 cm line, so radius 4 mm.
// - GPS: NEO-6M class, 1 Hz, 9600 baud NMEA, CEP 2.5 m (datasheet); the seed's stationary test
//   (report section on the locator) started 3.6 m off and wandered over minutes: a Gauss-Markov
//   walk of 1.5 m per axis with a 2 min time constant, plus 0.3 m white noise and rare multipath
//   jumps (non-Gaussian, as the report found).
#include "sim/sensors/sensor_suite.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "rover/sensing/gyro.h"

namespace rover {
namespace sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEarthRadiusM = 6371000.0;  // MODEL.md section 12
constexpr double kKnotM_S = 1852.0 / 3600.0;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("SensorNoise: ") + what);
}

uint64_t period_us(double rate_hz) { return static_cast<uint64_t>(std::llround(1e6 / rate_hz)); }

double sim_s(uint64_t t_us) { return static_cast<double>(t_us) * 1e-6; }

bool in_any(const std::vector<FaultWindow>& windows, double t_s) {
  for (const FaultWindow& w : windows) {
    if (w.contains(t_s)) return true;
  }
  return false;
}

// Sensor axis value for a robot-frame vector: inverse of the firmware's axis pick.
void place_axis(rover::sensing::MagAxis axis, double value, double* xyz) {
  switch (axis) {
    case rover::sensing::MagAxis::kPlusX: xyz[0] = value; break;
    case rover::sensing::MagAxis::kMinusX: xyz[0] = -value; break;
    case rover::sensing::MagAxis::kPlusY: xyz[1] = value; break;
    case rover::sensing::MagAxis::kMinusY: xyz[1] = -value; break;
    case rover::sensing::MagAxis::kPlusZ: xyz[2] = value; break;
    case rover::sensing::MagAxis::kMinusZ: xyz[2] = -value; break;
  }
}

// Fraction of a disc of radius rho lying beyond a line at signed distance h from its centre.
double disc_fraction_beyond(double h, double rho) {
  if (h >= rho) return 0.0;
  if (h <= -rho) return 1.0;
  const double u = h / rho;
  return (std::acos(u) - u * std::sqrt(1.0 - u * u)) / kPi;
}

// Days since 1970-01-01 of a civil date and back (H. Hinnant's algorithms).
int64_t days_from_civil(int64_t y, int m, int d) {
  y -= m <= 2 ? 1 : 0;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const int64_t yoe = y - era * 400;
  const int64_t doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

void civil_from_days(int64_t z, int* y, int* m, int* d) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const int64_t doe = z - era * 146097;
  const int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const int64_t mp = (5 * doy + 2) / 153;
  *d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  *m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  *y = static_cast<int>(yoe + era * 400 + (*m <= 2 ? 1 : 0));
}

// ddmm.mmmmmm (deg_digits = 2) or dddmm.mmmmmm (3), with the hemisphere letter.
std::string format_angle(double deg, int deg_digits, char pos, char neg) {
  const char hemi = deg < 0.0 ? neg : pos;
  const long long umin = std::llround(std::fabs(deg) * 60e6);  // 1e-6 minute: 1.9 mm of latitude
  const long long d = umin / 60000000LL;
  const long long rem = umin % 60000000LL;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%0*lld%02lld.%06lld,%c", deg_digits, d, rem / 1000000LL, rem % 1000000LL, hemi);
  return buf;
}

std::string finish_sentence(const std::string& body) {
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", SensorSuite::nmea_checksum(body));
  return "$" + body + tail;
}

}  // namespace

// ---- construction -----------------------------------------------------------------------------

SensorSuite::SensorSuite(const World& world, const SensorNoise& noise, const SensorFaults& faults, uint64_t seed)
    : _world(world), _noise(noise), _faults(faults) {
  const SensorNoise& n = _noise;
  require(n.encoder_slots > 0, "encoder_slots must be > 0");
  require(n.encoder_edges_per_slot == 1 || n.encoder_edges_per_slot == 2, "encoder_edges_per_slot must be 1 or 2");
  require(n.encoder_duty > 0.0 && n.encoder_duty < 1.0, "encoder_duty must be in (0, 1)");
  require(n.encoder_jitter_us >= 0.0, "encoder_jitter_us must be >= 0");
  require(n.encoder_bounce_prob >= 0.0 && n.encoder_bounce_prob <= 1.0, "encoder_bounce_prob must be in [0, 1]");
  require(n.encoder_bounce_max_us > 0.0 && n.encoder_bounce_max_us < 1000.0,
          "encoder_bounce_max_us must be in (0, 1000)");
  require(n.encoder_time_resolution_us >= 1, "encoder_time_resolution_us must be >= 1");
  require(n.gyro_rate_hz > 0.0 && n.gyro_rate_hz <= 1000.0, "gyro_rate_hz must be in (0, 1000]");
  require(n.gyro_z_sign == 1 || n.gyro_z_sign == -1, "gyro_z_sign must be +1 or -1");
  require(n.gyro_noise_rad_s >= 0.0 && n.gyro_bias_walk_rad_s_sqrt_s >= 0.0, "gyro noise must be >= 0");
  require(n.compass_rate_hz > 0.0 && n.compass_rate_hz <= 1000.0, "compass_rate_hz must be in (0, 1000]");
  require(n.compass_lsb_per_ut > 0.0, "compass_lsb_per_ut must be > 0");
  require(n.compass_noise_ut >= 0.0, "compass_noise_ut must be >= 0");
  require(n.mag_adc_min < n.mag_adc_max, "mag_adc_min must be < mag_adc_max");
  require(n.speed_of_sound_m_s > 0.0, "speed_of_sound_m_s must be > 0");
  require(n.sonar_cone_half_angle_rad >= 0.0 && n.sonar_cone_half_angle_rad < kPi / 2,
          "sonar_cone_half_angle_rad must be in [0, pi/2)");
  require(n.sonar_rays >= 1 && n.sonar_rays <= 64, "sonar_rays must be in 1..64");
  require(n.sonar_min_range_m >= 0.0 && n.sonar_max_range_m > n.sonar_min_range_m, "sonar range limits");
  require(n.sonar_range_noise_m >= 0.0, "sonar_range_noise_m must be >= 0");
  require(n.sonar_specular_miss_prob >= 0.0 && n.sonar_specular_miss_prob <= 1.0,
          "sonar_specular_miss_prob must be in [0, 1]");
  require(n.sonar_crosstalk_prob >= 0.0 && n.sonar_crosstalk_prob <= 1.0, "sonar_crosstalk_prob must be in [0, 1]");
  require(n.ir_footprint_radius_m >= 0.0, "ir_footprint_radius_m must be >= 0");
  require(n.ir_rate_hz > 0.0 && n.ir_rate_hz <= 100000.0, "ir_rate_hz must be in (0, 1e5]");
  require(n.ir_ambient_walk_per_sqrt_s >= 0.0 && n.ir_ambient_max >= 0.0, "IR ambient drift must be >= 0");
  require(n.gps_rate_hz >= 1.0 && n.gps_rate_hz <= 10.0, "gps_rate_hz must be in [1, 10]");
  require(n.gps_walk_sigma_m >= 0.0 && n.gps_walk_tau_s > 0.0, "gps_walk_sigma_m >= 0 and gps_walk_tau_s > 0");
  require(n.gps_white_sigma_m >= 0.0, "gps_white_sigma_m must be >= 0");
  require(n.gps_multipath_prob >= 0.0 && n.gps_multipath_prob <= 1.0, "gps_multipath_prob must be in [0, 1]");
  require(n.gps_multipath_jump_m >= 0.0 && n.gps_multipath_duration_s >= 0.0, "GPS multipath sizes must be >= 0");
  require(n.gps_satellites >= 0 && n.gps_satellites <= 99, "gps_satellites must be in 0..99");
  require(n.gps_month >= 1 && n.gps_month <= 12 && n.gps_day >= 1 && n.gps_day <= 31 && n.gps_year >= 1980 &&
              n.gps_year <= 2079,
          "GPS date");

  // One stream per sensor: changing one sensor's draws leaves the others' sequences alone.
  Rng master(seed);
  _rng_enc = master.split();
  _rng_gyro = master.split();
  _rng_mag = master.split();
  _rng_sonar = master.split();
  _rng_ir = master.split();
  _rng_gps = master.split();

  _edge_pitch_rad = 2.0 * kPi / n.encoder_slots;
  // The disc's phase relative to the slot edges at power-up is arbitrary.
  _truth.wheel_angle_left_rad = _rng_enc.uniform(0.0, _edge_pitch_rad);
  _truth.wheel_angle_right_rad = _rng_enc.uniform(0.0, _edge_pitch_rad);
  _truth.gyro_bias_rad_s = n.gyro_bias_rad_s;
  _gyro_period_us = std::max<uint64_t>(1, period_us(n.gyro_rate_hz));
  _mag_period_us = std::max<uint64_t>(1, period_us(n.compass_rate_hz));
  _ir_period_us = std::max<uint64_t>(1, period_us(n.ir_rate_hz));
  _gps_period_us = period_us(n.gps_rate_hz);
  // Start the slow GPS error in its stationary distribution: a receiver switched on some minutes
  // ago is already off by about sigma (the seed's stationary test began 3.6 m off).
  _gps_walk[0] = _rng_gps.normal(0.0, n.gps_walk_sigma_m);
  _gps_walk[1] = _rng_gps.normal(0.0, n.gps_walk_sigma_m);
}

// ---- public helpers ---------------------------------------------------------------------------

uint8_t SensorSuite::nmea_checksum(const std::string& body) {
  uint8_t c = 0;
  for (char ch : body) c = static_cast<uint8_t>(c ^ static_cast<uint8_t>(ch));
  return c;
}

void SensorSuite::enu_to_geodetic(double x_m, double y_m, double origin_lat_deg, double origin_lon_deg,
                                  double* lat_deg, double* lon_deg) {
  const double lat0 = origin_lat_deg * kPi / 180.0;
  *lat_deg = origin_lat_deg + (y_m / kEarthRadiusM) * 180.0 / kPi;
  *lon_deg = origin_lon_deg + (x_m / (kEarthRadiusM * std::cos(lat0))) * 180.0 / kPi;
  if (*lon_deg > 180.0) *lon_deg -= 360.0;
  if (*lon_deg <= -180.0) *lon_deg += 360.0;
}

std::string SensorSuite::nmea_sentences(double lat_deg, double lon_deg, bool valid, double utc_s, double speed_m_s,
                                        double course_deg, const SensorNoise& noise) {
  // UTC: centiseconds, rolling the date over midnight.
  const long long total_cs = std::llround(utc_s * 100.0);
  long long day_offset = total_cs / 8640000LL;
  long long tod_cs = total_cs % 8640000LL;
  if (tod_cs < 0) {
    tod_cs += 8640000LL;
    --day_offset;
  }
  char tbuf[16];
  std::snprintf(tbuf, sizeof tbuf, "%02lld%02lld%02lld.%02lld", tod_cs / 360000LL, (tod_cs / 6000LL) % 60LL,
                (tod_cs / 100LL) % 60LL, tod_cs % 100LL);
  int y = 0, m = 0, d = 0;
  civil_from_days(days_from_civil(noise.gps_year, noise.gps_month, noise.gps_day) + day_offset, &y, &m, &d);
  char dbuf[16];
  std::snprintf(dbuf, sizeof dbuf, "%02d%02d%02d", d, m, y % 100);

  std::string gga, rmc;
  if (valid) {
    const std::string lat = format_angle(lat_deg, 2, 'N', 'S');
    const std::string lon = format_angle(lon_deg, 3, 'E', 'W');
    char tail[96];
    std::snprintf(tail, sizeof tail, ",1,%02d,%.2f,%.1f,M,%.1f,M,,", noise.gps_satellites, noise.gps_hdop,
                  noise.gps_altitude_m, noise.gps_geoid_m);
    gga = std::string("GPGGA,") + tbuf + "," + lat + "," + lon + tail;
    double course = std::fmod(course_deg, 360.0);
    if (course < 0.0) course += 360.0;
    char mid[48];
    std::snprintf(mid, sizeof mid, ",%.3f,%.2f,", std::max(0.0, speed_m_s) / kKnotM_S, course);
    rmc = std::string("GPRMC,") + tbuf + ",A," + lat + "," + lon + mid + dbuf + ",,,A";
  } else {
    // What a u-blox 6 sends without a fix (time from its RTC, no position).
    gga = std::string("GPGGA,") + tbuf + ",,,,,0,00,99.99,,,,,,";
    rmc = std::string("GPRMC,") + tbuf + ",V,,,,,,," + dbuf + ",,,N";
  }
  return finish_sentence(gga) + finish_sentence(rmc);
}

void SensorSuite::ideal_mag_raw(double yaw_rad, double deflection_rad, const SensorNoise& noise, double* x_lsb,
                                double* y_lsb, double* z_lsb) {
  // Horizontal field points to magnetic north: ENU angle pi/2 - D, rotated by the local deflection;
  // in the robot frame it sits at that angle minus the yaw (CCW from forward).
  const double theta = 0.5 * kPi - noise.declination_rad + deflection_rad - yaw_rad;
  const double fwd = noise.field_horizontal_ut * std::cos(theta) + noise.hard_iron_forward_ut;
  const double left = noise.field_horizontal_ut * std::sin(theta) + noise.hard_iron_left_ut;
  const double up = noise.field_up_ut + noise.hard_iron_up_ut;
  double xyz[3] = {0.0, 0.0, 0.0};
  place_axis(noise.mag_forward_axis, fwd * noise.compass_lsb_per_ut, xyz);
  place_axis(noise.mag_left_axis, left * noise.compass_lsb_per_ut, xyz);
  place_axis(noise.mag_up_axis, up * noise.compass_lsb_per_ut, xyz);
  *x_lsb = xyz[0];
  *y_lsb = xyz[1];
  *z_lsb = xyz[2];
}

void SensorSuite::sonar_pose(int id, double x, double y, double yaw, double* sx, double* sy, double* axis) const {
  const rover::sensing::SonarMount& m = _noise.sonar_geometry.mount(static_cast<rover::sensing::SonarId>(id));
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double mx = static_cast<double>(m.x_m), my = static_cast<double>(m.y_m);
  *sx = x + c * mx - s * my;
  *sy = y + s * mx + c * my;
  *axis = yaw + static_cast<double>(m.yaw_rad);
}

double SensorSuite::nearest_echo(double sx, double sy, double axis, bool specular, double* angle,
                                 bool* lost_grazing) const {
  const SensorNoise& n = _noise;
  double best = -1.0, best_angle = axis;
  bool lost = false;
  for (int i = 0; i < n.sonar_rays; ++i) {
    const double off = n.sonar_rays == 1 ? 0.0 : n.sonar_cone_half_angle_rad * (2.0 * i / (n.sonar_rays - 1) - 1.0);
    double r = 0.0, inc = 0.0;
    if (!_world.raycast(sx, sy, axis + off, n.sonar_max_range_m, &r, &inc)) continue;
    if (specular && inc > n.sonar_specular_incidence_rad) {
      lost = true;
      continue;
    }
    if (best < 0.0 || r < best) {
      best = r;
      best_angle = axis + off;
    }
  }
  // A post's surface facing the sonar is always normal to the beam: never specular. Occlusion by
  // nearer obstacles is what the rays see; a post is taken only when nearer than every ray hit.
  for (const Circle& c : _world.circles) {
    const double dx = c.cx - sx, dy = c.cy - sy;
    const double d = std::sqrt(dx * dx + dy * dy);
    const double r = d - c.r;
    if (!(d > c.r) || r > n.sonar_max_range_m) continue;
    const double bearing = std::atan2(dy, dx);
    if (std::fabs(std::remainder(bearing - axis, 2.0 * kPi)) > n.sonar_cone_half_angle_rad) continue;
    if (best < 0.0 || r < best) {
      best = r;
      best_angle = bearing;
    }
  }
  if (angle) *angle = best_angle;
  if (lost_grazing) *lost_grazing = lost && best < 0.0;
  return best;
}

uint32_t SensorSuite::ideal_echo_us(int id, double x_m, double y_m, double yaw_rad, double* range_m) const {
  double sx = 0.0, sy = 0.0, axis = 0.0;
  sonar_pose(id, x_m, y_m, yaw_rad, &sx, &sy, &axis);
  const double best = nearest_echo(sx, sy, axis, false, nullptr, nullptr);
  if (range_m) *range_m = best;
  if (best < 0.0) return 0;
  rover::sensing::SonarParams sp;
  sp.speed_of_sound_m_s = static_cast<float>(_noise.speed_of_sound_m_s);
  return rover::sensing::sonar_echo_us(static_cast<float>(std::max(best, _noise.sonar_min_range_m)), sp);
}

// ---- the tick -----------------------------------------------------------------------------------

void SensorSuite::sample(uint64_t now_us, const PlantState& truth, double omega_l, double omega_r, bool fire_sonar,
                         int sonar_to_fire, rover::app::SensorInputs* out) {
  out->clear();
  if (!_started) {
    _started = true;
    _prev_us = now_us;
    _prev_omega[0] = omega_l;
    _prev_omega[1] = omega_r;
    _next_gyro_us = now_us;
    _last_gyro_us = now_us;
    _last_gyro_yaw = truth.yaw_rad;
    _next_mag_us = now_us;
    _next_ir_us = now_us;
    _last_ir_us = now_us;
    _next_gps_epoch_us = (now_us + _gps_period_us - 1) / _gps_period_us * _gps_period_us;
  }
  if (now_us < _prev_us) throw std::invalid_argument("SensorSuite::sample: time went backwards");
  sample_encoders(_prev_us, now_us, omega_l, omega_r, out);
  sample_gyro(now_us, truth, out);
  sample_compass(now_us, truth, out);
  sample_sonar(now_us, truth, fire_sonar, sonar_to_fire, out);
  sample_ir(now_us, truth, out);
  sample_gps(now_us, truth, out);
  _prev_us = now_us;
  _prev_omega[0] = omega_l;
  _prev_omega[1] = omega_r;
}

// ---- encoders ---------------------------------------------------------------------------------

void SensorSuite::wheel_edges(int side, double t0_us, double t1_us, double a0, double a1) {
  if (a1 == a0) return;
  const double pitch = _edge_pitch_rad;
  const double lo = std::min(a0, a1), hi = std::max(a0, a1);
  // Slot pattern: the beam opens at k * pitch and closes at (k + duty) * pitch.
  const int phases = _noise.encoder_edges_per_slot;
  const double offset[2] = {0.0, _noise.encoder_duty * pitch};
  std::vector<uint64_t> fresh;
  for (int p = 0; p < phases; ++p) {
    // Boundaries b = k pitch + offset crossed by the move: (a0, a1] forward, [a1, a0) backward.
    const double k_first = std::floor((lo - offset[p]) / pitch);
    for (double k = k_first; ; k += 1.0) {
      const double b = k * pitch + offset[p];
      if (b > hi) break;
      const bool crossed = a1 > a0 ? (b > a0 && b <= a1) : (b >= a1 && b < a0);
      if (!crossed) continue;
      double t = t0_us + (b - a0) / (a1 - a0) * (t1_us - t0_us);
      if (_noise.encoder_jitter_us > 0.0) t += _rng_enc.normal(0.0, _noise.encoder_jitter_us);
      t = std::max(t, 0.0);
      const double res = static_cast<double>(_noise.encoder_time_resolution_us);
      const uint64_t t_q = static_cast<uint64_t>(std::floor(t / res)) * _noise.encoder_time_resolution_us;
      fresh.push_back(t_q);
      ++_truth.edges_generated;
      if (_rng_enc.bernoulli(_noise.encoder_bounce_prob)) {
        const double bt = t + _rng_enc.uniform(0.05 * _noise.encoder_bounce_max_us, _noise.encoder_bounce_max_us);
        fresh.push_back(static_cast<uint64_t>(std::floor(bt / res)) * _noise.encoder_time_resolution_us);
        ++_truth.bounce_edges;
      }
    }
  }
  if (fresh.empty()) return;
  std::deque<uint64_t>& q = _edge_queue[side];
  q.insert(q.end(), fresh.begin(), fresh.end());
  std::sort(q.begin(), q.end());
}

void SensorSuite::sample_encoders(uint64_t t0_us, uint64_t t1_us, double omega_l, double omega_r,
                                  rover::app::SensorInputs* out) {
  const double dt_s = sim_s(t1_us - t0_us);
  double* angle[2] = {&_truth.wheel_angle_left_rad, &_truth.wheel_angle_right_rad};
  const double omega[2] = {omega_l, omega_r};
  for (int side = 0; side < 2; ++side) {
    const double a0 = *angle[side];
    // Trapezoid: exact for the linear change of omega across one physics step.
    const double a1 = a0 + 0.5 * (_prev_omega[side] + omega[side]) * dt_s;
    wheel_edges(side, static_cast<double>(t0_us), static_cast<double>(t1_us), a0, a1);
    *angle[side] = a1;
    std::deque<uint64_t>& q = _edge_queue[side];
    while (!q.empty() && q.front() <= t1_us) {
      const uint32_t count = side == 0 ? out->edges_left_count : out->edges_right_count;
      if (count >= rover::app::SensorInputs::kMaxEdges) {
        _truth.edges_deferred += q.size();
        break;
      }
      // An ISR cannot time-stamp an edge before the one it already queued.
      const uint64_t t = std::max(q.front(), _last_edge_us[side]);
      q.pop_front();
      _last_edge_us[side] = t;
      const uint32_t t32 = static_cast<uint32_t>(t & 0xFFFFFFFFull);
      if (side == 0) {
        out->add_edge_left(t32);
      } else {
        out->add_edge_right(t32);
      }
    }
  }
}

// ---- gyro -------------------------------------------------------------------------------------

void SensorSuite::sample_gyro(uint64_t now_us, const PlantState& truth, rover::app::SensorInputs* out) {
  if (now_us < _next_gyro_us) return;
  _next_gyro_us += _gyro_period_us;
  if (_next_gyro_us <= now_us) _next_gyro_us = now_us + _gyro_period_us;  // called slower than the rate
  const double dt_s = sim_s(now_us - _last_gyro_us);
  // The chip's DLPF averages: the mean rate since the last sample keeps the integral exact.
  const double rate = dt_s > 0.0 ? (truth.yaw_rad - _last_gyro_yaw) / dt_s : 0.0;
  _last_gyro_us = now_us;
  _last_gyro_yaw = truth.yaw_rad;
  _truth.gyro_bias_rad_s += _noise.gyro_bias_walk_rad_s_sqrt_s * std::sqrt(dt_s) * _rng_gyro.normal();
  const double measured =
      (1.0 + _noise.gyro_scale_error) * rate + _truth.gyro_bias_rad_s + _noise.gyro_noise_rad_s * _rng_gyro.normal();
  const double lsb = static_cast<double>(rover::sensing::gyro_rad_s_per_lsb(_noise.gyro_range));
  const double raw = std::nearbyint(_noise.gyro_z_sign * measured / lsb);
  int16_t value = static_cast<int16_t>(std::clamp(raw, -32768.0, 32767.0));
  if (_gyro_have_sample && in_any(_faults.gyro_freeze, sim_s(now_us))) value = _gyro_last_raw;
  _gyro_last_raw = value;
  _gyro_have_sample = true;
  out->gyro_z_raw = value;
  out->gyro_fresh = true;
}

// ---- compass ----------------------------------------------------------------------------------

void SensorSuite::sample_compass(uint64_t now_us, const PlantState& truth, rover::app::SensorInputs* out) {
  if (now_us < _next_mag_us) return;
  _next_mag_us += _mag_period_us;
  if (_next_mag_us <= now_us) _next_mag_us = now_us + _mag_period_us;
  SensorNoise n = _noise;
  n.field_horizontal_ut *= _world.magnetic_field_scale(truth.x_m, truth.y_m);
  double xyz[3];
  ideal_mag_raw(truth.yaw_rad, _world.magnetic_deflection_rad(truth.x_m, truth.y_m), n, &xyz[0], &xyz[1], &xyz[2]);
  int16_t raw[3];
  bool overflow = false;
  for (int i = 0; i < 3; ++i) {
    const double v = std::nearbyint(xyz[i] + _noise.compass_noise_ut * _noise.compass_lsb_per_ut * _rng_mag.normal());
    overflow = overflow || v < _noise.mag_adc_min || v > _noise.mag_adc_max;
    raw[i] = static_cast<int16_t>(std::clamp(v, -32768.0, 32767.0));
  }
  // The HMC5883L flags an overflow by writing -4096 to every axis of the sample.
  if (overflow) raw[0] = raw[1] = raw[2] = static_cast<int16_t>(_noise.mag_overflow_raw);
  out->mag_x_raw = raw[0];
  out->mag_y_raw = raw[1];
  out->mag_z_raw = raw[2];
  out->compass_fresh = true;
}

// ---- sonars -----------------------------------------------------------------------------------

bool SensorSuite::sonar_dropped(int id, double t_s) const {
  for (const SonarDropoutWindow& w : _faults.sonar_dropout) {
    if ((w.sonar < 0 || w.sonar == id) && t_s >= w.start_s && t_s < w.end_s) return true;
  }
  return false;
}

void SensorSuite::fire(int id, uint64_t fire_us, const PlantState& truth) {
  const SensorNoise& n = _noise;
  ++_truth.sonar_pings;
  PendingEcho& pending = _pending[id];
  pending.active = true;
  Ping& ping = _pings[id];
  ping.valid = false;
  ping.fire_us = fire_us;
  if (sonar_dropped(id, sim_s(fire_us))) {
    // Dead module or loose echo wire: the capture times out with no pulse.
    pending.echo_us = 0;
    pending.done_us = fire_us + n.sonar_rise_timeout_us;
    return;
  }
  double sx = 0.0, sy = 0.0, axis = 0.0;
  sonar_pose(id, truth.x_m, truth.y_m, truth.yaw_rad, &sx, &sy, &axis);
  // One roughness draw per ping: a smooth surface at grazing incidence reflects the whole beam away.
  const bool specular = _rng_sonar.bernoulli(n.sonar_specular_miss_prob);
  double best_angle = axis;
  bool lost_grazing = false;
  const double best = nearest_echo(sx, sy, axis, specular, &best_angle, &lost_grazing);
  const double c_us = n.speed_of_sound_m_s * 1e-6;
  double echo = -1.0;  // [us], < 0 = nothing returned
  if (best >= 0.0) {
    ping.valid = true;
    ping.path_m = best;
    ping.target_x = sx + best * std::cos(best_angle);
    ping.target_y = sy + best * std::sin(best_angle);
    double r = best + n.sonar_range_noise_m * _rng_sonar.normal();
    r = std::max(r, n.sonar_min_range_m);
    if (r <= n.sonar_max_range_m) echo = 2.0 * r / c_us;
  } else if (lost_grazing) {
    ++_truth.sonar_specular_misses;
  }
  // Cross-talk: another sonar's ping still in the air reaching this receiver, inside its cone,
  // before its own echo.
  if (n.sonar_crosstalk_prob > 0.0) {
    for (int j = 0; j < rover::sensing::kSonarCount; ++j) {
      const Ping& other = _pings[j];
      if (j == id || !other.valid || other.fire_us > fire_us) continue;
      const double dx = other.target_x - sx, dy = other.target_y - sy;
      const double back = std::sqrt(dx * dx + dy * dy);
      const double off_axis = std::fabs(std::remainder(std::atan2(dy, dx) - axis, 2.0 * kPi));
      if (off_axis > n.sonar_cone_half_angle_rad) continue;
      const double arrival = (other.path_m + back) / c_us - static_cast<double>(fire_us - other.fire_us);
      const double own = echo >= 0.0 ? echo : static_cast<double>(n.sonar_no_echo_us);
      if (arrival > 0.0 && arrival < own && _rng_sonar.bernoulli(n.sonar_crosstalk_prob)) {
        echo = arrival;
        ++_truth.sonar_crosstalk;
      }
    }
  }
  uint32_t pulse_us = n.sonar_no_echo_us;  // the module's no-target pulse
  if (echo >= 0.0) {
    // Same rounding as the firmware's inverse (sonar_echo_us), from the synthetic air's speed.
    rover::sensing::SonarParams sp;
    sp.speed_of_sound_m_s = static_cast<float>(n.speed_of_sound_m_s);
    pulse_us = std::max<uint32_t>(1, rover::sensing::sonar_echo_us(static_cast<float>(0.5 * echo * c_us), sp));
  }
  // The HAL stops waiting once the pulse reaches max_pulse_us and reports that length.
  if (n.sonar_max_pulse_us > 0) pulse_us = std::min(pulse_us, n.sonar_max_pulse_us);
  pending.echo_us = pulse_us;
  pending.done_us = fire_us + n.sonar_trigger_delay_us + pulse_us;
}

void SensorSuite::sample_sonar(uint64_t now_us, const PlantState& truth, bool fire_sonar, int id,
                               rover::app::SensorInputs* out) {
  // The board asked at its previous tick; the HAL pulsed the trigger right after it.
  if (fire_sonar && id >= 0 && id < rover::sensing::kSonarCount) fire(id, _prev_us, truth);
  for (int k = 0; k < rover::sensing::kSonarCount; ++k) {
    PendingEcho& p = _pending[k];
    if (!p.active || p.done_us > now_us) continue;
    p.active = false;
    out->echo_us[k] = p.echo_us;
    out->echo_fresh[k] = true;
  }
}

// ---- IR line sensors --------------------------------------------------------------------------

void SensorSuite::sample_ir(uint64_t now_us, const PlantState& truth, rover::app::SensorInputs* out) {
  if (now_us >= _next_ir_us) {
    _next_ir_us += _ir_period_us;
    if (_next_ir_us <= now_us) _next_ir_us = now_us + _ir_period_us;
    const SensorNoise& n = _noise;
    const double dt_s = sim_s(now_us - _last_ir_us);
    _last_ir_us = now_us;
    const double c = std::cos(truth.yaw_rad), s = std::sin(truth.yaw_rad);
    const double lateral[3] = {n.ir_lateral_m, 0.0, -n.ir_lateral_m};  // left, middle, right
    const double half_w = 0.5 * _world.tape_width_m;
    const double rho = n.ir_footprint_radius_m;
    // Every sensor is within ir_lateral_m of the bar's centre: one query there rules out the
    // tape for all three when it is far (the common case off the line).
    bool near_tape = false;
    if (!_world.tapes.empty()) {
      const double d_bar = _world.tape_distance_m(truth.x_m + c * n.ir_forward_m, truth.y_m + s * n.ir_forward_m);
      near_tape = d_bar - std::fabs(n.ir_lateral_m) < half_w + rho;
    }
    for (int k = 0; k < 3; ++k) {
      if (n.ir_ambient_walk_per_sqrt_s > 0.0 && dt_s > 0.0) {
        double& a = _truth.ir_ambient[k];
        a = std::clamp(a + n.ir_ambient_walk_per_sqrt_s * std::sqrt(dt_s) * _rng_ir.normal(), -n.ir_ambient_max,
                       n.ir_ambient_max);
      }
      double black = 0.0;
      if (near_tape) {
        const double px = truth.x_m + c * n.ir_forward_m - s * lateral[k];
        const double py = truth.y_m + s * n.ir_forward_m + c * lateral[k];
        const double d = _world.tape_distance_m(px, py);
        // Black fraction of the spot, the tape taken as straight across the spot.
        black = rho > 0.0 ? disc_fraction_beyond(d - half_w, rho) - disc_fraction_beyond(d + half_w, rho)
                          : (d <= half_w ? 1.0 : 0.0);
      }
      _ir_high[k] = !(black + _truth.ir_ambient[k] > n.ir_threshold);
    }
  }
  out->ir_left_high = _ir_high[0];
  out->ir_middle_high = _ir_high[1];
  out->ir_right_high = _ir_high[2];
}

// ---- GPS --------------------------------------------------------------------------------------

void SensorSuite::sample_gps(uint64_t now_us, const PlantState& truth, rover::app::SensorInputs* out) {
  const SensorNoise& n = _noise;
  while (now_us >= _next_gps_epoch_us) {
    const uint64_t epoch_us = _next_gps_epoch_us;
    _next_gps_epoch_us += _gps_period_us;
    const double t_s = sim_s(epoch_us);
    const double dt_s = sim_s(_gps_period_us);
    ++_truth.gps_epochs;
    // Error model, advanced every epoch (also in outages: the satellites keep moving).
    const double a = std::exp(-dt_s / n.gps_walk_tau_s);
    const double q = n.gps_walk_sigma_m * std::sqrt(1.0 - a * a);
    for (double& w : _gps_walk) w = a * w + q * _rng_gps.normal();
    if (t_s >= _gps_mp_until_s) {
      _gps_mp[0] = _gps_mp[1] = 0.0;
      if (_rng_gps.bernoulli(n.gps_multipath_prob)) {
        const double size = -n.gps_multipath_jump_m * std::log(1.0 - _rng_gps.uniform());
        const double dir = _rng_gps.uniform(0.0, 2.0 * kPi);
        _gps_mp[0] = size * std::cos(dir);
        _gps_mp[1] = size * std::sin(dir);
        _gps_mp_until_s = t_s - n.gps_multipath_duration_s * std::log(1.0 - _rng_gps.uniform());
      }
    }
    double ex = _gps_walk[0] + _gps_mp[0] + n.gps_white_sigma_m * _rng_gps.normal();
    double ey = _gps_walk[1] + _gps_mp[1] + n.gps_white_sigma_m * _rng_gps.normal();
    for (const GpsJumpWindow& j : _faults.gps_jump) {
      if (t_s >= j.start_s && t_s < j.end_s) {
        ex += j.dx_m;
        ey += j.dy_m;
      }
    }
    // Doppler speed and course from the truth displacement since the last epoch.
    double speed = 0.0;
    if (_gps_have_last) {
      const double dx = truth.x_m - _gps_last_x, dy = truth.y_m - _gps_last_y;
      speed = std::sqrt(dx * dx + dy * dy) / dt_s;
      if (speed > 0.05) _gps_course_deg = std::atan2(dx, dy) * 180.0 / kPi;
    }
    speed = std::max(0.0, speed + n.gps_speed_sigma_m_s * _rng_gps.normal());
    _gps_last_x = truth.x_m;
    _gps_last_y = truth.y_m;
    _gps_have_last = true;

    const bool fix = _world.has_gps_origin && !in_any(_faults.gps_outage, t_s);
    _truth.gps_valid = fix;
    _truth.gps_error_x_m = ex;
    _truth.gps_error_y_m = ey;
    if (!fix && !n.gps_outage_sends_invalid) continue;
    double lat = 0.0, lon = 0.0;
    enu_to_geodetic(truth.x_m + ex, truth.y_m + ey, _world.origin_lat_deg, _world.origin_lon_deg, &lat, &lon);
    const std::string text = nmea_sentences(lat, lon, fix, n.gps_utc_start_s + t_s, speed, _gps_course_deg, n);
    const double first_us = static_cast<double>(epoch_us) + n.gps_latency_ms * 1000.0;
    if (!_gps_pending.empty() && static_cast<double>(_gps_pending.back().first) > first_us) {
      // The UART is still busy with the last epoch when this one is ready (baud too low for the
      // rate): the receiver drops it, as its full TX buffer would.
      ++_truth.gps_epochs_dropped;
      continue;
    }
    _gps_log += text;
    const double byte_us = n.gps_baud > 0 ? 10.0 * 1e6 / static_cast<double>(n.gps_baud) : 0.0;  // 8N1
    for (std::size_t i = 0; i < text.size(); ++i) {
      const uint64_t at = static_cast<uint64_t>(std::llround(first_us + byte_us * static_cast<double>(i + 1)));
      _gps_pending.emplace_back(at, static_cast<uint8_t>(text[i]));
    }
  }
  _gps_out.clear();
  while (!_gps_pending.empty() && _gps_pending.front().first <= now_us && _gps_out.size() < 65535) {
    _gps_out.push_back(_gps_pending.front().second);
    _gps_pending.pop_front();
  }
  if (!_gps_out.empty()) {
    out->gps_bytes = _gps_out.data();
    out->gps_size = static_cast<uint16_t>(_gps_out.size());
  }
}

}  // namespace sim
}  // namespace rover
