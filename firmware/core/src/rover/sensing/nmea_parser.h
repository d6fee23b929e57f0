// SPDX-License-Identifier: MIT
#pragma once
// NMEA 0183 (v2.3 to 4.11) sentence parser for the GPS UART, fed one byte at a time.
// Accepted: talkers GP GN GL GA BD GB, sentences GGA RMC VTG GSA GLL GNS ZDA, checksum required.
// Every other sentence (GSV, TXT, proprietary $P...) is counted as unsupported and skipped without
// being buffered. Anything that fails is counted by reason (NmeaCounters) and changes no data.
// Positions are int32 in 1e-7 deg (GeoPoint): a float would give only ~0.5 m at 50 deg, and the
// local ENU plane (geodetic.h) needs centimetres. Absent numeric fields are NaN (floats) or 0.
// There is no seed variant: the seed used an Arduino GPS library and gives no parsing algorithm.
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "rover/sensing/geodetic.h"

namespace rover {
namespace sensing {

/// Sentence formatter of an accepted sentence; kNone when feed() completed nothing.
enum class NmeaSentence : uint8_t { kNone = 0, kGga, kRmc, kVtg, kGsa, kGll, kGns, kZda };

/// Talker of an accepted sentence (GP GPS, GN multi-GNSS, GL GLONASS, GA Galileo, BD/GB BeiDou).
enum class NmeaTalker : uint8_t { kNone = 0, kGp, kGn, kGl, kGa, kBd, kGb };

/// UTC time of day; valid is false when the field was empty.
struct NmeaTime {
  uint8_t hour{0};
  uint8_t minute{0};
  /// 0..60 (60 only for a leap second).
  uint8_t second{0};
  /// Fraction of the second, truncated to ms.
  uint16_t millisecond{0};
  bool valid{false};
};

/// UTC calendar date; valid is false when unknown.
struct NmeaDate {
  /// Four-digit year (RMC's yy maps to 1980..2079).
  uint16_t year{0};
  uint8_t month{0};
  uint8_t day{0};
  bool valid{false};
};

/// GGA: fix data.
struct GgaData {
  NmeaTalker talker{NmeaTalker::kNone};
  NmeaTime time;
  /// False when the latitude/longitude fields were empty (then position is 0, 0).
  bool has_position{false};
  GeoPoint position;
  /// 0 invalid, 1 GPS, 2 DGPS, 3 PPS, 4 RTK fixed, 5 RTK float, 6 estimated, 7 manual, 8 simulated; empty = 0.
  uint8_t quality{0};
  /// Satellites used; empty = 0.
  uint8_t satellites{0};
  /// Horizontal dilution of precision; NaN when empty.
  float hdop{NAN};
  /// Antenna altitude above mean sea level; NaN when empty [m].
  float altitude_m{NAN};
  /// Geoid height above the WGS-84 ellipsoid; NaN when empty [m].
  float geoid_separation_m{NAN};
};

/// RMC: recommended minimum data.
struct RmcData {
  NmeaTalker talker{NmeaTalker::kNone};
  NmeaTime time;
  NmeaDate date;
  /// Status 'A' and a mode indicator (if any) other than 'N'.
  bool status_valid{false};
  /// NMEA 2.3 mode indicator (A autonomous, D differential, E estimated, N not valid, ...); 0 if absent.
  char mode{0};
  bool has_position{false};
  GeoPoint position;
  /// Speed over ground; NaN when empty [m/s].
  float speed_m_s{NAN};
  /// Course over ground, clockwise from true north; NaN when empty [deg].
  float course_deg{NAN};
  /// Magnetic variation, east positive; NaN when empty [deg].
  float magnetic_variation_deg{NAN};
};

/// VTG: course and speed over ground.
struct VtgData {
  NmeaTalker talker{NmeaTalker::kNone};
  /// Course clockwise from true north; NaN when empty [deg].
  float course_deg{NAN};
  /// Course clockwise from magnetic north; NaN when empty [deg].
  float course_magnetic_deg{NAN};
  /// Speed over ground (from knots, else from km/h); NaN when both are empty [m/s].
  float speed_m_s{NAN};
  /// Mode indicator; 0 if absent.
  char mode{0};
};

/// GSA: DOP and active satellites (one per constellation with talker GN).
struct GsaData {
  NmeaTalker talker{NmeaTalker::kNone};
  /// 'A' automatic or 'M' manual 2D/3D selection; 0 if empty.
  char selection{0};
  /// 1 no fix, 2 2D, 3 3D; 0 if empty.
  uint8_t fix_type{0};
  /// Non-empty satellite id fields (of 12).
  uint8_t satellites_used{0};
  /// Dilutions of precision; NaN when empty.
  float pdop{NAN};
  float hdop{NAN};
  float vdop{NAN};
  /// NMEA 4.1 GNSS system id (1 GPS, 2 GLONASS, 3 Galileo, 4 BeiDou); 0 if absent.
  uint8_t system_id{0};
};

/// GLL: geographic position.
struct GllData {
  NmeaTalker talker{NmeaTalker::kNone};
  NmeaTime time;
  /// Status 'A' and a mode indicator (if any) other than 'N'.
  bool status_valid{false};
  char mode{0};
  bool has_position{false};
  GeoPoint position;
};

/// GNS: multi-constellation fix data.
struct GnsData {
  NmeaTalker talker{NmeaTalker::kNone};
  NmeaTime time;
  bool has_position{false};
  GeoPoint position;
  /// The first mode character that is not 'N' mapped to the GGA scale (A 1, D 2, P 3, R 4, F 5, E 6,
  /// M 7, S 8); 0 when every constellation says 'N' or the field is empty.
  uint8_t quality{0};
  uint8_t satellites{0};
  float hdop{NAN};
  /// Orthometric height; NaN when empty [m].
  float altitude_m{NAN};
  float geoid_separation_m{NAN};
};

/// ZDA: UTC time and date.
struct ZdaData {
  NmeaTalker talker{NmeaTalker::kNone};
  NmeaTime time;
  NmeaDate date;
};

/// The receiver's latest state, merged from the accepted sentences in arrival order.
struct NmeaFix {
  /// The last position sentence (GGA, RMC, GLL, GNS) carried a position and said it is a fix
  /// (GGA/GNS quality > 0, RMC/GLL status valid).
  bool valid{false};
  /// Position of the last valid fix (kept while later sentences say "no fix") [1e-7 deg].
  GeoPoint position;
  /// Time of the last sentence that had one.
  NmeaTime time;
  /// Date of the last RMC or ZDA that had one.
  NmeaDate date;
  /// From the last GGA/GNS.
  uint8_t quality{0};
  uint8_t satellites{0};
  float hdop{NAN};
  float altitude_m{NAN};
  /// From the last RMC/VTG; NaN when unknown [m/s], [deg clockwise from true north].
  float speed_m_s{NAN};
  float course_deg{NAN};
  /// Incremented by every valid fix, i.e. whenever position is written (fresh-fix detector).
  uint32_t position_updates{0};
  /// The sentence that last updated position or validity.
  NmeaSentence source{NmeaSentence::kNone};
};

/// What the parser accepted and why it rejected the rest (counts since construction or reset()).
struct NmeaCounters {
  /// Sentences parsed and applied.
  uint32_t accepted{0};
  /// '*' present but the two hex digits are missing, not hex, or do not match the XOR.
  uint32_t checksum{0};
  /// Checksum right but a field is out of range or not a number, too few fields, or a bad address.
  uint32_t malformed{0};
  /// Longer than NmeaParserParams::max_sentence_chars before the line end.
  uint32_t overlong{0};
  /// Line ended without a '*hh' checksum.
  uint32_t missing_checksum{0};
  /// Well-formed address of a sentence or talker we do not parse (GSV, TXT, $P..., ...).
  uint32_t unsupported{0};
  /// Cut short: a new '$' or a byte that is not printable ASCII before the line end (or flush()).
  uint32_t truncated{0};
  /// Bytes outside any sentence, line ends excluded (wrong baud rate shows up here).
  uint32_t noise_bytes{0};
};

struct NmeaParserParams {
  /// Longest accepted sentence, counted after '$' up to the line end and including "*hh". The
  /// standard allows 79 (82 with '$' and CR LF); real receivers send up to 90 (8 decimals of
  /// minutes, see nmea-rtk.log). Clamped to NmeaParser::kBufferSize.
  uint8_t max_sentence_chars{96};
};

/// Byte-by-byte NMEA 0183 parser with a fixed buffer (no heap).
class NmeaParser {
 public:
  /// Buffer capacity: the largest usable max_sentence_chars.
  static constexpr uint8_t kBufferSize = 96;
  /// Field starts remembered per sentence (GSA, the widest parsed sentence, has 19 with the address).
  static constexpr uint8_t kMaxFields = 24;

