// SPDX-License-Identifier: MIT
#pragma once
// Pin map of both Arduino Mega 2560 boards (Arduino pin numbers; AVR port bits in the comments).
// docs/wiring.md is the wiring table for people; keep the two in step. The seed gives SD CS 53,
// MOSI 51, MISO 50, SCK 52 and the external-interrupt pins 2, 3, 18, 19, 20, 21; of those, 20/21
// are the I2C bus (SDA/SCL) and 18/19 carry Serial1 (the GPS), so the encoders take INT4/INT5
// (D2/D3) and the three sonar echoes use pin-change interrupts PCINT16..18 (A8..A10, one vector).
// Portable (numbers only). One scalar constant per pin (the simavr harness reads this file's
// `constexpr uint8_t kName = N;` lines); the arrays below are built from them.
#include <stdint.h>

namespace rover {
namespace hal {
namespace pins {

// ---- both boards --------------------------------------------------------------------------------
/// I2C bus (TWI): SDA = D20 (PD1), SCL = D21 (PD0).
constexpr uint8_t kSda = 20;
constexpr uint8_t kScl = 21;
/// UART link variant on USART2: TX2 = D16 (PH1), RX2 = D17 (PH0); cross TX/RX between the boards.
constexpr uint8_t kLinkUart = 2;
constexpr uint8_t kLinkTx = 16;
constexpr uint8_t kLinkRx = 17;
/// Console and CSV log: USART0 (the USB serial port), D0/D1.
constexpr uint8_t kConsoleUart = 0;

// ---- sensor board -------------------------------------------------------------------------------
/// Wheel encoders (FC-02, both edges): left = D2 (PE4, INT4), right = D3 (PE5, INT5).
constexpr uint8_t kEncoderLeft = 2;
constexpr uint8_t kEncoderRight = 3;
/// GPS on USART1 (receive only): the receiver's TX to RX1 = D19 (PD2). TX1 = D18 stays unused.
constexpr uint8_t kGpsUart = 1;
constexpr uint8_t kGpsRx = 19;
/// HC-SR04 triggers: left D22 (PA0), middle D24 (PA2), right D26 (PA4).
constexpr uint8_t kSonarLeftTrig = 22;
constexpr uint8_t kSonarMiddleTrig = 24;
constexpr uint8_t kSonarRightTrig = 26;
/// HC-SR04 echoes: left A8 = D62 (PK0, PCINT16), middle A9 = D63 (PK1, PCINT17),
/// right A10 = D64 (PK2, PCINT18).
constexpr uint8_t kSonarLeftEcho = 62;
constexpr uint8_t kSonarMiddleEcho = 63;
constexpr uint8_t kSonarRightEcho = 64;
/// Index sensing::SonarId (left, middle, right).
constexpr uint8_t kSonarTrig[3] = {kSonarLeftTrig, kSonarMiddleTrig, kSonarRightTrig};
constexpr uint8_t kSonarEcho[3] = {kSonarLeftEcho, kSonarMiddleEcho, kSonarRightEcho};
/// Bit of port K / PCMSK2 of each echo pin.
constexpr uint8_t kSonarEchoBit[3] = {0, 1, 2};
/// IR line sensors (active low): left D30 (PC7), middle D32 (PC5), right D34 (PC3).
constexpr uint8_t kIrLeft = 30;
constexpr uint8_t kIrMiddle = 32;
constexpr uint8_t kIrRight = 34;
/// SD card on SPI (seed): CS D53 (PB0), MOSI D51 (PB2), MISO D50 (PB3), SCK D52 (PB1).
constexpr uint8_t kSdCs = 53;
constexpr uint8_t kSdMosi = 51;
constexpr uint8_t kSdMiso = 50;
constexpr uint8_t kSdSck = 52;

// ---- motor board: Adafruit motor shield v1 (AFMotor pinout) -------------------------------------
/// 74HC595: latch D12 (PB6), clock D4 (PG5), output enable D7 (PH4, active low), data D8 (PH5).
constexpr uint8_t kShieldLatch = 12;
constexpr uint8_t kShieldClock = 4;
constexpr uint8_t kShieldEnable = 7;
constexpr uint8_t kShieldData = 8;
/// L293D enables (PWM, ~490 Hz): M1 D11 (PB5, OC1A), M2 D3 (PE5, OC3C), M3 D6 (PH3, OC4A),
/// M4 D5 (PE3, OC3A).
constexpr uint8_t kShieldPwmM1 = 11;
constexpr uint8_t kShieldPwmM2 = 3;
constexpr uint8_t kShieldPwmM3 = 6;
constexpr uint8_t kShieldPwmM4 = 5;
constexpr uint8_t kShieldPwm[4] = {kShieldPwmM1, kShieldPwmM2, kShieldPwmM3, kShieldPwmM4};
/// Shield channels of each side (rover_config.h kShieldLeftMask): M1, M2 left; M3, M4 right.
constexpr uint8_t kLeftMotorA = 1;
constexpr uint8_t kLeftMotorB = 2;
constexpr uint8_t kRightMotorA = 3;
constexpr uint8_t kRightMotorB = 4;

}  // namespace pins
}  // namespace hal
}  // namespace rover
