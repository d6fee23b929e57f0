// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "rover/sensing/geodetic.h"
#include "rover/sensing/nmea_parser.h"
#include "sim/sensors/sensor_suite.h"
#include "sim/tests/sensor_test_util.h"

using rover::app::SensorInputs;
using rover::sensing::GeodeticConverter;
using rover::sensing::NmeaParser;
using rover::sensing::NmeaSentence;
using rover::sim::PlantState;
using rover::sim::SensorFaults;
using rover::sim::SensorNoise;
using rover::sim::SensorSuite;
using rover::sim::World;
using rover::sim::testing::quiet_noise;

namespace {

World outdoor() {
  World w;
  w.has_gps_origin = true;
  return w;
}

struct Fix {
  double t_s;
  bool valid;
  double x_m, y_m;  // parsed fix in the local frame (valid only)
};

// Tick the suite every step_us for duration_s with the robot at `pose`, feed every GPS byte to the
// firmware's parser and collect the fixes (one per position update).
std::vector<Fix> run_gps(SensorSuite* suite, const World& w, double duration_s, PlantState pose = PlantState(),
                         uint64_t step_us = 1000, NmeaParser* parser_out = nullptr, std::string* bytes = nullptr,
                         double speed_x_m_s = 0.0) {
  NmeaParser local;
  NmeaParser& parser = parser_out ? *parser_out : local;
  rover::sensing::GeodeticParams gp;
  gp.origin_lat_e7 = static_cast<int32_t>(std::llround(w.origin_lat_deg * 1e7));
  gp.origin_lon_e7 = static_cast<int32_t>(std::llround(w.origin_lon_deg * 1e7));
  GeodeticConverter conv(gp);
  std::vector<Fix> fixes;
  SensorInputs in;
  const double x0 = pose.x_m;
  for (uint64_t t = 0; static_cast<double>(t) <= duration_s * 1e6; t += step_us) {
    pose.x_m = x0 + speed_x_m_s * static_cast<double>(t) * 1e-6;
    suite->sample(t, pose, 0, 0, false, 0, &in);
    for (uint16_t i = 0; i < in.gps_size; ++i) {
      if (bytes) bytes->push_back(static_cast<char>(in.gps_bytes[i]));
      const NmeaSentence s = parser.feed(in.gps_bytes[i]);
      if (s != NmeaSentence::kGga) continue;
      Fix f{static_cast<double>(t) * 1e-6, parser.fix().valid, 0, 0};
      if (f.valid) {
        const auto local_m = conv.to_local(parser.fix().position);
        f.x_m = static_cast<double>(local_m.x);
        f.y_m = static_cast<double>(local_m.y);
      }
      fixes.push_back(f);
    }
  }
  return fixes;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) out.push_back(line);
  return out;
}
}  // namespace

TEST(SensorGps, ChecksumOfTheStandardExample) {
  EXPECT_EQ(SensorSuite::nmea_checksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), 0x47);
}

TEST(SensorGps, SentencesParseBackToTheSamePosition) {
  const SensorNoise n;
  const double lat = 50.3777991234, lon = -4.1268234567;
  const std::string text = SensorSuite::nmea_sentences(lat, lon, true, 45296.78, 0.7, 93.5, n);
  NmeaParser parser;
  const uint16_t accepted = parser.feed_buffer(reinterpret_cast<const uint8_t*>(text.data()), text.size());
  EXPECT_EQ(accepted, 2u);
  EXPECT_EQ(parser.rejected(), 0u);
  EXPECT_TRUE(parser.fix().valid);
  EXPECT_NEAR(parser.fix().position.lat_e7, std::llround(lat * 1e7), 1);
  EXPECT_NEAR(parser.fix().position.lon_e7, std::llround(lon * 1e7), 1);
  EXPECT_EQ(parser.fix().quality, 1);
  EXPECT_EQ(parser.fix().satellites, 7);
  EXPECT_EQ(parser.fix().time.hour, 12);
  EXPECT_EQ(parser.fix().time.minute, 34);
  EXPECT_EQ(parser.fix().time.second, 56);
  EXPECT_EQ(parser.fix().time.millisecond, 780);
  EXPECT_EQ(parser.fix().date.day, 15);
  EXPECT_EQ(parser.fix().date.month, 6);
  EXPECT_EQ(parser.fix().date.year, 2016);
  EXPECT_NEAR(static_cast<double>(parser.fix().speed_m_s), 0.7, 0.001);
  EXPECT_NEAR(static_cast<double>(parser.fix().course_deg), 93.5, 0.01);
  // Text form: ddmm.mmmmmm for the latitude, dddmm.mmmmmm for the longitude.
  EXPECT_NE(text.find(",5022.667947,N,00407.609407,W,"), std::string::npos) << text;
  for (const std::string& line : lines_of(text)) EXPECT_LE(line.size(), 82u);
}