  explicit NmeaParser(const NmeaParserParams& params = NmeaParserParams());

  /// Consume one received byte; returns the sentence type when it completed an accepted sentence.
  NmeaSentence feed(uint8_t byte);
  /// Consume n bytes; returns how many sentences were accepted (per-sentence data: use feed()).
  uint16_t feed_buffer(const uint8_t* data, size_t n);
  /// End of input: a sentence in progress counts as truncated.
  void flush();
  /// Forget all data and counters.
  void reset();

  const NmeaCounters& counters() const { return _counters; }
  /// Sum of the rejection counters (checksum, malformed, overlong, missing, unsupported, truncated).
  uint32_t rejected() const;
  const NmeaFix& fix() const { return _fix; }
  const GgaData& gga() const { return _gga; }
  const RmcData& rmc() const { return _rmc; }
  const VtgData& vtg() const { return _vtg; }
  const GsaData& gsa() const { return _gsa; }
  const GllData& gll() const { return _gll; }
  const GnsData& gns() const { return _gns; }
  const ZdaData& zda() const { return _zda; }
  const NmeaParserParams& params() const { return _params; }

 private:
  enum class State : uint8_t { kIdle, kBody, kSkip };

  void start_sentence();
  NmeaSentence end_sentence();
  /// Classifies the address when its ',' (or the line end) arrives; false = skip the sentence.
  bool classify_address();
  void split_fields();
  NmeaSentence parse_fields();
  /// parse(&d) on a fresh d (defaults from flash), copied to *stored only when it succeeds: a
  /// sentence that fails changes no data.
  template <class Data>
  bool parse_into(bool (NmeaParser::*parse)(Data*) const, Data* stored);

