// SPDX-License-Identifier: MIT
#include "rover/log/log_record.h"

#include "rover/log/fixed_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace rover::log;

namespace {

LogRecord sample() {
  LogRecord r;
  r.t_ms = 123450;
  r.v_left_m_s = 0.412f;
  r.v_right_m_s = -0.005f;
  r.ticks_left = 1234;
  r.ticks_right = -56;
  r.yaw_rate_rad_s = -0.1234f;
  r.yaw_rad = 3.1416f;
  r.compass_yaw_rad = -1.5708f;
  r.compass_valid = true;
  r.gyro_valid = true;
  r.sonar_left_m = 0.05f;
  r.sonar_middle_m = 1.234f;
  r.sonar_right_m = 4.0f;
  r.sonar_left_status = 0;
  r.sonar_middle_status = 2;
  r.sonar_right_status = 4;
  r.line_code = 5;
  r.gps_lat_e7 = 503777990;
  r.gps_lon_e7 = -41268230;
  r.gps_quality = 1;
  r.gps_satellites = 8;
  r.gps_hdop = 0.9f;
  r.gps_age_ms = 250;
  r.est_x_m = 2.5f;
  r.est_y_m = -0.75f;
  r.est_yaw_rad = 0.0f;
  r.cmd_v_m_s = 0.3f;
  r.cmd_yaw_rate_rad_s = 0.05f;
  r.pwm_left = 80;
  r.pwm_right = 255;
  r.dir_left = 1;
  r.dir_right = 2;
  r.mode = 1;
  r.observer = 2;
  r.failsafe = false;
  r.guidance_state = 3;
  r.target_x_m = 4.0f;
  r.target_y_m = 0.0f;
  r.link_lost = 3;
  r.link_rejected = 1;
  return r;
}

std::string row(const LogRecord& r) {
  char buf[kMaxRowChars + 1];
  const size_t n = format_row(r, buf, sizeof buf);
  EXPECT_GT(n, 0u);
  EXPECT_EQ(std::strlen(buf), n);
  return buf;
}

ParseStatus parse(const std::string& line, LogRecord* out, uint8_t* col = nullptr) {
  return parse_row(line.data(), line.size(), out, col);
}

// The widest value of every column: negative extremes, full counters.
LogRecord widest() {
  LogRecord r;
  r.t_ms = UINT32_MAX;
  r.v_left_m_s = r.v_right_m_s = -99.999f;
  r.ticks_left = r.ticks_right = INT32_MIN;
  r.yaw_rate_rad_s = -99.9999f;
  r.yaw_rad = r.compass_yaw_rad = -9.9999f;
  r.compass_valid = r.gyro_valid = true;
  r.sonar_left_m = r.sonar_middle_m = r.sonar_right_m = 99.999f;
  r.sonar_left_status = r.sonar_middle_status = r.sonar_right_status = 7;
  r.line_code = 7;
  r.gps_lat_e7 = -900000000;
  r.gps_lon_e7 = -1800000000;
  r.gps_quality = r.gps_satellites = 255;
  r.gps_hdop = 99.99f;
  r.gps_age_ms = UINT32_MAX;
  r.est_x_m = r.est_y_m = -4999.999f;
  r.est_yaw_rad = -9.9999f;
  r.cmd_v_m_s = -99.999f;
  r.cmd_yaw_rate_rad_s = -99.9999f;
  r.pwm_left = r.pwm_right = 255;
  r.dir_left = r.dir_right = 3;
  r.mode = 1;
  r.observer = 3;
  r.failsafe = true;
  r.guidance_state = 255;
  r.target_x_m = r.target_y_m = -4999.999f;
  r.link_lost = r.link_rejected = UINT32_MAX;
  return r;
}

}  // namespace

