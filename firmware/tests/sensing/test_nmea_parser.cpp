// SPDX-License-Identifier: MIT
#include "rover/sensing/nmea_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using rover::sensing::GeoPoint;
using rover::sensing::NmeaCounters;
using rover::sensing::NmeaParser;
using rover::sensing::NmeaParserParams;
using rover::sensing::NmeaSentence;
using rover::sensing::NmeaTalker;

namespace {

// "$" body "*hh" + line end, with the right checksum.
std::string sentence(const std::string& body, const char* eol = "\r\n") {
  unsigned sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  char hex[4];
  std::snprintf(hex, sizeof hex, "%02X", sum);
  return "$" + body + "*" + hex + eol;
}

std::vector<NmeaSentence> feed(NmeaParser& p, const std::string& bytes) {
  std::vector<NmeaSentence> out;
  for (char c : bytes) {
    const NmeaSentence s = p.feed(static_cast<uint8_t>(c));
    if (s != NmeaSentence::kNone) out.push_back(s);
  }
  return out;
}

double deg(int32_t e7) { return static_cast<double>(e7) * 1e-7; }

const std::string kGga = "GPGGA,123519.25,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,";
const std::string kRmc = "GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W";

}  // namespace

TEST(NmeaParser, ParsesGgaFields) {
  NmeaParser p;
  const auto ev = feed(p, sentence(kGga));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0], NmeaSentence::kGga);
  const auto& g = p.gga();
  EXPECT_EQ(g.talker, NmeaTalker::kGp);
  EXPECT_TRUE(g.time.valid);
  EXPECT_EQ(g.time.hour, 12);
  EXPECT_EQ(g.time.minute, 35);
  EXPECT_EQ(g.time.second, 19);
  EXPECT_EQ(g.time.millisecond, 250);
  ASSERT_TRUE(g.has_position);
  // 48 deg 07.038' = 48.1173 deg; 11 deg 31.000' = 11.516666.. deg (rounded to nearest 1e-7).
  EXPECT_EQ(g.position.lat_e7, 481173000);
  EXPECT_EQ(g.position.lon_e7, 115166667);
  EXPECT_EQ(g.quality, 1);
  EXPECT_EQ(g.satellites, 8);
  EXPECT_FLOAT_EQ(g.hdop, 0.9f);
  EXPECT_FLOAT_EQ(g.altitude_m, 545.4f);
  EXPECT_FLOAT_EQ(g.geoid_separation_m, 46.9f);
  EXPECT_TRUE(p.fix().valid);
  EXPECT_EQ(p.fix().position.lat_e7, 481173000);
  EXPECT_EQ(p.fix().position_updates, 1u);
  EXPECT_EQ(p.counters().accepted, 1u);
  EXPECT_EQ(p.rejected(), 0u);
}

TEST(NmeaParser, ParsesRmcFields) {
  NmeaParser p;
  ASSERT_EQ(feed(p, sentence(kRmc)).size(), 1u);
  const auto& r = p.rmc();
  EXPECT_TRUE(r.status_valid);
  EXPECT_EQ(r.mode, '\0');
  EXPECT_TRUE(r.date.valid);
  EXPECT_EQ(r.date.year, 1994);
  EXPECT_EQ(r.date.month, 3);
  EXPECT_EQ(r.date.day, 23);
  EXPECT_NEAR(r.speed_m_s, 22.4f * 1852.0f / 3600.0f, 1e-4f);
  EXPECT_FLOAT_EQ(r.course_deg, 84.4f);
  EXPECT_FLOAT_EQ(r.magnetic_variation_deg, -3.1f);  // W is negative
  EXPECT_TRUE(p.fix().date.valid);
  EXPECT_NEAR(p.fix().speed_m_s, 11.5236f, 1e-3f);
}

