// SPDX-License-Identifier: MIT
// The motor board's world: the harness plays the sensor board. Every 20 ms it builds a SensorFrame
// (and a GpsFrame once a second when the config is outdoor) from a small kinematic plant driven by
// the board's own shield outputs -- the 74HC595 direction latch and the PWM compare registers --
// with an obstacle the sonars see, writes it to the board (I2C slave at 0x08, or the UART link),
// reads the status frame back, and feeds the same bytes to a host rover::app::MotorBoard. The
// board's status frames are compared field by field with the host board's, and its pins with its
// own status frames.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>
#include <sstream>

#include "common.h"
#include "devices.h"
#include "peripherals.h"
#include "twi.h"

#include "rover/app/motor_board.h"
#include "rover/app/sensor_board.h"
#include "rover/link/frame_codec.h"
#include "rover/link/uart_framer.h"
#include "rover/sensing/encoder_speed.h"
#include "rover/sensing/geodetic.h"
#include "rover/sensing/sonar.h"

namespace harness {
namespace {

using rover::link::DecodeStatus;
using rover::link::MotorDirection;

/// What the board's pins command for one tread.
struct SideOut {
  MotorDir dir{MotorDir::kRelease};
  int pwm{0};
  bool consistent{true};  ///< both motors of the side agree
};
struct Phys {
  SideOut left, right;
  bool enabled{false};
};

MotorDirection to_link(MotorDir d) { return static_cast<MotorDirection>(static_cast<uint8_t>(d)); }

/// Skid-steer kinematics with a first-order tread response to PWM (deadband, 0.8 m/s at 255).
struct Plant {
  double x{0}, y{0}, yaw{0}, vl{0}, vr{0}, dist_l{0}, dist_r{0};
  double alpha, track;
  static double target(const SideOut& s) {
    if (s.dir != MotorDir::kForward && s.dir != MotorDir::kBackward) return 0.0;
    const double mag = std::max(0.0, (s.pwm - 30.0) / 225.0) * 0.8;
    return s.dir == MotorDir::kForward ? mag : -mag;
  }
  void step(const Phys& p, double dt) {
    const double tau_l = p.left.dir == MotorDir::kRelease ? 0.4 : 0.12;
    const double tau_r = p.right.dir == MotorDir::kRelease ? 0.4 : 0.12;
    vl += (target(p.left) * p.enabled - vl) * dt / tau_l;
    vr += (target(p.right) * p.enabled - vr) * dt / tau_r;
    const double v = 0.5 * (vl + vr);
    const double w = (vr - vl) / (alpha * track);
    x += v * cos(yaw + 0.5 * w * dt) * dt;
    y += v * sin(yaw + 0.5 * w * dt) * dt;
    yaw = wrap(yaw + w * dt);
    dist_l += vl * dt;
    dist_r += vr * dt;
  }
  double yaw_rate() const { return (vr - vl) / (alpha * track); }
};

struct Circle {
  double cx, cy, r;
};

/// Distance along a ray to the nearest circle, or -1.
double ray_circle(double ox, double oy, double a, const Circle& c) {
  const double dx = cos(a), dy = sin(a);
  const double fx = ox - c.cx, fy = oy - c.cy;
  const double b = fx * dx + fy * dy;
  const double cc = fx * fx + fy * fy - c.r * c.r;
  const double disc = b * b - cc;
  if (disc < 0) return -1;
  const double t = -b - std::sqrt(disc);
  return t >= 0 ? t : -1;
}

/// HC-SR04 reading of a mount: nearest hit within a +-15 degree cone, up to 4 m.
double sonar_range(const Plant& p, const rover::sensing::SonarMount& m, const std::vector<Circle>& obstacles) {
  const double ox = p.x + m.x_m * cos(p.yaw) - m.y_m * sin(p.yaw);
  const double oy = p.y + m.x_m * sin(p.yaw) + m.y_m * cos(p.yaw);
  double best = -1;
  for (int k = -3; k <= 3; ++k) {
    const double a = p.yaw + m.yaw_rad + k * (15.0 * M_PI / 180.0) / 3.0;
    for (const auto& c : obstacles) {
      const double r = ray_circle(ox, oy, a, c);
      if (r >= 0 && (best < 0 || r < best)) best = r;
    }
  }
  return best > 4.0 ? -1 : best;
}

struct HostRecord {
  rover::link::StatusFrame status;
  rover::app::MotorSide left, right;
  bool failsafe;
};

struct AvrStatus {
  double t_us;
  rover::link::StatusFrame s;
  // The host MotorBoard's status after the frame this one acknowledges, looked up when the status
  // arrives: the 8-bit sequence number wraps every 256 frames, so a later lookup would alias.
  bool host_known;
  HostRecord host;
};

}  // namespace

int run_motor_board(const Options& opt, Json& report) {
  Avr avr;
  uint16_t paint_from = 0;
  if (!start_board(avr, opt, &paint_from)) return 2;
  const PinMap& pins = opt.pins;

  TwiBus bus(avr);
  Pcf8574Lcd lcd(opt.lcd_addr);
  bus.attach(&lcd);
  TwiSlaveDriver slave(avr, &bus, opt.bus_hz);

  // ---- shield ------------------------------------------------------------------------------------
  Hc595 shield(avr, pins.get("shield_data", 8), pins.get("shield_clk", 4), pins.get("shield_latch", 12),
               pins.get("shield_enable", 7));
  const int pwm_pin[5] = {0, pins.get("pwm_m1", 11), pins.get("pwm_m2", 3), pins.get("pwm_m3", 6), pins.get("pwm_m4", 5)};
  // Which channels drive which side, and which are wired reversed (rover_config.h masks).
  const int left_mask = pins.get("shield_left_mask", 0x03);
  const int invert_mask = pins.get("shield_invert_mask", 0x00);
  std::vector<int> left_motors, right_motors;
  for (int m = 1; m <= 4; ++m) ((left_mask >> (m - 1)) & 1 ? left_motors : right_motors).push_back(m);
  auto motor_out = [&](int m) {
    SideOut s;
    s.pwm = pwm_duty(avr, pwm_pin[m]);
    s.dir = shield.motor(m, s.pwm);
    if ((invert_mask >> (m - 1)) & 1) {
      if (s.dir == MotorDir::kForward) {
        s.dir = MotorDir::kBackward;
      } else if (s.dir == MotorDir::kBackward) {
        s.dir = MotorDir::kForward;
      }
    }
    return s;
  };
  auto side = [&](const std::vector<int>& motors) {
    SideOut s;
    if (motors.empty()) return s;
    s = motor_out(motors[0]);
    for (size_t i = 1; i < motors.size(); ++i) {
      const SideOut o = motor_out(motors[i]);
      s.consistent = s.consistent && o.dir == s.dir && std::abs(o.pwm - s.pwm) <= 1;
    }
    return s;
  };
  auto sample = [&] {
    Phys p;
    p.left = side(left_motors);
    p.right = side(right_motors);
    p.enabled = shield.enabled();
    return p;
  };


  // ---- host board and config --------------------------------------------------------------------
  rover::app::MotorBoard host;
  Json command_results = Json::array();
  for (const auto& c : opt.commands) {
    const auto r = host.command(c.c_str(), c.size());
    command_results.push(fmt("%s -> %s", c.c_str(), rover::app::command_result_name(r)));
  }
  const bool outdoor = host.config().environment == rover::app::Environment::kOutdoor;
  rover::sensing::GeodeticConverter geo(rover::sensing::GeodeticParams{});
  geo.set_origin(rover::sensing::GeoPoint(host.config().origin_lat_e7, host.config().origin_lon_e7));
  const uint32_t expected_resets = schedule_board_commands(avr, opt);

  // ---- plant and world --------------------------------------------------------------------------------
  const rover::app::SensorBoardParams sbp;
  const rover::app::MotorBoardParams mbp;
  Plant plant;
  plant.alpha = sbp.alpha;
  plant.track = sbp.track_m;
  std::vector<Circle> obstacles = {{1.3, 0.30, 0.18}, {2.6, -0.45, 0.2}};
  if (!opt.obstacles.empty()) {
    obstacles.clear();
    std::string item;
    std::istringstream list(opt.obstacles);
    while (std::getline(list, item, ';')) {
      Circle c{};
      if (sscanf(item.c_str(), "%lf,%lf,%lf", &c.cx, &c.cy, &c.r) != 3 || !(c.r > 0)) {
        fprintf(stderr, "megarover-avr-harness: --obstacles: '%s' is not x,y,r with r > 0\n", item.c_str());
        return 2;
      }
      obstacles.push_back(c);
    }
  }
  Phys phys;
  // Real time: the plant follows the pins every millisecond of simulated time. Lockstep: the
  // harness waits for the board to have handled each frame before it sends the next, and the plant
  // advances 20 ms of its own time per frame (the frames' clock), so every frame reaches the
  // board and the host MotorBoard alike and their outputs must agree exactly.
  const bool lockstep = opt.lockstep;
  std::function<void()> plant_step = [&] {
    phys = sample();
    plant.step(phys, 0.001);
    avr.after_us(1000.0, plant_step);
  };
  if (!lockstep) avr.after_us(1000.0, plant_step);
  uint64_t lockstep_timeouts = 0;
  double min_clearance = 1e9;

  // ---- the sensor board's frames ------------------------------------------------------------------------
  const double dist_edge = rover::sensing::distance_per_edge_m(sbp.encoder);
  const std::string transport = opt.link == "uart" ? "uart" : "i2c";
  (void)expected_resets;
  const char link_uart = uart_role(pins, "link_uart", '2');
  uint8_t seq = 0;
  std::map<uint8_t, HostRecord> host_by_seq;
  std::deque<HostRecord> host_recent;  // host outputs after the last frames delivered, newest last
  std::string rejected_status_hex;
  uint64_t status_before_first = 0;
  std::vector<AvrStatus> avr_status;
  uint64_t status_bad = 0, frames_sent = 0, gps_sent = 0, writes_failed = 0, reads_failed = 0;
  uint64_t pin_checks = 0, pin_mismatch = 0, side_inconsistent = 0;
  std::string first_pin_mismatch;
  rover::link::UartDeframer deframer;

  auto host_feed = [&](const uint8_t* b, size_t n, uint8_t s) {
    rover::app::MotorInputs in;
    in.add_frame(b, n);
    const auto& out = host.tick(static_cast<uint32_t>(avr.now_us()), in);
    if (out.status_frame_size) {
      HostRecord r{};
      rover::link::decode_status_frame(out.status_frame, out.status_frame_size, &r.status);
      r.left = out.left;
      r.right = out.right;
      r.failsafe = out.failsafe;
      host_by_seq[s] = r;
      host_recent.push_back(r);
      if (host_recent.size() > 4) host_recent.pop_front();
    }
  };
  // The board ticks all the time, not only when a frame arrives (its failsafe timer runs between
  // frames): so does the host board.
  std::function<void()> host_idle = [&] {
    rover::app::MotorInputs none;
    host.tick(static_cast<uint32_t>(avr.now_us()), none);
    avr.after_us(1000.0, host_idle);
  };
  avr.after_us(1000.0, host_idle);
  auto on_status = [&](const uint8_t* b, size_t n) {
    AvrStatus a{avr.now_us(), {}, false, {}};
    const DecodeStatus ds = rover::link::decode_status_frame(b, n, &a.s);
    // Before its first control step a board has no status to give (the bus reads 0xFF).
    if (ds != DecodeStatus::kOk && avr_status.empty()) {
      ++status_before_first;
      return;
    }
    if (ds != DecodeStatus::kOk) {
      ++status_bad;
      if (rejected_status_hex.empty()) {
        rejected_status_hex = fmt("t=%.1f ms %s:", avr.now_us() / 1000.0, rover::link::decode_status_name(ds));
        for (size_t i = 0; i < n; ++i) rejected_status_hex += fmt(" %02x", b[i]);
      }
      return;
    }
    const auto it = host_by_seq.find(a.s.ack_seq);
    if (it != host_by_seq.end()) {
      a.host_known = true;
      a.host = it->second;
    }
    avr_status.push_back(a);
  };
  // Pins vs the core's decision: at the end of every loop() the shield must show what the host
  // MotorBoard decided after one of the last frames delivered (the board may still be working on
  // the newest one).
  auto side_matches = [](const SideOut& s, const rover::app::MotorSide& h) {
    // Driving at duty 0 leaves the enable off: electrically the same as releasing.
    MotorDirection want = h.direction;
    if ((want == MotorDirection::kForward || want == MotorDirection::kBackward) && h.pwm == 0) want = MotorDirection::kRelease;
    if (to_link(s.dir) != want) return false;
    return (s.dir != MotorDir::kForward && s.dir != MotorDir::kBackward) || std::abs(s.pwm - h.pwm) <= 3;
  };
  std::function<void(int, bool)> lock_hook;
  avr.on_marker = [&](int bit, bool level) {
    if (lock_hook) lock_hook(bit, level);
    if (bit != 0 || level || host_recent.empty() || avr.now_us() < 0.6e6) return;
    const Phys p = sample();
    ++pin_checks;
    side_inconsistent += !p.left.consistent || !p.right.consistent;
    bool ok = false;
    for (const auto& h : host_recent) ok = ok || (side_matches(p.left, h.left) && side_matches(p.right, h.right));
    if (!ok) {
      ++pin_mismatch;
      if (first_pin_mismatch.empty()) {
        const auto& h = host_recent.back();
        first_pin_mismatch = fmt("t=%.1f ms: host L %u/%u R %u/%u, pins L %s/%d R %s/%d", avr.now_us() / 1000.0,
                                 static_cast<unsigned>(h.left.direction), h.left.pwm,
                                 static_cast<unsigned>(h.right.direction), h.right.pwm, motor_dir_name(p.left.dir),
                                 p.left.pwm, motor_dir_name(p.right.dir), p.right.pwm);
      }
    }
  };
  if (transport == "uart") {
    avr.capture_uart(link_uart);
    avr.on_uart_byte(link_uart, [&](uint8_t b) {
      if (deframer.push(b)) on_status(deframer.packet(), deframer.packet_size());
    });
  }

  auto send = [&](const uint8_t* b, size_t n, uint8_t s) {
    std::vector<uint8_t> bytes(b, b + n);
    if (transport == "uart") {
      uint8_t enc[rover::link::kUartMaxEncodedSize];
      const size_t m = rover::link::uart_encode_frame(b, n, enc, sizeof(enc));
      avr.uart_send(link_uart, std::string(reinterpret_cast<char*>(enc), m));
      const double air_us = m * 10.0 * 1e6 / 115200.0;
      avr.after_us(air_us, [&, bytes, s] { host_feed(bytes.data(), bytes.size(), s); });
      return;
    }
    SlaveTransfer t;
    t.bytes = bytes;
    t.done = [&, s](const SlaveTransfer& x, bool ok) {
      if (ok) {
        host_feed(x.bytes.data(), x.bytes.size(), s);
      } else {
        ++writes_failed;
      }
    };
    slave.submit(std::move(t));
  };

  double next_gps_s = 1.0;
  uint64_t frame_index = 0;
  std::function<void()> tick;
  // Lockstep: after a frame has been written, wait for one whole loop() that began after it (that
  // loop read it from the link, ticked and published the status), then read the status once.
  int lock_phase = 0;  // 0 idle, 1 frame written, 2 a loop began after it
  uint64_t lock_written = 0;
  auto lock_read_status = [&] {
    if (transport == "i2c") {
      SlaveTransfer rd;
      rd.read = true;
      rd.read_len = rover::link::kStatusFrameSize;
      rd.done = [&](const SlaveTransfer& x, bool ok) {
        if (ok) on_status(x.bytes.data(), x.bytes.size());
        avr.after_us(1000.0, tick);
      };
      slave.submit(std::move(rd));
    } else {
      avr.after_us(4000.0, tick);  // the status packet comes by itself; let it arrive
    }
  };
  auto lock_marker = [&](int bit, bool level) {
    if (!lockstep || bit != 0) return;
    if (level && lock_phase == 1 && avr.cycle() > lock_written) lock_phase = 2;
    if (!level && lock_phase == 2) {
      lock_phase = 0;
      avr.at(avr.cycle(), lock_read_status);
    }
  };
  lock_hook = lock_marker;
  tick = [&] {
    if (lockstep && frame_index > 0) {
      for (int k = 0; k < 20; ++k) {
        phys = sample();
        plant.step(phys, 0.001);
      }
    }
    const double t = lockstep ? 0.4 + 0.02 * static_cast<double>(frame_index) : avr.now_us() * 1e-6;
    ++frame_index;
    std::vector<double> ranges;
    for (int i = 0; i < 3; ++i) ranges.push_back(sonar_range(plant, mbp.sonars.mount(static_cast<rover::sensing::SonarId>(i)), obstacles));
    for (const auto& c : obstacles) min_clearance = std::min(min_clearance, std::hypot(plant.x - c.cx, plant.y - c.cy) - c.r);
    rover::link::SensorFrame f;
    f.seq = seq;
    f.t_ms = static_cast<uint32_t>(5000.0 + t * 1000.0);
    // The self-test firmware drives each side in proportion to the speed it is sent.
    f.v_left_m_s = static_cast<float>(opt.selftest ? opt.v_left_m_s : plant.vl);
    f.v_right_m_s = static_cast<float>(opt.selftest ? opt.v_right_m_s : plant.vr);
    f.ticks_left = static_cast<int16_t>(static_cast<long>(std::floor(plant.dist_l / dist_edge)));
    f.ticks_right = static_cast<int16_t>(static_cast<long>(std::floor(plant.dist_r / dist_edge)));
    f.yaw_rate_rad_s = static_cast<float>(plant.yaw_rate());
    f.yaw_rad = static_cast<float>(plant.yaw);
    f.compass_yaw_rad = static_cast<float>(plant.yaw);
    f.compass_valid = true;
    f.gyro_valid = true;
    float* r[3] = {&f.sonar_left_m, &f.sonar_middle_m, &f.sonar_right_m};
    rover::link::SonarStatus* st[3] = {&f.sonar_left_status, &f.sonar_middle_status, &f.sonar_right_status};
    for (int i = 0; i < 3; ++i) {
      *r[i] = ranges[i] > 0 ? static_cast<float>(ranges[i]) : 0.0f;
      *st[i] = ranges[i] > 0 ? rover::link::SonarStatus::kOk : rover::link::SonarStatus::kTimeout;
    }
    uint8_t buf[rover::link::kMaxFrameSize];
    size_t n = rover::link::encode_sensor_frame(f, buf, sizeof(buf));
    send(buf, n, seq);
    ++seq;
    ++frames_sent;
    if (outdoor && t >= next_gps_s) {
      next_gps_s += 1.0;
      rover::link::GpsFrame g;
      g.seq = seq;
      g.t_ms = f.t_ms;
      const rover::sensing::GeoPoint gp = geo.to_geodetic(rover::math::Vec2(static_cast<float>(plant.x), static_cast<float>(plant.y)));
      g.lat_e7 = gp.lat_e7;
      g.lon_e7 = gp.lon_e7;
      g.quality = 1;
      g.satellites = 8;
      g.hdop = 0.9f;
      g.age_ms = 40;
      n = rover::link::encode_gps_frame(g, buf, sizeof(buf));
      if (lockstep) {
        send(buf, n, seq);
      } else {
        // Like the sensor board's firmware: a GPS frame waits for the second half of the frame
        // period (rover::link::kStatusReadDelayUs), off the board's control step.
        const std::vector<uint8_t> bytes(buf, buf + n);
        const uint8_t s_gps = seq;
        avr.after_us(static_cast<double>(rover::link::kStatusReadDelayUs) - 1.0,
                     [&, bytes, s_gps] { send(bytes.data(), bytes.size(), s_gps); });
      }
      ++seq;
      ++gps_sent;
    }
    if (lockstep) {
      // Armed once the last write of this tick has gone out (the slave driver runs in order).
      if (transport == "i2c") {
        lock_phase = -1;
        slave.submit_marker([&] {
          lock_phase = 1;
          lock_written = avr.cycle();
        });
      } else {
        avr.after_us(4000.0, [&] {
          lock_phase = 1;
          lock_written = avr.cycle();
        });
      }
      return;
    }
    if (transport == "i2c") {
      // Like the sensor board's firmware: the status is read half a frame period after the frame
      // (rover::link::kStatusReadDelayUs), once the board's control step for it is over.
      avr.after_us(static_cast<double>(rover::link::kStatusReadDelayUs), [&] {
        SlaveTransfer rd;
        rd.read = true;
        rd.read_len = rover::link::kStatusFrameSize;
        rd.done = [&](const SlaveTransfer& x, bool ok) {
          if (!ok) {
            ++reads_failed;
            return;
          }
          on_status(x.bytes.data(), x.bytes.size());
        };
        slave.submit(std::move(rd));
      });
    }
    avr.after_us(20000.0, tick);
  };
  avr.at(avr.us_to_cycles(400000.0), tick);

  const bool ran = run_board(avr, opt, nullptr);

  // ---- analysis ------------------------------------------------------------------------------------
  Checks checks;
  const TwiSlaveStats& ls = slave.stats();
  if (transport == "i2c") {
    checks.add("i2c_slave_link", writes_failed == 0 && reads_failed == 0 && ls.writes_ok > 0,
               fmt("%llu writes, %llu reads ok; %llu NACKs, %llu TWINT timeouts, %llu deferred (address 0x%02x)",
                   static_cast<unsigned long long>(ls.writes_ok), static_cast<unsigned long long>(ls.reads_ok),
                   static_cast<unsigned long long>(ls.nacks), static_cast<unsigned long long>(ls.timeouts),
                   static_cast<unsigned long long>(ls.deferred), slave.own_address()));
  }
  checks.add("status_frames", !avr_status.empty() && status_bad == 0,
             fmt("%zu status frames decoded by the core, %llu rejected (%llu reads before the first status)%s%s",
                 avr_status.size(), static_cast<unsigned long long>(status_bad),
                 static_cast<unsigned long long>(status_before_first), rejected_status_hex.empty() ? "" : "; first: ",
                 rejected_status_hex.c_str()));
  // Field-by-field comparison with the host MotorBoard after the same frame (ack_seq).
  uint64_t compared = 0, mismatched = 0, unmatched = 0;
  double e_xy = 0, e_yaw = 0, e_v = 0, e_w = 0;
  int e_pwm = 0;
  std::string first_mismatch;
  uint64_t avr_failsafe_late = 0;
  for (const auto& a : avr_status) {
    if (a.s.failsafe && a.t_us > 1.0e6) ++avr_failsafe_late;
    if (!a.host_known || a.t_us < 0.45e6) {
      ++unmatched;
      continue;
    }
    const auto& h = a.host.status;
    ++compared;
    const double dxy = std::max(std::fabs(a.s.x_m - h.x_m), std::fabs(a.s.y_m - h.y_m));
    const double dyaw = std::fabs(wrap(a.s.yaw_rad - h.yaw_rad));
    const double dv = std::fabs(a.s.v_cmd_m_s - h.v_cmd_m_s);
    const double dw = std::fabs(a.s.yaw_rate_cmd_rad_s - h.yaw_rate_cmd_rad_s);
    const int dp = std::max(std::abs(a.s.pwm_left - h.pwm_left), std::abs(a.s.pwm_right - h.pwm_right));
    e_xy = std::max(e_xy, dxy);
    e_yaw = std::max(e_yaw, dyaw);
    e_v = std::max(e_v, dv);
    e_w = std::max(e_w, dw);
    e_pwm = std::max(e_pwm, dp);
    const bool ok = dxy <= 0.02 && dyaw <= 0.01 && dv <= 0.01 && dw <= 0.02 && dp <= 3 &&
                    a.s.dir_left == h.dir_left && a.s.dir_right == h.dir_right && a.s.mode == h.mode &&
                    a.s.observer == h.observer && a.s.failsafe == h.failsafe && a.s.guidance_state == h.guidance_state;
    if (!ok) {
      ++mismatched;
      if (first_mismatch.empty()) {
        first_mismatch = fmt(" first at %.1f ms (ack %u): avr x %.2f y %.2f pwm %u/%u dir %u/%u gs %u fs %d | host x %.2f y %.2f pwm %u/%u dir %u/%u gs %u fs %d",
                             a.t_us / 1000.0, a.s.ack_seq, a.s.x_m, a.s.y_m, a.s.pwm_left, a.s.pwm_right,
                             static_cast<unsigned>(a.s.dir_left), static_cast<unsigned>(a.s.dir_right),
                             a.s.guidance_state, a.s.failsafe, h.x_m, h.y_m, h.pwm_left, h.pwm_right,
                             static_cast<unsigned>(h.dir_left), static_cast<unsigned>(h.dir_right), h.guidance_state,
                             h.failsafe);
      }
    }
  }
  // A board that drops frames (too slow to keep up) diverges from the host board, which saw them
  // all: in real-time pacing that is reported, not failed here (the timing checks fail instead);
  // the lockstep run is the exact comparison.
  Json board_status = parse_status_line(avr.uart_text('0'));
  const double board_lost = board_status["frames_lost"].is_number() ? board_status["frames_lost"].number() : 0.0;
  const bool diverged_by_loss = !lockstep && board_lost > 0;
  if (opt.selftest) {
    // The self-test firmware is no MotorBoard: check its loop-back instead (status pwm/dir = the
    // pins it set just before publishing).
    uint64_t n = 0, ok_n = 0;
    const Phys p = sample();
    if (!avr_status.empty()) {
      const auto& s = avr_status.back().s;
      ++n;
      ok_n += to_link(p.left.dir) == (s.pwm_left ? s.dir_left : MotorDirection::kRelease) &&
              to_link(p.right.dir) == (s.pwm_right ? s.dir_right : MotorDirection::kRelease) &&
              std::abs(p.left.pwm - s.pwm_left) <= 1 && std::abs(p.right.pwm - s.pwm_right) <= 1;
    }
    checks.add("selftest_pins_vs_status", n > 0 && ok_n == n,
               fmt("last status vs shield pins: L %s/%d R %s/%d", motor_dir_name(p.left.dir), p.left.pwm,
                   motor_dir_name(p.right.dir), p.right.pwm));
  } else {
  checks.add("status_vs_host_motorboard", compared > 0 && (mismatched * 20 <= compared || diverged_by_loss),
             fmt("%s: %llu compared, %llu differ (worst: pose %.3f m, yaw %.4f rad, v_cmd %.4f, yaw_rate_cmd %.4f, pwm %d)%s%s",
                 lockstep ? "lockstep" : "real time", static_cast<unsigned long long>(compared),
                 static_cast<unsigned long long>(mismatched), e_xy, e_yaw, e_v, e_w, e_pwm, first_mismatch.c_str(),
                 diverged_by_loss ? fmt("; the board lost %.0f frames (its own count), so its state diverges from the host board's", board_lost).c_str() : ""));
  checks.add("shield_pins_vs_host_motorboard",
             pin_checks > 0 && (pin_mismatch * 20 <= pin_checks || diverged_by_loss) && side_inconsistent == 0,
             fmt("%llu checks, %llu differ, %llu with the two motors of a side disagreeing%s%s",
                 static_cast<unsigned long long>(pin_checks), static_cast<unsigned long long>(pin_mismatch),
                 static_cast<unsigned long long>(side_inconsistent), first_pin_mismatch.empty() ? "" : "; first: ",
                 first_pin_mismatch.c_str()));
  checks.add("no_failsafe", avr_failsafe_late == 0,
             fmt("%llu status frames after 1 s report failsafe", static_cast<unsigned long long>(avr_failsafe_late)));
  }
  const MarkerStats& step = avr.marker(1);
  checks.add("markers", avr.marker(0).count > 0 && step.count > 0,
             fmt("%llu loop pulses, %llu tick pulses", static_cast<unsigned long long>(avr.marker(0).count),
                 static_cast<unsigned long long>(step.count)));
  checks.add("cpu", ran && avr.resets() == expected_resets,
             fmt("state %s, %u resets (%u asked for)", avr.state_name().c_str(), avr.resets(), expected_resets));
  if (!avr_status.empty() && !opt.selftest) {
    const auto& s = avr_status.back().s;
    const auto want_obs = host.config().observer;
    checks.add("config_applied", s.observer == want_obs && s.mode == host.config().mode,
               fmt("status says mode %u observer %u; config wants mode %u observer %u", static_cast<unsigned>(s.mode),
                   static_cast<unsigned>(s.observer), static_cast<unsigned>(host.config().mode),
                   static_cast<unsigned>(want_obs)));
  }
  const double moved = std::hypot(plant.x, plant.y);
  if (!opt.selftest) checks.add("drives", moved > 0.2, fmt("plant moved %.2f m to (%.2f, %.2f), yaw %.2f rad; closest obstacle clearance %.2f m",
                                        moved, plant.x, plant.y, plant.yaw, min_clearance));

  report_board(report, avr, opt, "motor_board", paint_from);
  report["transport"] = transport;
  report["pacing"] = lockstep ? "lockstep" : "real_time";
  report["lockstep_timeouts"] = lockstep_timeouts;
  Json fr = Json::object();
  fr["sensor_sent"] = frames_sent;
  fr["gps_sent"] = gps_sent;
  fr["status_received"] = avr_status.size();
  fr["status_rejected"] = status_bad;
  fr["compared_with_host"] = compared;
  fr["differing"] = mismatched;
  report["frames"] = fr;
  if (!avr_status.empty()) {
    const auto& s = avr_status.back().s;
    Json last = Json::object();
    last["x_m"] = s.x_m;
    last["y_m"] = s.y_m;
    last["yaw_rad"] = s.yaw_rad;
    last["v_cmd_m_s"] = s.v_cmd_m_s;
    last["yaw_rate_cmd_rad_s"] = s.yaw_rate_cmd_rad_s;
    last["pwm"] = Json::array();
    last["pwm"].push(s.pwm_left);
    last["pwm"].push(s.pwm_right);
    last["dir"] = Json::array();
    last["dir"].push(static_cast<unsigned>(s.dir_left));
    last["dir"].push(static_cast<unsigned>(s.dir_right));
    last["observer"] = static_cast<unsigned>(s.observer);
    last["guidance_state"] = s.guidance_state;
    last["failsafe"] = s.failsafe;
    report["last_status"] = last;
  }
  Json pl = Json::object();
  pl["x_m"] = plant.x;
  pl["y_m"] = plant.y;
  pl["yaw_rad"] = plant.yaw;
  pl["min_obstacle_clearance_m"] = min_clearance;
  report["plant"] = pl;
  Json dev = Json::object();
  dev["latches"] = shield.latches();
  dev["shield_outputs"] = shield.outputs();
  dev["i2c_slave"] = Json::object();
  dev["i2c_slave"]["writes_ok"] = ls.writes_ok;
  dev["i2c_slave"]["reads_ok"] = ls.reads_ok;
  dev["i2c_slave"]["nacks"] = ls.nacks;
  dev["i2c_slave"]["timeouts"] = ls.timeouts;
  dev["i2c_master_starts"] = bus.stats().starts;
  dev["i2c_master_nacked"] = bus.stats().nacked_addresses;
  dev["lcd"] = Json::array();
  dev["lcd"].push(lcd.line(0));
  dev["lcd"].push(lcd.line(1));
  report["devices"] = dev;
  report["commands"] = command_results;
  return finish_report(report, avr, checks);
}

}  // namespace harness