TEST(LogRecord, HeaderIsStable) {
  // Tools and users' spreadsheets depend on these names and their order: change them only with
  // docs/log-format.md, and then update this string deliberately.
  const std::string expected =
      "t_ms,v_left_m_s,v_right_m_s,ticks_left,ticks_right,yaw_rate_rad_s,yaw_rad,compass_yaw_rad,"
      "compass_valid,gyro_valid,sonar_left_m,sonar_middle_m,sonar_right_m,sonar_left_status,"
      "sonar_middle_status,sonar_right_status,line_code,gps_lat_deg,gps_lon_deg,gps_quality,"
      "gps_satellites,gps_hdop,gps_age_ms,est_x_m,est_y_m,est_yaw_rad,cmd_v_m_s,cmd_yaw_rate_rad_s,"
      "pwm_left,pwm_right,dir_left,dir_right,mode,observer,failsafe,guidance_state,target_x_m,"
      "target_y_m,link_lost,link_rejected\n";
  char buf[kHeaderChars + 1];
  ASSERT_EQ(format_header(buf, sizeof buf), kHeaderChars);
  EXPECT_EQ(std::string(buf), expected);
  EXPECT_TRUE(is_header(buf, std::strlen(buf)));
  EXPECT_TRUE(is_header(expected.c_str(), expected.size() - 1));  // without the newline
}

TEST(LogRecord, ColumnTableIsConsistent) {
  std::set<std::string> names;
  for (uint8_t i = 0; i < kColumnCount; ++i) {
    const ColumnSpec& c = column_spec(i);
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate " << c.name;
    EXPECT_LE(c.min_raw, c.max_raw) << c.name;
    if (c.kind == ColumnKind::kReal) {
      EXPECT_GT(c.decimals, 0) << c.name;
    }
  }
  EXPECT_EQ(names.size(), kColumnCount);
  EXPECT_STREQ(column_spec(0).name, "t_ms");
  EXPECT_STREQ(column_spec(kColumnCount - 1).name, "link_rejected");
}

TEST(LogRecord, GoldenRow) {
  EXPECT_EQ(row(sample()),
            "123450,0.412,-0.005,1234,-56,-0.1234,3.1416,-1.5708,1,1,0.050,1.234,4.000,0,2,4,5,"
            "50.3777990,-4.1268230,1,8,0.90,250,2.500,-0.750,0.0000,0.300,0.0500,80,255,1,2,1,2,0,3,"
            "4.000,0.000,3,1\n");
}

TEST(LogRecord, FormatParseRoundTrip) {
  const LogRecord in = sample();
  LogRecord out;
  ASSERT_EQ(parse(row(in), &out), ParseStatus::kOk);
  EXPECT_EQ(out.t_ms, in.t_ms);
  EXPECT_FLOAT_EQ(out.v_left_m_s, in.v_left_m_s);
  EXPECT_FLOAT_EQ(out.v_right_m_s, in.v_right_m_s);
  EXPECT_EQ(out.ticks_left, in.ticks_left);
  EXPECT_EQ(out.ticks_right, in.ticks_right);
  EXPECT_FLOAT_EQ(out.yaw_rate_rad_s, in.yaw_rate_rad_s);
  EXPECT_FLOAT_EQ(out.yaw_rad, in.yaw_rad);
  EXPECT_FLOAT_EQ(out.compass_yaw_rad, in.compass_yaw_rad);
  EXPECT_EQ(out.compass_valid, in.compass_valid);
  EXPECT_EQ(out.gyro_valid, in.gyro_valid);
  EXPECT_FLOAT_EQ(out.sonar_left_m, in.sonar_left_m);
  EXPECT_FLOAT_EQ(out.sonar_middle_m, in.sonar_middle_m);
  EXPECT_FLOAT_EQ(out.sonar_right_m, in.sonar_right_m);
  EXPECT_EQ(out.sonar_left_status, in.sonar_left_status);
  EXPECT_EQ(out.sonar_middle_status, in.sonar_middle_status);
  EXPECT_EQ(out.sonar_right_status, in.sonar_right_status);
  EXPECT_EQ(out.line_code, in.line_code);
  EXPECT_EQ(out.gps_lat_e7, in.gps_lat_e7);
  EXPECT_EQ(out.gps_lon_e7, in.gps_lon_e7);
  EXPECT_EQ(out.gps_quality, in.gps_quality);
  EXPECT_EQ(out.gps_satellites, in.gps_satellites);
  EXPECT_FLOAT_EQ(out.gps_hdop, in.gps_hdop);
  EXPECT_EQ(out.gps_age_ms, in.gps_age_ms);
  EXPECT_FLOAT_EQ(out.est_x_m, in.est_x_m);
  EXPECT_FLOAT_EQ(out.est_y_m, in.est_y_m);
  EXPECT_FLOAT_EQ(out.est_yaw_rad, in.est_yaw_rad);
  EXPECT_FLOAT_EQ(out.cmd_v_m_s, in.cmd_v_m_s);
  EXPECT_FLOAT_EQ(out.cmd_yaw_rate_rad_s, in.cmd_yaw_rate_rad_s);
  EXPECT_EQ(out.pwm_left, in.pwm_left);
  EXPECT_EQ(out.pwm_right, in.pwm_right);
  EXPECT_EQ(out.dir_left, in.dir_left);
  EXPECT_EQ(out.dir_right, in.dir_right);
  EXPECT_EQ(out.mode, in.mode);
  EXPECT_EQ(out.observer, in.observer);
  EXPECT_EQ(out.failsafe, in.failsafe);
  EXPECT_EQ(out.guidance_state, in.guidance_state);
  EXPECT_FLOAT_EQ(out.target_x_m, in.target_x_m);
  EXPECT_FLOAT_EQ(out.target_y_m, in.target_y_m);
  EXPECT_EQ(out.link_lost, in.link_lost);
  EXPECT_EQ(out.link_rejected, in.link_rejected);
}

