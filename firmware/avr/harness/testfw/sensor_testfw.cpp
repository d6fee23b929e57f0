// SPDX-License-Identifier: MIT
// Harness self-test firmware, sensor-board side: exercises every peripheral the harness emulates
// with the plainest Arduino code, and reports what it saw on Serial so the harness can compare.
#include <Arduino.h>
#include <SPI.h>
#include <Wire.h>

#include "rover/link/frame_codec.h"
#include "testfw_pins.h"

using namespace rover::link;

extern uint8_t __heap_start;

static volatile uint16_t g_edges_l = 0, g_edges_r = 0;
static volatile uint32_t g_echo_rise[3];
static volatile uint32_t g_echo_us[3];
static volatile uint8_t g_echo_fresh = 0;
static uint8_t g_last_pinb = 0;

static void isr_left() { ++g_edges_l; }
static void isr_right() { ++g_edges_r; }

ISR(PCINT0_vect) {
  const uint8_t now = PINB;
  const uint8_t changed = now ^ g_last_pinb;
  g_last_pinb = now;
  const uint32_t t = micros();
  for (uint8_t i = 0; i < 3; ++i) {
    const uint8_t m = static_cast<uint8_t>(1u << (4 + i));
    if (!(changed & m)) continue;
    if (now & m) {
      g_echo_rise[i] = t;
    } else {
      g_echo_us[i] = t - g_echo_rise[i];
      g_echo_fresh |= static_cast<uint8_t>(1u << i);
    }
  }
}

static uint8_t reg_read(uint8_t addr, uint8_t reg, uint8_t* buf, uint8_t n) {
  Wire.beginTransmission(addr);
  Wire.write(reg);
  if (Wire.endTransmission(false) != 0) return 0;
  const uint8_t got = Wire.requestFrom(addr, n);
  for (uint8_t i = 0; i < got; ++i) buf[i] = static_cast<uint8_t>(Wire.read());
  return got;
}
static uint8_t reg_write(uint8_t addr, uint8_t reg, uint8_t v) {
  Wire.beginTransmission(addr);
  Wire.write(reg);
  Wire.write(v);
  return Wire.endTransmission();
}

static uint8_t sd_cmd(uint8_t cmd, uint32_t arg, uint8_t crc) {
  SPI.transfer(0x40 | cmd);
  SPI.transfer(static_cast<uint8_t>(arg >> 24));
  SPI.transfer(static_cast<uint8_t>(arg >> 16));
  SPI.transfer(static_cast<uint8_t>(arg >> 8));
  SPI.transfer(static_cast<uint8_t>(arg));
  SPI.transfer(crc);
  uint8_t r = 0xFF;
  for (uint8_t i = 0; i < 10 && (r & 0x80); ++i) r = SPI.transfer(0xFF);
  return r;
}

static uint8_t g_who = 0;
static char g_compass = '-';
static uint8_t g_sd_r1 = 0xFF;
static uint32_t g_gps_bytes = 0, g_gps_dollars = 0;
static uint32_t g_frames = 0, g_status_ok = 0, g_status_bad = 0;
static int16_t g_gyro = 0, g_mag_x = 0;
static uint8_t g_seq = 0;
static uint32_t g_next_frame = 0, g_next_sonar = 0, g_next_print = 0;
static uint8_t g_sonar = 0;
static uint16_t g_prev_l = 0, g_prev_r = 0;
static int16_t g_ticks_l = 0, g_ticks_r = 0;

