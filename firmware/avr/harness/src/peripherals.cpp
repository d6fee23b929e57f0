// SPDX-License-Identifier: MIT
#include "peripherals.h"

#include <cmath>

namespace harness {

// ---- HC-SR04 -----------------------------------------------------------------------------------

// Time from the trigger's falling edge to the echo's rising edge: the 8-cycle 40 kHz burst
// (200 us) plus the module's processing, about 460 us on the common boards [us].
constexpr double kEchoDelayUs = 460.0;
constexpr double kNoEchoUs = 38000.0;

double Sonar::echo_width_us(double range_m) {
  if (range_m <= 0.0) return kNoEchoUs;
  return 2.0 * range_m / 343.0 * 1e6;
}

Sonar::Sonar(Avr& avr, std::string name, int trig, int echo, std::function<double(double)> range)
    : _avr(avr), _name(std::move(name)), _echo(echo), _range(std::move(range)) {
  _avr.on_pin_change(trig, [this](bool high) {
    const double now = _avr.now_us();
    if (high) {
      _rise_us = now;
      return;
    }
    if (_rise_us < 0.0) return;
    const double width = now - _rise_us;
    _rise_us = -1.0;
    // The datasheet asks for 10 us; the module's controller reacts to about half of that, so a
    // 9.x us pulse from delayMicroseconds(10) still fires it (counted, and reported).
    if (width < 10.0) ++_short;
    if (_min_width < 0 || width < _min_width) _min_width = width;
    if (width < 5.0) return;
    if (_busy) {
      ++_busy_triggers;
      return;
    }
    _busy = true;
    const double r = _range(now);
    const double w = echo_width_us(r);
    _pings.push_back(Ping{now, w, r});
    _avr.after_us(kEchoDelayUs, [this, w] {
      _avr.drive(_echo, true);
      _avr.after_us(w, [this] {
        _avr.drive(_echo, false);
        _busy = false;
      });
    });
  });
  _avr.drive(_echo, false);
}

// ---- encoder -----------------------------------------------------------------------------------

Encoder::Encoder(Avr& avr, int pin, double dist, std::function<double(double)> speed)
    : _avr(avr), _pin(pin), _dist(dist), _speed(std::move(speed)) {}

void Encoder::start() {
  _avr.drive(_pin, _level);
  schedule();
}

void Encoder::schedule() {
  const double v = std::fabs(_speed(_avr.now_us()));
  if (v < 1e-4 || _dist <= 0.0) {
    _avr.after_us(5000.0, [this] { schedule(); });  // wheel stopped: look again later
    return;
  }
  _avr.after_us(_dist / v * 1e6, [this] {
    _level = !_level;
    _avr.drive(_pin, _level);
    ++_edges;
    if (_times.size() < 2000000) _times.push_back(_avr.now_us());
    schedule();
  });
}

// ---- 74HC595 -----------------------------------------------------------------------------------

const char* motor_dir_name(MotorDir d) {
  switch (d) {
    case MotorDir::kRelease: return "release";
    case MotorDir::kForward: return "forward";
    case MotorDir::kBackward: return "backward";
    case MotorDir::kBrake: return "brake";
  }
  return "?";
}

Hc595::Hc595(Avr& avr, int data, int clock, int latch, int enable) : _avr(avr), _data(data), _enable_pin(enable) {
  _avr.on_pin_change(clock, [this](bool high) {
    if (!high) return;
    ++_clocks;
    _shift = static_cast<uint8_t>((_shift << 1) | (_avr.port_bit(_data) ? 1 : 0));
  });
  _avr.on_pin_change(latch, [this](bool high) {
    if (!high) return;
    _out = _shift;
    ++_latches;
    if (on_latch) on_latch();
  });
}

// AFMotor.h: MOTOR1_A 2, MOTOR1_B 3, MOTOR2_A 1, MOTOR2_B 4, MOTOR3_A 5, MOTOR3_B 7,
// MOTOR4_A 0, MOTOR4_B 6. A high + B low = FORWARD.
static const int kBitA[5] = {0, 2, 1, 5, 0};
static const int kBitB[5] = {0, 3, 4, 7, 6};

bool Hc595::input_a(int m) const { return m >= 1 && m <= 4 && ((_out >> kBitA[m]) & 1); }
bool Hc595::input_b(int m) const { return m >= 1 && m <= 4 && ((_out >> kBitB[m]) & 1); }

MotorDir Hc595::motor(int m, int enable_pwm) const {
  if (m < 1 || m > 4 || enable_pwm <= 0 || !enabled()) return MotorDir::kRelease;
  const bool a = input_a(m), b = input_b(m);
  if (a == b) return MotorDir::kBrake;
  return a ? MotorDir::kForward : MotorDir::kBackward;
}

// ---- PWM ---------------------------------------------------------------------------------------

namespace {
struct PwmChannel {
  int pin;
  uint16_t tccra;  // data address of TCCRnA
  uint8_t com_shift;
  uint16_t ocr;  // low byte of OCRnx
};
// ATmega2560 / Arduino Mega: the compare outputs behind analogWrite().
const PwmChannel kPwm[] = {
    {2, 0x90, 4, 0x9A},  {3, 0x90, 2, 0x9C},  {4, 0x44, 4, 0x48},   {5, 0x90, 6, 0x98},
    {6, 0xA0, 6, 0xA8},  {7, 0xA0, 4, 0xAA},  {8, 0xA0, 2, 0xAC},   {9, 0xB0, 4, 0xB4},
    {10, 0xB0, 6, 0xB3}, {11, 0x80, 6, 0x88}, {12, 0x80, 4, 0x8A},  {13, 0x44, 6, 0x47},
    {44, 0x120, 2, 0x12C}, {45, 0x120, 4, 0x12A}, {46, 0x120, 6, 0x128},
};
}  // namespace

bool is_pwm_pin(int p) {
  for (const auto& c : kPwm) {
    if (c.pin == p) return true;
  }
  return false;
}

int pwm_duty(const Avr& avr, int p) {
  for (const auto& c : kPwm) {
    if (c.pin != p) continue;
    const int com = (avr.data(c.tccra) >> c.com_shift) & 3;
    if (com == 2) return avr.data(c.ocr);
    if (com == 3) return 255 - avr.data(c.ocr);
    break;
  }
  return avr.port_bit(p) ? 255 : 0;
}

}  // namespace harness