TEST(LogRecord, RandomRecordsRoundTripWithinResolution) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> speed(-2.0f, 2.0f), angle(-3.2f, 3.2f), range(0.0f, 5.0f),
      pos(-500.0f, 500.0f);
  for (int i = 0; i < 300; ++i) {
    LogRecord r;
    r.t_ms = static_cast<uint32_t>(rng());
    r.v_left_m_s = speed(rng);
    r.v_right_m_s = speed(rng);
    r.ticks_left = static_cast<int32_t>(rng());
    r.yaw_rate_rad_s = speed(rng);
    r.yaw_rad = angle(rng);
    r.sonar_middle_m = range(rng);
    r.gps_lat_e7 = static_cast<int32_t>(rng() % 1800000001u) - 900000000;
    r.gps_lon_e7 = static_cast<int32_t>(rng() % 3600000001u) - 1800000000;
    r.gps_hdop = range(rng);
    r.est_x_m = pos(rng);
    r.est_y_m = pos(rng);
    r.pwm_left = static_cast<uint8_t>(rng());
    r.link_lost = static_cast<uint32_t>(rng());
    const std::string text = row(r);
    LogRecord back;
    ASSERT_EQ(parse(text, &back), ParseStatus::kOk) << text;
    EXPECT_NEAR(back.v_left_m_s, r.v_left_m_s, 0.0005f);
    EXPECT_NEAR(back.yaw_rad, r.yaw_rad, 0.00005f);
    EXPECT_NEAR(back.est_x_m, r.est_x_m, 0.0006f);  // half an LSB plus float spacing at 500 m
    EXPECT_NEAR(back.gps_hdop, r.gps_hdop, 0.005f);
    EXPECT_EQ(back.gps_lat_e7, r.gps_lat_e7);
    EXPECT_EQ(back.gps_lon_e7, r.gps_lon_e7);
    EXPECT_EQ(back.ticks_left, r.ticks_left);
    EXPECT_EQ(back.t_ms, r.t_ms);
    EXPECT_EQ(back.link_lost, r.link_lost);
    EXPECT_EQ(back.pwm_left, r.pwm_left);
    // Formatting what was parsed reproduces the text exactly.
    ASSERT_EQ(row(back), text);
  }
}

TEST(LogRecord, NegativeNumbersAndZeroPadding) {
  LogRecord r;
  r.v_left_m_s = -0.0004f;   // rounds to zero: no "-0.000"
  r.v_right_m_s = -0.0006f;  // rounds to -0.001
  r.yaw_rad = -0.05f;
  r.sonar_left_m = 0.007f;
  r.gps_lat_e7 = -5;         // -0.0000005 deg
  r.ticks_left = -1;
  const std::string text = row(r);
  EXPECT_NE(text.find(",0.000,-0.001,"), std::string::npos) << text;
  EXPECT_NE(text.find(",-0.0500,"), std::string::npos) << text;
  EXPECT_NE(text.find(",0.007,"), std::string::npos) << text;
  EXPECT_NE(text.find(",-0.0000005,"), std::string::npos) << text;
  EXPECT_EQ(text.rfind("0,", 0), 0u);  // t_ms 0
  LogRecord back;
  ASSERT_EQ(parse(text, &back), ParseStatus::kOk);
  EXPECT_EQ(back.gps_lat_e7, -5);
  EXPECT_EQ(back.ticks_left, -1);
  EXPECT_FLOAT_EQ(back.v_right_m_s, -0.001f);
}