void setup() {
  // Paint the stack region so the harness can read the high-water mark.
  for (uint8_t* p = &__heap_start; p < reinterpret_cast<uint8_t*>(SP) - 32; ++p) *p = 0xAA;
  Serial.begin(115200);
  Serial2.begin(9600);
  Serial.println(F("testfw sensor boot"));
  pinMode(kPinSonarLeftTrig, OUTPUT);
  pinMode(kPinSonarMiddleTrig, OUTPUT);
  pinMode(kPinSonarRightTrig, OUTPUT);
  pinMode(kPinIrLeft, INPUT_PULLUP);
  pinMode(kPinIrMiddle, INPUT_PULLUP);
  pinMode(kPinIrRight, INPUT_PULLUP);
  attachInterrupt(digitalPinToInterrupt(kPinEncoderLeft), isr_left, CHANGE);
  attachInterrupt(digitalPinToInterrupt(kPinEncoderRight), isr_right, CHANGE);
  g_last_pinb = PINB;
  PCMSK0 |= _BV(PCINT4) | _BV(PCINT5) | _BV(PCINT6);
  PCICR |= _BV(PCIE0);

  Wire.begin();
  Wire.setClock(100000);
  Wire.setWireTimeout(25000, true);
  reg_write(0x68, 0x6B, 0x00);  // wake
  reg_write(0x68, 0x1B, 0x00);  // +-250 dps
  reg_read(0x68, 0x75, &g_who, 1);
  uint8_t id[3] = {0, 0, 0};
  if (reg_read(0x1E, 10, id, 3) == 3 && id[0] == 'H' && id[1] == '4' && id[2] == '3') {
    g_compass = 'H';
    reg_write(0x1E, 0x00, 0x18);  // 75 Hz
    reg_write(0x1E, 0x01, 0x20);  // 1090 LSB/G
    reg_write(0x1E, 0x02, 0x00);  // continuous
  } else if (reg_read(0x0D, 0x0D, id, 1) == 1 && id[0] == 0xFF) {
    g_compass = 'Q';
    reg_write(0x0D, 0x0B, 0x01);
    reg_write(0x0D, 0x09, 0x0D);  // continuous, 200 Hz, 2 G, OSR 512
  }

  SPI.begin();
  pinMode(kPinSdCs, OUTPUT);
  digitalWrite(kPinSdCs, HIGH);
  SPI.beginTransaction(SPISettings(250000, MSBFIRST, SPI_MODE0));
  for (uint8_t i = 0; i < 10; ++i) SPI.transfer(0xFF);
  digitalWrite(kPinSdCs, LOW);
  g_sd_r1 = sd_cmd(0, 0, 0x95);
  digitalWrite(kPinSdCs, HIGH);
  SPI.endTransaction();

  Serial.print(F("who=0x"));
  Serial.print(g_who, HEX);
  Serial.print(F(" compass="));
  Serial.print(g_compass);
  Serial.print(F(" sd_r1=0x"));
  Serial.println(g_sd_r1, HEX);
}

static void send_frame(uint32_t now_ms) {
  uint8_t b[6];
  if (reg_read(0x68, 0x43, b, 6) == 6) g_gyro = static_cast<int16_t>((b[4] << 8) | b[5]);
  if (g_compass == 'H' && reg_read(0x1E, 3, b, 6) == 6) g_mag_x = static_cast<int16_t>((b[0] << 8) | b[1]);
  if (g_compass == 'Q' && reg_read(0x0D, 0, b, 6) == 6) g_mag_x = static_cast<int16_t>((b[1] << 8) | b[0]);
  noInterrupts();
  const uint16_t el = g_edges_l, er = g_edges_r;
  interrupts();
  const uint16_t dl = static_cast<uint16_t>(el - g_prev_l), dr = static_cast<uint16_t>(er - g_prev_r);
  g_prev_l = el;
  g_prev_r = er;
  g_ticks_l = static_cast<int16_t>(g_ticks_l + dl);
  g_ticks_r = static_cast<int16_t>(g_ticks_r + dr);
  SensorFrame f;
  f.seq = g_seq++;
  f.t_ms = now_ms;
  // 2 pi 0.034 m / 40 edges per 20 ms.
  f.v_left_m_s = static_cast<float>(dl) * 0.00534071f / 0.02f;
  f.v_right_m_s = static_cast<float>(dr) * 0.00534071f / 0.02f;
  f.ticks_left = g_ticks_l;
  f.ticks_right = g_ticks_r;
  f.yaw_rate_rad_s = static_cast<float>(g_gyro) * (3.14159265f / 180.0f / 131.0f);
  f.gyro_valid = true;
  f.line_code = static_cast<uint8_t>((digitalRead(kPinIrLeft) ? 0 : 4) | (digitalRead(kPinIrMiddle) ? 0 : 2) |
                                     (digitalRead(kPinIrRight) ? 0 : 1));
  noInterrupts();
  const uint32_t e0 = g_echo_us[0], e1 = g_echo_us[1], e2 = g_echo_us[2];
  interrupts();
  f.sonar_left_m = static_cast<float>(e0) * 0.0001715f;
  f.sonar_middle_m = static_cast<float>(e1) * 0.0001715f;
  f.sonar_right_m = static_cast<float>(e2) * 0.0001715f;
  f.sonar_left_status = e0 > 23300 ? SonarStatus::kTimeout : SonarStatus::kOk;
  f.sonar_middle_status = e1 > 23300 ? SonarStatus::kTimeout : SonarStatus::kOk;
  f.sonar_right_status = e2 > 23300 ? SonarStatus::kTimeout : SonarStatus::kOk;
  uint8_t buf[kSensorFrameSize];
  const size_t n = encode_sensor_frame(f, buf, sizeof(buf));
  Wire.beginTransmission(kI2cAddress);
  Wire.write(buf, n);
  Wire.endTransmission();
  ++g_frames;
  uint8_t st[kStatusFrameSize];
  const uint8_t got = Wire.requestFrom(kI2cAddress, static_cast<uint8_t>(kStatusFrameSize));
  for (uint8_t i = 0; i < got && i < sizeof(st); ++i) st[i] = static_cast<uint8_t>(Wire.read());
  StatusFrame s;
  if (decode_status_frame(st, got, &s) == DecodeStatus::kOk) {
    ++g_status_ok;
  } else {
    ++g_status_bad;
  }
}

