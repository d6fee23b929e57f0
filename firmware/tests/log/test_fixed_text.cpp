// SPDX-License-Identifier: MIT
#include "rover/log/fixed_text.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

using namespace rover::log;

namespace {

std::string fixed(int32_t raw, uint8_t decimals) {
  char buf[32];
  TextWriter w(buf, sizeof buf);
  w.put_fixed(raw, decimals);
  EXPECT_FALSE(w.truncated());
  return buf;
}

std::string u32(uint32_t v) {
  char buf[32];
  TextWriter w(buf, sizeof buf);
  w.put_u32(v);
  return buf;
}

bool parse(const std::string& s, uint8_t decimals, int32_t* out) {
  return parse_fixed(s.data(), s.size(), decimals, out);
}

}  // namespace

TEST(FixedText, UnsignedDigits) {
  EXPECT_EQ(u32(0), "0");
  EXPECT_EQ(u32(7), "7");
  EXPECT_EQ(u32(10), "10");
  EXPECT_EQ(u32(1000000000u), "1000000000");
  EXPECT_EQ(u32(4294967295u), "4294967295");
}

TEST(FixedText, DigitCountsAtEveryPowerOfTen) {
  uint32_t p = 1;
  for (int digits = 1; digits <= 10; ++digits, p *= 10u) {
    EXPECT_EQ(u32(p), std::to_string(p));
    if (p > 1) {
      EXPECT_EQ(u32(p - 1u), std::to_string(p - 1u));
    }
    if (digits < 10) {
      EXPECT_EQ(u32(p * 10u - 1u), std::to_string(p * 10u - 1u));
    }
  }
}

TEST(FixedText, ZeroPaddingOfDecimals) {
  EXPECT_EQ(fixed(5, 3), "0.005");
  EXPECT_EQ(fixed(50, 3), "0.050");
  EXPECT_EQ(fixed(1234, 3), "1.234");
  EXPECT_EQ(fixed(1000, 3), "1.000");
  EXPECT_EQ(fixed(0, 3), "0.000");
  EXPECT_EQ(fixed(0, 0), "0");
  EXPECT_EQ(fixed(503777990, 7), "50.3777990");
}

TEST(FixedText, NegativeNumbers) {
  EXPECT_EQ(fixed(-5, 3), "-0.005");
  EXPECT_EQ(fixed(-50, 3), "-0.050");
  EXPECT_EQ(fixed(-1234, 3), "-1.234");
  EXPECT_EQ(fixed(-7, 0), "-7");
  EXPECT_EQ(fixed(-41268230, 7), "-4.1268230");
  EXPECT_EQ(fixed(std::numeric_limits<int32_t>::min(), 0), "-2147483648");
  EXPECT_EQ(fixed(std::numeric_limits<int32_t>::min(), 9), "-2.147483648");
  EXPECT_EQ(fixed(std::numeric_limits<int32_t>::max(), 4), "214748.3647");
}

TEST(FixedText, MatchesPrintfOnRandomValues) {
  std::mt19937 rng(5);
  for (int i = 0; i < 2000; ++i) {
    const int32_t raw = static_cast<int32_t>(rng()) >> (rng() % 31);
    const uint8_t d = static_cast<uint8_t>(rng() % 8);
    long long p = 1;
    for (int k = 0; k < d; ++k) p *= 10;
    const long long mag = raw < 0 ? -static_cast<long long>(raw) : raw;
    char expect[40];
    if (d == 0) std::snprintf(expect, sizeof expect, "%s%lld", raw < 0 ? "-" : "", mag);
    else std::snprintf(expect, sizeof expect, "%s%lld.%0*lld", raw < 0 ? "-" : "", mag / p, d, mag % p);
    ASSERT_EQ(fixed(raw, d), expect) << raw << " d=" << int(d);
  }
}

TEST(FixedText, TruncationIsReportedAndNeverOverflows) {
  char buf[8];
  std::memset(buf, 'X', sizeof buf);
  TextWriter w(buf, 5);  // room for 4 characters and the NUL
  w.put_str("abc");
  EXPECT_FALSE(w.truncated());
  w.put_fixed(-1234, 2);  // "-12.34" does not fit
  EXPECT_TRUE(w.truncated());
  EXPECT_EQ(w.length(), 4u);
  EXPECT_STREQ(buf, "abc-");
  EXPECT_EQ(buf[5], 'X');
  w.put_char('z');  // stays truncated, writes nothing
  EXPECT_STREQ(buf, "abc-");
  TextWriter none(nullptr, 10);
  none.put_char('a');
  EXPECT_TRUE(none.truncated());
  EXPECT_EQ(none.length(), 0u);
}

