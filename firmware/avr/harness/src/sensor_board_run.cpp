// SPDX-License-Identifier: MIT
// The sensor board's world: a robot that stands still for still_s (gyro calibration), then drives
// its treads at (v_left, v_right) and turns at the rate that tread difference gives; an MPU6050 and
// a compass that measure that motion, three sonars at fixed ranges, IR sensors cycling through line
// patterns, a GPS sending GGA + RMC at 1 Hz, an SD card, an LCD, and the motor board as the I2C
// slave at 0x08 -- a host build of rover::app::MotorBoard, so the status frames are the core's.
// Every frame the board sends is decoded with the core codec and compared with that truth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "common.h"
#include "devices.h"
#include "peripherals.h"
#include "sd_card.h"
#include "twi.h"

#include "rover/app/motor_board.h"
#include "rover/app/sensor_board.h"
#include "rover/link/frame_codec.h"
#include "rover/link/uart_framer.h"
#include "rover/math/angle.h"
#include "rover/sensing/compass.h"
#include "rover/sensing/encoder_speed.h"

namespace harness {
namespace {

using rover::link::DecodeStatus;
using rover::link::FrameType;

/// The scripted motion and environment, as functions of simulated time [s].
struct World {
  double still_s, v_left, v_right, yaw0{0.6}, rate;
  double declination;
  double range_left{0.80}, range_middle{1.50}, range_right{-1.0};
  double v_l(double t) const { return t < still_s ? 0.0 : v_left; }
  double v_r(double t) const { return t < still_s ? 0.0 : v_right; }
  double yaw_rate(double t) const { return t < still_s ? 0.0 : rate; }
  double yaw(double t) const { return wrap(yaw0 + (t < still_s ? 0.0 : rate * (t - still_s))); }
  /// Earth field in sensor axes (x forward, y left, z up) for a robot at yaw(t) [uT]: 19.7 uT
  /// horizontal towards magnetic north, 44 uT down (Plymouth, WMM).
  FieldSample field(double t) const {
    const double north = M_PI / 2 - declination;  // ENU angle of magnetic north
    const double a = north - yaw(t);
    return FieldSample{19.7 * cos(a), 19.7 * sin(a), -44.0};
  }
  /// IR pattern L<<2|M<<1|R (1 = line seen), changing every second.
  static uint8_t line_code(double t) {
    static const uint8_t kCodes[] = {2, 0, 7, 4, 1, 3};
    return kCodes[static_cast<size_t>(t) % sizeof(kCodes)];
  }
};

struct NmeaFix {
  double t_s;
  int32_t lat_e7, lon_e7;
};

std::string nmea(const std::string& body) {
  uint8_t x = 0;
  for (char c : body) x ^= static_cast<uint8_t>(c);
  return "$" + body + fmt("*%02X\r\n", x);
}

// ddmm.mmmmm with 5 decimals of minutes, as u-blox receivers send; returns the value actually sent.
std::string nmea_coord(double deg, bool lat, int32_t* sent_e7) {
  const double a = std::fabs(deg);
  int d = static_cast<int>(a);
  double m = std::round((a - d) * 60.0 * 1e5) / 1e5;
  if (m >= 60.0) {
    m -= 60.0;
    ++d;
  }
  *sent_e7 = static_cast<int32_t>(std::lround((d + m / 60.0) * 1e7)) * (deg < 0 ? -1 : 1);
  return lat ? fmt("%02d%08.5f,%c", d, m, deg < 0 ? 'S' : 'N') : fmt("%03d%08.5f,%c", d, m, deg < 0 ? 'W' : 'E');
}

/// The motor board on the bus: collects what the sensor board writes, runs it through a host
/// MotorBoard and answers reads with that board's latest status frame.
class MotorPeer : public I2cDevice {
 public:
  explicit MotorPeer(std::function<void(const std::vector<uint8_t>&)> on_frame) : _on_frame(std::move(on_frame)) {}
  bool answers(uint8_t a) const override { return a == rover::link::kI2cAddress; }
  void start(uint8_t, bool read) override {
    _writing = !read;
    if (read) {
      _tx = 0;
      ++reads;
    } else {
      _rx.clear();
    }
  }
  bool write(uint8_t b) override {
    _rx.push_back(b);
    return _rx.size() <= rover::link::kWireBufferSize;  // a Wire slave NACKs past its buffer
  }
  uint8_t read() override { return _tx < status.size() ? status[_tx++] : 0xFF; }
  void stop() override {
    if (_writing && !_rx.empty()) _on_frame(_rx);
    _writing = false;
  }
  std::string name() const override { return "motor_board_peer"; }
  std::vector<uint8_t> status;
  uint64_t reads{0};

