// SPDX-License-Identifier: MIT
#include "rover/app/board_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "rover/util/crc8.h"

using rover::app::apply_command;
using rover::app::BoardConfig;
using rover::app::CommandResult;
using rover::app::ConfigStatus;
using rover::app::decode_config;
using rover::app::encode_config;
using rover::app::Environment;
using rover::app::kConfigSize;
using rover::app::TargetKind;
using rover::app::Variant;
namespace rlink = rover::link;

namespace {

BoardConfig non_default() {
  BoardConfig c;
  c.mode = rlink::Mode::kLine;
  c.observer = rlink::ObserverKind::kEkf;
  c.guidance = Variant::kSeed;
  c.speed = Variant::kSeed;
  c.heading = Variant::kDefault;
  c.estimator = Variant::kSeed;
  c.control = Variant::kDefault;
  c.environment = Environment::kOutdoor;
  c.target_kind = TargetKind::kGps;
  c.target_x_m = -12.345f;
  c.target_y_m = 0.125f;
  c.target_lat_e7 = 503780001;
  c.target_lon_e7 = -41270002;
  c.origin_lat_e7 = -337000000;
  c.origin_lon_e7 = 1512000000;
  return c;
}

void expect_same(const BoardConfig& a, const BoardConfig& b) {
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.observer, b.observer);
  EXPECT_EQ(a.guidance, b.guidance);
  EXPECT_EQ(a.speed, b.speed);
  EXPECT_EQ(a.heading, b.heading);
  EXPECT_EQ(a.estimator, b.estimator);
  EXPECT_EQ(a.control, b.control);
  EXPECT_EQ(a.environment, b.environment);
  EXPECT_EQ(a.target_kind, b.target_kind);
  EXPECT_EQ(a.target_x_m, b.target_x_m);
  EXPECT_EQ(a.target_y_m, b.target_y_m);
  EXPECT_EQ(a.target_lat_e7, b.target_lat_e7);
  EXPECT_EQ(a.target_lon_e7, b.target_lon_e7);
  EXPECT_EQ(a.origin_lat_e7, b.origin_lat_e7);
  EXPECT_EQ(a.origin_lon_e7, b.origin_lon_e7);
}

CommandResult run(const char* line, BoardConfig* c) { return apply_command(line, c); }

}  // namespace

TEST(BoardConfig, DefaultsAreTheDocumentedOnes) {
  const BoardConfig c;
  EXPECT_EQ(c.mode, rlink::Mode::kTarget);
  EXPECT_EQ(c.observer, rlink::ObserverKind::kDeadReckoning);
  EXPECT_EQ(c.guidance, Variant::kDefault);
  EXPECT_EQ(c.environment, Environment::kIndoor);
  EXPECT_EQ(c.target_kind, TargetKind::kRelative);
  EXPECT_FLOAT_EQ(c.target_x_m, 4.0f);
  EXPECT_FLOAT_EQ(c.target_y_m, 0.0f);
  EXPECT_EQ(c.origin_lat_e7, 503777990);
  EXPECT_EQ(c.origin_lon_e7, -41268230);
  EXPECT_TRUE(rover::app::config_valid(c));
}

TEST(BoardConfig, EncodeDecodeRoundTrip) {
  for (const BoardConfig& c : {BoardConfig(), non_default()}) {
    uint8_t buf[kConfigSize + 4];
    ASSERT_EQ(encode_config(c, buf, sizeof buf), kConfigSize);
    BoardConfig out;
    out.target_x_m = 99.0f;  // must be overwritten
    ASSERT_EQ(decode_config(buf, kConfigSize, &out), ConfigStatus::kOk);
    expect_same(out, c);
  }
}

TEST(BoardConfig, ImageLayoutIsPinned) {
  uint8_t buf[kConfigSize];
  ASSERT_EQ(encode_config(non_default(), buf, sizeof buf), kConfigSize);
  EXPECT_EQ(buf[0], 'M');
  EXPECT_EQ(buf[1], 'R');
  EXPECT_EQ(buf[2], rover::app::kConfigVersion);
  EXPECT_EQ(buf[3], 1);           // line
  EXPECT_EQ(buf[4], 2);           // ekf
  EXPECT_EQ(buf[5], 0x04 | 0x10);  // heading and control default, the rest seed
  EXPECT_EQ(buf[6], 1);           // outdoor
  EXPECT_EQ(buf[7], 1);           // gps target
  // target_lat 503780001 = 0x1E0712A1, little-endian at 16.
  EXPECT_EQ(buf[16], 0xA1);
  EXPECT_EQ(buf[17], 0x12);
  EXPECT_EQ(buf[18], 0x07);
  EXPECT_EQ(buf[19], 0x1E);
  EXPECT_EQ(buf[kConfigSize - 1], rover::util::crc8(buf, kConfigSize - 1));
}

