// SPDX-License-Identifier: MIT
// Cycle counts of the control step's building blocks on the ATmega2560, for bench/bench_avr.py.
// Bare metal (no Arduino core): Timer1 counts CPU cycles (prescaler 1, overflows extend it), each
// kernel runs kRepeat times on inputs read through volatile, the results go out on USART0 as
// "name cycles_per_call" lines, then the CPU sleeps with interrupts off, which ends simavr's run.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <math.h>
#include <stdint.h>

#include "rover/app/motor_board.h"
#include "rover/control/cascade.h"
#include "rover/estimation/ekf.h"
#include "rover/guidance/potential_field.h"
#include "rover/link/frame_codec.h"
#include "rover/util/crc16.h"

namespace {

volatile uint16_t g_overflows = 0;
volatile float g_sink = 0.0f;
volatile float g_in[4] = {0.7f, -1.3f, 0.25f, 2.9f};
constexpr uint8_t kRepeat = 16;

void uart_put(char c) {
  while ((UCSR0A & _BV(UDRE0)) == 0) {
  }
  UDR0 = static_cast<uint8_t>(c);
}
void uart_str(const char* s) {
  while (*s != '\0') uart_put(*s++);
}
void uart_u32(uint32_t v) {
  char buf[11];
  uint8_t n = 0;
  do {
    buf[n++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0u);
  while (n > 0) uart_put(buf[--n]);
}

uint32_t cycles() {
  const uint8_t sreg = SREG;
  cli();
  uint16_t ov = g_overflows;
  const uint16_t t = TCNT1;
  if ((TIFR1 & _BV(TOV1)) != 0 && t < 0x8000u) ++ov;  // overflowed between the two reads
  SREG = sreg;
  return (static_cast<uint32_t>(ov) << 16) | t;
}

template <typename F>
void report(const char* name, F f) {
  const uint32_t t0 = cycles();
  for (uint8_t i = 0; i < kRepeat; ++i) f(i);
  const uint32_t t1 = cycles();
  uart_str(name);
  uart_put(' ');
  uart_u32((t1 - t0) / kRepeat);
  uart_put('\n');
}

void report_value(const char* name, uint32_t value) {
  uart_str(name);
  uart_put(' ');
  uart_u32(value);
  uart_put('\n');
}

// The motor board's whole tick for a sensor frame (EKF, potential field, cascade, status) on a
// robot driving at a wall ahead and to the left, 20 ms apart, with ten idle ticks between frames
// for its deferred work (as the loop gives it); reported: worst and mean frame tick, worst idle
// tick. Deterministic: the same frames every run, so two builds compare cycle for cycle.
rover::app::MotorBoard g_board;
rover::app::MotorInputs g_inputs;

void control_steps() {
  rover::app::BoardConfig cfg;
  cfg.observer = rover::link::ObserverKind::kEkf;
  g_board.configure(cfg);
  uint32_t worst = 0, total = 0, worst_idle = 0, steps = 0;
  uint8_t buf[rover::link::kMaxFrameSize];
  for (uint16_t k = 0; k < 150; ++k) {
    rover::link::SensorFrame f;
    f.seq = static_cast<uint8_t>(k);
    f.t_ms = 20u * k;
    f.v_left_m_s = f.v_right_m_s = 0.25f;
    f.ticks_left = f.ticks_right = static_cast<int16_t>(k * 3);
    f.yaw_rad = 0.002f * static_cast<float>(k);
    f.compass_yaw_rad = f.yaw_rad;
    f.compass_valid = f.gyro_valid = true;
    f.sonar_left_m = 0.45f - 0.001f * static_cast<float>(k);
    f.sonar_middle_m = 0.9f - 0.003f * static_cast<float>(k);
    f.sonar_right_m = 1.4f;
    f.sonar_left_status = f.sonar_middle_status = f.sonar_right_status = rover::link::SonarStatus::kOk;
    const size_t n = rover::link::encode_sensor_frame(f, buf, sizeof buf);
    g_inputs.clear();
    g_inputs.add_frame(buf, n);
    const uint32_t now_us = 20000u * k;
    const uint32_t t0 = cycles();
    g_board.tick(now_us, g_inputs);
    const uint32_t dt = cycles() - t0;
    if (k >= 25) {  // the start-up frames (failsafe, first steps) are not steps of a run
      worst = dt > worst ? dt : worst;
      total += dt;
      ++steps;
    }
    g_inputs.clear();
    for (uint8_t i = 1; i <= 10; ++i) {
      const uint32_t t1 = cycles();
      g_board.tick(now_us + 1000u * i, g_inputs);
      const uint32_t di = cycles() - t1;
      worst_idle = di > worst_idle ? di : worst_idle;
    }
  }
  report_value("control_step_worst", worst);
  report_value("control_step_mean", total / steps);
  report_value("idle_tick_worst", worst_idle);
}

}  // namespace

ISR(TIMER1_OVF_vect) { g_overflows = static_cast<uint16_t>(g_overflows + 1u); }

int main() {
  UBRR0 = 0;  // the simulator ignores the baud rate
  UCSR0B = _BV(TXEN0);
  TCCR1A = 0;
  TCCR1B = _BV(CS10);  // clk / 1
  TIMSK1 = _BV(TOIE1);
  sei();

  report("empty", [](uint8_t) { g_sink = g_in[0]; });
  report("mul", [](uint8_t) { g_sink = g_in[0] * g_in[1]; });
  report("add", [](uint8_t) { g_sink = g_in[0] + g_in[1]; });
  report("div", [](uint8_t) { g_sink = g_in[0] / g_in[1]; });
  report("compare", [](uint8_t) { g_sink = g_in[0] < g_in[1] ? 1.0f : 0.0f; });
  report("sqrtf", [](uint8_t) { g_sink = sqrtf(g_in[3]); });
  report("mul+lroundf", [](uint8_t) { g_sink = static_cast<float>(lroundf(g_in[3] * 100.0f)); });
  report("sinf+cosf", [](uint8_t) { g_sink = sinf(g_in[1]) + cosf(g_in[1]); });
  report("atan2f", [](uint8_t) { g_sink = atan2f(g_in[1], g_in[0]); });
  report("crc16_31B", [](uint8_t i) {
    uint8_t buf[31];
    for (uint8_t k = 0; k < 31; ++k) buf[k] = static_cast<uint8_t>(k + i);
    g_sink = static_cast<float>(rover::util::crc16(buf, sizeof buf));
  });
  control_steps();
  cli();
  sleep_enable();
  sleep_cpu();
  return 0;
}
