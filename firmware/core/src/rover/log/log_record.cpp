// SPDX-License-Identifier: MIT
#include "rover/log/log_record.h"

#include <math.h>

#include "rover/log/fixed_text.h"
#include "rover/util/flash.h"
#include "rover/util/quantize.h"
#include "rover/util/scalar.h"

namespace rover {
namespace log {
namespace {

constexpr ColumnKind kU = ColumnKind::kUnsigned;
constexpr ColumnKind kI = ColumnKind::kInteger;
constexpr ColumnKind kR = ColumnKind::kReal;

// The column table, one line per column in CSV order: CSV name (with SI unit), the LogRecord
// member it holds, kind, decimals, min_raw, max_raw. An X-macro because the names become separate
// flash strings (a table of pointers to string literals would keep the 475 characters in RAM on
// the AVR), and because it also generates the per-column switches of get_cell / set_cell.
// Ranges are generous physical bounds: they bound the row length, not the robot. Every real
// column stays below 5.12e6 raw units, where float(raw) / 10^d and back is exact for all d <= 4,
// so format -> parse -> format reproduces the text (a float cannot hold 1 mm beyond ~8 km).
#define ROVER_LOG_COLUMNS(X)                                        \
  X(t_ms, t_ms, kU, 0, 0, 0)                                        \
  X(v_left_m_s, v_left_m_s, kR, 3, -99999, 99999)                   \
  X(v_right_m_s, v_right_m_s, kR, 3, -99999, 99999)                 \
  X(ticks_left, ticks_left, kI, 0, INT32_MIN, INT32_MAX)            \
  X(ticks_right, ticks_right, kI, 0, INT32_MIN, INT32_MAX)          \
  X(yaw_rate_rad_s, yaw_rate_rad_s, kR, 4, -999999, 999999)         \
  X(yaw_rad, yaw_rad, kR, 4, -99999, 99999)                         \
  X(compass_yaw_rad, compass_yaw_rad, kR, 4, -99999, 99999)         \
  X(compass_valid, compass_valid, kI, 0, 0, 1)                      \
  X(gyro_valid, gyro_valid, kI, 0, 0, 1)                            \
  X(sonar_left_m, sonar_left_m, kR, 3, 0, 99999)                    \
  X(sonar_middle_m, sonar_middle_m, kR, 3, 0, 99999)                \
  X(sonar_right_m, sonar_right_m, kR, 3, 0, 99999)                  \
  X(sonar_left_status, sonar_left_status, kI, 0, 0, 7)              \
  X(sonar_middle_status, sonar_middle_status, kI, 0, 0, 7)          \
  X(sonar_right_status, sonar_right_status, kI, 0, 0, 7)            \
  X(line_code, line_code, kI, 0, 0, 7)                              \
  X(gps_lat_deg, gps_lat_e7, kI, 7, -900000000, 900000000)          \
  X(gps_lon_deg, gps_lon_e7, kI, 7, -1800000000, 1800000000)        \
  X(gps_quality, gps_quality, kI, 0, 0, 255)                        \
  X(gps_satellites, gps_satellites, kI, 0, 0, 255)                  \
  X(gps_hdop, gps_hdop, kR, 2, 0, 9999)                             \
  X(gps_age_ms, gps_age_ms, kU, 0, 0, 0)                            \
  X(est_x_m, est_x_m, kR, 3, -4999999, 4999999)                     \
  X(est_y_m, est_y_m, kR, 3, -4999999, 4999999)                     \
  X(est_yaw_rad, est_yaw_rad, kR, 4, -99999, 99999)                 \
  X(cmd_v_m_s, cmd_v_m_s, kR, 3, -99999, 99999)                     \
  X(cmd_yaw_rate_rad_s, cmd_yaw_rate_rad_s, kR, 4, -999999, 999999) \
  X(pwm_left, pwm_left, kI, 0, 0, 255)                              \
  X(pwm_right, pwm_right, kI, 0, 0, 255)                            \
  X(dir_left, dir_left, kI, 0, 0, 3)                                \
  X(dir_right, dir_right, kI, 0, 0, 3)                              \
  X(mode, mode, kI, 0, 0, 1)                                        \
  X(observer, observer, kI, 0, 0, 3)                                \
  X(failsafe, failsafe, kI, 0, 0, 1)                                \
  X(guidance_state, guidance_state, kI, 0, 0, 255)                  \
  X(target_x_m, target_x_m, kR, 3, -4999999, 4999999)               \
  X(target_y_m, target_y_m, kR, 3, -4999999, 4999999)               \
  X(link_lost, link_lost, kU, 0, 0, 0)                              \
  X(link_rejected, link_rejected, kU, 0, 0, 0)

// Column indexes, in table order: kCol_<CSV name>.
enum Col : uint8_t {
#define ROVER_LOG_COLUMN_INDEX(name, member, kind, decimals, min_raw, max_raw) kCol_##name,
  ROVER_LOG_COLUMNS(ROVER_LOG_COLUMN_INDEX)
#undef ROVER_LOG_COLUMN_INDEX
  kColEnd
};
static_assert(kColEnd == kColumnCount, "kColumnCount matches the column table");

#define ROVER_LOG_COLUMN_NAME(name, member, kind, decimals, min_raw, max_raw) \
  constexpr char kName_##name[] ROVER_PROGMEM = #name;
ROVER_LOG_COLUMNS(ROVER_LOG_COLUMN_NAME)
#undef ROVER_LOG_COLUMN_NAME

// In flash on the AVR, names included: read a row with util::flash_read, a name with the flash
// string helpers (the constexpr size checks below read it at compile time, which is fine).
constexpr ColumnSpec kColumns[kColumnCount] ROVER_PROGMEM = {
#define ROVER_LOG_COLUMN_SPEC(name, member, kind, decimals, min_raw, max_raw) \
  {kName_##name, kind, decimals, min_raw, max_raw},
    ROVER_LOG_COLUMNS(ROVER_LOG_COLUMN_SPEC)
#undef ROVER_LOG_COLUMN_SPEC
};

constexpr float kPow10f[5] ROVER_PROGMEM = {1.0f, 10.0f, 100.0f, 1000.0f, 10000.0f};

// --- compile-time sizes, so kMaxRowChars / kHeaderChars in the header cannot drift ---

constexpr size_t strlen_constexpr(const char* s) {
  size_t n = 0;
  while (s[n] != '\0') ++n;
  return n;
}
constexpr size_t digits_of(uint32_t v) {
  size_t n = 1;
  while (v >= 10u) {
    v /= 10u;
    ++n;
  }
  return n;
}
constexpr uint32_t magnitude(int32_t v) { return v < 0 ? 0u - static_cast<uint32_t>(v) : static_cast<uint32_t>(v); }
constexpr size_t fixed_width(int32_t raw, uint8_t decimals) {
  return (raw < 0 ? 1u : 0u) +
         (digits_of(magnitude(raw)) > decimals ? digits_of(magnitude(raw)) : decimals + 1u) +
         (decimals > 0 ? 1u : 0u);
}
constexpr size_t column_width(const ColumnSpec& c) {
  return c.kind == ColumnKind::kUnsigned
             ? 10u
             : (fixed_width(c.min_raw, c.decimals) > fixed_width(c.max_raw, c.decimals)
                    ? fixed_width(c.min_raw, c.decimals)
                    : fixed_width(c.max_raw, c.decimals));
}
constexpr size_t max_row_chars() {
  size_t n = kColumnCount;  // separators: kColumnCount - 1 commas and the '\n'
  for (uint8_t i = 0; i < kColumnCount; ++i) n += column_width(kColumns[i]);
  return n;
}
constexpr size_t header_chars() {
  size_t n = kColumnCount;
  for (uint8_t i = 0; i < kColumnCount; ++i) n += strlen_constexpr(kColumns[i].name);
  return n;
}
static_assert(max_row_chars() == kMaxRowChars, "kMaxRowChars must equal the table's worst case");
static_assert(header_chars() == kHeaderChars, "kHeaderChars must equal the header's length");

// Value of one column, in whichever member its kind uses.
struct Cell {
  uint32_t u{0};
  int32_t i{0};
  float f{0.0f};
};

// The Cell member of each kind.
#define ROVER_LOG_CELL_kU u
#define ROVER_LOG_CELL_kI i
#define ROVER_LOG_CELL_kR f

Cell get_cell(const LogRecord& r, uint8_t col) {
  Cell c;
  switch (col) {
#define ROVER_LOG_GET_CELL(name, member, kind, decimals, min_raw, max_raw) \
  case kCol_##name:                                                        \
    c.ROVER_LOG_CELL_##kind = r.member;                                    \
    break;
    ROVER_LOG_COLUMNS(ROVER_LOG_GET_CELL)
#undef ROVER_LOG_GET_CELL
    default: break;
  }
  return c;
}

// Integer columns were range-checked against the table, so the narrowing casts are exact (and a
// bool member takes value != 0).
void set_cell(LogRecord* r, uint8_t col, const Cell& c) {
  switch (col) {
#define ROVER_LOG_SET_CELL(name, member, kind, decimals, min_raw, max_raw) \
  case kCol_##name:                                                        \
    r->member = static_cast<decltype(r->member)>(c.ROVER_LOG_CELL_##kind); \
    break;
    ROVER_LOG_COLUMNS(ROVER_LOG_SET_CELL)
#undef ROVER_LOG_SET_CELL
    default: break;
  }
}
#undef ROVER_LOG_CELL_kU
#undef ROVER_LOG_CELL_kI
#undef ROVER_LOG_CELL_kR
#undef ROVER_LOG_COLUMNS

// Reads from the (flash) table only the fields the column's kind needs: format_row runs every
// log period on the sensor board, and a whole-row copy per column costs ~0.2 ms there.
void put_cell(TextWriter* w, const ColumnSpec* spec, const Cell& c) {
  const ColumnKind kind = util::flash_read(&spec->kind);
  if (kind == ColumnKind::kUnsigned) {
    w->put_u32(c.u);
    return;
  }
  if (kind == ColumnKind::kReal && isnan(c.f)) {
    w->put_flash_str(ROVER_PSTR("nan"));
    return;
  }
  const uint8_t decimals = util::flash_read(&spec->decimals);
  const int32_t min_raw = util::flash_read(&spec->min_raw);
  const int32_t max_raw = util::flash_read(&spec->max_raw);
  if (kind == ColumnKind::kInteger) {
    w->put_fixed(util::clamp(c.i, min_raw, max_raw), decimals);
  } else {
    w->put_fixed(util::quantize(c.f, util::flash_read(&kPow10f[decimals]), min_raw, max_raw), decimals);
  }
}

bool parse_cell(const char* text, size_t len, const ColumnSpec& s, Cell* c) {
  switch (s.kind) {
    case ColumnKind::kUnsigned: return parse_u32(text, len, &c->u);
    case ColumnKind::kInteger: {
      int32_t raw;
      if (!parse_fixed(text, len, s.decimals, &raw) || raw < s.min_raw || raw > s.max_raw) return false;
      c->i = raw;
      return true;
    }
    case ColumnKind::kReal: {
      if (len == 3 && (text[0] == 'n' || text[0] == 'N') && (text[1] == 'a' || text[1] == 'A') &&
          (text[2] == 'n' || text[2] == 'N')) {
        c->f = NAN;
        return true;
      }
      int32_t raw;
      if (!parse_fixed(text, len, s.decimals, &raw) || raw < s.min_raw || raw > s.max_raw) return false;
      c->f = static_cast<float>(raw) / util::flash_read(&kPow10f[s.decimals]);
      return true;
    }
  }
  return false;
}

// Length without a trailing "\n" / "\r\n".
size_t strip_eol(const char* line, size_t len) {
  if (len > 0 && line[len - 1] == '\n') --len;
  if (len > 0 && line[len - 1] == '\r') --len;
  return len;
}

size_t finish(TextWriter* w, char* buf, size_t capacity) {
  if (w->truncated()) {
    if (buf != nullptr && capacity > 0) buf[0] = '\0';
    return 0;
  }
  return w->length();
}

}  // namespace

ColumnSpec column_spec(uint8_t i) { return util::flash_read(&kColumns[i < kColumnCount ? i : kColumnCount - 1]); }

size_t format_header(char* buf, size_t capacity) {
  TextWriter w(buf, capacity);
  for (uint8_t i = 0; i < kColumnCount; ++i) {
    if (i > 0) w.put_char(',');
    w.put_flash_str(util::flash_read(&kColumns[i].name));
  }
  w.put_char('\n');
  return finish(&w, buf, capacity);
}

size_t format_row(const LogRecord& record, char* buf, size_t capacity) {
  TextWriter w(buf, capacity);
  for (uint8_t i = 0; i < kColumnCount; ++i) {
    if (i > 0) w.put_char(',');
    put_cell(&w, &kColumns[i], get_cell(record, i));
  }
  w.put_char('\n');
  return finish(&w, buf, capacity);
}

ParseStatus parse_row(const char* line, size_t len, LogRecord* out, uint8_t* bad_column) {
  if (line == nullptr) len = 0;
  len = strip_eol(line, len);
  if (len == 0) return ParseStatus::kEmpty;
  LogRecord r;
  uint8_t col = 0;
  size_t start = 0;
  for (size_t i = 0; i <= len; ++i) {
    if (i < len && line[i] != ',') continue;
    if (col >= kColumnCount) {
      if (bad_column != nullptr) *bad_column = col;
      return ParseStatus::kTooManyColumns;
    }
    Cell c;
    if (!parse_cell(line + start, i - start, util::flash_read(&kColumns[col]), &c)) {
      if (bad_column != nullptr) *bad_column = col;
      return ParseStatus::kBadField;
    }
    set_cell(&r, col, c);
    ++col;
    start = i + 1;
  }
  if (col < kColumnCount) {
    if (bad_column != nullptr) *bad_column = col;
    return ParseStatus::kTooFewColumns;
  }
  if (out != nullptr) *out = r;
  return ParseStatus::kOk;
}

bool is_header(const char* line, size_t len) {
  if (line == nullptr) return false;
  len = strip_eol(line, len);
  size_t pos = 0;
  for (uint8_t i = 0; i < kColumnCount; ++i) {
    if (i > 0) {
      if (pos >= len || line[pos] != ',') return false;
      ++pos;
    }
    const char* name = util::flash_read(&kColumns[i].name);
    const size_t n = util::flash_strlen(name);
    if (len - pos < n || !util::flash_equals(line + pos, n, name)) return false;
    pos += n;
  }
  return pos == len;
}

}  // namespace log
}  // namespace rover
