// SPDX-License-Identifier: MIT
#include "rover/app/board_config.h"

#include <math.h>
#include <string.h>

#include "rover/log/fixed_text.h"
#include "rover/util/byte_codec.h"
#include "rover/util/crc8.h"
#include "rover/util/flash.h"

namespace rover {
namespace app {

namespace {

constexpr uint8_t kMagic0 = 'M';
constexpr uint8_t kMagic1 = 'R';
constexpr uint8_t kVariantBitsUsed = 0x1Fu;
// magic, version, five enum/bit bytes, two f32 targets, four i32 positions, CRC.
static_assert(kConfigSize == 2u + 1u + 5u + 2u * 4u + 4u * 4u + 1u, "kConfigSize matches the documented layout");
constexpr int32_t kMaxLatE7 = 900000000;
constexpr int32_t kMaxLonE7 = 1800000000;

bool lat_ok(int32_t lat_e7) { return lat_e7 >= -kMaxLatE7 && lat_e7 <= kMaxLatE7; }
bool lon_ok(int32_t lon_e7) { return lon_e7 >= -kMaxLonE7 && lon_e7 <= kMaxLonE7; }
bool target_ok(float v_m) { return !isnan(v_m) && v_m >= -kMaxTargetM && v_m <= kMaxTargetM; }

uint8_t variant_bits(const BoardConfig& c) {
  uint8_t b = 0;
  if (c.guidance == Variant::kDefault) b = static_cast<uint8_t>(b | 0x01u);
  if (c.speed == Variant::kDefault) b = static_cast<uint8_t>(b | 0x02u);
  if (c.heading == Variant::kDefault) b = static_cast<uint8_t>(b | 0x04u);
  if (c.estimator == Variant::kDefault) b = static_cast<uint8_t>(b | 0x08u);
  if (c.control == Variant::kDefault) b = static_cast<uint8_t>(b | 0x10u);
  return b;
}

Variant bit_variant(uint8_t bits, uint8_t mask) { return (bits & mask) != 0 ? Variant::kDefault : Variant::kSeed; }

// ---- command line tokens ----

constexpr uint8_t kMaxWords = 5;

struct Word {
  const char* text;
  uint8_t len;
};

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

/// Case-insensitive match of a word against a lower-case keyword in flash (ROVER_PSTR).
bool word_is(const Word& w, const char* keyword) {
  for (uint8_t i = 0; i < w.len; ++i) {
    const char k = util::flash_char(keyword + i);
    if (k == '\0' || lower(w.text[i]) != k) return false;
  }
  return util::flash_char(keyword + w.len) == '\0';
}

/// Split into at most kMaxWords words; returns the count, or kMaxWords + 1 when there are more
/// (or a word is longer than 255 characters).
uint8_t split_words(const char* line, size_t len, Word* words) {
  uint8_t count = 0;
  size_t i = 0;
  while (i < len && line[i] != '\0') {
    if (is_space(line[i])) {
      ++i;
      continue;
    }
    const size_t start = i;
    while (i < len && line[i] != '\0' && !is_space(line[i])) ++i;
    if (count == kMaxWords || i - start > 255u) return static_cast<uint8_t>(kMaxWords + 1);
    words[count].text = line + start;
    words[count].len = static_cast<uint8_t>(i - start);
    ++count;
  }
  return count;
}

bool parse_variant(const Word& w, Variant* out) {
  if (word_is(w, ROVER_PSTR("default"))) {
    *out = Variant::kDefault;
    return true;
  }
  if (word_is(w, ROVER_PSTR("seed"))) {
    *out = Variant::kSeed;
    return true;
  }
  return false;
}

bool parse_observer(const Word& w, link::ObserverKind* out) {
  if (word_is(w, ROVER_PSTR("dead_reckoning")) || word_is(w, ROVER_PSTR("dr"))) {
    *out = link::ObserverKind::kDeadReckoning;
  } else if (word_is(w, ROVER_PSTR("kalman")) || word_is(w, ROVER_PSTR("kf"))) {
    *out = link::ObserverKind::kKalman;
  } else if (word_is(w, ROVER_PSTR("ekf"))) {
    *out = link::ObserverKind::kEkf;
  } else if (word_is(w, ROVER_PSTR("locator"))) {
    *out = link::ObserverKind::kLocator;
  } else {
    return false;
  }
  return true;
}

/// Two numbers with `decimals` kept; distinguishes malformed (kBadArgument) from count errors.
CommandResult parse_pair(const Word* words, uint8_t count, uint8_t first, uint8_t decimals, int32_t* a,
                         int32_t* b) {
  if (count < first + 2u) return CommandResult::kMissingArgument;
  if (count > first + 2u) return CommandResult::kTooManyArguments;
  if (!log::parse_fixed(words[first].text, words[first].len, decimals, a)) return CommandResult::kBadArgument;
  if (!log::parse_fixed(words[first + 1].text, words[first + 1].len, decimals, b)) return CommandResult::kBadArgument;
  return CommandResult::kOk;
}

CommandResult expect_count(uint8_t count, uint8_t wanted) {
  if (count < wanted) return CommandResult::kMissingArgument;
  if (count > wanted) return CommandResult::kTooManyArguments;
  return CommandResult::kOk;
}

CommandResult apply_words(const Word* w, uint8_t count, BoardConfig* c) {
  const Word& cmd = w[0];
  CommandResult r;
  if (word_is(cmd, ROVER_PSTR("defaults"))) {
    r = expect_count(count, 1);
    if (r == CommandResult::kOk) *c = util::flash_default<BoardConfig>();
    return r;
  }
  if (word_is(cmd, ROVER_PSTR("mode"))) {
    if ((r = expect_count(count, 2)) != CommandResult::kOk) return r;
    if (word_is(w[1], ROVER_PSTR("target"))) {
      c->mode = link::Mode::kTarget;
    } else if (word_is(w[1], ROVER_PSTR("line"))) {
      c->mode = link::Mode::kLine;
    } else {
      return CommandResult::kBadArgument;
    }
    return CommandResult::kOk;
  }
  if (word_is(cmd, ROVER_PSTR("observer"))) {
    if ((r = expect_count(count, 2)) != CommandResult::kOk) return r;
    return parse_observer(w[1], &c->observer) ? CommandResult::kOk : CommandResult::kBadArgument;
  }
  Variant* slot = nullptr;
  if (word_is(cmd, ROVER_PSTR("guidance"))) slot = &c->guidance;
  if (word_is(cmd, ROVER_PSTR("speed"))) slot = &c->speed;
  if (word_is(cmd, ROVER_PSTR("heading"))) slot = &c->heading;
  if (word_is(cmd, ROVER_PSTR("estimator"))) slot = &c->estimator;
  if (word_is(cmd, ROVER_PSTR("control"))) slot = &c->control;
  if (slot != nullptr) {
    if ((r = expect_count(count, 2)) != CommandResult::kOk) return r;
    return parse_variant(w[1], slot) ? CommandResult::kOk : CommandResult::kBadArgument;
  }
  if (word_is(cmd, ROVER_PSTR("variants"))) {
    if ((r = expect_count(count, 2)) != CommandResult::kOk) return r;
    Variant v;
    if (!parse_variant(w[1], &v)) return CommandResult::kBadArgument;
    c->guidance = c->speed = c->heading = c->estimator = c->control = v;
    return CommandResult::kOk;
  }
  if (word_is(cmd, ROVER_PSTR("env")) || word_is(cmd, ROVER_PSTR("environment"))) {
    if ((r = expect_count(count, 2)) != CommandResult::kOk) return r;
    if (word_is(w[1], ROVER_PSTR("indoor"))) {
      c->environment = Environment::kIndoor;
    } else if (word_is(w[1], ROVER_PSTR("outdoor"))) {
      c->environment = Environment::kOutdoor;
    } else {
      return CommandResult::kBadArgument;
    }
    return CommandResult::kOk;
  }
  if (word_is(cmd, ROVER_PSTR("target"))) {
    int32_t a = 0, b = 0;
    if (count >= 2 && word_is(w[1], ROVER_PSTR("gps"))) {
      if ((r = parse_pair(w, count, 2, 7, &a, &b)) != CommandResult::kOk) return r;
      if (!lat_ok(a) || !lon_ok(b)) return CommandResult::kOutOfRange;
      c->target_kind = TargetKind::kGps;
      c->target_lat_e7 = a;
      c->target_lon_e7 = b;
      return CommandResult::kOk;
    }
    if ((r = parse_pair(w, count, 1, 3, &a, &b)) != CommandResult::kOk) return r;
    const float x_m = static_cast<float>(a) * 0.001f;
    const float y_m = static_cast<float>(b) * 0.001f;
    if (!target_ok(x_m) || !target_ok(y_m)) return CommandResult::kOutOfRange;
    c->target_kind = TargetKind::kRelative;
    c->target_x_m = x_m;
    c->target_y_m = y_m;
    return CommandResult::kOk;
  }
  if (word_is(cmd, ROVER_PSTR("origin"))) {
    int32_t a = 0, b = 0;
    if ((r = parse_pair(w, count, 1, 7, &a, &b)) != CommandResult::kOk) return r;
    if (!lat_ok(a) || !lon_ok(b)) return CommandResult::kOutOfRange;
    c->origin_lat_e7 = a;
    c->origin_lon_e7 = b;
    return CommandResult::kOk;
  }
  return CommandResult::kUnknownCommand;
}

}  // namespace

// ---- names: one list per enum gives the RAM function and its flash twin (*_name_flash) ---------

#define ROVER_CONFIG_STATUS_NAMES(X)          \
  X(ConfigStatus::kOk, "ok")                  \
  X(ConfigStatus::kBadLength, "bad_length")   \
  X(ConfigStatus::kBadMagic, "bad_magic")     \
  X(ConfigStatus::kBadCrc, "bad_crc")         \
  X(ConfigStatus::kBadVersion, "bad_version") \
  X(ConfigStatus::kBadValue, "bad_value")
#define ROVER_COMMAND_RESULT_NAMES(X)                       \
  X(CommandResult::kOk, "ok")                               \
  X(CommandResult::kEmpty, "empty")                         \
  X(CommandResult::kUnknownCommand, "unknown_command")      \
  X(CommandResult::kBadArgument, "bad_argument")            \
  X(CommandResult::kMissingArgument, "missing_argument")    \
  X(CommandResult::kTooManyArguments, "too_many_arguments") \
  X(CommandResult::kOutOfRange, "out_of_range")
// For a value outside the enum, mode, variant and environment keep their old two-way choice
// (the fallback of ROVER_NAME_FUNCTIONS below: "target", "default", "indoor").
#define ROVER_MODE_NAMES(X) X(link::Mode::kTarget, "target") X(link::Mode::kLine, "line")
#define ROVER_OBSERVER_NAMES(X)                           \
  X(link::ObserverKind::kDeadReckoning, "dead_reckoning") \
  X(link::ObserverKind::kKalman, "kalman")                \
  X(link::ObserverKind::kEkf, "ekf")                      \
  X(link::ObserverKind::kLocator, "locator")
#define ROVER_VARIANT_NAMES(X) X(Variant::kSeed, "seed") X(Variant::kDefault, "default")
#define ROVER_ENVIRONMENT_NAMES(X) X(Environment::kIndoor, "indoor") X(Environment::kOutdoor, "outdoor")

bool config_valid(const BoardConfig& c) {
  return static_cast<uint8_t>(c.mode) <= static_cast<uint8_t>(link::Mode::kLine) &&
         static_cast<uint8_t>(c.observer) <= static_cast<uint8_t>(link::ObserverKind::kLocator) &&
         static_cast<uint8_t>(c.guidance) <= 1u && static_cast<uint8_t>(c.speed) <= 1u &&
         static_cast<uint8_t>(c.heading) <= 1u && static_cast<uint8_t>(c.estimator) <= 1u &&
         static_cast<uint8_t>(c.control) <= 1u &&
         static_cast<uint8_t>(c.environment) <= static_cast<uint8_t>(Environment::kOutdoor) &&
         static_cast<uint8_t>(c.target_kind) <= static_cast<uint8_t>(TargetKind::kGps) && target_ok(c.target_x_m) &&
         target_ok(c.target_y_m) && lat_ok(c.target_lat_e7) && lon_ok(c.target_lon_e7) && lat_ok(c.origin_lat_e7) &&
         lon_ok(c.origin_lon_e7);
}

ROVER_NAME_FUNCTIONS(config_status_name, ConfigStatus, ROVER_CONFIG_STATUS_NAMES, "unknown")

size_t encode_config(const BoardConfig& c, uint8_t* buf, size_t capacity) {
  if (buf == nullptr || capacity < kConfigSize || !config_valid(c)) return 0;
  util::ByteWriter w(buf, capacity);
  w.u8(kMagic0);
  w.u8(kMagic1);
  w.u8(kConfigVersion);
  w.u8(static_cast<uint8_t>(c.mode));
  w.u8(static_cast<uint8_t>(c.observer));
  w.u8(variant_bits(c));
  w.u8(static_cast<uint8_t>(c.environment));
  w.u8(static_cast<uint8_t>(c.target_kind));
  w.f32(c.target_x_m);
  w.f32(c.target_y_m);
  w.i32(c.target_lat_e7);
  w.i32(c.target_lon_e7);
  w.i32(c.origin_lat_e7);
  w.i32(c.origin_lon_e7);
  w.u8(util::crc8(buf, kConfigSize - 1u));
  return w.ok() && w.size() == kConfigSize ? kConfigSize : 0;
}

ConfigStatus decode_config(const uint8_t* buf, size_t len, BoardConfig* out) {
  if (buf == nullptr || len != kConfigSize) return ConfigStatus::kBadLength;
  if (buf[0] != kMagic0 || buf[1] != kMagic1) return ConfigStatus::kBadMagic;
  if (util::crc8(buf, kConfigSize - 1u) != buf[kConfigSize - 1u]) return ConfigStatus::kBadCrc;
  if (buf[2] != kConfigVersion) return ConfigStatus::kBadVersion;
  util::ByteReader r(buf + 3, kConfigSize - 4u);
  const uint8_t mode = r.u8();
  const uint8_t observer = r.u8();
  const uint8_t bits = r.u8();
  const uint8_t env = r.u8();
  const uint8_t kind = r.u8();
  if (mode > static_cast<uint8_t>(link::Mode::kLine) ||
      observer > static_cast<uint8_t>(link::ObserverKind::kLocator) || (bits & ~kVariantBitsUsed) != 0 ||
      env > static_cast<uint8_t>(Environment::kOutdoor) || kind > static_cast<uint8_t>(TargetKind::kGps)) {
    return ConfigStatus::kBadValue;
  }
  BoardConfig c = util::flash_default<BoardConfig>();
  c.mode = static_cast<link::Mode>(mode);
  c.observer = static_cast<link::ObserverKind>(observer);
  c.guidance = bit_variant(bits, 0x01u);
  c.speed = bit_variant(bits, 0x02u);
  c.heading = bit_variant(bits, 0x04u);
  c.estimator = bit_variant(bits, 0x08u);
  c.control = bit_variant(bits, 0x10u);
  c.environment = static_cast<Environment>(env);
  c.target_kind = static_cast<TargetKind>(kind);
  c.target_x_m = r.f32();
  c.target_y_m = r.f32();
  c.target_lat_e7 = r.i32();
  c.target_lon_e7 = r.i32();
  c.origin_lat_e7 = r.i32();
  c.origin_lon_e7 = r.i32();
  if (!r.ok() || !config_valid(c)) return ConfigStatus::kBadValue;
  *out = c;
  return ConfigStatus::kOk;
}

ROVER_NAME_FUNCTIONS(command_result_name, CommandResult, ROVER_COMMAND_RESULT_NAMES, "unknown")

CommandResult apply_command(const char* line, size_t len, BoardConfig* config) {
  if (line == nullptr || config == nullptr) return CommandResult::kEmpty;
  Word words[kMaxWords];
  const uint8_t count = split_words(line, len, words);
  if (count == 0) return CommandResult::kEmpty;
  if (count > kMaxWords) return CommandResult::kTooManyArguments;
  BoardConfig candidate = *config;
  const CommandResult r = apply_words(words, count, &candidate);
  if (r == CommandResult::kOk) *config = candidate;
  return r;
}

CommandResult apply_command(const char* line, BoardConfig* config) {
  return apply_command(line, line == nullptr ? 0 : strlen(line), config);
}

ROVER_NAME_FUNCTIONS(mode_name, link::Mode, ROVER_MODE_NAMES, "target")
ROVER_NAME_FUNCTIONS(observer_name, link::ObserverKind, ROVER_OBSERVER_NAMES, "unknown")
ROVER_NAME_FUNCTIONS(variant_name, Variant, ROVER_VARIANT_NAMES, "default")
ROVER_NAME_FUNCTIONS(environment_name, Environment, ROVER_ENVIRONMENT_NAMES, "indoor")

}  // namespace app
}  // namespace rover
