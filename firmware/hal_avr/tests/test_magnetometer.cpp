// SPDX-License-Identifier: MIT
// Magnetometer: HMC5883L / QMC5883L detection, configuration, byte order, overflow.
#include <gtest/gtest.h>

#include "fake_twi_bus.h"
#include "hal_avr/magnetometer.h"

using namespace rover::hal;

namespace {

struct FakeHmc : fake::RegisterDevice {
  FakeHmc(int16_t x, int16_t y, int16_t z) {
    regs[0x0A] = 'H';
    regs[0x0B] = '4';
    regs[0x0C] = '3';
    set(x, y, z);
  }
  void set(int16_t x, int16_t y, int16_t z) {
    const int16_t v[3] = {x, z, y};  // register order X, Z, Y
    for (int i = 0; i < 3; ++i) {
      regs[3 + 2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(v[i]) >> 8);
      regs[4 + 2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(v[i]) & 0xFF);
    }
  }
};

struct FakeQmc : fake::RegisterDevice {
  FakeQmc(int16_t x, int16_t y, int16_t z) {
    regs[0x0D] = 0xFF;
    const int16_t v[3] = {x, y, z};
    for (int i = 0; i < 3; ++i) {
      regs[2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(v[i]) & 0xFF);
      regs[2 * i + 1] = static_cast<uint8_t>(static_cast<uint16_t>(v[i]) >> 8);
    }
    regs[6] = 0x01;  // DRDY
  }
};

class MagnetometerTest : public ::testing::Test {
 protected:
  void SetUp() override { fake::Bus::get().reset(); }
  void TearDown() override { fake::Bus::get().reset(); }
  int run(Magnetometer* m, uint32_t* now, uint32_t until, int16_t* x, int16_t* y, int16_t* z) {
    int n = 0;
    for (; *now < until; *now += 1000) n += m->service(*now, x, y, z) ? 1 : 0;
    return n;
  }
};

}  // namespace

TEST_F(MagnetometerTest, DetectsAnHmc5883lAndReadsXzyBigEndian) {
  FakeHmc chip(123, -456, 789);
  fake::Bus::get().attach(0x1E, &chip);
  Magnetometer m;
  uint32_t now = 0;
  int16_t x = 0, y = 0, z = 0;
  m.begin(now);
  const int n = run(&m, &now, 1000000, &x, &y, &z);
  EXPECT_EQ(m.chip(), MagChip::kHmc5883l);
  EXPECT_TRUE(m.detected_once());
  EXPECT_NEAR(n, 15, 1) << "15 Hz";
  EXPECT_EQ(x, 123);
  EXPECT_EQ(y, -456);
  EXPECT_EQ(z, 789);
  const std::vector<std::pair<uint8_t, uint8_t>> config = {{0x00, 0x70}, {0x01, 0x20}, {0x02, 0x00}};
  EXPECT_EQ(chip.writes, config);
  EXPECT_FLOAT_EQ(mag_lsb_per_ut(MagChip::kHmc5883l), 10.9f);
}

TEST_F(MagnetometerTest, DetectsAQmc5883lWhenNoHmcAnswers) {
  FakeQmc chip(-2000, 300, 1500);
  fake::Bus::get().attach(0x0D, &chip);
  Magnetometer m;
  uint32_t now = 0;
  int16_t x = 0, y = 0, z = 0;
  m.begin(now);
  const int n = run(&m, &now, 1000000, &x, &y, &z);
  EXPECT_EQ(m.chip(), MagChip::kQmc5883l);
  EXPECT_GT(n, 10);
  EXPECT_EQ(x, -2000);
  EXPECT_EQ(y, 300);
  EXPECT_EQ(z, 1500);
  ASSERT_FALSE(chip.writes.empty());
  EXPECT_EQ(chip.writes.back(), std::make_pair(uint8_t{0x09}, uint8_t{0x15})) << "continuous, 50 Hz, 8 G, OSR 512 last";
  EXPECT_FLOAT_EQ(mag_lsb_per_ut(MagChip::kQmc5883l), 30.0f);
}

TEST_F(MagnetometerTest, QmcSampleWithoutDataReadyIsNotFresh) {
  FakeQmc chip(1, 2, 3);
  chip.regs[6] = 0x00;
  fake::Bus::get().attach(0x0D, &chip);
  Magnetometer m;
  uint32_t now = 0;
  int16_t x = 0, y = 0, z = 0;
  m.begin(now);
  EXPECT_EQ(run(&m, &now, 500000, &x, &y, &z), 0);
  EXPECT_TRUE(m.running());
}

TEST_F(MagnetometerTest, NoChipIsReportedAndRetried) {
  Magnetometer m;
  uint32_t now = 0;
  int16_t x = 0, y = 0, z = 0;
  m.begin(now);
  run(&m, &now, 10000, &x, &y, &z);
  EXPECT_TRUE(m.detected_once());
  EXPECT_EQ(m.chip(), MagChip::kNone);
  FakeHmc chip(1, 2, 3);
  fake::Bus::get().attach(0x1E, &chip);
  EXPECT_GT(run(&m, &now, 2500000, &x, &y, &z), 0) << "found on a later retry";
}

TEST(MagnetometerDecode, ByteOrderAndOverflow) {
  const uint8_t hmc[6] = {0x01, 0x02, 0xFF, 0xFE, 0x80, 0x00};  // X, Z, Y
  int16_t x = 0, y = 0, z = 0;
  hmc5883l_decode(hmc, &x, &y, &z);
  EXPECT_EQ(x, 0x0102);
  EXPECT_EQ(z, -2);
  EXPECT_EQ(y, -32768);
  const uint8_t qmc_ok[7] = {0x02, 0x01, 0xFE, 0xFF, 0x00, 0x80, 0x01};  // X, Y, Z LSB first, status
  EXPECT_TRUE(qmc5883l_decode(qmc_ok, -4096, &x, &y, &z));
  EXPECT_EQ(x, 0x0102);
  EXPECT_EQ(y, -2);
  EXPECT_EQ(z, -32768);
  const uint8_t qmc_ovl[7] = {0x02, 0x01, 0xFE, 0xFF, 0x00, 0x80, 0x03};
  EXPECT_TRUE(qmc5883l_decode(qmc_ovl, -4096, &x, &y, &z));
  EXPECT_EQ(x, -4096);
  EXPECT_EQ(y, -4096);
  EXPECT_EQ(z, -4096);
  EXPECT_STREQ(mag_chip_name(MagChip::kQmc5883l), "qmc5883l");
  for (unsigned v = 0; v < 4; ++v) {
    const MagChip c = static_cast<MagChip>(v);
    EXPECT_STREQ(mag_chip_name_flash(c), mag_chip_name(c)) << v;
  }
}