// A number is appended in one piece when it fits and character by character when it does not:
// both must give the same cut-off prefix and the same exact-fit boundary.
TEST(FixedText, NumbersFillTheBufferToTheLastByte) {
  char buf[8];
  TextWriter exact(buf, 6);
  exact.put_u32(12345);
  EXPECT_FALSE(exact.truncated());
  EXPECT_STREQ(buf, "12345");
  TextWriter cut(buf, 5);
  cut.put_u32(12345);
  EXPECT_TRUE(cut.truncated());
  EXPECT_STREQ(buf, "1234");
  TextWriter cut_decimals(buf, 4);
  cut_decimals.put_char('x');
  cut_decimals.put_fixed(1234, 3);  // "1.234": only "1." fits after the x
  EXPECT_TRUE(cut_decimals.truncated());
  EXPECT_STREQ(buf, "x1.");
}

TEST(FixedText, ParsesWhatItFormats) {
  std::mt19937 rng(11);
  for (int i = 0; i < 2000; ++i) {
    const int32_t raw = static_cast<int32_t>(rng());
    const uint8_t d = static_cast<uint8_t>(rng() % 10);
    int32_t back = 0;
    ASSERT_TRUE(parse(fixed(raw, d), d, &back)) << fixed(raw, d);
    ASSERT_EQ(back, raw);
  }
}

TEST(FixedText, ParseAcceptsOtherDecimalCountsAndRounds) {
  int32_t v = 0;
  ASSERT_TRUE(parse("0.5", 3, &v));
  EXPECT_EQ(v, 500);
  ASSERT_TRUE(parse("12", 3, &v));
  EXPECT_EQ(v, 12000);
  ASSERT_TRUE(parse("+1.2", 1, &v));
  EXPECT_EQ(v, 12);
  ASSERT_TRUE(parse("0.0005", 3, &v));
  EXPECT_EQ(v, 1);
  ASSERT_TRUE(parse("-0.0005", 3, &v));
  EXPECT_EQ(v, -1);
  ASSERT_TRUE(parse("0.00049", 3, &v));
  EXPECT_EQ(v, 0);
  ASSERT_TRUE(parse("-0.000", 3, &v));
  EXPECT_EQ(v, 0);
  ASSERT_TRUE(parse("12.7", 0, &v));
  EXPECT_EQ(v, 13);
  ASSERT_TRUE(parse(".25", 2, &v));
  EXPECT_EQ(v, 25);
}

TEST(FixedText, ParseRejectsMalformedAndOverflow) {
  int32_t v = 42;
  for (const char* bad : {"", "-", "+", ".", "1.2.3", "1e3", " 1", "1 ", "abc", "0x10", "--1", "1,2",
                          "nan", "2147483648", "-2147483649", "99999999999"}) {
    EXPECT_FALSE(parse(bad, 0, &v)) << bad;
  }
  EXPECT_FALSE(parse("214748.3648", 4, &v));
  EXPECT_TRUE(parse("-214748.3648", 4, &v));
  EXPECT_EQ(v, std::numeric_limits<int32_t>::min());
  EXPECT_FALSE(parse("1", 10, &v));  // more decimals than supported
  v = 42;
  EXPECT_FALSE(parse("x", 0, &v));
  EXPECT_EQ(v, 42);  // untouched on failure
}

TEST(FixedText, ParseUnsigned) {
  uint32_t v = 0;
  EXPECT_TRUE(parse_u32("4294967295", 10, &v));
  EXPECT_EQ(v, 4294967295u);
  EXPECT_TRUE(parse_u32("0", 1, &v));
  EXPECT_EQ(v, 0u);
  EXPECT_FALSE(parse_u32("4294967296", 10, &v));
  EXPECT_FALSE(parse_u32("-1", 2, &v));
  EXPECT_FALSE(parse_u32("", 0, &v));
  EXPECT_FALSE(parse_u32("1.0", 3, &v));
}
