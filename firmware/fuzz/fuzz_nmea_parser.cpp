// SPDX-License-Identifier: MIT
// libFuzzer target for rover::sensing::NmeaParser: feeds every input byte and checks the
// invariants the rest of the firmware relies on. Any violation aborts (reported as a crash).
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmath>

#include "rover/sensing/geodetic.h"
#include "rover/sensing/nmea_parser.h"

using rover::sensing::GeodeticConverter;
using rover::sensing::GeoPoint;
using rover::sensing::NmeaCounters;
using rover::sensing::NmeaDate;
using rover::sensing::NmeaParser;
using rover::sensing::NmeaParserParams;
using rover::sensing::NmeaSentence;
using rover::sensing::NmeaTime;

namespace {

#define FUZZ_CHECK(cond)                                                 \
  do {                                                                   \
    if (!(cond)) {                                                       \
      fprintf(stderr, "invariant failed: %s (line %d)\n", #cond, __LINE__); \
      abort();                                                           \
    }                                                                    \
  } while (0)

void check_point(GeoPoint p) {
  FUZZ_CHECK(p.lat_e7 >= -900000000 && p.lat_e7 <= 900000000);
  FUZZ_CHECK(p.lon_e7 > -1800000000 && p.lon_e7 <= 1800000000);
}

void check_time(const NmeaTime& t) {
  if (!t.valid) return;
  FUZZ_CHECK(t.hour < 24 && t.minute < 60 && t.second <= 60 && t.millisecond < 1000);
}

void check_date(const NmeaDate& d) {
  if (!d.valid) return;
  FUZZ_CHECK(d.day >= 1 && d.day <= 31 && d.month >= 1 && d.month <= 12);
}

// A float field is either NaN (empty) or a finite number.
void check_float(float v) { FUZZ_CHECK(std::isnan(v) || std::isfinite(v)); }

void check_counters_monotone(const NmeaCounters& a, const NmeaCounters& b) {
  FUZZ_CHECK(b.accepted >= a.accepted && b.checksum >= a.checksum && b.malformed >= a.malformed);
  FUZZ_CHECK(b.overlong >= a.overlong && b.missing_checksum >= a.missing_checksum);
  FUZZ_CHECK(b.unsupported >= a.unsupported && b.truncated >= a.truncated && b.noise_bytes >= a.noise_bytes);
}

uint32_t total(const NmeaCounters& c) {
  return c.accepted + c.checksum + c.malformed + c.overlong + c.missing_checksum + c.unsupported +
         c.truncated + c.noise_bytes;
}

void check_state(const NmeaParser& p) {
  check_point(p.gga().position);
  check_point(p.rmc().position);
  check_point(p.gll().position);
  check_point(p.gns().position);
  check_point(p.fix().position);
  check_time(p.gga().time);
  check_time(p.rmc().time);
  check_time(p.gll().time);
  check_time(p.gns().time);
  check_time(p.zda().time);
  check_time(p.fix().time);
  check_date(p.rmc().date);
  check_date(p.zda().date);
  check_date(p.fix().date);
  FUZZ_CHECK(p.gga().quality <= 9);
  FUZZ_CHECK(p.gsa().fix_type <= 3 && p.gsa().satellites_used <= 12);
  const float floats[] = {p.gga().hdop, p.gga().altitude_m, p.gga().geoid_separation_m, p.rmc().speed_m_s,
                          p.rmc().course_deg, p.rmc().magnetic_variation_deg, p.vtg().speed_m_s,
                          p.vtg().course_deg, p.gsa().pdop, p.gsa().hdop, p.gsa().vdop, p.gns().hdop,
                          p.fix().speed_m_s, p.fix().hdop};
  for (const float v : floats) check_float(v);
  if (p.fix().valid) FUZZ_CHECK(p.fix().position_updates > 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  NmeaParser parser;
  // A second parser with a length limit taken from the input explores the overlong path.
  NmeaParserParams params;
  params.max_sentence_chars = size > 0 ? data[0] : 0;
  NmeaParser limited(params);
  FUZZ_CHECK(limited.params().max_sentence_chars <= NmeaParser::kBufferSize);

  GeodeticConverter geo;
  bool origin_set = false;
  for (size_t i = 0; i < size; ++i) {
    const NmeaCounters before = parser.counters();
    const uint32_t updates_before = parser.fix().position_updates;
    const NmeaSentence s = parser.feed(data[i]);
    const NmeaCounters& after = parser.counters();
    check_counters_monotone(before, after);
    // One byte completes at most one event, and '$' may close a truncated one.
    FUZZ_CHECK(total(after) - total(before) <= 1u);
    FUZZ_CHECK((s != NmeaSentence::kNone) == (after.accepted == before.accepted + 1));
    FUZZ_CHECK(parser.fix().position_updates - updates_before <= 1u);
    if (s != NmeaSentence::kNone) {
      check_state(parser);
      if (parser.fix().valid) {
        if (!origin_set) {
          geo.set_origin(parser.fix().position);
          origin_set = true;
        }
        const rover::math::Vec2 v = geo.to_local(parser.fix().position);
        FUZZ_CHECK(std::isfinite(v.x) && std::isfinite(v.y));
        check_point(geo.to_geodetic(v));
      }
    }
    limited.feed(data[i]);
  }
  parser.flush();
  limited.flush();
  check_state(parser);
  check_state(limited);

  // Bulk feeding is the same machine: identical counters and data.
  NmeaParser bulk;
  bulk.feed_buffer(data, size);
  bulk.flush();
  const NmeaCounters& a = parser.counters();
  const NmeaCounters& b = bulk.counters();
  FUZZ_CHECK(a.accepted == b.accepted && a.checksum == b.checksum && a.malformed == b.malformed &&
             a.overlong == b.overlong && a.missing_checksum == b.missing_checksum &&
             a.unsupported == b.unsupported && a.truncated == b.truncated && a.noise_bytes == b.noise_bytes);
  FUZZ_CHECK(bulk.fix().position.lat_e7 == parser.fix().position.lat_e7 &&
             bulk.fix().position.lon_e7 == parser.fix().position.lon_e7);
  return 0;
}