TEST(SensorGps, InvalidSentencesAndMidnightRollover) {
  SensorNoise n;
  n.gps_day = 31;
  n.gps_month = 12;
  n.gps_year = 2016;
  const std::string text = SensorSuite::nmea_sentences(0, 0, false, 86400.0 + 5.0, 0, 0, n);
  EXPECT_NE(text.find("$GPRMC,000005.00,V,,,,,,,010117,,,N*"), std::string::npos) << text;
  NmeaParser parser;
  EXPECT_EQ(parser.feed_buffer(reinterpret_cast<const uint8_t*>(text.data()), text.size()), 2u);
  EXPECT_FALSE(parser.fix().valid);
  EXPECT_EQ(parser.fix().quality, 0);
}

TEST(SensorGps, NoiselessFixIsTheTruthWithinCentimetres) {
  const World w = outdoor();
  SensorSuite suite(w, quiet_noise(), {}, 1);
  PlantState p;
  p.x_m = 12.34;
  p.y_m = -56.78;
  NmeaParser parser;
  const auto fixes = run_gps(&suite, w, 3.5, p, 1000, &parser);
  ASSERT_EQ(fixes.size(), 4u);  // epochs at 0, 1, 2, 3 s (1 Hz default)
  for (const Fix& f : fixes) {
    EXPECT_TRUE(f.valid);
    EXPECT_NEAR(f.x_m, 12.34, 0.02);
    EXPECT_NEAR(f.y_m, -56.78, 0.02);
  }
  EXPECT_EQ(parser.rejected(), 0u);
  EXPECT_EQ(parser.counters().accepted, 8u);
  // The first epoch's bytes arrive after the latency, at 9600 baud (~1 ms per byte).
  EXPECT_GT(fixes[0].t_s, 0.05 + 0.06);
  EXPECT_LT(fixes[0].t_s, 0.05 + 0.1);
}

TEST(SensorGps, EnuToGeodeticInvertsModelSection12) {
  double lat = 0, lon = 0;
  SensorSuite::enu_to_geodetic(100.0, 200.0, 50.0, -4.0, &lat, &lon);
  const double k = 3.14159265358979323846 / 180.0;
  EXPECT_NEAR(6371000.0 * (lat - 50.0) * k, 200.0, 1e-6);
  EXPECT_NEAR(6371000.0 * std::cos(50.0 * k) * (lon + 4.0) * k, 100.0, 1e-6);
}

TEST(SensorGps, RatesAndBaudLimit) {
  const World w = outdoor();
  SensorNoise n = quiet_noise();
  n.gps_rate_hz = 5.0;
  n.gps_baud = 38400;
  SensorSuite s5(w, n, {}, 2);
  EXPECT_EQ(run_gps(&s5, w, 9.9).size(), 50u);
  EXPECT_EQ(s5.truth().gps_epochs_dropped, 0u);
  // 10 Hz of GGA + RMC (~150 bytes) does not fit 9600 baud: the receiver drops epochs, but every
  // sentence that goes out is whole.
  n.gps_rate_hz = 10.0;
  n.gps_baud = 9600;
  SensorSuite s10(w, n, {}, 2);
  NmeaParser parser;
  const auto fixes = run_gps(&s10, w, 10.0, PlantState(), 1000, &parser);
  EXPECT_NEAR(static_cast<double>(s10.truth().gps_epochs_dropped), 50.0, 1.0);
  EXPECT_NEAR(static_cast<double>(fixes.size()), 50.0, 1.0);  // every other epoch goes out
  EXPECT_EQ(parser.rejected(), 0u);
  n.gps_baud = 0;  // instantaneous
  SensorSuite s10i(w, n, {}, 2);
  EXPECT_EQ(run_gps(&s10i, w, 9.95).size(), 100u);
  n.gps_rate_hz = 20.0;
  EXPECT_THROW(SensorSuite(w, n, {}, 2), std::invalid_argument);
}

TEST(SensorGps, SpeedAndCourseOfAMovingRobot) {
  const World w = outdoor();
  SensorSuite suite(w, quiet_noise(), {}, 3);
  NmeaParser parser;
  run_gps(&suite, w, 4.5, PlantState(), 1000, &parser, nullptr, 0.7);  // East at 0.7 m/s
  EXPECT_NEAR(static_cast<double>(parser.fix().speed_m_s), 0.7, 0.01);
  EXPECT_NEAR(static_cast<double>(parser.fix().course_deg), 90.0, 0.1);
}

