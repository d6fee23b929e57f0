// SPDX-License-Identifier: MIT
#pragma once
// Pin map of the harness self-test firmware (same format the harness reads from
// firmware/hal_avr/board_pins.h: one named constant per Arduino pin).
#include <stdint.h>

// Sensor board
constexpr uint8_t kPinEncoderLeft = 2;     // INT4, CHANGE
constexpr uint8_t kPinEncoderRight = 3;    // INT5, CHANGE
constexpr uint8_t kPinSonarLeftTrig = 22;
constexpr uint8_t kPinSonarMiddleTrig = 24;
constexpr uint8_t kPinSonarRightTrig = 26;
constexpr uint8_t kPinSonarLeftEcho = 10;   // PB4, PCINT4
constexpr uint8_t kPinSonarMiddleEcho = 11; // PB5, PCINT5
constexpr uint8_t kPinSonarRightEcho = 12;  // PB6, PCINT6
constexpr uint8_t kPinIrLeft = 30;
constexpr uint8_t kPinIrMiddle = 31;
constexpr uint8_t kPinIrRight = 32;
constexpr uint8_t kPinSdCs = 53;
constexpr char kGpsUart = '2';              // Serial2 (RX2 = D17), 9600 baud
constexpr char kLinkUart = '1';             // Serial1, UART link variant

// Motor board (Adafruit motor shield v1 layout)
constexpr uint8_t kPinShieldLatch = 12;
constexpr uint8_t kPinShieldClk = 4;
constexpr uint8_t kPinShieldEnable = 7;
constexpr uint8_t kPinShieldData = 8;
constexpr uint8_t kPinPwmM1 = 11;
constexpr uint8_t kPinPwmM2 = 3;
constexpr uint8_t kPinPwmM3 = 6;
constexpr uint8_t kPinPwmM4 = 5;
constexpr uint8_t kLeftMotorA = 1;   // shield motors driving the left tread
constexpr uint8_t kLeftMotorB = 2;
constexpr uint8_t kRightMotorA = 3;
constexpr uint8_t kRightMotorB = 4;