 private:
  std::function<void(const std::vector<uint8_t>&)> _on_frame;
  std::vector<uint8_t> _rx;
  bool _writing{false};
  size_t _tx{0};
};

struct RxFrame {
  double rx_us;
  std::string transport;
  size_t size;
  DecodeStatus status;
  FrameType type;
  rover::link::SensorFrame sensor;
  rover::link::GpsFrame gps;
  double clock_offset_ms;      ///< simulated time of the board's millis() = 0 [ms]
  double t_s() const { return (sensor.t_ms + clock_offset_ms) * 1e-3; }
  int8_t dir_left, dir_right;  ///< direction the served status frames implied at this time
  double dir_changed_us;       ///< last time that direction changed
};

int8_t dir_sign(rover::link::MotorDirection d, int8_t previous) {
  if (d == rover::link::MotorDirection::kForward) return 1;
  if (d == rover::link::MotorDirection::kBackward) return -1;
  return previous;
}

const char* status_name(rover::link::SonarStatus s) {
  switch (s) {
    case rover::link::SonarStatus::kOk: return "ok";
    case rover::link::SonarStatus::kNoEcho: return "no_echo";
    case rover::link::SonarStatus::kTooClose: return "too_close";
    case rover::link::SonarStatus::kTooFar: return "too_far";
    case rover::link::SonarStatus::kTimeout: return "timeout";
  }
  return "?";
}

}  // namespace

int run_sensor_board(const Options& opt, Json& report) {
  Avr avr;
  uint16_t paint_from = 0;
  if (!start_board(avr, opt, &paint_from)) return 2;
  avr.fix_spi_timing();
  const PinMap& pins = opt.pins;

  const rover::app::SensorBoardParams sbp;
  const rover::sensing::CompassParams cp;
  World w{opt.still_s, opt.v_left_m_s, opt.v_right_m_s, 0.6,
          (opt.v_right_m_s - opt.v_left_m_s) / (sbp.alpha * sbp.track_m), cp.declination_rad};
  auto t_s = [&avr] { return avr.now_us() * 1e-6; };

  // ---- I2C bus: MPU6050, compass, LCD, motor board peer -----------------------------------------
  TwiBus bus(avr);
  Mpu6050 mpu(avr, [&](double us) { return w.yaw_rate(us * 1e-6); }, opt.seed);
  mpu.present = opt.gyro;
  Hmc5883l hmc(avr, [&](double us) { return w.field(us * 1e-6); }, opt.seed + 1);
  Qmc5883l qmc(avr, [&](double us) { return w.field(us * 1e-6); }, opt.seed + 2);
  hmc.present = opt.compass == "hmc";
  qmc.present = opt.compass == "qmc";
  Pcf8574Lcd lcd(opt.lcd_addr);
  bus.attach(&mpu);
  bus.attach(&hmc);
  bus.attach(&qmc);
  bus.attach(&lcd);

  rover::app::MotorBoard host_motor;
  for (const auto& c : opt.commands) host_motor.command(c.c_str(), c.size());
  std::vector<RxFrame> frames;
  int8_t dir_l = 1, dir_r = 1;
  double dir_changed_us = 0.0;
  uint64_t served_status = 0;
  MotorPeer peer([&](const std::vector<uint8_t>&) {});
  const char link_uart = uart_role(pins, "link_uart", '2');

  auto on_frame = [&](const std::vector<uint8_t>& bytes, const char* transport) {
    RxFrame f{};
    f.rx_us = avr.now_us();
    f.transport = transport;
    f.size = bytes.size();
    f.status = rover::link::check_frame(bytes.data(), bytes.size(), &f.type, nullptr);
    if (f.status == DecodeStatus::kOk && f.type == FrameType::kSensor) {
      f.status = rover::link::decode_sensor_frame(bytes.data(), bytes.size(), &f.sensor);
    } else if (f.status == DecodeStatus::kOk && f.type == FrameType::kGps) {
      f.status = rover::link::decode_gps_frame(bytes.data(), bytes.size(), &f.gps);
    }
    // The board's millis() restarts at each reset: its t_ms maps to simulated time through this.
    f.clock_offset_ms = static_cast<double>(avr.last_reset_cycle()) * 1e3 / opt.freq_hz;
    f.dir_left = dir_l;
    f.dir_right = dir_r;
    f.dir_changed_us = dir_changed_us;
    frames.push_back(f);
    // The motor board's side: the core MotorBoard on the host, fed the same bytes.
    rover::app::MotorInputs in;
    in.add_frame(bytes.data(), bytes.size());
    const rover::app::MotorOutputs& out = host_motor.tick(static_cast<uint32_t>(avr.now_us()), in);
    if (out.status_frame_size) {
      peer.status.assign(out.status_frame, out.status_frame + out.status_frame_size);
      ++served_status;
      rover::link::StatusFrame s;
      if (rover::link::decode_status_frame(out.status_frame, out.status_frame_size, &s) == DecodeStatus::kOk) {
        const int8_t nl = dir_sign(s.dir_left, dir_l), nr = dir_sign(s.dir_right, dir_r);
        if (nl != dir_l || nr != dir_r) dir_changed_us = avr.now_us();
        dir_l = nl;
        dir_r = nr;
      }
    }
    return out;
  };
  peer = MotorPeer([&](const std::vector<uint8_t>& b) { on_frame(b, "i2c"); });
  bus.attach(&peer);

  // UART link variant: COBS packets on the link UART, status frames sent back the same way.
  rover::link::UartDeframer deframer;
  uint64_t uart_status_sent = 0;
  if (opt.link != "i2c") {
    avr.capture_uart(link_uart);
    avr.on_uart_byte(link_uart, [&](uint8_t b) {
      if (!deframer.push(b)) return;
      std::vector<uint8_t> bytes(deframer.packet(), deframer.packet() + deframer.packet_size());
      const rover::app::MotorOutputs& out = on_frame(bytes, "uart");
      if (out.status_frame_size) {
        uint8_t enc[rover::link::kUartMaxEncodedSize];
        const size_t n = rover::link::uart_encode_frame(out.status_frame, out.status_frame_size, enc, sizeof(enc));
        avr.uart_send(link_uart, std::string(reinterpret_cast<char*>(enc), n));
        ++uart_status_sent;
      }
    });
  }

  // ---- pins: encoders, sonars, IR ----------------------------------------------------------------
  const double dist_edge = rover::sensing::distance_per_edge_m(sbp.encoder);
  Encoder enc_l(avr, pins.get("enc_left", 2), dist_edge, [&](double us) { return w.v_l(us * 1e-6); });
  Encoder enc_r(avr, pins.get("enc_right", 3), dist_edge, [&](double us) { return w.v_r(us * 1e-6); });
  enc_l.start();
  enc_r.start();
  std::vector<std::unique_ptr<Sonar>> sonars;
  const char* kSides[3] = {"left", "middle", "right"};
  const double ranges[3] = {w.range_left, w.range_middle, w.range_right};
  const int default_trig[3] = {22, 24, 26}, default_echo[3] = {10, 11, 12};
  for (int i = 0; i < 3; ++i) {
    const int trig = pins.get(std::string("sonar_") + kSides[i] + "_trig", default_trig[i]);
    const int echo = pins.get(std::string("sonar_") + kSides[i] + "_echo", default_echo[i]);
    const double r = ranges[i];
    sonars.emplace_back(new Sonar(avr, kSides[i], trig, echo, [r](double) { return r; }));
  }
  const int ir_pin[3] = {pins.get("ir_left", 30), pins.get("ir_middle", 31), pins.get("ir_right", 32)};
  std::function<void()> ir_update = [&] {
    const uint8_t code = World::line_code(t_s());
    for (int i = 0; i < 3; ++i) avr.drive(ir_pin[i], !((code >> (2 - i)) & 1));  // active low
    avr.after_us(1e6 - std::fmod(avr.now_us(), 1e6), ir_update);
  };
  ir_update();

  // ---- GPS -----------------------------------------------------------------------------------------
  const char gps_uart = uart_role(pins, "gps_uart", '1');
  std::vector<NmeaFix> fixes;
  const double lat0 = 50.3778123, lon0 = -4.1267890;
  std::function<void()> gps_send = [&] {
    const double t = t_s();
    const int sec = static_cast<int>(t);
    const double lat = lat0 + 1e-6 * sec, lon = lon0 - 2e-6 * sec;  // creeping north-west
    NmeaFix fx{t, 0, 0};
    const std::string la = nmea_coord(lat, true, &fx.lat_e7);
    const std::string lo = nmea_coord(lon, false, &fx.lon_e7);
    const std::string hms = fmt("12%02d%02d.00", (sec / 60) % 60, sec % 60);
    std::string s = nmea("GPGGA," + hms + "," + la + "," + lo + ",1,08,0.9,45.0,M,50.0,M,,");
    s += nmea("GPRMC," + hms + ",A," + la + "," + lo + ",0.05,45.0,141223,,,A");
    fixes.push_back(fx);
    avr.uart_send(gps_uart, s);
    avr.after_us(1e6, gps_send);
  };
  avr.at(avr.us_to_cycles(500000.0), gps_send);

  // ---- SD card ---------------------------------------------------------------------------------------
  const int sd_cs = pins.get("sd_cs", 53);
  SdCard sd(avr, sd_cs, opt.sd != "none", opt.sd != "sdsc");
  sd.busy_us = opt.sd_busy_us;
  sd.slow_every = opt.sd_slow_every;
  sd.slow_us = opt.sd_slow_us;
  bool sd_image_ok = true;
  if (opt.sd != "none" && !opt.sd_image.empty()) sd_image_ok = sd.load_image(opt.sd_image);

  // ---- serial commands ---------------------------------------------------------------------------------
  const uint32_t expected_resets = schedule_board_commands(avr, opt);

  // ---- run ---------------------------------------------------------------------------------------------
  uint64_t query_at = 0;
  const bool ran = run_board(avr, opt, &query_at);
  if (opt.sd != "none" && !opt.sd_out.empty()) sd.save_image(opt.sd_out);

  // ---- analysis ----------------------------------------------------------------------------------------
  Checks checks;
  // Frames after the console query are left out: answering it is the harness's doing.
  const double query_us = static_cast<double>(query_at) * 1e6 / opt.freq_hz;
  std::vector<const RxFrame*> sf, gf;
  uint64_t bad = 0;
  for (const auto& f : frames) {
    if (f.rx_us >= query_us) continue;
    if (f.status != DecodeStatus::kOk) {
      ++bad;
    } else if (f.type == FrameType::kSensor) {
      sf.push_back(&f);
    } else if (f.type == FrameType::kGps) {
      gf.push_back(&f);
    }
  }
  // Frame period from the board's own clock (t_ms) and from the arrival times.
  double tms_sum = 0, rx_max = 0;
  uint64_t periods = 0, seq_gaps = 0;
  double rx_sum = 0;
  for (size_t i = 1; i < sf.size(); ++i) {
    const double dt = static_cast<double>(sf[i]->sensor.t_ms - sf[i - 1]->sensor.t_ms);
    const double drx = (sf[i]->rx_us - sf[i - 1]->rx_us) / 1000.0;
    if (sf[i]->rx_us < opt.warmup_s * 1e6) continue;
    if (sf[i]->clock_offset_ms != sf[i - 1]->clock_offset_ms) continue;  // a reset in between
    tms_sum += dt;
    rx_sum += drx;
    rx_max = std::max(rx_max, drx);
    ++periods;
  }
  // Sequence: one counter for sensor and GPS frames.
  std::vector<const RxFrame*> ok_frames;
  for (const auto& f : frames) {
    if (f.status == DecodeStatus::kOk && f.rx_us < query_us) ok_frames.push_back(&f);
  }
  for (size_t i = 1; i < ok_frames.size(); ++i) {
    if (ok_frames[i]->clock_offset_ms != ok_frames[i - 1]->clock_offset_ms) continue;  // rebooted
    const uint8_t a = ok_frames[i - 1]->type == FrameType::kSensor ? ok_frames[i - 1]->sensor.seq : ok_frames[i - 1]->gps.seq;
    const uint8_t b = ok_frames[i]->type == FrameType::kSensor ? ok_frames[i]->sensor.seq : ok_frames[i]->gps.seq;
    if (static_cast<uint8_t>(b - a) != 1) ++seq_gaps;
  }
  const double frame_period_ms = periods ? tms_sum / periods : 0.0;
  checks.add("sensor_frames_received", sf.size() >= static_cast<size_t>((query_us * 1e-6 - 0.5) * 45),
             fmt("%zu sensor frames, %zu GPS frames, %llu rejected by the core decoder", sf.size(), gf.size(),
                 static_cast<unsigned long long>(bad)));
  checks.add("frames_decode", bad == 0, fmt("%llu of %zu frames failed check_frame/decode", static_cast<unsigned long long>(bad), frames.size()));
  checks.add("frame_period", periods > 0 && std::fabs(frame_period_ms - 20.0) <= 0.5 && rx_max <= 30.0,
             fmt("mean %.3f ms on the board clock, %.3f ms by arrival, worst gap %.2f ms", frame_period_ms,
                 periods ? rx_sum / periods : 0.0, rx_max));
  checks.add("sequence", seq_gaps == 0, fmt("%llu gaps in seq", static_cast<unsigned long long>(seq_gaps)));

  // Wheel speeds vs the commanded encoder rate, sign from the served status frames.
  double err_l = 0, err_r = 0, sum_l = 0, sum_r = 0;
  uint64_t n_speed = 0;
  for (const RxFrame* f : sf) {
    const double t = f->t_s();
    if (t < w.still_s + 0.5 || f->rx_us - f->dir_changed_us < 80000.0) continue;
    const double el = f->sensor.v_left_m_s - f->dir_left * w.v_left;
    const double er = f->sensor.v_right_m_s - f->dir_right * w.v_right;
    err_l = std::max(err_l, std::fabs(el));
    err_r = std::max(err_r, std::fabs(er));
    sum_l += f->sensor.v_left_m_s * f->dir_left;
    sum_r += f->sensor.v_right_m_s * f->dir_right;
    ++n_speed;
  }
  const double tol_v = 0.03 * std::max(w.v_left, w.v_right) + 0.002;
  if (!opt.selftest) checks.add("wheel_speed", n_speed > 0 && err_l <= tol_v && err_r <= tol_v,
             fmt("%llu frames: mean |v| %.4f / %.4f m/s for commanded %.3f / %.3f, worst error %.4f / %.4f (tol %.4f)",
                 static_cast<unsigned long long>(n_speed), n_speed ? sum_l / n_speed : 0.0,
                 n_speed ? sum_r / n_speed : 0.0, w.v_left, w.v_right, err_l, err_r, tol_v));
  // Tick counters vs the edges emitted between the first and the last frame.
  if (sf.size() >= 2) {
    auto edges_between = [](const Encoder& e, double a_us, double b_us) {
      const auto& t = e.edge_times();
      return std::lower_bound(t.begin(), t.end(), b_us) - std::lower_bound(t.begin(), t.end(), a_us);
    };
    // From a quarter into the run (after any reset) to the end.
    size_t k = sf.size() / 4;
    while (k + 1 < sf.size() && sf[k]->clock_offset_ms != sf.back()->clock_offset_ms) ++k;
    const RxFrame* a = sf[k];
    const RxFrame* b = sf.back();
    const long tl = std::labs(rover::link::tick_delta(b->sensor.ticks_left, a->sensor.ticks_left));
    const long tr = std::labs(rover::link::tick_delta(b->sensor.ticks_right, a->sensor.ticks_right));
    const long el = edges_between(enc_l, a->t_s() * 1e6, b->t_s() * 1e6);
    const long er = edges_between(enc_r, a->t_s() * 1e6, b->t_s() * 1e6);
    checks.add("encoder_ticks", std::labs(tl - el) <= 2 && std::labs(tr - er) <= 2,
               fmt("ticks in frames %ld / %ld, edges emitted %ld / %ld", tl, tr, el, er));
  }
  // Gyro rate, compass yaw and fused yaw vs the truth.
  double e_rate = 0, e_cyaw = 0, e_yaw = 0;
  uint64_t n_rate = 0, n_valid_gyro = 0, n_valid_compass = 0, n_after = 0;
  // Without a compass the heading has no absolute reference: compare its change since 1 s.
  double yaw_offset = 0.0;
  bool have_offset = opt.compass != "none";
  for (const RxFrame* f : sf) {
    const double t = f->t_s();
    if (t < 1.0) continue;
    ++n_after;
    n_valid_gyro += f->sensor.gyro_valid;
    n_valid_compass += f->sensor.compass_valid;
    if (t < w.still_s + 0.3 && t > w.still_s - 0.1) continue;
    e_rate = std::max(e_rate, std::fabs(f->sensor.yaw_rate_rad_s - w.yaw_rate(t)));
    e_cyaw = std::max(e_cyaw, std::fabs(wrap(f->sensor.compass_yaw_rad - w.yaw(t))));
    if (!have_offset) {
      yaw_offset = wrap(f->sensor.yaw_rad - w.yaw(t));
      have_offset = true;
    }
    e_yaw = std::max(e_yaw, std::fabs(wrap(f->sensor.yaw_rad - w.yaw(t) - yaw_offset)));
    ++n_rate;
  }
  checks.add("gyro_valid", opt.gyro ? n_valid_gyro == n_after : n_valid_gyro == 0,
             fmt("gyro_valid in %llu of %llu frames after 1 s (MPU6050 %s)", static_cast<unsigned long long>(n_valid_gyro),
                 static_cast<unsigned long long>(n_after), opt.gyro ? "present" : "absent"));
  if (!opt.selftest) checks.add("compass_valid", opt.compass != "none" ? n_valid_compass == n_after : n_valid_compass == 0,
             fmt("compass_valid in %llu of %llu frames after 1 s (compass %s)",
                 static_cast<unsigned long long>(n_valid_compass), static_cast<unsigned long long>(n_after),
                 opt.compass.c_str()));
  if (opt.gyro) {
    checks.add("yaw_rate", n_rate > 0 && e_rate <= 0.01,
               fmt("worst |yaw_rate - truth| %.4f rad/s (truth %.4f after %.1f s)", e_rate, w.rate, w.still_s));
  }
  if (opt.compass != "none" && !opt.selftest) {
    checks.add("compass_yaw", n_rate > 0 && e_cyaw <= 3.0 * M_PI / 180.0,
               fmt("worst |compass_yaw - truth| %.2f deg", e_cyaw * 180.0 / M_PI));
  }
  if (!opt.selftest) checks.add("fused_yaw", n_rate > 0 && e_yaw <= 5.0 * M_PI / 180.0,
             fmt("worst |yaw - truth| %.2f deg%s", e_yaw * 180.0 / M_PI,
                 opt.compass == "none" ? " (no compass: change since the first frame after 1 s)" : ""));
  // Sonars.
  Json sonar_j = Json::object();
  for (int i = 0; i < 3; ++i) {
    double emax = 0;
    uint64_t n = 0, n_ok = 0;
    uint64_t by_status[8] = {};
    for (const RxFrame* f : sf) {
      if (f->t_s() < 1.0) continue;
      const float r = i == 0 ? f->sensor.sonar_left_m : i == 1 ? f->sensor.sonar_middle_m : f->sensor.sonar_right_m;
      const auto st = i == 0 ? f->sensor.sonar_left_status : i == 1 ? f->sensor.sonar_middle_status : f->sensor.sonar_right_status;
      ++by_status[static_cast<uint8_t>(st) & 7];
      ++n;
      if (ranges[i] > 0) {
        if (st == rover::link::SonarStatus::kOk) {
          ++n_ok;
          emax = std::max(emax, std::fabs(r - ranges[i]));
        }
      } else if (st == rover::link::SonarStatus::kTimeout || st == rover::link::SonarStatus::kNoEcho ||
                 st == rover::link::SonarStatus::kTooFar) {
        ++n_ok;
      }
    }
    Json s = Json::object();
    s["pings"] = sonars[i]->pings().size();
    s["min_trigger_us"] = sonars[i]->min_trigger_us();
    s["short_triggers"] = sonars[i]->short_triggers();
    s["truth_m"] = ranges[i];
    s["frames_ok"] = n_ok;
    s["worst_error_m"] = emax;
    std::string st_text;
    for (int k = 0; k < 5; ++k) {
      if (by_status[k]) st_text += fmt("%s%s %llu", st_text.empty() ? "" : ", ", status_name(static_cast<rover::link::SonarStatus>(k)),
                                       static_cast<unsigned long long>(by_status[k]));
    }
    s["frames_by_status"] = st_text;
    sonar_j[kSides[i]] = s;
    checks.add(std::string("sonar_") + kSides[i], n > 0 && n_ok == n && emax <= 0.02 && !sonars[i]->pings().empty(),
               ranges[i] > 0 ? fmt("%llu/%llu frames ok (%s), worst error %.4f m at %.2f m, %zu pings",
                                   static_cast<unsigned long long>(n_ok), static_cast<unsigned long long>(n),
                                   st_text.c_str(), emax, ranges[i], sonars[i]->pings().size())
                             : fmt("%llu/%llu frames report no target, %zu pings", static_cast<unsigned long long>(n_ok),
                                   static_cast<unsigned long long>(n), sonars[i]->pings().size()));
  }
  // IR line code, away from the pattern changes.
  uint64_t n_line = 0, n_line_ok = 0;
  for (const RxFrame* f : sf) {
    const double t = f->t_s();
    const double frac = t - std::floor(t);
    if (t < 0.5 || frac < 0.08 || frac > 0.95) continue;
    ++n_line;
    n_line_ok += f->sensor.line_code == World::line_code(t);
  }
  checks.add("line_code", n_line > 0 && n_line_ok == n_line,
             fmt("%llu/%llu frames carry the IR pattern", static_cast<unsigned long long>(n_line_ok),
                 static_cast<unsigned long long>(n_line)));
  // GPS frames vs the fixes sent.
  uint64_t gps_match = 0;
  int64_t worst_e7 = 0;
  for (const RxFrame* g : gf) {
    // The frame carries the most recent fix sent before it.
    const NmeaFix* best = nullptr;
    for (const auto& fx : fixes) {
      if (fx.t_s * 1e6 <= g->rx_us) best = &fx;
    }
    if (!best) continue;
    const int64_t d = std::max(std::llabs(static_cast<long long>(g->gps.lat_e7) - best->lat_e7),
                               std::llabs(static_cast<long long>(g->gps.lon_e7) - best->lon_e7));
    worst_e7 = std::max<int64_t>(worst_e7, d);
    gps_match += d <= 2 && g->gps.quality == 1 && g->gps.satellites == 8;
  }
  if (!opt.selftest) checks.add("gps_frames", gf.size() + 1 >= fixes.size() && !gf.empty() && gps_match == gf.size(),
             fmt("%zu GPS frames for %zu fixes sent, %llu match (worst %lld e-7 deg), %llu bytes dropped at the UART",
                 gf.size(), fixes.size(), static_cast<unsigned long long>(gps_match), static_cast<long long>(worst_e7),
                 static_cast<unsigned long long>(avr.uart_dropped(gps_uart))));
  checks.add("status_read_back", peer.reads > 0 || uart_status_sent > 0,
             fmt("%llu status reads over I2C, %llu status packets over UART, %llu status frames from the host MotorBoard",
                 static_cast<unsigned long long>(peer.reads), static_cast<unsigned long long>(uart_status_sent),
                 static_cast<unsigned long long>(served_status)));
  MarkerStats& loop = avr.marker(0);
  checks.add("markers", loop.count > 0 && avr.marker(1).count > 0,
             fmt("%llu loop pulses, %llu tick pulses on GPIOR0", static_cast<unsigned long long>(loop.count),
                 static_cast<unsigned long long>(avr.marker(1).count)));
  checks.add("cpu", ran && avr.resets() == expected_resets,
             fmt("state %s, %u resets (%u asked for)", avr.state_name().c_str(), avr.resets(), expected_resets));
  if (opt.sd != "none") {
    checks.add("sd_card", sd.stats().initialized && sd.stats().blocks_written > 0 && sd_image_ok,
               fmt("initialised %s, %llu blocks written, %llu read%s", sd.stats().initialized ? "yes" : "no",
                   static_cast<unsigned long long>(sd.stats().blocks_written),
                   static_cast<unsigned long long>(sd.stats().blocks_read), sd_image_ok ? "" : ", IMAGE NOT LOADED"));
  }

  // ---- report ------------------------------------------------------------------------------------------
  report_board(report, avr, opt, "sensor_board", paint_from);
  report["frame_period_ms"] = frame_period_ms;
  report["frame_gap_max_ms"] = rx_max;
  Json fr = Json::object();
  fr["sensor"] = sf.size();
  fr["gps"] = gf.size();
  fr["rejected"] = bad;
  fr["seq_gaps"] = seq_gaps;
  fr["status_frames_served"] = served_status;
  report["frames"] = fr;
  if (!sf.empty()) {
    const auto& s = sf.back()->sensor;
    Json last = Json::object();
    last["t_ms"] = s.t_ms;
    last["v_left_m_s"] = s.v_left_m_s;
    last["v_right_m_s"] = s.v_right_m_s;
    last["ticks_left"] = s.ticks_left;
    last["ticks_right"] = s.ticks_right;
    last["yaw_rate_rad_s"] = s.yaw_rate_rad_s;
    last["yaw_rad"] = s.yaw_rad;
    last["compass_yaw_rad"] = s.compass_yaw_rad;
    last["sonar_m"] = Json::array();
    last["sonar_m"].push(s.sonar_left_m);
    last["sonar_m"].push(s.sonar_middle_m);
    last["sonar_m"].push(s.sonar_right_m);
    last["sonar_status"] = Json::array();
    last["sonar_status"].push(status_name(s.sonar_left_status));
    last["sonar_status"].push(status_name(s.sonar_middle_status));
    last["sonar_status"].push(status_name(s.sonar_right_status));
    last["line_code"] = s.line_code;
    report["last_sensor_frame"] = last;
  }
  Json truth = Json::object();
  truth["v_left_m_s"] = w.v_left;
  truth["v_right_m_s"] = w.v_right;
  truth["yaw_rate_rad_s"] = w.rate;
  truth["still_s"] = w.still_s;
  truth["distance_per_edge_m"] = dist_edge;
  report["truth"] = truth;
  report["sonars"] = sonar_j;
  Json dev = Json::object();
  dev["mpu6050_gyro_reads"] = mpu.gyro_reads;
  dev["mpu6050_woken"] = mpu.woke;
  dev["mpu6050_gyro_config"] = mpu.gyro_config();
  dev["hmc5883l_samples"] = hmc.samples_read;
  dev["qmc5883l_samples"] = qmc.samples_read;
  dev["encoder_edges"] = Json::array();
  dev["encoder_edges"].push(enc_l.edges());
  dev["encoder_edges"].push(enc_r.edges());
  dev["i2c_starts"] = bus.stats().starts;
  dev["i2c_nacked_addresses"] = bus.stats().nacked_addresses;
  dev["gps_fixes_sent"] = fixes.size();
  dev["lcd"] = Json::array();
  dev["lcd"].push(lcd.line(0));
  dev["lcd"].push(lcd.line(1));
  Json sdj = Json::object();
  sdj["mode"] = opt.sd;
  sdj["initialized"] = sd.stats().initialized;
  sdj["init_ms"] = sd.stats().init_cycle * 1e3 / opt.freq_hz;
  sdj["blocks_written"] = sd.stats().blocks_written;
  sdj["blocks_read"] = sd.stats().blocks_read;
  sdj["commands"] = sd.stats().commands;
  sdj["crc_errors"] = sd.stats().crc_errors;
  sdj["spi_bytes"] = sd.stats().bytes;
  sdj["spi_bytes_retimed"] = avr.spi_bytes_retimed();
  {
    // SPI clock the firmware left configured: F_CPU / divider (SPR1:0 of SPCR, SPI2X of SPSR).
    const uint8_t spcr = avr.data(0x4C), spsr = avr.data(0x4D);
    static const int kDiv[4] = {4, 16, 64, 128};
    const int div = kDiv[spcr & 3] / ((spsr & 1) ? 2 : 1);
    sdj["spi_clock_hz"] = static_cast<double>(opt.freq_hz) / div;
  }
  sdj["illegal_commands"] = sd.stats().illegal;
  sdj["busy_us"] = opt.sd_busy_us;
  dev["sd"] = sdj;
  report["devices"] = dev;
  return finish_report(report, avr, checks);
}

}  // namespace harness