TEST(NmeaParser, RmcVoidStatusIsNoFixAndKeepsLastGoodPosition) {
  NmeaParser p;
  feed(p, sentence(kGga));
  feed(p, sentence("GPRMC,123520,V,4000.000,N,00100.000,E,,,230394,,,N"));
  EXPECT_EQ(p.counters().accepted, 2u);
  EXPECT_FALSE(p.rmc().status_valid);
  EXPECT_TRUE(p.rmc().has_position);
  EXPECT_FALSE(p.fix().valid);
  EXPECT_EQ(p.fix().position.lat_e7, 481173000);  // the void position did not overwrite it
  EXPECT_EQ(p.fix().position_updates, 1u);
  EXPECT_TRUE(std::isnan(p.rmc().speed_m_s));
  EXPECT_TRUE(std::isnan(p.rmc().course_deg));
}

TEST(NmeaParser, ModeNMakesRmcInvalidEvenWithStatusA) {
  NmeaParser p;
  feed(p, sentence("GPRMC,123520,A,4000.000,N,00100.000,E,0.0,0.0,230394,,,N"));
  EXPECT_EQ(p.counters().accepted, 1u);
  EXPECT_FALSE(p.rmc().status_valid);
  EXPECT_EQ(p.rmc().mode, 'N');
}

TEST(NmeaParser, ParsesVtgGsaGllGnsZda) {
  NmeaParser p;
  feed(p, sentence("GNVTG,054.7,T,034.4,M,005.5,N,010.2,K,A"));
  EXPECT_FLOAT_EQ(p.vtg().course_deg, 54.7f);
  EXPECT_FLOAT_EQ(p.vtg().course_magnetic_deg, 34.4f);
  EXPECT_NEAR(p.vtg().speed_m_s, 5.5f * 1852.0f / 3600.0f, 1e-4f);
  EXPECT_EQ(p.vtg().mode, 'A');
  EXPECT_EQ(p.vtg().talker, NmeaTalker::kGn);

  feed(p, sentence("GPVTG,,T,,M,,N,36.0,K,A"));  // knots empty: km/h is used
  EXPECT_NEAR(p.vtg().speed_m_s, 10.0f, 1e-5f);
  EXPECT_TRUE(std::isnan(p.vtg().course_deg));

  feed(p, sentence("GNGSA,A,3,04,05,,09,12,,,24,,,,,2.5,1.3,2.1,1"));
  EXPECT_EQ(p.gsa().selection, 'A');
  EXPECT_EQ(p.gsa().fix_type, 3);
  EXPECT_EQ(p.gsa().satellites_used, 5);
  EXPECT_FLOAT_EQ(p.gsa().pdop, 2.5f);
  EXPECT_FLOAT_EQ(p.gsa().hdop, 1.3f);
  EXPECT_FLOAT_EQ(p.gsa().vdop, 2.1f);
  EXPECT_EQ(p.gsa().system_id, 1);

  feed(p, sentence("GLGLL,3751.65,S,14507.36,W,225444.5,A,D"));
  EXPECT_TRUE(p.gll().status_valid);
  EXPECT_EQ(p.gll().position.lat_e7, -378608333);
  EXPECT_EQ(p.gll().position.lon_e7, -1451226667);
  EXPECT_EQ(p.gll().time.millisecond, 500);
  EXPECT_EQ(p.gll().talker, NmeaTalker::kGl);

  feed(p, sentence("GNGNS,120213.000,5957.0062,N,01100.6429,E,NDD,11,1.3,168.9,39.5,,,V"));
  EXPECT_EQ(p.gns().quality, 2);  // first letter that is not N: D = differential
  EXPECT_EQ(p.gns().satellites, 11);
  EXPECT_FLOAT_EQ(p.gns().altitude_m, 168.9f);
  EXPECT_TRUE(p.fix().valid);
  EXPECT_EQ(p.fix().source, NmeaSentence::kGns);

  feed(p, sentence("GPZDA,201530.00,04,07,2002,00,00"));
  EXPECT_TRUE(p.zda().date.valid);
  EXPECT_EQ(p.zda().date.year, 2002);
  EXPECT_EQ(p.zda().date.month, 7);
  EXPECT_EQ(p.zda().date.day, 4);
  EXPECT_EQ(p.fix().date.year, 2002);
  EXPECT_EQ(p.fix().time.hour, 20);
  EXPECT_EQ(p.counters().accepted, 6u);
  EXPECT_EQ(p.rejected(), 0u);
}