TEST(BoardConfig, EncodeRefusesSmallBufferAndInvalidConfig) {
  uint8_t buf[kConfigSize];
  EXPECT_EQ(encode_config(BoardConfig(), buf, kConfigSize - 1), 0u);
  EXPECT_EQ(encode_config(BoardConfig(), nullptr, kConfigSize), 0u);
  BoardConfig bad;
  bad.target_x_m = NAN;
  EXPECT_EQ(encode_config(bad, buf, sizeof buf), 0u);
  bad = BoardConfig();
  bad.origin_lat_e7 = 900000001;
  EXPECT_EQ(encode_config(bad, buf, sizeof buf), 0u);
}

TEST(BoardConfig, DecodeRejectsEveryBitFlip) {
  uint8_t good[kConfigSize];
  ASSERT_EQ(encode_config(non_default(), good, sizeof good), kConfigSize);
  for (size_t byte = 0; byte < kConfigSize; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      uint8_t buf[kConfigSize];
      std::memcpy(buf, good, sizeof buf);
      buf[byte] = static_cast<uint8_t>(buf[byte] ^ (1u << bit));
      BoardConfig out;
      const ConfigStatus st = decode_config(buf, sizeof buf, &out);
      EXPECT_NE(st, ConfigStatus::kOk) << "byte " << byte << " bit " << bit;
      expect_same(out, BoardConfig());  // untouched on failure
    }
  }
}

TEST(BoardConfig, DecodeReportsWhy) {
  uint8_t buf[kConfigSize];
  BoardConfig out;
  ASSERT_EQ(encode_config(BoardConfig(), buf, sizeof buf), kConfigSize);
  EXPECT_EQ(decode_config(buf, kConfigSize - 1, &out), ConfigStatus::kBadLength);
  EXPECT_EQ(decode_config(nullptr, kConfigSize, &out), ConfigStatus::kBadLength);

  uint8_t blank[kConfigSize];
  std::memset(blank, 0xFF, sizeof blank);  // erased EEPROM
  EXPECT_EQ(decode_config(blank, sizeof blank, &out), ConfigStatus::kBadMagic);

  uint8_t other[kConfigSize];
  std::memcpy(other, buf, sizeof other);
  other[2] = 2;  // a future layout, CRC recomputed: intact but not ours
  other[kConfigSize - 1] = rover::util::crc8(other, kConfigSize - 1);
  EXPECT_EQ(decode_config(other, sizeof other, &out), ConfigStatus::kBadVersion);

  std::memcpy(other, buf, sizeof other);
  other[4] = 7;  // observer out of range, CRC recomputed
  other[kConfigSize - 1] = rover::util::crc8(other, kConfigSize - 1);
  EXPECT_EQ(decode_config(other, sizeof other, &out), ConfigStatus::kBadValue);

  std::memcpy(other, buf, sizeof other);
  other[5] = 0x3F;  // a reserved variant bit
  other[kConfigSize - 1] = rover::util::crc8(other, kConfigSize - 1);
  EXPECT_EQ(decode_config(other, sizeof other, &out), ConfigStatus::kBadValue);
  EXPECT_STREQ(rover::app::config_status_name(ConfigStatus::kBadCrc), "bad_crc");
}

