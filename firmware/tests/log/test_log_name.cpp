// SPDX-License-Identifier: MIT
#include "rover/log/log_name.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

using namespace rover::log;

namespace {

std::string name(uint32_t n) {
  char buf[kLogNameChars + 1];
  EXPECT_TRUE(format_log_name(n, buf, sizeof buf)) << n;
  return buf;
}

}  // namespace

TEST(LogName, FormatsEightDotThree) {
  EXPECT_EQ(name(42), "LOG00042.CSV");
  EXPECT_EQ(name(0), "LOG00000.CSV");
  EXPECT_EQ(name(7), "LOG00007.CSV");
  EXPECT_EQ(name(10000), "LOG10000.CSV");
  EXPECT_EQ(name(99999), "LOG99999.CSV");
  EXPECT_EQ(name(123).size(), kLogNameChars);
}

TEST(LogName, FormatRejectsTooLargeNumberAndSmallBuffer) {
  char buf[kLogNameChars + 1];
  std::memset(buf, 'X', sizeof buf);
  EXPECT_FALSE(format_log_name(100000, buf, sizeof buf));
  EXPECT_STREQ(buf, "");
  char small[kLogNameChars + 2];
  std::memset(small, 'X', sizeof small);
  EXPECT_FALSE(format_log_name(1, small, kLogNameChars));  // no room for the NUL
  EXPECT_EQ(small[kLogNameChars], 'X');
  EXPECT_FALSE(format_log_name(1, nullptr, 20));
}

TEST(LogName, ParsesAndRoundTrips) {
  uint32_t n = 0;
  ASSERT_TRUE(parse_log_name("LOG00042.CSV", &n));
  EXPECT_EQ(n, 42u);
  ASSERT_TRUE(parse_log_name("log00043.csv", &n));  // vfat mounts may show lower case
  EXPECT_EQ(n, 43u);
  for (uint32_t k : {0u, 1u, 9u, 10u, 999u, 54321u, 99999u}) {
    ASSERT_TRUE(parse_log_name(name(k).c_str(), &n));
    EXPECT_EQ(n, k);
  }
}

TEST(LogName, RejectsNonMatchingNames) {
  uint32_t n = 77;
  for (const char* bad : {"", "LOG", "LOG0042.CSV", "LOG000042.CSV", "LOG00042.CS", "LOG00042.CSVX",
                          "LOG00042.TXT", "LOGA0042.CSV", "LOG-0042.CSV", "XLOG0042.CSV", "LOG00042CSV",
                          "LOG00042_CSV", "DAT00042.CSV", " LOG00042.CSV", "LOG00042.CSV ", "LOG 0042.CSV",
                          "CONFIG.TXT", "SYSTEM~1"}) {
    EXPECT_FALSE(parse_log_name(bad, &n)) << '"' << bad << '"';
  }
  EXPECT_FALSE(parse_log_name(nullptr, &n));
  EXPECT_EQ(n, 77u);
}

TEST(LogName, NextNumberAfterHighest) {
  uint32_t next = 0;
  ASSERT_TRUE(next_log_number(false, 0, &next));
  EXPECT_EQ(next, kFirstLogNumber);
  ASSERT_TRUE(next_log_number(true, 41, &next));
  EXPECT_EQ(next, 42u);
  ASSERT_TRUE(next_log_number(true, 0, &next));
  EXPECT_EQ(next, 1u);
  EXPECT_FALSE(next_log_number(true, kMaxLogNumber, &next));
}

TEST(LogName, ScannerFindsNextFreeNameAmongOtherFiles) {
  LogNameScanner s;
  char buf[kLogNameChars + 1];
  ASSERT_TRUE(s.next_name(buf, sizeof buf));
  EXPECT_STREQ(buf, "LOG00001.CSV");
  // A directory listing in arbitrary order with unrelated files and near misses.
  for (const char* entry : {"CONFIG.TXT", "LOG00007.CSV", "LOG00041.CSV", "LOG0099.CSV", "LOG00003.CSV",
                            "LOG99999.TXT", "log00012.csv"}) {
    s.add(entry);
  }
  EXPECT_TRUE(s.any());
  EXPECT_EQ(s.highest(), 41u);
  ASSERT_TRUE(s.next_name(buf, sizeof buf));
  EXPECT_STREQ(buf, "LOG00042.CSV");
}

TEST(LogName, ScannerReportsWhenNoNameIsLeft) {
  LogNameScanner s;
  EXPECT_TRUE(s.add("LOG99999.CSV"));
  uint32_t n;
  EXPECT_FALSE(s.next_number(&n));
  char buf[kLogNameChars + 1] = "junk";
  EXPECT_FALSE(s.next_name(buf, sizeof buf));
  EXPECT_STREQ(buf, "");
}