void loop() {
  GPIOR0 |= 1;
  const uint32_t now = millis();
  while (Serial2.available()) {
    if (Serial2.read() == '$') ++g_gps_dollars;
    ++g_gps_bytes;
  }
  if (static_cast<int32_t>(now - g_next_frame) >= 0) {
    g_next_frame += 20;
    GPIOR0 |= 2;
    send_frame(now);
    GPIOR0 &= static_cast<uint8_t>(~2);
  }
  if (static_cast<int32_t>(now - g_next_sonar) >= 0) {
    g_next_sonar += 40;
    const uint8_t trig[3] = {kPinSonarLeftTrig, kPinSonarMiddleTrig, kPinSonarRightTrig};
    digitalWrite(trig[g_sonar], HIGH);
    delayMicroseconds(12);
    digitalWrite(trig[g_sonar], LOW);
    g_sonar = static_cast<uint8_t>((g_sonar + 1) % 3);
  }
  if (static_cast<int32_t>(now - g_next_print) >= 0) {
    g_next_print += 1000;
    noInterrupts();
    const uint16_t el = g_edges_l, er = g_edges_r;
    const uint32_t e0 = g_echo_us[0], e1 = g_echo_us[1], e2 = g_echo_us[2];
    interrupts();
    Serial.print(F("T="));
    Serial.print(now);
    Serial.print(F(" edges="));
    Serial.print(el);
    Serial.print(',');
    Serial.print(er);
    Serial.print(F(" gyro="));
    Serial.print(g_gyro);
    Serial.print(F(" magx="));
    Serial.print(g_mag_x);
    Serial.print(F(" echo="));
    Serial.print(e0);
    Serial.print(',');
    Serial.print(e1);
    Serial.print(',');
    Serial.print(e2);
    Serial.print(F(" ir="));
    Serial.print(digitalRead(kPinIrLeft));
    Serial.print(digitalRead(kPinIrMiddle));
    Serial.print(digitalRead(kPinIrRight));
    Serial.print(F(" gps="));
    Serial.print(g_gps_bytes);
    Serial.print('/');
    Serial.print(g_gps_dollars);
    Serial.print(F(" frames="));
    Serial.print(g_frames);
    Serial.print(F(" status="));
    Serial.print(g_status_ok);
    Serial.print('/');
    Serial.println(g_status_bad);
  }
  GPIOR0 &= static_cast<uint8_t>(~1);
}