TEST(BoardConfig, CommandGoodCommandsChangeTheirField) {
  BoardConfig c;
  EXPECT_EQ(run("mode line", &c), CommandResult::kOk);
  EXPECT_EQ(c.mode, rlink::Mode::kLine);
  EXPECT_EQ(run("MODE Target\r\n", &c), CommandResult::kOk);
  EXPECT_EQ(c.mode, rlink::Mode::kTarget);
  EXPECT_EQ(run("observer ekf", &c), CommandResult::kOk);
  EXPECT_EQ(c.observer, rlink::ObserverKind::kEkf);
  EXPECT_EQ(run("observer kf", &c), CommandResult::kOk);
  EXPECT_EQ(c.observer, rlink::ObserverKind::kKalman);
  EXPECT_EQ(run("observer locator", &c), CommandResult::kOk);
  EXPECT_EQ(c.observer, rlink::ObserverKind::kLocator);
  EXPECT_EQ(run("observer dead_reckoning", &c), CommandResult::kOk);
  EXPECT_EQ(c.observer, rlink::ObserverKind::kDeadReckoning);
  EXPECT_EQ(run("guidance seed", &c), CommandResult::kOk);
  EXPECT_EQ(c.guidance, Variant::kSeed);
  EXPECT_EQ(run("speed seed", &c), CommandResult::kOk);
  EXPECT_EQ(run("heading seed", &c), CommandResult::kOk);
  EXPECT_EQ(run("estimator seed", &c), CommandResult::kOk);
  EXPECT_EQ(run("control seed", &c), CommandResult::kOk);
  EXPECT_EQ(c.speed, Variant::kSeed);
  EXPECT_EQ(c.control, Variant::kSeed);
  EXPECT_EQ(run("variants default", &c), CommandResult::kOk);
  EXPECT_EQ(c.guidance, Variant::kDefault);
  EXPECT_EQ(c.speed, Variant::kDefault);
  EXPECT_EQ(c.heading, Variant::kDefault);
  EXPECT_EQ(c.estimator, Variant::kDefault);
  EXPECT_EQ(c.control, Variant::kDefault);
  EXPECT_EQ(run("env outdoor", &c), CommandResult::kOk);
  EXPECT_EQ(c.environment, Environment::kOutdoor);
  EXPECT_EQ(run("  environment\tindoor  ", &c), CommandResult::kOk);
  EXPECT_EQ(c.environment, Environment::kIndoor);
}

TEST(BoardConfig, CommandTargetsAndOriginParseExactly) {
  BoardConfig c;
  EXPECT_EQ(run("target 4.0 0.0", &c), CommandResult::kOk);
  EXPECT_EQ(c.target_kind, TargetKind::kRelative);
  EXPECT_FLOAT_EQ(c.target_x_m, 4.0f);
  EXPECT_FLOAT_EQ(c.target_y_m, 0.0f);
  EXPECT_EQ(run("target -2.5 +1.25", &c), CommandResult::kOk);
  EXPECT_FLOAT_EQ(c.target_x_m, -2.5f);
  EXPECT_FLOAT_EQ(c.target_y_m, 1.25f);
  EXPECT_EQ(run("target 3 .5", &c), CommandResult::kOk);
  EXPECT_FLOAT_EQ(c.target_x_m, 3.0f);
  EXPECT_FLOAT_EQ(c.target_y_m, 0.5f);
  EXPECT_EQ(run("target gps 50.3779123 -4.1268235", &c), CommandResult::kOk);
  EXPECT_EQ(c.target_kind, TargetKind::kGps);
  EXPECT_EQ(c.target_lat_e7, 503779123);
  EXPECT_EQ(c.target_lon_e7, -41268235);
  EXPECT_FLOAT_EQ(c.target_x_m, 3.0f);  // the relative target is kept for a later switch back
  EXPECT_EQ(run("origin -33.8688 151.2093", &c), CommandResult::kOk);
  EXPECT_EQ(c.origin_lat_e7, -338688000);
  EXPECT_EQ(c.origin_lon_e7, 1512093000);
  EXPECT_EQ(run("defaults", &c), CommandResult::kOk);
  expect_same(c, BoardConfig());
}

