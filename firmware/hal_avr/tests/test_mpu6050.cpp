// SPDX-License-Identifier: MIT
// Mpu6050 against a simulated chip on the fake bus: probing, the init sequence, sample reads,
// and the lock-up handling (frozen samples, failing reads).
#include <gtest/gtest.h>

#include "fake_twi_bus.h"
#include "hal_avr/mpu6050.h"

using namespace rover::hal;

namespace {

struct FakeMpu : fake::RegisterDevice {
  int16_t gyro_z{0};
  bool frozen{false};
  int reads{0};
  FakeMpu() { regs[0x75] = 0x68; }
  void on_read(uint8_t r) override {
    if (r == 0x47) {
      ++reads;
      if (!frozen) gyro_z = static_cast<int16_t>(gyro_z + 3);  // a live gyro's noise
      regs[0x47] = static_cast<uint8_t>(static_cast<uint16_t>(gyro_z) >> 8);
      regs[0x48] = static_cast<uint8_t>(static_cast<uint16_t>(gyro_z) & 0xFF);
    }
  }
  int count_writes(uint8_t reg, uint8_t value) const {
    int n = 0;
    for (const auto& w : writes) n += (w.first == reg && w.second == value) ? 1 : 0;
    return n;
  }
};

class Mpu6050Test : public ::testing::Test {
 protected:
  void SetUp() override { fake::Bus::get().reset(); }
  void TearDown() override { fake::Bus::get().reset(); }

  // Service every step_us until `until_us`; counts fresh samples.
  int run(Mpu6050* m, uint32_t* now_us, uint32_t until_us, uint32_t step_us = 1000) {
    int fresh = 0;
    int16_t raw = 0;
    for (; *now_us < until_us; *now_us += step_us) fresh += m->service(*now_us, &raw) ? 1 : 0;
    return fresh;
  }
};

}  // namespace

TEST_F(Mpu6050Test, FindsTheChipAtEitherAddressAndConfiguresIt) {
  FakeMpu chip;
  fake::Bus::get().attach(0x69, &chip);  // AD0 high
  Mpu6050Params p;
  p.range = rover::sensing::GyroRange::k500Dps;
  Mpu6050 m(p);
  uint32_t now = 0;
  m.begin(now);
  run(&m, &now, 50000);
  EXPECT_EQ(m.address(), 0x69);
  EXPECT_EQ(m.who_am_i(), 0x68);
  EXPECT_EQ(m.state(), Mpu6050State::kReset) << "waiting the 100 ms after DEVICE_RESET";
  run(&m, &now, 150000);
  ASSERT_TRUE(m.running());
  const std::vector<std::pair<uint8_t, uint8_t>> expected = {
      {0x6B, 0x80}, {0x6B, 0x01}, {0x19, 9}, {0x1A, 3}, {0x1B, 0x08}};
  EXPECT_EQ(chip.writes, expected);
}

TEST_F(Mpu6050Test, ReadsGyroZBigEndianAtItsPeriod) {
  FakeMpu chip;
  fake::Bus::get().attach(0x68, &chip);
  Mpu6050 m;
  uint32_t now = 0;
  m.begin(now);
  run(&m, &now, 200000);
  ASSERT_TRUE(m.running());
  chip.frozen = true;  // hold one value (0xFC18 on the wire) for a few samples
  chip.gyro_z = -1000;
  int16_t raw = 0;
  int got = 0;
  for (int i = 0; i < 100 && got < 2; ++i, now += 500) got += m.service(now, &raw) ? 1 : 0;
  ASSERT_EQ(got, 2);
  EXPECT_EQ(raw, -1000);
  chip.frozen = false;
  const int before = chip.reads;
  const int fresh = run(&m, &now, now + 1000000, 1000);
  EXPECT_NEAR(fresh, 100, 1) << "100 Hz";
  EXPECT_NEAR(chip.reads - before, 100, 1);
  EXPECT_EQ(m.counters().read_errors, 0);
}

TEST_F(Mpu6050Test, FrozenSamplesResetTheChip) {
  FakeMpu chip;
  fake::Bus::get().attach(0x68, &chip);
  Mpu6050 m;
  uint32_t now = 0;
  m.begin(now);
  run(&m, &now, 200000);
  ASSERT_TRUE(m.running());
  chip.frozen = true;
  run(&m, &now, now + 600000);  // 60 identical samples at 100 Hz > freeze_limit 50
  EXPECT_EQ(m.counters().freezes, 1);
  EXPECT_EQ(chip.count_writes(0x6B, 0x80), 2) << "boot reset + the freeze reset";
  chip.frozen = false;
  run(&m, &now, now + 300000);
  EXPECT_TRUE(m.running());
  EXPECT_EQ(m.counters().freezes, 1);
  EXPECT_EQ(fake::Bus::get().recoveries, 0) << "a frozen chip still answers: no bus recovery";
}

TEST_F(Mpu6050Test, FailingReadsAskForBusRecoveryAndReinitialise) {
  FakeMpu chip;
  fake::Bus::get().attach(0x68, &chip);
  Mpu6050 m;
  uint32_t now = 0;
  m.begin(now);
  run(&m, &now, 200000);
  ASSERT_TRUE(m.running());
  fake::Bus::get().force = TwiResult::kTimeout;  // SDA held low: every transfer times out
  run(&m, &now, now + 35000);
  EXPECT_GE(m.counters().read_errors, 3);
  EXPECT_EQ(fake::Bus::get().recoveries, 1);
  EXPECT_FALSE(m.running());
  fake::Bus::get().force = TwiResult::kIdle;  // the recovery freed the bus
  run(&m, &now, now + 1000000);
  EXPECT_TRUE(m.running());
  EXPECT_GE(m.counters().reinits, 1);
}

TEST_F(Mpu6050Test, NoChipBacksOffAndFindsOneThatAppearsLater) {
  Mpu6050 m;
  uint32_t now = 0;
  m.begin(now);
  run(&m, &now, 10000);
  EXPECT_EQ(m.state(), Mpu6050State::kBackoff);
  const size_t probes = fake::Bus::get().log.size();
  EXPECT_EQ(probes, 2u) << "0x68 and 0x69, then wait";
  run(&m, &now, 400000);
  EXPECT_EQ(fake::Bus::get().log.size(), probes) << "no bus traffic while backing off";
  FakeMpu chip;
  fake::Bus::get().attach(0x68, &chip);
  run(&m, &now, 1000000);
  EXPECT_TRUE(m.running());
}

TEST_F(Mpu6050Test, AFullQueueDelaysButDoesNotLoseTheTransfer) {
  FakeMpu chip;
  fake::Bus::get().attach(0x68, &chip);
  Mpu6050 m;
  uint32_t now = 0;
  m.begin(now);
  fake::Bus::get().refuse = true;
  run(&m, &now, 5000);
  EXPECT_TRUE(fake::Bus::get().log.empty());
  fake::Bus::get().refuse = false;
  run(&m, &now, 200000);
  EXPECT_TRUE(m.running());
}