TEST(LogRecord, NanIsWrittenAndReadBack) {
  LogRecord r = sample();
  r.gps_hdop = std::numeric_limits<float>::quiet_NaN();
  r.est_yaw_rad = std::numeric_limits<float>::quiet_NaN();
  const std::string text = row(r);
  EXPECT_NE(text.find(",nan,250,"), std::string::npos) << text;
  LogRecord back;
  ASSERT_EQ(parse(text, &back), ParseStatus::kOk);
  EXPECT_TRUE(std::isnan(back.gps_hdop));
  EXPECT_TRUE(std::isnan(back.est_yaw_rad));
}

TEST(LogRecord, OutOfRangeValuesAreClamped) {
  LogRecord r;
  r.v_left_m_s = 1e9f;
  r.v_right_m_s = -std::numeric_limits<float>::infinity();
  r.sonar_left_m = -1.0f;
  r.est_x_m = 1e12f;
  const std::string text = row(r);
  EXPECT_EQ(text.find("0,99.999,-99.999,"), 0u) << text;
  LogRecord back;
  ASSERT_EQ(parse(text, &back), ParseStatus::kOk);
  EXPECT_FLOAT_EQ(back.sonar_left_m, 0.0f);
  EXPECT_FLOAT_EQ(back.est_x_m, 4999.999f);
}

TEST(LogRecord, WorstCaseRowHasExactlyMaxLength) {
  EXPECT_EQ(row(widest()).size(), kMaxRowChars);
  EXPECT_LT(row(sample()).size(), kMaxRowChars);
  LogRecord back;
  EXPECT_EQ(parse(row(widest()), &back), ParseStatus::kOk);
}

TEST(LogRecord, BufferTooSmallIsReportedNeverOverflows) {
  const LogRecord r = sample();
  const std::string full = row(r);
  for (size_t cap = 0; cap <= full.size(); ++cap) {
    std::vector<char> buf(cap + 16, 'X');
    EXPECT_EQ(format_row(r, buf.data(), cap), 0u) << cap;
    if (cap > 0) {
      EXPECT_EQ(buf[0], '\0') << cap;  // no cut-off row to append by mistake
    }
    for (size_t i = cap; i < buf.size(); ++i) ASSERT_EQ(buf[i], 'X') << "overrun at cap " << cap;
  }
  std::vector<char> buf(full.size() + 1);
  EXPECT_EQ(format_row(r, buf.data(), buf.size()), full.size());
  EXPECT_EQ(format_row(r, nullptr, 100), 0u);
  char small[10];
  EXPECT_EQ(format_header(small, sizeof small), 0u);
  EXPECT_STREQ(small, "");
}

TEST(LogRecord, ParseRejectsWrongColumnCount) {
  const std::string text = row(sample());
  LogRecord out;
  uint8_t col = 0;
  const std::string missing = text.substr(0, text.rfind(','));  // drop the last column
  EXPECT_EQ(parse(missing, &out, &col), ParseStatus::kTooFewColumns);
  EXPECT_EQ(col, kColumnCount - 1);
  std::string extra = text.substr(0, text.size() - 1) + ",7\n";
  EXPECT_EQ(parse(extra, &out, &col), ParseStatus::kTooManyColumns);
  EXPECT_EQ(col, kColumnCount);
  extra = text.substr(0, text.size() - 1) + ",\n";  // trailing comma
  EXPECT_EQ(parse(extra, &out, &col), ParseStatus::kTooManyColumns);
}

