// SPDX-License-Identifier: MIT
// Harness self-test firmware, motor-board side: I2C slave at 0x08 (Wire onReceive/onRequest),
// a 74HC595 direction latch and four PWM outputs like the L293D shield, GPIOR0 markers.
#include <Arduino.h>
#include <Wire.h>

#include "rover/link/frame_codec.h"
#include "testfw_pins.h"

using namespace rover::link;

extern uint8_t __heap_start;

static uint8_t g_rx[32];
static volatile uint8_t g_rx_len = 0;
static volatile bool g_rx_new = false;
static uint8_t g_status[kStatusFrameSize];
static volatile uint8_t g_status_len = 0;
static uint32_t g_frames_ok = 0, g_frames_bad = 0, g_requests = 0;
static uint8_t g_seq = 0;
static uint8_t g_latch = 0;

static void on_receive(int n) {
  uint8_t i = 0;
  while (Wire.available() && i < sizeof(g_rx)) g_rx[i++] = static_cast<uint8_t>(Wire.read());
  while (Wire.available()) Wire.read();
  g_rx_len = i;
  g_rx_new = true;
  (void)n;
}
static void on_request() {
  ++g_requests;
  Wire.write(g_status, g_status_len ? g_status_len : 1);
}

static void latch_tx(uint8_t v) {
  digitalWrite(kPinShieldLatch, LOW);
  for (uint8_t i = 0; i < 8; ++i) {
    digitalWrite(kPinShieldClk, LOW);
    digitalWrite(kPinShieldData, (v & _BV(7 - i)) ? HIGH : LOW);
    digitalWrite(kPinShieldClk, HIGH);
  }
  digitalWrite(kPinShieldLatch, HIGH);
}

// AFMotor.h bit map: motor m -> (A, B) bits of the latch.
static const uint8_t kA[5] = {0, 2, 1, 5, 0};
static const uint8_t kB[5] = {0, 3, 4, 7, 6};
static void set_dir(uint8_t m, MotorDirection d) {
  g_latch &= static_cast<uint8_t>(~(_BV(kA[m]) | _BV(kB[m])));
  if (d == MotorDirection::kForward) g_latch |= _BV(kA[m]);
  if (d == MotorDirection::kBackward) g_latch |= _BV(kB[m]);
  if (d == MotorDirection::kBrake) g_latch |= static_cast<uint8_t>(_BV(kA[m]) | _BV(kB[m]));
}

void setup() {
  for (uint8_t* p = &__heap_start; p < reinterpret_cast<uint8_t*>(SP) - 32; ++p) *p = 0xAA;
  Serial.begin(115200);
  Serial.println(F("testfw motor boot"));
  pinMode(kPinShieldLatch, OUTPUT);
  pinMode(kPinShieldClk, OUTPUT);
  pinMode(kPinShieldData, OUTPUT);
  pinMode(kPinShieldEnable, OUTPUT);
  latch_tx(0);
  digitalWrite(kPinShieldEnable, LOW);
  Wire.begin(kI2cAddress);
  Wire.onReceive(on_receive);
  Wire.onRequest(on_request);
}

void loop() {
  GPIOR0 |= 1;
  if (g_rx_new) {
    GPIOR0 |= 2;
    uint8_t buf[32];
    noInterrupts();
    const uint8_t n = g_rx_len;
    memcpy(buf, g_rx, n);
    g_rx_new = false;
    interrupts();
    SensorFrame f;
    if (decode_sensor_frame(buf, n, &f) == DecodeStatus::kOk) {
      ++g_frames_ok;
      // Drive each side in proportion to the speed it reports (a loop-back the harness can check).
      const float vl = f.v_left_m_s, vr = f.v_right_m_s;
      const uint8_t pl = static_cast<uint8_t>(vl > 0.6f ? 255 : vl * 425.0f);
      const uint8_t pr = static_cast<uint8_t>(vr > 0.6f ? 255 : vr * 425.0f);
      const MotorDirection dl = pl ? MotorDirection::kForward : MotorDirection::kRelease;
      const MotorDirection dr = pr ? MotorDirection::kForward : MotorDirection::kRelease;
      set_dir(kLeftMotorA, dl);
      set_dir(kLeftMotorB, dl);
      set_dir(kRightMotorA, dr);
      set_dir(kRightMotorB, dr);
      latch_tx(g_latch);
      analogWrite(kPinPwmM1, pl);
      analogWrite(kPinPwmM2, pl);
      analogWrite(kPinPwmM3, pr);
      analogWrite(kPinPwmM4, pr);
      StatusFrame s;
      s.seq = g_seq++;
      s.ack_seq = f.seq;
      s.t_ms = millis();
      s.pwm_left = pl;
      s.pwm_right = pr;
      s.dir_left = dl;
      s.dir_right = dr;
      uint8_t st[kStatusFrameSize];
      const size_t m = encode_status_frame(s, st, sizeof(st));
      noInterrupts();
      memcpy(g_status, st, m);
      g_status_len = static_cast<uint8_t>(m);
      interrupts();
    } else {
      ++g_frames_bad;
    }
    GPIOR0 &= static_cast<uint8_t>(~2);
  }
  static uint32_t next_print = 1000;
  if (static_cast<int32_t>(millis() - next_print) >= 0) {
    next_print += 1000;
    Serial.print(F("T="));
    Serial.print(millis());
    Serial.print(F(" frames="));
    Serial.print(g_frames_ok);
    Serial.print('/');
    Serial.print(g_frames_bad);
    Serial.print(F(" requests="));
    Serial.println(g_requests);
  }
  GPIOR0 &= static_cast<uint8_t>(~1);
}