TEST(NmeaParser, AcceptsAllTalkers) {
  const char* talkers[] = {"GP", "GN", "GL", "GA", "BD", "GB"};
  const NmeaTalker expected[] = {NmeaTalker::kGp, NmeaTalker::kGn, NmeaTalker::kGl,
                                 NmeaTalker::kGa, NmeaTalker::kBd, NmeaTalker::kGb};
  for (int i = 0; i < 6; ++i) {
    NmeaParser p;
    feed(p, sentence(std::string(talkers[i]) + kGga.substr(2)));
    EXPECT_EQ(p.counters().accepted, 1u) << talkers[i];
    EXPECT_EQ(p.gga().talker, expected[i]) << talkers[i];
  }
}

TEST(NmeaParser, SouthAndWestAreNegative) {
  NmeaParser p;
  feed(p, sentence("GPGGA,030719.000,3747.0873,S,17518.8938,E,1,08,1.1,59.9,M,23.7,M,,0000"));
  EXPECT_NEAR(deg(p.gga().position.lat_e7), -37.784788333, 1e-7);
  EXPECT_NEAR(deg(p.gga().position.lon_e7), 175.314896667, 1e-7);
  feed(p, sentence("GPGGA,030719.000,3747.0873,N,17518.8938,W,1,08,1.1,59.9,M,23.7,M,,0000"));
  EXPECT_NEAR(deg(p.gga().position.lat_e7), 37.784788333, 1e-7);
  EXPECT_NEAR(deg(p.gga().position.lon_e7), -175.314896667, 1e-7);
}

TEST(NmeaParser, KeepsCentimetreResolutionOfEightDecimalMinutes) {
  NmeaParser p;
  // 41 deg 34.49795459' = 41.574965909833 deg; 93 deg 45.03431408' = 93.750571901333 deg.
  feed(p, sentence("GNGGA,132819.60,4134.49795459,N,09345.03431408,W,2,10,0.9,278.161,M,-31.442,M,6.6,0133"));
  ASSERT_EQ(p.counters().accepted, 1u);
  EXPECT_EQ(p.gga().position.lat_e7, 415749659);
  EXPECT_EQ(p.gga().position.lon_e7, -937505719);
  EXPECT_EQ(p.gga().time.millisecond, 600);
  EXPECT_FLOAT_EQ(p.gga().geoid_separation_m, -31.442f);
  // 1e-7 deg = 6e-6 minute. Rounding to nearest uses the 8th decimal of the minutes:
  // 0.00000299' = 0.498e-7 deg -> 0, 0.00000300' = 0.5e-7 deg -> 1 (half up).
  feed(p, sentence("GPGLL,0000.00000299,N,00000.00000300,E,000000,A"));
  EXPECT_EQ(p.gll().position.lat_e7, 0);
  EXPECT_EQ(p.gll().position.lon_e7, 1);
}

TEST(NmeaParser, EmptyFieldsMeanNoFixAndNoPosition) {
  NmeaParser p;
  const auto ev = feed(p, sentence("GPGGA,,,,,,0,00,99.99,,,,,,"));
  ASSERT_EQ(ev.size(), 1u);
  const auto& g = p.gga();
  EXPECT_FALSE(g.time.valid);
  EXPECT_FALSE(g.has_position);
  EXPECT_EQ(g.quality, 0);
  EXPECT_EQ(g.satellites, 0);
  EXPECT_FLOAT_EQ(g.hdop, 99.99f);
  EXPECT_TRUE(std::isnan(g.altitude_m));
  EXPECT_TRUE(std::isnan(g.geoid_separation_m));
  EXPECT_FALSE(p.fix().valid);
  EXPECT_EQ(p.fix().position_updates, 0u);

  feed(p, sentence("GPRMC,,V,,,,,,,,,,N"));
  EXPECT_EQ(p.counters().accepted, 2u);
  EXPECT_FALSE(p.rmc().has_position);
  EXPECT_FALSE(p.rmc().date.valid);
  // Quality > 0 but no position is still no fix.
  feed(p, sentence("GPGGA,120000,,,,,1,05,1.0,,,,,,"));
  EXPECT_EQ(p.counters().accepted, 3u);
  EXPECT_FALSE(p.fix().valid);
}

