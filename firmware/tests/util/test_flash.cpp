// SPDX-License-Identifier: MIT
#include "rover/util/flash.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

namespace {

struct Row {
  const char* name;
  uint8_t kind;
  int32_t min_raw;
  float gain;
};

struct Defaults {
  float nan_value{NAN};
  float gain{0.25f};
  int32_t offset{-7};
  bool on{true};
};

constexpr char kAlpha[] ROVER_PROGMEM = "alpha";
constexpr char kEmpty[] ROVER_PROGMEM = "";
constexpr Row kRows[] ROVER_PROGMEM = {{kAlpha, 1, -5, 0.5f}, {kEmpty, 2, INT32_MIN, -1.0f}};
constexpr uint32_t kWords[] ROVER_PROGMEM = {1u, 0xDEADBEEFu};

enum class Colour : uint8_t { kRed = 0, kGreen = 1 };
#define TEST_COLOUR_NAMES(X) X(Colour::kRed, "red") X(Colour::kGreen, "green")
ROVER_NAME_FUNCTIONS(colour_name, Colour, TEST_COLOUR_NAMES, "unknown")

}  // namespace

using rover::util::flash_byte;
using rover::util::flash_char;
using rover::util::flash_copy;
using rover::util::flash_default;
using rover::util::flash_equals;
using rover::util::flash_read;
using rover::util::flash_strlen;

TEST(Flash, ReadsRowsFieldByField) {
  const Row a = flash_read(&kRows[0]);
  EXPECT_EQ(a.name, kAlpha);
  EXPECT_EQ(a.kind, 1);
  EXPECT_EQ(a.min_raw, -5);
  EXPECT_EQ(a.gain, 0.5f);
  const Row b = flash_read(&kRows[1]);
  EXPECT_EQ(b.min_raw, INT32_MIN);
  EXPECT_EQ(b.gain, -1.0f);
  EXPECT_EQ(flash_read(&kRows[1].name), kEmpty);
  EXPECT_EQ(flash_read(&kWords[1]), 0xDEADBEEFu);
}

TEST(Flash, DefaultIsBitIdenticalToValueInitialised) {
  const Defaults d = flash_default<Defaults>();
  const Defaults ref{};
  EXPECT_TRUE(std::isnan(d.nan_value));
  EXPECT_EQ(std::memcmp(&d.nan_value, &ref.nan_value, sizeof(float)), 0);
  EXPECT_EQ(d.gain, 0.25f);
  EXPECT_EQ(d.offset, -7);
  EXPECT_TRUE(d.on);
}

TEST(Flash, BytesAndCopies) {
  EXPECT_EQ(flash_char(kAlpha + 1), 'l');
  EXPECT_EQ(flash_byte(kAlpha + 5), 0);
  char buf[6] = {'x', 'x', 'x', 'x', 'x', 'x'};
  flash_copy(buf, kAlpha, 3);
  EXPECT_EQ(std::memcmp(buf, "alpxxx", 6), 0);
}

TEST(Flash, StringLengthAndEquality) {
  EXPECT_EQ(flash_strlen(kAlpha), 5u);
  EXPECT_EQ(flash_strlen(kEmpty), 0u);
  EXPECT_TRUE(flash_equals("alpha", 5, kAlpha));
  EXPECT_TRUE(flash_equals("alphabet", 5, kAlpha));  // only n characters of text count
  EXPECT_FALSE(flash_equals("alph", 4, kAlpha));     // shorter than the flash string
  EXPECT_FALSE(flash_equals("alphas", 6, kAlpha));   // longer
  EXPECT_FALSE(flash_equals("alpHa", 5, kAlpha));
  EXPECT_TRUE(flash_equals("", 0, kEmpty));
  EXPECT_FALSE(flash_equals("a", 1, kEmpty));
  EXPECT_TRUE(flash_equals("GGA,1", 3, ROVER_PSTR("GGA")));
}

TEST(Flash, NameFunctionsGiveTheSameTextTwice) {
  EXPECT_STREQ(colour_name(Colour::kRed), "red");
  EXPECT_STREQ(colour_name_flash(Colour::kGreen), "green");
  EXPECT_STREQ(colour_name(static_cast<Colour>(9)), "unknown");
  EXPECT_STREQ(colour_name_flash(static_cast<Colour>(9)), "unknown");
}
