// SPDX-License-Identifier: MIT
#include "rover/sensing/nmea_parser.h"

#include <string.h>

#include "rover/util/flash.h"
#include "rover/util/scalar.h"

namespace rover {
namespace sensing {

namespace {

constexpr float kKnotToMS = 1852.0f / 3600.0f;
constexpr float kKmhToMS = 1.0f / 3.6f;
constexpr uint32_t kE7 = 10000000u;
// Longest address we classify as well-formed ("PMTK001", "PQVERNO", "PERDCRX" fit).
constexpr uint8_t kMaxAddressChars = 10;

bool is_digit(char c) { return c >= '0' && c <= '9'; }
uint8_t digit(char c) { return static_cast<uint8_t>(c - '0'); }

int8_t hex_value(char c) {
  if (c >= '0' && c <= '9') return static_cast<int8_t>(c - '0');
  if (c >= 'A' && c <= 'F') return static_cast<int8_t>(c - 'A' + 10);
  if (c >= 'a' && c <= 'f') return static_cast<int8_t>(c - 'a' + 10);
  return -1;
}

// Digits only, at most 9 of them (no uint32 overflow), value <= max.
bool parse_uint(const char* s, uint8_t n, uint32_t max, uint32_t* out) {
  if (n == 0 || n > 9) return false;
  uint32_t v = 0;
  for (uint8_t i = 0; i < n; ++i) {
    if (!is_digit(s[i])) return false;
    v = v * 10u + digit(s[i]);
  }
  if (v > max) return false;
  *out = v;
  return true;
}

// Optional small unsigned field: empty gives 0.
bool parse_opt_u8(const char* s, uint8_t n, uint8_t max, uint8_t* out) {
  if (n == 0) {
    *out = 0;
    return true;
  }
  uint32_t v = 0;
  if (!parse_uint(s, n, max, &v)) return false;
  *out = static_cast<uint8_t>(v);
  return true;
}

// [+-]digits[.digits] with at least one digit. Nine significant digits are kept (float has ~7);
// further fraction digits are checked and dropped, further integer digits are out of any NMEA range.
bool parse_decimal(const char* s, uint8_t n, float* out) {
  uint8_t i = 0;
  bool negative = false;
  if (i < n && (s[i] == '-' || s[i] == '+')) {
    negative = s[i] == '-';
    ++i;
  }
  uint32_t mantissa = 0;
  uint8_t significant = 0;
  uint8_t fraction = 0;
  bool dot = false;
  bool any = false;
  for (; i < n; ++i) {
    const char c = s[i];
    if (c == '.') {
      if (dot) return false;
      dot = true;
      continue;
    }
    if (!is_digit(c)) return false;
    any = true;
    if (significant < 9 && (!dot || fraction < 9)) {
      mantissa = mantissa * 10u + digit(c);
      if (mantissa != 0) ++significant;
      if (dot) ++fraction;
    } else if (!dot) {
      return false;
    }
  }
  if (!any) return false;
  float scale = 1.0f;
  for (uint8_t k = 0; k < fraction; ++k) scale *= 10.0f;  // exact up to 1e10
  const float v = static_cast<float>(mantissa) / scale;
  *out = negative ? -v : v;
  return true;
}

// Optional decimal: empty gives NaN.
bool parse_opt_decimal(const char* s, uint8_t n, float* out) {
  if (n == 0) {
    *out = NAN;
    return true;
  }
  return parse_decimal(s, n, out);
}

// hhmmss[.fff...]; empty leaves valid = false.
bool parse_time(const char* s, uint8_t n, NmeaTime* out) {
  *out = NmeaTime();
  if (n == 0) return true;
  if (n < 6) return false;
  for (uint8_t i = 0; i < 6; ++i) {
    if (!is_digit(s[i])) return false;
  }
  const uint8_t h = static_cast<uint8_t>(digit(s[0]) * 10 + digit(s[1]));
  const uint8_t m = static_cast<uint8_t>(digit(s[2]) * 10 + digit(s[3]));
  const uint8_t sec = static_cast<uint8_t>(digit(s[4]) * 10 + digit(s[5]));
  if (h > 23 || m > 59 || sec > 60) return false;
  uint16_t ms = 0;
  if (n > 6) {
    if (s[6] != '.') return false;
    uint8_t used = 0;
    for (uint8_t i = 7; i < n; ++i) {
      if (!is_digit(s[i])) return false;
      // Truncate, never round: rounding .9996 would give 1000 ms.
      if (used < 3) {
        ms = static_cast<uint16_t>(ms * 10u + digit(s[i]));
        ++used;
      }
    }
    for (; used < 3; ++used) ms = static_cast<uint16_t>(ms * 10u);
  }
  out->hour = h;
  out->minute = m;
  out->second = sec;
  out->millisecond = ms;
  out->valid = true;
  return true;
}

bool valid_day_month(uint8_t day, uint8_t month) { return day >= 1 && day <= 31 && month >= 1 && month <= 12; }

// RMC ddmmyy; empty leaves valid = false. Two-digit years 80..99 are 19yy (GPS started in 1980).
bool parse_date_ddmmyy(const char* s, uint8_t n, NmeaDate* out) {
  *out = NmeaDate();
  if (n == 0) return true;
  if (n != 6) return false;
  for (uint8_t i = 0; i < 6; ++i) {
    if (!is_digit(s[i])) return false;
  }
  const uint8_t day = static_cast<uint8_t>(digit(s[0]) * 10 + digit(s[1]));
  const uint8_t month = static_cast<uint8_t>(digit(s[2]) * 10 + digit(s[3]));
  const uint8_t yy = static_cast<uint8_t>(digit(s[4]) * 10 + digit(s[5]));
  if (!valid_day_month(day, month)) return false;
  out->day = day;
  out->month = month;
  out->year = static_cast<uint16_t>(yy >= 80 ? 1900u + yy : 2000u + yy);
  out->valid = true;
  return true;
}

// [d]ddmm[.mmmm...] -> 1e-7 deg, rounded to nearest using the 8th decimal of the minutes.
// Integer arithmetic throughout: minutes in 1e-7 min stay below 6e8 and fit uint32.
bool parse_angle_e7(const char* s, uint8_t n, uint32_t max_deg, uint32_t* out) {
  uint8_t i = 0;
  uint32_t whole = 0;
  uint8_t whole_digits = 0;
  for (; i < n && is_digit(s[i]); ++i) {
    if (++whole_digits > 5) return false;
    whole = whole * 10u + digit(s[i]);
  }
  if (whole_digits < 2) return false;
  uint32_t frac_e7 = 0;
  uint8_t frac_digits = 0;
  uint8_t round_digit = 0;
  if (i < n) {
    if (s[i] != '.') return false;
    for (++i; i < n; ++i) {
      if (!is_digit(s[i])) return false;
      if (frac_digits < 7) {
        frac_e7 = frac_e7 * 10u + digit(s[i]);
      } else if (frac_digits == 7) {
        round_digit = digit(s[i]);
      }
      if (frac_digits < 8) ++frac_digits;
    }
  }
  for (uint8_t k = frac_digits; k < 7; ++k) frac_e7 *= 10u;
  const uint32_t deg = whole / 100u;
  const uint32_t min = whole % 100u;
  if (min >= 60u || deg > max_deg) return false;
  const uint32_t min_e7 = min * kE7 + frac_e7;
  uint32_t deg_e7 = min_e7 / 60u;
  const uint32_t rem = min_e7 % 60u;
  // Exact remainder in 1e-8 min is 10 rem + round_digit, out of 600 per 1e-7 deg.
  if ((10u * rem + round_digit) * 2u >= 600u) ++deg_e7;
  deg_e7 += deg * kE7;
  if (deg_e7 > max_deg * kE7) return false;
  *out = deg_e7;
  return true;
}

bool field_is(const char* s, uint8_t n, char c) { return n == 1 && s[0] == c; }

// Optional single character: empty gives 0; anything longer than one character is malformed.
bool parse_opt_char(const char* s, uint8_t n, char* out) {
  if (n > 1) return false;
  *out = n == 1 ? s[0] : '\0';
  return true;
}

// GNS/RMC mode letters. 'N' and empty are "no fix"; anything else must be a known letter.
bool valid_mode_char(char c) {
  return c == 'A' || c == 'D' || c == 'E' || c == 'F' || c == 'M' || c == 'N' || c == 'P' || c == 'R' ||
         c == 'S';
}

uint8_t mode_quality(char c) {
  switch (c) {
    case 'A': return 1;
    case 'D': return 2;
    case 'P': return 3;
    case 'R': return 4;
    case 'F': return 5;
    case 'E': return 6;
    case 'M': return 7;
    case 'S': return 8;
    default: return 0;
  }
}

NmeaTalker talker_of(char a, char b) {
  if (a == 'G') {
    switch (b) {
      case 'P': return NmeaTalker::kGp;
      case 'N': return NmeaTalker::kGn;
      case 'L': return NmeaTalker::kGl;
      case 'A': return NmeaTalker::kGa;
      case 'B': return NmeaTalker::kGb;
      default: return NmeaTalker::kNone;
    }
  }
  if (a == 'B' && b == 'D') return NmeaTalker::kBd;
  return NmeaTalker::kNone;
}

NmeaSentence sentence_of(const char* f) {
  if (util::flash_equals(f, 3, ROVER_PSTR("GGA"))) return NmeaSentence::kGga;
  if (util::flash_equals(f, 3, ROVER_PSTR("RMC"))) return NmeaSentence::kRmc;
  if (util::flash_equals(f, 3, ROVER_PSTR("VTG"))) return NmeaSentence::kVtg;
  if (util::flash_equals(f, 3, ROVER_PSTR("GSA"))) return NmeaSentence::kGsa;
  if (util::flash_equals(f, 3, ROVER_PSTR("GLL"))) return NmeaSentence::kGll;
  if (util::flash_equals(f, 3, ROVER_PSTR("GNS"))) return NmeaSentence::kGns;
  if (util::flash_equals(f, 3, ROVER_PSTR("ZDA"))) return NmeaSentence::kZda;
  return NmeaSentence::kNone;
}

// Fewest data fields (after the address) each sentence must carry: everything up to the last
// field that gives it meaning. Later optional fields (NMEA 2.3/4.1 additions) may be absent.
uint8_t min_fields(NmeaSentence s) {
  switch (s) {
    case NmeaSentence::kGga: return 9;   // ... altitude
    case NmeaSentence::kRmc: return 9;   // ... date
    case NmeaSentence::kVtg: return 8;   // ... speed km/h, 'K'
    case NmeaSentence::kGsa: return 17;  // ... VDOP
    case NmeaSentence::kGll: return 6;   // ... status
    case NmeaSentence::kGns: return 8;   // ... HDOP
    case NmeaSentence::kZda: return 4;   // ... year
    default: return 255;
  }
}

}  // namespace

NmeaParser::NmeaParser(const NmeaParserParams& params) : _params(params) {
  _params.max_sentence_chars = util::min_of(_params.max_sentence_chars, kBufferSize);
  reset();
}

void NmeaParser::reset() {
  _state = State::kIdle;
  _len = 0;
  _address_done = false;
  _type = NmeaSentence::kNone;
  _talker = NmeaTalker::kNone;
  _field_count = 0;
  // From flash: `_fix = NmeaFix();` and the like copy RAM images of their NaN defaults on the AVR.
  _counters = NmeaCounters();
  _fix = util::flash_default<NmeaFix>();
  _gga = util::flash_default<GgaData>();
  _rmc = util::flash_default<RmcData>();
  _vtg = util::flash_default<VtgData>();
  _gsa = util::flash_default<GsaData>();
  _gll = util::flash_default<GllData>();
  _gns = util::flash_default<GnsData>();
  _zda = util::flash_default<ZdaData>();
}

uint32_t NmeaParser::rejected() const {
  return _counters.checksum + _counters.malformed + _counters.overlong + _counters.missing_checksum +
         _counters.unsupported + _counters.truncated;
}

void NmeaParser::start_sentence() {
  _state = State::kBody;
  _len = 0;
  _address_done = false;
  _type = NmeaSentence::kNone;
  _talker = NmeaTalker::kNone;
}

void NmeaParser::flush() {
  if (_state == State::kBody) ++_counters.truncated;
  _state = State::kIdle;
}

uint16_t NmeaParser::feed_buffer(const uint8_t* data, size_t n) {
  uint16_t accepted = 0;
  for (size_t i = 0; i < n; ++i) {
    if (feed(data[i]) != NmeaSentence::kNone && accepted < 0xFFFFu) ++accepted;
  }
  return accepted;
}

NmeaSentence NmeaParser::feed(uint8_t byte) {
  // '$' always starts a sentence ('!' too: AIS-style encapsulation, then unsupported), so a lost
  // line end costs one sentence, not two.
  if (byte == '$' || byte == '!') {
    if (_state == State::kBody) ++_counters.truncated;
    start_sentence();
    return NmeaSentence::kNone;
  }
  const bool line_end = byte == '\r' || byte == '\n';
  switch (_state) {
    case State::kIdle:
      if (!line_end) ++_counters.noise_bytes;
      return NmeaSentence::kNone;
    case State::kSkip:
      if (line_end) _state = State::kIdle;
      return NmeaSentence::kNone;
    case State::kBody:
      break;
  }
  if (line_end) {
    _state = State::kIdle;
    return end_sentence();
  }
  if (byte < 0x20 || byte > 0x7E) {
    // NMEA is printable ASCII: a control or 8-bit byte means the line was corrupted or cut.
    ++_counters.truncated;
    _state = State::kSkip;
    return NmeaSentence::kNone;
  }
  if (_len >= _params.max_sentence_chars) {
    ++_counters.overlong;
    _state = State::kSkip;
    return NmeaSentence::kNone;
  }
  const char c = static_cast<char>(byte);
  _buf[_len++] = c;
  if (!_address_done && (c == ',' || c == '*')) {
    // Deciding at the address lets unsupported sentences (most of the traffic: GSV) be skipped
    // without buffering them, whatever their length.
    if (!classify_address()) _state = State::kSkip;
  }
  return NmeaSentence::kNone;
}

bool NmeaParser::classify_address() {
  _address_done = true;
  uint8_t n = 0;
  while (n < _len && _buf[n] != ',' && _buf[n] != '*') ++n;
  bool well_formed = n >= 1 && n <= kMaxAddressChars;
  for (uint8_t i = 0; i < n && well_formed; ++i) {
    const char c = _buf[i];
    well_formed = (c >= 'A' && c <= 'Z') || is_digit(c);
  }
  if (!well_formed) {
    ++_counters.malformed;
    return false;
  }
  if (n == 5 && _buf[0] != 'P') {
    _talker = talker_of(_buf[0], _buf[1]);
    _type = sentence_of(_buf + 2);
  }
  if (_talker == NmeaTalker::kNone || _type == NmeaSentence::kNone) {
    ++_counters.unsupported;
    return false;
  }
  return true;
}

NmeaSentence NmeaParser::end_sentence() {
  if (!_address_done && !classify_address()) return NmeaSentence::kNone;
  // The checksum must be the last three characters: '*' and two hex digits.
  const void* star_ptr = memchr(_buf, '*', _len);
  if (star_ptr == nullptr) {
    ++_counters.missing_checksum;
    return NmeaSentence::kNone;
  }
  const uint8_t star = static_cast<uint8_t>(static_cast<const char*>(star_ptr) - _buf);
  if (star + 3 != _len) {
    ++_counters.checksum;
    return NmeaSentence::kNone;
  }
  const int8_t hi = hex_value(_buf[star + 1]);
  const int8_t lo = hex_value(_buf[star + 2]);
  uint8_t sum = 0;
  for (uint8_t i = 0; i < star; ++i) sum = static_cast<uint8_t>(sum ^ static_cast<uint8_t>(_buf[i]));
  if (hi < 0 || lo < 0 || sum != static_cast<uint8_t>((hi << 4) | lo)) {
    ++_counters.checksum;
    return NmeaSentence::kNone;
  }
  _len = star;  // from here on the buffer is the address and the fields only
  split_fields();
  const NmeaSentence s = parse_fields();
  if (s == NmeaSentence::kNone) {
    ++_counters.malformed;
  } else {
    ++_counters.accepted;
  }
  return s;
}

void NmeaParser::split_fields() {
  _field_count = 1;
  _field_start[0] = 0;
  for (uint8_t i = 0; i < _len; ++i) {
    if (_buf[i] != ',') continue;
    // Fields past kMaxFields are never read by any parsed sentence: count them, do not store them.
    if (_field_count < kMaxFields) _field_start[_field_count] = static_cast<uint8_t>(i + 1);
    if (_field_count < 255) ++_field_count;
  }
}

const char* NmeaParser::field(uint8_t i, uint8_t* len) const {
  if (i >= _field_count || i >= kMaxFields) {
    *len = 0;
    return _buf;
  }
  const uint8_t start = _field_start[i];
  uint8_t end = start;
  while (end < _len && _buf[end] != ',') ++end;
  *len = static_cast<uint8_t>(end - start);
  return _buf + start;
}

bool NmeaParser::parse_position(uint8_t first, GeoPoint* out, bool* has) const {
  uint8_t n_lat, n_ns, n_lon, n_ew;
  const char* lat = field(first, &n_lat);
  const char* ns = field(static_cast<uint8_t>(first + 1), &n_ns);
  const char* lon = field(static_cast<uint8_t>(first + 2), &n_lon);
  const char* ew = field(static_cast<uint8_t>(first + 3), &n_ew);
  *has = false;
  *out = GeoPoint();
  if (n_lat == 0 && n_ns == 0 && n_lon == 0 && n_ew == 0) return true;  // no fix: no position
  uint32_t lat_e7 = 0, lon_e7 = 0;
  if (!parse_angle_e7(lat, n_lat, 90u, &lat_e7) || !parse_angle_e7(lon, n_lon, 180u, &lon_e7)) return false;
  const bool north = field_is(ns, n_ns, 'N');
  const bool east = field_is(ew, n_ew, 'E');
  if (!north && !field_is(ns, n_ns, 'S')) return false;
  if (!east && !field_is(ew, n_ew, 'W')) return false;
  const int32_t lat_s = static_cast<int32_t>(lat_e7);
  const int32_t lon_s = static_cast<int32_t>(lon_e7);
  // 180 deg W and 180 deg E are the same meridian; keep the documented (-180, 180] range.
  *out = GeoPoint(north ? lat_s : -lat_s, (east || lon_s == 180 * kE7PerDeg) ? lon_s : -lon_s);
  *has = true;
  return true;
}

template <class Data>
bool NmeaParser::parse_into(bool (NmeaParser::*parse)(Data*) const, Data* stored) {
  Data d = util::flash_default<Data>();
  if (!(this->*parse)(&d)) return false;
  *stored = d;
  return true;
}

NmeaSentence NmeaParser::parse_fields() {
  if (_field_count < static_cast<uint16_t>(min_fields(_type)) + 1u) return NmeaSentence::kNone;
  switch (_type) {
    case NmeaSentence::kGga:
      if (!parse_into(&NmeaParser::parse_gga, &_gga)) return NmeaSentence::kNone;
      apply_fix(_gga);
      break;
    case NmeaSentence::kRmc:
      if (!parse_into(&NmeaParser::parse_rmc, &_rmc)) return NmeaSentence::kNone;
      apply_position(_type, _rmc.time, _rmc.has_position, _rmc.position, _rmc.status_valid);
      if (_rmc.date.valid) _fix.date = _rmc.date;
      _fix.speed_m_s = _rmc.speed_m_s;
      _fix.course_deg = _rmc.course_deg;
      break;
    case NmeaSentence::kVtg:
      if (!parse_into(&NmeaParser::parse_vtg, &_vtg)) return NmeaSentence::kNone;
      _fix.speed_m_s = _vtg.speed_m_s;
      _fix.course_deg = _vtg.course_deg;
      break;
    case NmeaSentence::kGsa:
      if (!parse_into(&NmeaParser::parse_gsa, &_gsa)) return NmeaSentence::kNone;
      break;
    case NmeaSentence::kGll:
      if (!parse_into(&NmeaParser::parse_gll, &_gll)) return NmeaSentence::kNone;
      apply_position(_type, _gll.time, _gll.has_position, _gll.position, _gll.status_valid);
      break;
    case NmeaSentence::kGns:
      if (!parse_into(&NmeaParser::parse_gns, &_gns)) return NmeaSentence::kNone;
      apply_fix(_gns);
      break;
    case NmeaSentence::kZda:
      if (!parse_into(&NmeaParser::parse_zda, &_zda)) return NmeaSentence::kNone;
      if (_zda.time.valid) _fix.time = _zda.time;
      if (_zda.date.valid) _fix.date = _zda.date;
      break;
    case NmeaSentence::kNone:
      return NmeaSentence::kNone;
  }
  return _type;
}

void NmeaParser::apply_position(NmeaSentence s, const NmeaTime& time, bool has_position, GeoPoint p,
                                bool valid) {
  if (time.valid) _fix.time = time;
  _fix.source = s;
  _fix.valid = valid && has_position;
  // Receivers repeat their last position with a "no fix" flag; it must not overwrite a good one.
  if (_fix.valid) {
    _fix.position = p;
    ++_fix.position_updates;
  }
}

template <class FixData>
void NmeaParser::apply_fix(const FixData& d) {
  apply_position(_type, d.time, d.has_position, d.position, d.quality > 0);
  _fix.quality = d.quality;
  _fix.satellites = d.satellites;
  _fix.hdop = d.hdop;
  _fix.altitude_m = d.altitude_m;
}

bool NmeaParser::decimal_field(uint8_t i, float* out) const {
  uint8_t n;
  const char* f = field(i, &n);
  return parse_opt_decimal(f, n, out);
}

bool NmeaParser::u8_field(uint8_t i, uint8_t max, uint8_t* out) const {
  uint8_t n;
  const char* f = field(i, &n);
  return parse_opt_u8(f, n, max, out);
}

bool NmeaParser::time_field(uint8_t i, NmeaTime* out) const {
  uint8_t n;
  const char* f = field(i, &n);
  return parse_time(f, n, out);
}

bool NmeaParser::status_field(uint8_t i, bool* active) const {
  uint8_t n;
  const char* f = field(i, &n);
  *active = field_is(f, n, 'A');
  return *active || n == 0 || field_is(f, n, 'V');
}

bool NmeaParser::mode_field(uint8_t i, char* out) const {
  uint8_t n;
  const char* f = field(i, &n);
  return parse_opt_char(f, n, out) && (*out == '\0' || valid_mode_char(*out));
}

// A sentence that fails is dropped whole (parse_fields), so the fields may be read in any order.
template <class FixData>
bool NmeaParser::parse_fix_fields(FixData* out) const {
  out->talker = _talker;
  return time_field(1, &out->time) && parse_position(2, &out->position, &out->has_position) &&
         u8_field(7, 255, &out->satellites) && decimal_field(8, &out->hdop) && decimal_field(9, &out->altitude_m);
}

bool NmeaParser::parse_gga(GgaData* out) const {
  // 1 time, 2-5 lat N lon E, 6 quality, 7 satellites, 8 HDOP, 9 altitude, 10 M, 11 geoid, 12 M, 13 age, 14 station
  return parse_fix_fields(out) && u8_field(6, 9, &out->quality) && decimal_field(11, &out->geoid_separation_m);
}

bool NmeaParser::parse_rmc(RmcData* out) const {
  // 1 time, 2 status, 3-6 lat N lon E, 7 speed kn, 8 course, 9 date, 10 variation, 11 E/W, 12 mode
  out->talker = _talker;
  if (!time_field(1, &out->time)) return false;
  bool active = false;
  if (!status_field(2, &active)) return false;
  if (!parse_position(3, &out->position, &out->has_position)) return false;
  float knots = NAN;
  if (!decimal_field(7, &knots)) return false;
  out->speed_m_s = knots * kKnotToMS;
  if (!decimal_field(8, &out->course_deg)) return false;
  uint8_t n;
  const char* f = field(9, &n);
  if (!parse_date_ddmmyy(f, n, &out->date)) return false;
  if (!decimal_field(10, &out->magnetic_variation_deg)) return false;
  f = field(11, &n);
  if (field_is(f, n, 'W')) {
    out->magnetic_variation_deg = -out->magnetic_variation_deg;
  } else if (n != 0 && !field_is(f, n, 'E')) {
    return false;
  }
  if (!mode_field(12, &out->mode)) return false;
  out->status_valid = active && out->mode != 'N';
  return true;
}

bool NmeaParser::parse_vtg(VtgData* out) const {
  // 1 course true, 2 T, 3 course magnetic, 4 M, 5 speed kn, 6 N, 7 speed km/h, 8 K, 9 mode
  out->talker = _talker;
  if (!decimal_field(1, &out->course_deg)) return false;
  if (!decimal_field(3, &out->course_magnetic_deg)) return false;
  float knots = NAN, kmh = NAN;
  if (!decimal_field(5, &knots)) return false;
  if (!decimal_field(7, &kmh)) return false;
  out->speed_m_s = util::is_finite(knots) ? knots * kKnotToMS : kmh * kKmhToMS;
  return mode_field(9, &out->mode);
}

bool NmeaParser::parse_gsa(GsaData* out) const {
  // 1 selection A/M, 2 fix type, 3-14 satellite ids, 15 PDOP, 16 HDOP, 17 VDOP, 18 system id
  uint8_t n;
  const char* f;
  out->talker = _talker;
  f = field(1, &n);
  if (!parse_opt_char(f, n, &out->selection)) return false;
  if (out->selection != '\0' && out->selection != 'A' && out->selection != 'M') return false;
  if (!u8_field(2, 3, &out->fix_type)) return false;
  out->satellites_used = 0;
  for (uint8_t i = 3; i <= 14; ++i) {
    f = field(i, &n);
    if (n == 0) continue;
    uint32_t id = 0;
    if (!parse_uint(f, n, 999u, &id)) return false;
    ++out->satellites_used;
  }
  if (!decimal_field(15, &out->pdop)) return false;
  if (!decimal_field(16, &out->hdop)) return false;
  if (!decimal_field(17, &out->vdop)) return false;
  return u8_field(18, 15, &out->system_id);
}

bool NmeaParser::parse_gll(GllData* out) const {
  // 1-4 lat N lon E, 5 time, 6 status, 7 mode
  out->talker = _talker;
  if (!parse_position(1, &out->position, &out->has_position)) return false;
  if (!time_field(5, &out->time)) return false;
  bool active = false;
  if (!status_field(6, &active)) return false;
  if (!mode_field(7, &out->mode)) return false;
  out->status_valid = active && out->mode != 'N';
  return true;
}

bool NmeaParser::parse_gns(GnsData* out) const {
  // 1 time, 2-5 lat N lon E, 6 mode letters (one per constellation), 7 satellites, 8 HDOP,
  // 9 orthometric height, 10 geoid separation, 11 age, 12 station, 13 navigational status
  if (!parse_fix_fields(out)) return false;
  uint8_t n;
  const char* f = field(6, &n);
  out->quality = 0;
  for (uint8_t i = 0; i < n; ++i) {
    if (!valid_mode_char(f[i])) return false;
    if (out->quality == 0) out->quality = mode_quality(f[i]);
  }
  return decimal_field(10, &out->geoid_separation_m);
}

bool NmeaParser::parse_zda(ZdaData* out) const {
  // 1 time, 2 day, 3 month, 4 year, 5 zone hours, 6 zone minutes (local zone ignored: UTC is what we use)
  out->talker = _talker;
  if (!time_field(1, &out->time)) return false;
  uint8_t nd, nm, ny;
  const char* fd = field(2, &nd);
  const char* fm = field(3, &nm);
  const char* fy = field(4, &ny);
  out->date = NmeaDate();
  if (nd == 0 && nm == 0 && ny == 0) return true;
  uint32_t day = 0, month = 0, year = 0;
  if (nd > 2 || nm > 2 || ny != 4) return false;
  if (!parse_uint(fd, nd, 31u, &day) || !parse_uint(fm, nm, 12u, &month) || !parse_uint(fy, ny, 9999u, &year))
    return false;
  if (!valid_day_month(static_cast<uint8_t>(day), static_cast<uint8_t>(month))) return false;
  out->date.day = static_cast<uint8_t>(day);
  out->date.month = static_cast<uint8_t>(month);
  out->date.year = static_cast<uint16_t>(year);
  out->date.valid = true;
  return true;
}

}  // namespace sensing
}  // namespace rover