TEST(NmeaParser, RejectsEverySingleBitFlip) {
  const std::string good = sentence(kGga);
  for (size_t i = 1; i + 2 < good.size(); ++i) {  // every char after '$' up to the line end
    for (int bit = 0; bit < 8; ++bit) {
      std::string bad = good;
      bad[i] = static_cast<char>(bad[i] ^ (1 << bit));
      // Hex digits are case-insensitive: A -> a in the checksum is the same checksum.
      if (i + 4 >= good.size() && std::tolower(bad[i]) == std::tolower(good[i])) continue;
      NmeaParser p;
      feed(p, bad);
      EXPECT_EQ(p.counters().accepted, 0u) << "flip of bit " << bit << " at " << i << ": " << bad;
      EXPECT_GE(p.rejected(), 1u);
    }
  }
  NmeaParser p;
  std::string bad = good;
  bad[10] = '9';  // a digit of the time
  feed(p, bad);
  EXPECT_EQ(p.counters().checksum, 1u);
  EXPECT_EQ(p.gga().talker, NmeaTalker::kNone);  // nothing applied
}

TEST(NmeaParser, ChecksumHexMayBeLowerCase) {
  int tried = 0;
  for (int k = 0; k < 100; ++k) {
    std::string s = sentence("GPGLL,4916." + std::to_string(10 + k) + ",N,12311.12,W,225444,A");
    const size_t star = s.find('*');
    if (s[star + 1] < 'A' && s[star + 2] < 'A') continue;  // no letter to lower-case
    s[star + 1] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[star + 1])));
    s[star + 2] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[star + 2])));
    NmeaParser p;
    feed(p, s);
    EXPECT_EQ(p.counters().accepted, 1u) << s;
    ++tried;
  }
  EXPECT_GT(tried, 5);
}

TEST(NmeaParser, CountsMissingAndBadlyPlacedChecksums) {
  NmeaParser p;
  feed(p, "$" + kGga + "\r\n");
  EXPECT_EQ(p.counters().missing_checksum, 1u);
  std::string s = sentence(kGga);
  feed(p, s.substr(0, s.size() - 3) + "\r\n");  // one hex digit only
  feed(p, s.substr(0, s.size() - 2) + "0\r\n");   // extra char after the checksum
  feed(p, s.substr(0, s.size() - 4) + "ZZ\r\n");  // not hex
  EXPECT_EQ(p.counters().checksum, 3u);
  EXPECT_EQ(p.counters().accepted, 0u);
}

TEST(NmeaParser, LineEndsCrLfLfAndCr) {
  NmeaParser p;
  feed(p, sentence(kGga, "\r\n") + sentence(kGga, "\n") + sentence(kGga, "\r") + sentence(kGga, "\n\n\r\r"));
  EXPECT_EQ(p.counters().accepted, 4u);
  EXPECT_EQ(p.rejected(), 0u);
  EXPECT_EQ(p.counters().noise_bytes, 0u);
}

TEST(NmeaParser, SplitAcrossFeedsIsTheSameAsWhole) {
  const std::string all = sentence(kGga) + sentence(kRmc);
  for (size_t cut = 0; cut <= all.size(); ++cut) {
    NmeaParser p;
    const auto* bytes = reinterpret_cast<const uint8_t*>(all.data());
    const uint16_t n1 = p.feed_buffer(bytes, cut);
    const uint16_t n2 = p.feed_buffer(bytes + cut, all.size() - cut);
    EXPECT_EQ(n1 + n2, 2) << "cut at " << cut;
    EXPECT_EQ(p.gga().position.lat_e7, 481173000);
    EXPECT_EQ(p.rmc().date.day, 23);
  }
}

TEST(NmeaParser, DollarRestartsAndCountsTheCutSentence) {
  NmeaParser p;
  const std::string s = sentence(kGga);
  const auto ev = feed(p, s.substr(0, 30) + s);  // cut mid-sentence, no line end
  EXPECT_EQ(ev.size(), 1u);
  EXPECT_EQ(p.counters().truncated, 1u);
  EXPECT_EQ(p.counters().accepted, 1u);
}

