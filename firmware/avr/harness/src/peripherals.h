// SPDX-License-Identifier: MIT
#pragma once
// Pin-level peripherals: HC-SR04 sonars (trigger -> echo pulse), slotted-disc wheel encoders
// (edges at a wheel speed), IR line sensors (levels), the motor shield's 74HC595 direction latch
// and the PWM of its L293D enables (read from the timer compare registers).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "avr_sim.h"

namespace harness {

/// One HC-SR04: a trigger pulse of >= 10 us starts a measurement; after the 8-cycle 40 kHz burst
/// the echo pin goes high for the round trip time of the range (or ~38 ms without a target).
class Sonar {
 public:
  /// range(t_us) = distance to the target [m], <= 0 for none.
  Sonar(Avr& avr, std::string name, int trig_pin, int echo_pin, std::function<double(double)> range);

  struct Ping {
    double trigger_us;   ///< falling edge of the trigger
    double echo_us;      ///< echo pulse width [us]
    double range_m;      ///< the truth used
  };
  const std::vector<Ping>& pings() const { return _pings; }
  /// Triggers shorter than the datasheet's 10 us (still accepted down to 5 us).
  uint64_t short_triggers() const { return _short; }
  /// Shortest trigger pulse seen [us] (-1 = none).
  double min_trigger_us() const { return _min_width; }
  uint64_t busy_triggers() const { return _busy_triggers; }
  const std::string& name() const { return _name; }
  /// Echo pulse width for a range [us] (speed of sound 343 m/s, the HC-SR04's 38 ms timeout).
  static double echo_width_us(double range_m);

 private:
  Avr& _avr;
  std::string _name;
  int _echo;
  std::function<double(double)> _range;
  double _rise_us{-1.0};
  bool _busy{false};
  uint64_t _short{0};
  double _min_width{-1.0};
  uint64_t _busy_triggers{0};
  std::vector<Ping> _pings;
};

/// Single-channel slotted-disc encoder: one pin, one edge per dist_per_edge_m of tread travel.
class Encoder {
 public:
  /// speed(t_us) = tread speed [m/s] (its sign is invisible to the single channel).
  Encoder(Avr& avr, int pin, double dist_per_edge_m, std::function<double(double)> speed);
  void start();
  uint64_t edges() const { return _edges; }
  /// Edge times [us] (kept for the checks).
  const std::vector<double>& edge_times() const { return _times; }

 private:
  void schedule();
  Avr& _avr;
  int _pin;
  double _dist;
  std::function<double(double)> _speed;
  bool _level{false};
  uint64_t _edges{0};
  std::vector<double> _times;
};

/// Direction of one DC motor from its two L293D inputs (A, B) in the 74HC595 latch.
enum class MotorDir : uint8_t { kRelease = 0, kForward = 1, kBackward = 2, kBrake = 3 };
const char* motor_dir_name(MotorDir d);

/// The Adafruit-v1-style shield's 74HC595: serial data, clock (rising edge shifts), latch
/// (rising edge copies to the outputs), output enable (active low).
class Hc595 {
 public:
  Hc595(Avr& avr, int data_pin, int clock_pin, int latch_pin, int enable_pin);
  uint8_t outputs() const { return _out; }
  bool enabled() const { return _enable_pin < 0 || !_avr.port_bit(_enable_pin); }
  uint64_t latches() const { return _latches; }
  uint64_t clocks() const { return _clocks; }
  /// Motor 1..4 inputs (A, B) from the latched bits (AFMotor.h bit map).
  bool input_a(int m) const;
  bool input_b(int m) const;
  /// Motor 1..4 bridge state from its inputs and its enable duty: enable 0 = release (outputs
  /// off, the motor coasts); enable on with A == B = brake (the L293D shorts the motor); else
  /// forward (A high) / backward (B high).
  MotorDir motor(int m, int enable_pwm) const;
  std::function<void()> on_latch;

 private:
  Avr& _avr;
  int _data, _enable_pin;
  uint8_t _shift{0};
  uint8_t _out{0};
  uint64_t _latches{0};
  uint64_t _clocks{0};
};

/// Duty 0..255 the firmware outputs on a PWM-capable Mega pin: OCRnx when the compare output is
/// connected (COMnx), else the plain PORT level (analogWrite(0/255) is digitalWrite).
int pwm_duty(const Avr& avr, int arduino_pin);
/// True when the pin has a timer compare output (is a PWM pin on the Mega).
bool is_pwm_pin(int arduino_pin);

}  // namespace harness