TEST(LogRecord, ParseRejectsBadFieldAndNamesTheColumn) {
  std::vector<std::string> cells;
  {
    std::string text = row(sample());
    text.pop_back();
    std::stringstream ss(text);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
  }
  ASSERT_EQ(cells.size(), kColumnCount);
  auto join = [](const std::vector<std::string>& c) {
    std::string s;
    for (size_t i = 0; i < c.size(); ++i) s += (i ? "," : "") + c[i];
    return s;
  };
  struct Case { uint8_t col; const char* text; };
  const Case cases[] = {{0, "-1"}, {0, "12.5"}, {1, "abc"}, {1, ""}, {1, "1e3"}, {3, "2147483648"},
                        {8, "2"}, {13, "8"}, {17, "91.0000000"}, {21, "-0.10"}, {28, "256"}, {30, "4"},
                        {1, "100.000"}, {22, "nan"}, {28, "nan"}};
  for (const Case& c : cases) {
    auto bad = cells;
    bad[c.col] = c.text;
    LogRecord out = sample();
    out.t_ms = 999;
    uint8_t col = 255;
    EXPECT_EQ(parse(join(bad), &out, &col), ParseStatus::kBadField) << int(c.col) << " '" << c.text << "'";
    EXPECT_EQ(col, c.col);
    EXPECT_EQ(out.t_ms, 999u);  // untouched
  }
}

TEST(LogRecord, ParseHandlesLineEndingsHeaderAndBlank) {
  std::string text = row(sample());
  LogRecord out;
  EXPECT_EQ(parse(text, &out), ParseStatus::kOk);
  EXPECT_EQ(parse(text.substr(0, text.size() - 1), &out), ParseStatus::kOk);            // no newline
  EXPECT_EQ(parse(text.substr(0, text.size() - 1) + "\r\n", &out), ParseStatus::kOk);   // CRLF
  EXPECT_EQ(parse("", &out), ParseStatus::kEmpty);
  EXPECT_EQ(parse("\r\n", &out), ParseStatus::kEmpty);
  char header[kHeaderChars + 1];
  format_header(header, sizeof header);
  uint8_t col = 255;
  EXPECT_EQ(parse(header, &out, &col), ParseStatus::kBadField);
  EXPECT_EQ(col, 0);
  EXPECT_FALSE(is_header(text.c_str(), text.size()));
  std::string almost(header);
  almost[3] = 'X';
  EXPECT_FALSE(is_header(almost.c_str(), almost.size()));
  EXPECT_FALSE(is_header(header, kHeaderChars - 2));  // cut short
}

TEST(LogRecord, EveryInRangeRealValueRoundTripsExactly) {
  // Text -> record -> text for real columns across their whole range (the float holds each step).
  std::string base = row(sample());
  base.pop_back();
  std::vector<std::string> cells;
  std::stringstream ss(base);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  for (uint8_t c = 0; c < kColumnCount; ++c) {
    const ColumnSpec& spec = column_spec(c);
    if (spec.kind != ColumnKind::kReal) continue;
    const int64_t span = static_cast<int64_t>(spec.max_raw) - spec.min_raw;
    for (int64_t k = 0; k <= 2000; ++k) {
      const int32_t raw = static_cast<int32_t>(spec.min_raw + span * k / 2000 - (k % 3));
      if (raw < spec.min_raw) continue;
      char text[32];
      TextWriter w(text, sizeof text);
      w.put_fixed(raw, spec.decimals);
      auto line = cells;
      line[c] = text;
      std::string joined;
      for (size_t i = 0; i < line.size(); ++i) joined += (i ? "," : "") + line[i];
      joined += "\n";
      LogRecord r;
      ASSERT_EQ(parse(joined, &r), ParseStatus::kOk) << spec.name << " " << text;
      ASSERT_EQ(row(r), joined) << spec.name << " " << text;
    }
  }
}

TEST(LogRecord, DocsListEveryColumn) {
  std::ifstream f(std::string(MEGAROVER_SOURCE_DIR) + "/docs/log-format.md");
  ASSERT_TRUE(f.good()) << "docs/log-format.md missing";
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string doc = ss.str();
  for (uint8_t i = 0; i < kColumnCount; ++i) {
    const std::string cell = std::string("| `") + column_spec(i).name + "` |";
    EXPECT_NE(doc.find(cell), std::string::npos) << "column " << column_spec(i).name << " not documented";
  }
}