  bool parse_gga(GgaData* out) const;
  bool parse_rmc(RmcData* out) const;
  bool parse_vtg(VtgData* out) const;
  bool parse_gsa(GsaData* out) const;
  bool parse_gll(GllData* out) const;
  bool parse_gns(GnsData* out) const;
  bool parse_zda(ZdaData* out) const;

  /// Field i (0 = address): pointer into the buffer and its length (0 for absent fields).
  const char* field(uint8_t i, uint8_t* len) const;
  /// Field i by one rule each; false when it is malformed. Optional decimal (empty = NaN), optional
  /// unsigned <= max (empty = 0), optional hhmmss[.f] time, status 'A' / 'V' / empty (active only
  /// for 'A'), mode letter (empty = 0).
  bool decimal_field(uint8_t i, float* out) const;
  bool u8_field(uint8_t i, uint8_t max, uint8_t* out) const;
  bool time_field(uint8_t i, NmeaTime* out) const;
  bool status_field(uint8_t i, bool* active) const;
  bool mode_field(uint8_t i, char* out) const;
  bool parse_position(uint8_t lat_field, GeoPoint* out, bool* has) const;
  /// The fields GGA and GNS share (same numbers): talker, 1 time, 2-5 position, 7 satellites,
  /// 8 HDOP, 9 altitude. FixData is GgaData or GnsData.
  template <class FixData>
  bool parse_fix_fields(FixData* out) const;
  void apply_position(NmeaSentence s, const NmeaTime& time, bool has_position, GeoPoint p, bool valid);
  /// What a GGA or GNS changes in the fix (a fix when quality > 0).
  template <class FixData>
  void apply_fix(const FixData& d);

  NmeaParserParams _params;
  State _state{State::kIdle};
  uint8_t _len{0};
  bool _address_done{false};
  NmeaSentence _type{NmeaSentence::kNone};
  NmeaTalker _talker{NmeaTalker::kNone};
  uint8_t _field_count{0};
  char _buf[kBufferSize];
  uint8_t _field_start[kMaxFields];

  NmeaCounters _counters;
  NmeaFix _fix;
  GgaData _gga;
  RmcData _rmc;
  VtgData _vtg;
  GsaData _gsa;
  GllData _gll;
  GnsData _gns;
  ZdaData _zda;
};

}  // namespace sensing
}  // namespace rover
