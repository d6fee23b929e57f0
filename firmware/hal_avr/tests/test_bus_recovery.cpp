// SPDX-License-Identifier: MIT
// recover_i2c_bus(): clocking a slave that holds SDA low free, and the STOP that ends it.
#include <gtest/gtest.h>

#include "hal_avr/bus_recovery.h"

using rover::hal::BusRecovery;
using rover::hal::recover_i2c_bus;

namespace {

// Open-drain lines with a slave that holds SDA low until it has seen `hold_clocks` SCL rising
// edges (the rest of a byte it was sending when the master lost track).
struct StuckSlaveBus {
  int hold_clocks{0};
  bool scl_shorted{false};
  bool master_scl_low{false};
  bool master_sda_low{false};
  int rising_edges{0};
  bool stop_seen{false};

  bool scl() const { return !master_scl_low && !scl_shorted; }
  bool slave_sda_low() const { return rising_edges < hold_clocks; }
  bool sda() const { return !master_sda_low && !slave_sda_low(); }

  void scl_low() { master_scl_low = true; }
  void scl_release() {
    const bool was = scl();
    master_scl_low = false;
    if (!was && scl()) ++rising_edges;
  }
  void sda_low() { master_sda_low = true; }
  void sda_release() {
    const bool was = sda();
    master_sda_low = false;
    if (!was && sda() && scl()) stop_seen = true;
  }
  bool scl_high() const { return scl(); }
  bool sda_high() const { return sda(); }
  void wait() const {}
};

}  // namespace

TEST(BusRecovery, FreeBusGetsOnlyAStop) {
  StuckSlaveBus bus;
  EXPECT_EQ(recover_i2c_bus(bus), BusRecovery::kBusFree);
  EXPECT_TRUE(bus.stop_seen);
  EXPECT_EQ(bus.rising_edges, 1) << "just the clock edge of the STOP";
}

TEST(BusRecovery, ClocksAStuckSlaveFreeThenSendsStop) {
  for (int k = 1; k <= 9; ++k) {
    StuckSlaveBus bus;
    bus.hold_clocks = k;
    EXPECT_EQ(recover_i2c_bus(bus), BusRecovery::kRecovered) << k;
    EXPECT_EQ(bus.rising_edges, k + 1) << "k clocks, then the STOP's";
    EXPECT_TRUE(bus.stop_seen);
    EXPECT_TRUE(bus.sda() && bus.scl()) << "both lines released";
  }
}

TEST(BusRecovery, GivesUpAfterNineClocks) {
  StuckSlaveBus bus;
  bus.hold_clocks = 100;
  EXPECT_EQ(recover_i2c_bus(bus), BusRecovery::kSdaStuck);
  EXPECT_EQ(bus.rising_edges, 9);
}

TEST(BusRecovery, ReportsAClockHeldLow) {
  StuckSlaveBus bus;
  bus.scl_shorted = true;
  EXPECT_EQ(recover_i2c_bus(bus), BusRecovery::kSclStuck);
  EXPECT_STREQ(rover::hal::bus_recovery_name(BusRecovery::kSclStuck), "scl_stuck");
}