TEST(SensorGps, OutageSendsNoFixOrSilence) {
  const World w = outdoor();
  SensorFaults f;
  f.gps_outage.push_back({2.0, 5.0});
  SensorSuite suite(w, quiet_noise(), f, 4);
  const auto fixes = run_gps(&suite, w, 7.5);
  ASSERT_EQ(fixes.size(), 8u);
  for (const Fix& fx : fixes) {
    const double epoch_s = std::floor(fx.t_s);  // bytes arrive within 0.3 s of the epoch
    const bool in_outage = epoch_s >= 2.0 && epoch_s < 5.0;
    EXPECT_EQ(fx.valid, !in_outage) << fx.t_s;
  }
  SensorNoise quiet = quiet_noise();
  quiet.gps_outage_sends_invalid = false;
  SensorSuite silent(w, quiet, f, 4);
  const auto fs = run_gps(&silent, w, 7.5);
  EXPECT_EQ(fs.size(), 5u);  // 0, 1, 5, 6, 7
  for (const Fix& fx : fs) EXPECT_TRUE(fx.valid);
}

TEST(SensorGps, IndoorsWithoutOriginHasNoFix) {
  World indoor;  // has_gps_origin = false
  SensorSuite suite(indoor, quiet_noise(), {}, 5);
  const auto fixes = run_gps(&suite, indoor, 2.5);
  ASSERT_EQ(fixes.size(), 3u);
  for (const Fix& f : fixes) EXPECT_FALSE(f.valid);
}

TEST(SensorGps, JumpWindowOffsetsTheFix) {
  const World w = outdoor();
  SensorFaults f;
  f.gps_jump.push_back({3.0, 5.0, 8.0, -6.0});
  SensorSuite suite(w, quiet_noise(), f, 6);
  const auto fixes = run_gps(&suite, w, 6.5);
  ASSERT_EQ(fixes.size(), 7u);
  for (const Fix& fx : fixes) {
    const bool jumped = fx.t_s >= 3.0 && fx.t_s < 5.0;
    EXPECT_NEAR(fx.x_m, jumped ? 8.0 : 0.0, 0.02) << fx.t_s;
    EXPECT_NEAR(fx.y_m, jumped ? -6.0 : 0.0, 0.02) << fx.t_s;
  }
}

TEST(SensorGps, DefaultErrorIsSlowAndHeavyTailedNotWhite) {
  const World w = outdoor();
  SensorNoise n;
  n.gps_multipath_prob = 0.02;
  SensorSuite suite(w, n, {}, 7);
  // 1 hour at 1 Hz; the suite is ticked every 100 ms to keep the test fast.
  const auto fixes = run_gps(&suite, w, 3600.0, PlantState(), 100000);
  ASSERT_GT(fixes.size(), 3500u);
  std::vector<double> e;
  for (const Fix& f : fixes) e.push_back(f.x_m);
  double m = 0;
  for (double v : e) m += v;
  m /= static_cast<double>(e.size());
  double c0 = 0, c1 = 0;
  for (size_t i = 0; i + 1 < e.size(); ++i) {
    c0 += (e[i] - m) * (e[i] - m);
    c1 += (e[i] - m) * (e[i + 1] - m);
  }
  // Strongly correlated from one fix to the next (white noise would give ~0).
  EXPECT_GT(c1 / c0, 0.8);
  // Increments: multipath jumps make them heavy-tailed (Gaussian kurtosis = 3).
  std::vector<double> d;
  for (size_t i = 1; i < e.size(); ++i) d.push_back(e[i] - e[i - 1]);
  double s2 = 0, s4 = 0;
  for (double v : d) {
    s2 += v * v;
    s4 += v * v * v * v;
  }
  s2 /= static_cast<double>(d.size());
  s4 /= static_cast<double>(d.size());
  EXPECT_GT(s4 / (s2 * s2), 6.0);
  // Every byte produced is a well-formed sentence.
  NmeaParser parser;
  const std::string& log = suite.gps_log();
  parser.feed_buffer(reinterpret_cast<const uint8_t*>(log.data()), log.size());
  EXPECT_EQ(parser.rejected(), 0u);
  EXPECT_EQ(parser.counters().accepted, 2 * suite.truth().gps_epochs);
  EXPECT_EQ(suite.truth().gps_epochs_dropped, 0u);
}