TEST(BoardConfig, CommandBadCommandsLeaveTheConfigUntouched) {
  struct Case {
    const char* line;
    CommandResult expected;
  };
  const Case cases[] = {
      {"", CommandResult::kEmpty},
      {"   \r\n", CommandResult::kEmpty},
      {"fly away", CommandResult::kUnknownCommand},
      {"modes target", CommandResult::kUnknownCommand},
      {"mode", CommandResult::kMissingArgument},
      {"mode lines", CommandResult::kBadArgument},
      {"mode line now", CommandResult::kTooManyArguments},
      {"observer ukf", CommandResult::kBadArgument},
      {"guidance fancy", CommandResult::kBadArgument},
      {"env space", CommandResult::kBadArgument},
      {"target", CommandResult::kMissingArgument},
      {"target 4.0", CommandResult::kMissingArgument},
      {"target 4.0 0.0 1.0", CommandResult::kTooManyArguments},
      {"target four 0", CommandResult::kBadArgument},
      {"target 4.0.0 0", CommandResult::kBadArgument},
      {"target 4e3 0", CommandResult::kBadArgument},
      {"target - 0", CommandResult::kBadArgument},
      {"target 1000 0", CommandResult::kOutOfRange},
      {"target 0 -327.5", CommandResult::kOutOfRange},
      {"target 99999999999 0", CommandResult::kBadArgument},
      {"target gps 91 0", CommandResult::kOutOfRange},
      {"target gps 45", CommandResult::kMissingArgument},
      {"target gps 45 181", CommandResult::kOutOfRange},
      {"origin 50.3", CommandResult::kMissingArgument},
      {"origin 50.3 x", CommandResult::kBadArgument},
      {"defaults now", CommandResult::kTooManyArguments},
      {"a b c d e f", CommandResult::kTooManyArguments},
  };
  for (const Case& k : cases) {
    BoardConfig c = non_default();
    EXPECT_EQ(run(k.line, &c), k.expected) << "'" << k.line << "'";
    expect_same(c, non_default());
  }
  BoardConfig c;
  EXPECT_EQ(apply_command(nullptr, &c), CommandResult::kEmpty);
  EXPECT_STREQ(rover::app::command_result_name(CommandResult::kOutOfRange), "out_of_range");
}

TEST(BoardConfig, CommandLengthBoundsTheLine) {
  BoardConfig c;
  const char text[] = "mode lineXXXX";
  EXPECT_EQ(apply_command(text, 9, &c), CommandResult::kOk);  // "mode line" only
  EXPECT_EQ(c.mode, rlink::Mode::kLine);
  const std::string with_nul("mode target\0garbage", 19);
  EXPECT_EQ(apply_command(with_nul.data(), with_nul.size(), &c), CommandResult::kOk);  // stops at NUL
  EXPECT_EQ(c.mode, rlink::Mode::kTarget);
}

TEST(BoardConfig, NamesMatchTheCommandWords) {
  BoardConfig c;
  for (rlink::ObserverKind o : {rlink::ObserverKind::kDeadReckoning, rlink::ObserverKind::kKalman,
                               rlink::ObserverKind::kEkf, rlink::ObserverKind::kLocator}) {
    const std::string line = std::string("observer ") + rover::app::observer_name(o);
    ASSERT_EQ(run(line.c_str(), &c), CommandResult::kOk);
    EXPECT_EQ(c.observer, o);
  }
  EXPECT_STREQ(rover::app::mode_name(rlink::Mode::kLine), "line");
  EXPECT_STREQ(rover::app::variant_name(Variant::kSeed), "seed");
  EXPECT_STREQ(rover::app::environment_name(Environment::kOutdoor), "outdoor");
}

// The *_flash twins (flash strings on the AVR) spell every value, in range or not, the same.
TEST(BoardConfig, FlashNamesEqualRamNames) {
  namespace a = rover::app;
  for (int v = 0; v < 12; ++v) {
    const uint8_t u = static_cast<uint8_t>(v);
    EXPECT_STREQ(a::config_status_name_flash(static_cast<ConfigStatus>(u)),
                 a::config_status_name(static_cast<ConfigStatus>(u)));
    EXPECT_STREQ(a::command_result_name_flash(static_cast<CommandResult>(u)),
                 a::command_result_name(static_cast<CommandResult>(u)));
    EXPECT_STREQ(a::mode_name_flash(static_cast<rlink::Mode>(u)), a::mode_name(static_cast<rlink::Mode>(u)));
    EXPECT_STREQ(a::observer_name_flash(static_cast<rlink::ObserverKind>(u)),
                 a::observer_name(static_cast<rlink::ObserverKind>(u)));
    EXPECT_STREQ(a::variant_name_flash(static_cast<Variant>(u)), a::variant_name(static_cast<Variant>(u)));
    EXPECT_STREQ(a::environment_name_flash(static_cast<Environment>(u)),
                 a::environment_name(static_cast<Environment>(u)));
  }
  EXPECT_STREQ(a::mode_name(static_cast<rlink::Mode>(7)), "target");  // out of range: the old fallbacks
  EXPECT_STREQ(a::variant_name(static_cast<Variant>(7)), "default");
  EXPECT_STREQ(a::environment_name(static_cast<Environment>(7)), "indoor");
  EXPECT_STREQ(a::observer_name(static_cast<rlink::ObserverKind>(7)), "unknown");
}