TEST(NmeaParser, BinaryNoiseAndNulBytesAreSurvived) {
  NmeaParser p;
  std::string noise;
  for (int i = 0; i < 256; ++i) {
    if (i != '$' && i != '!') noise.push_back(static_cast<char>(i));
  }
  std::string with_nul = sentence(kGga);
  with_nul[20] = '\0';
  feed(p, noise + sentence(kGga) + std::string(5, '\0') + with_nul + noise + sentence(kRmc));
  EXPECT_EQ(p.counters().accepted, 2u);
  EXPECT_EQ(p.counters().truncated, 1u);  // the one with a NUL inside
  EXPECT_GE(p.counters().noise_bytes, 2u * 250u);
  EXPECT_EQ(p.gga().position.lat_e7, 481173000);

  // Random bytes never crash it and never produce an out-of-range position.
  std::mt19937 rng(1234);
  NmeaParser q;
  std::string prefix = "$GPGGA,1";
  for (int round = 0; round < 2000; ++round) {
    std::string junk = prefix;
    const int n = static_cast<int>(rng() % 120);
    for (int i = 0; i < n; ++i) junk.push_back(static_cast<char>(rng() % 256));
    feed(q, junk);
    EXPECT_LE(std::abs(q.fix().position.lat_e7), 900000000);
  }
  feed(q, "\r\n" + sentence(kGga));
  EXPECT_EQ(q.gga().position.lat_e7, 481173000);
}

TEST(NmeaParser, OverlongIsRejectedAtTheConfiguredLimit) {
  // A valid sentence of exactly 96 characters after '$' (address, fields and "*hh").
  std::string body = "GPGGA,123519.25,4807.03800000,N,01131.00000000,E,1,08,0.9,545.4,M,46.9,M,";
  while (body.size() < 93) body += "0";
  ASSERT_EQ(sentence(body).size(), 1u + 96u + 2u);
  {
    NmeaParser p;
    feed(p, sentence(body));
    EXPECT_EQ(p.counters().accepted, 1u);
  }
  {
    NmeaParser p;
    feed(p, sentence(body + "0"));
    EXPECT_EQ(p.counters().overlong, 1u);
    EXPECT_EQ(p.counters().accepted, 0u);
    // Recovers on the next sentence.
    feed(p, sentence(kGga));
    EXPECT_EQ(p.counters().accepted, 1u);
    EXPECT_EQ(p.counters().overlong, 1u);
  }
  {
    NmeaParserParams params;
    params.max_sentence_chars = 82 - 3;  // the standard's limit
    NmeaParser p(params);
    feed(p, sentence(body));
    EXPECT_EQ(p.counters().overlong, 1u);
    feed(p, sentence(kGga));
    EXPECT_EQ(p.counters().accepted, 1u);
  }
  {
    NmeaParser p;
    feed(p, "$GPGGA," + std::string(10000, '1') + "\r\n");  // a very long line stays one rejection
    EXPECT_EQ(p.counters().overlong, 1u);
    EXPECT_EQ(p.counters().noise_bytes, 0u);
  }
}

TEST(NmeaParser, UnsupportedSentencesAreCountedAndSkippedWhateverTheirLength) {
  NmeaParser p;
  feed(p, sentence("GPGSV,3,1,11,14,86,335,41,22,54,049,36,24,54,134,38,51,48,161,31"));
  feed(p, sentence("PMTK001,604,3"));
  feed(p, sentence("GQGGA" + kGga.substr(5)));  // QZSS talker
  feed(p, "$PSTI,030," + std::string(200, 'x') + "\r\n");
  feed(p, sentence("GPTXT,01,01,02,u-blox ag - www.u-blox.com"));
  EXPECT_EQ(p.counters().unsupported, 5u);
  EXPECT_EQ(p.counters().overlong, 0u);
  EXPECT_EQ(p.counters().accepted, 0u);
}

TEST(NmeaParser, MalformedFieldsAreRejectedWithoutSideEffects) {
  const char* bad[] = {
      "GPGGA,123519,4860.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",    // minutes 60
      "GPGGA,123519,9100.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",    // latitude 91
      "GPGGA,123519,4807.038,N,18100.000,E,1,08,0.9,545.4,M,46.9,M,,",    // longitude 181
      "GPGGA,123519,4807.038,X,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",    // hemisphere
      "GPGGA,123519,4807.038,,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",     // hemisphere missing
      "GPGGA,123519,,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",            // latitude missing
      "GPGGA,123519,48O7.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",    // letter O
      "GPGGA,123519,4807.0.38,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",   // two dots
      "GPGGA,253519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",    // hour 25
      "GPGGA,1235,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",      // short time
      "GPGGA,123519,4807.038,N,01131.000,E,A,08,0.9,545.4,M,46.9,M,,",    // quality letter
      "GPGGA,123519,4807.038,N,01131.000,E,1,08,x.9,545.4,M,46.9,M,,",    // HDOP
      "GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9",                     // too few fields
      "GPRMC,123519,Q,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W", // status
      "GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,321394,003.1,W", // day 32
      "GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,231394,003.1,W", // month 13
      "GPGSA,A,4,,,,,,,,,,,,,1.0,1.0,1.0",                                 // fix type 4
      "GPZDA,201530.00,04,13,2002,00,00",                                  // month 13
      "GPgGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",    // lower-case address
      "",                                                                  // empty address
  };
  NmeaParser p;
  feed(p, sentence(kGga));
  for (const char* b : bad) {
    feed(p, sentence(b));
  }
  EXPECT_EQ(p.counters().malformed, sizeof bad / sizeof bad[0]);
  EXPECT_EQ(p.counters().accepted, 1u);
  EXPECT_EQ(p.gga().position.lat_e7, 481173000);
  EXPECT_EQ(p.gga().time.millisecond, 250);
  EXPECT_FALSE(p.rmc().date.valid);
}

TEST(NmeaParser, FlushCountsAPartialSentenceAndResetClears) {
  NmeaParser p;
  feed(p, sentence(kGga) + "$GPGGA,0125");
  p.flush();
  EXPECT_EQ(p.counters().truncated, 1u);
  p.flush();
  EXPECT_EQ(p.counters().truncated, 1u);
  p.reset();
  EXPECT_EQ(p.counters().accepted, 0u);
  EXPECT_EQ(p.counters().truncated, 0u);
  EXPECT_FALSE(p.gga().has_position);
}

TEST(NmeaParser, LongitudeOnTheAntimeridianIsPositive) {
  NmeaParser p;
  feed(p, sentence("GPGLL,0000.000,N,18000.000,W,000000,A"));
  EXPECT_EQ(p.gll().position.lon_e7, 1800000000);
}

// ---------------------------------------------------------------------------------------------
// Real receiver logs (gpsd regression suite) and gpsd's own decoding of them (.chk).

namespace {

std::string data_dir() { return std::string(MEGAROVER_SOURCE_DIR) + "/../shared/data/nmea"; }

bool read_file(const std::string& path, std::string* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  *out = ss.str();
  return true;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::string line;
  std::istringstream ss(text);
  while (std::getline(ss, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.push_back(line);
  }
  return out;
}

// gpsd's test logs start with '#' comment lines; a receiver never sends them.
std::string strip_comments(const std::string& log) {
  std::string out;
  size_t pos = 0;
  while (pos < log.size()) {
    size_t end = log.find('\n', pos);
    end = end == std::string::npos ? log.size() : end + 1;
    if (log[pos] != '#') out.append(log, pos, end - pos);
    pos = end;
  }
  return out;
}

bool json_number(const std::string& json, const char* key, double* v) {
  const std::string k = std::string("\"") + key + "\":";
  const size_t at = json.find(k);
  if (at == std::string::npos) return false;
  *v = std::strtod(json.c_str() + at + k.size(), nullptr);
  return true;
}

bool json_string(const std::string& json, const char* key, std::string* v) {
  const std::string k = std::string("\"") + key + "\":\"";
  const size_t at = json.find(k);
  if (at == std::string::npos) return false;
  const size_t end = json.find('"', at + k.size());
  *v = json.substr(at + k.size(), end - at - k.size());
  return true;
}

const char* kLogs[] = {"bt-q818.log",     "bu353s4.log",  "firefly-II.log", "furuno_gl_ga.log",
                       "garmin-10x.log",  "holux-gm-210.log", "neo-m8n.log", "nmea-rtk.log",
                       "polarx2.log",     "quectel-L70.log",  "skytraq-fix.log", "ublox-lea-5h.log"};

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
long days_from_civil(int y, int m, int d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

bool is_supported(const std::string& s) {
  if (s.size() < 6 || s[0] != '$') return false;
  const std::string t = s.substr(1, 2), f = s.substr(3, 3);
  const bool talker = t == "GP" || t == "GN" || t == "GL" || t == "GA" || t == "BD" || t == "GB";
  const bool type = f == "GGA" || f == "RMC" || f == "VTG" || f == "GSA" || f == "GLL" || f == "GNS" || f == "ZDA";
  return talker && type;
}

#define SKIP_WITHOUT_DATA()                                                                  \
  do {                                                                                       \
    std::string probe;                                                                       \
    if (!read_file(data_dir() + "/README.md", &probe))                                       \
      GTEST_SKIP() << "NMEA receiver logs not found in " << data_dir()                       \
                   << " (the shared data folder is outside the repository)";                 \
  } while (0)

}  // namespace

TEST(NmeaParser, EveryRealLogParsesRawAndWithoutComments) {
  SKIP_WITHOUT_DATA();
  for (const char* name : kLogs) {
    std::string log;
    ASSERT_TRUE(read_file(data_dir() + "/" + name, &log)) << name;
    NmeaParser raw, clean;
    raw.feed_buffer(reinterpret_cast<const uint8_t*>(log.data()), log.size());
    raw.flush();
    const std::string stripped = strip_comments(log);
    clean.feed_buffer(reinterpret_cast<const uint8_t*>(stripped.data()), stripped.size());
    clean.flush();
    // Comment lines only add noise; they never swallow or break a sentence.
    EXPECT_EQ(raw.counters().accepted, clean.counters().accepted) << name;
    EXPECT_GT(clean.counters().accepted, 0u) << name;
    EXPECT_EQ(clean.counters().overlong, 0u) << name;
    EXPECT_EQ(clean.counters().malformed, 0u) << name;
    EXPECT_EQ(clean.counters().truncated, 0u) << name;
    EXPECT_EQ(clean.counters().noise_bytes, 0u) << name;
    const NmeaCounters& c = clean.counters();
    std::printf("  %-17s accepted %3u unsupported %3u checksum %2u missing %u\n", name,
                static_cast<unsigned>(c.accepted), static_cast<unsigned>(c.unsupported),
                static_cast<unsigned>(c.checksum), static_cast<unsigned>(c.missing_checksum));
  }
}

TEST(NmeaParser, FireflyHas23BadChecksumGgaAndHoluxATruncatedGga) {
  SKIP_WITHOUT_DATA();
  std::string log;
  ASSERT_TRUE(read_file(data_dir() + "/firefly-II.log", &log));
  {
    NmeaParser p;
    int gga = 0, rmc = 0, zda = 0;
    for (const NmeaSentence s : feed(p, strip_comments(log))) {
      gga += s == NmeaSentence::kGga;
      rmc += s == NmeaSentence::kRmc;
      zda += s == NmeaSentence::kZda;
    }
    EXPECT_EQ(p.counters().checksum, 23u);
    EXPECT_EQ(gga, 0);
    EXPECT_EQ(rmc, 23);
    EXPECT_EQ(zda, 23);
    EXPECT_EQ(p.rejected(), 23u);
  }
  ASSERT_TRUE(read_file(data_dir() + "/holux-gm-210.log", &log));
  {
    NmeaParser p;
    feed(p, strip_comments(log));
    EXPECT_EQ(p.counters().missing_checksum, 1u);  // the last GGA, cut mid-field
    EXPECT_EQ(p.counters().checksum, 0u);
    EXPECT_EQ(p.gga().time.second, 29);  // the last complete GGA is 01:25:29.562
    EXPECT_EQ(p.gga().time.millisecond, 562);
  }
}

// For each TPV report with lat/lon in the .chk, compare it with our decoding of the last
// position sentence (GGA, RMC, GLL, GNS) before it; gpsd repeats every sentence it accepted.
TEST(NmeaParser, FixesAgreeWithGpsdOnEveryRealLog) {
  SKIP_WITHOUT_DATA();
  int total_compared = 0;
  for (const char* name : kLogs) {
    std::string chk;
    ASSERT_TRUE(read_file(data_dir() + "/" + name + ".chk", &chk)) << name;
    NmeaParser p;
    bool have_pos = false;
    GeoPoint pos;
    int compared = 0, agreed = 0, times = 0, times_agreed = 0, supported = 0, tpv = 0, dates = 0,
        dates_rollover = 0;
    double worst = 0.0;
    for (const std::string& line : lines_of(chk)) {
      if (line.empty()) continue;
      if (line[0] == '$' || line[0] == '!') {
        const uint32_t before = p.counters().accepted;
        feed(p, line + "\r\n");
        if (is_supported(line)) {
          ++supported;
          EXPECT_EQ(p.counters().accepted, before + 1) << name << ": we rejected " << line;
        }
        const std::string f = line.substr(3, 3);
        if (f == "GGA" && p.gga().has_position) { have_pos = true; pos = p.gga().position; }
        if (f == "RMC" && p.rmc().has_position) { have_pos = true; pos = p.rmc().position; }
        if (f == "GLL" && p.gll().has_position) { have_pos = true; pos = p.gll().position; }
        if (f == "GNS" && p.gns().has_position) { have_pos = true; pos = p.gns().position; }
        continue;
      }
      if (line.find("\"class\":\"TPV\"") == std::string::npos) continue;
      ++tpv;
      double lat = 0, lon = 0;
      if (json_number(line, "lat", &lat) && json_number(line, "lon", &lon) && have_pos) {
        ++compared;
        const double err = std::max(std::fabs(deg(pos.lat_e7) - lat), std::fabs(deg(pos.lon_e7) - lon));
        worst = std::max(worst, err);
        // Our resolution is 1e-7 deg (rounded to nearest), gpsd prints 9 decimals.
        if (err <= 1e-7) ++agreed;
        EXPECT_LE(err, 1e-7) << name << ": " << line;
      }
      std::string t;
      if (json_string(line, "time", &t) && t.size() >= 23 && p.fix().time.valid) {
        ++times;
        char ours[32];
        std::snprintf(ours, sizeof ours, "%02u:%02u:%02u.%03u", p.fix().time.hour, p.fix().time.minute,
                      p.fix().time.second, p.fix().time.millisecond);
        if (t.substr(11, 12) == ours) ++times_agreed;
        EXPECT_EQ(t.substr(11, 12), std::string(ours)) << name << ": " << line;
        if (p.fix().date.valid) {
          // gpsd moves dates it believes are before a GPS week-number rollover by 1024 weeks
          // (neo-m8n: 2015 -> 2034); the receiver's date is what we report.
          const long ours_days = days_from_civil(p.fix().date.year, p.fix().date.month, p.fix().date.day);
          const long gpsd_days = days_from_civil(std::atoi(t.substr(0, 4).c_str()), std::atoi(t.substr(5, 2).c_str()),
                                                 std::atoi(t.substr(8, 2).c_str()));
          ++dates;
          if (ours_days != gpsd_days) ++dates_rollover;
          EXPECT_EQ((gpsd_days - ours_days) % (1024 * 7), 0) << name << ": " << line;
        }
      }
    }
    // gpsd accepted every sentence in the .chk; we must accept every one of the types we parse.
    EXPECT_EQ(p.counters().accepted, static_cast<uint32_t>(supported)) << name;
    EXPECT_EQ(p.counters().checksum + p.counters().malformed + p.counters().missing_checksum, 0u) << name;
    std::printf("  %-17s TPV %3d  lat/lon %3d/%3d agree (worst %.1e deg)  time %3d/%3d  date %3d (%d +1024 wk)\n",
                name, tpv, agreed, compared, worst, times_agreed, times, dates, dates_rollover);
    total_compared += compared;
  }
  EXPECT_GT(total_compared, 300);
}
