// SPDX-License-Identifier: MIT
// Bindings of firmware/core log (the SD / serial CSV record and the 8.3 log file names) as
// megarover._core.log. Translation only: tools read and write logs with this formatter and
// parser. Enum values drop the C++ `k` and are snake_case; constants are UPPER_CASE; C++ "false +
// out parameter" results become None.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "helpers.h"
#include "register.h"
#include "rover/log/log_name.h"
#include "rover/log/log_record.h"

namespace nb = nanobind;
using namespace rover::log;

namespace {

#define ROVER_LOG_RECORD(X, T)                                                                              \
  X(T, t_ms) X(T, v_left_m_s) X(T, v_right_m_s) X(T, ticks_left) X(T, ticks_right) X(T, yaw_rate_rad_s)     \
  X(T, yaw_rad) X(T, compass_yaw_rad) X(T, compass_valid) X(T, gyro_valid) X(T, sonar_left_m)               \
  X(T, sonar_middle_m) X(T, sonar_right_m) X(T, sonar_left_status) X(T, sonar_middle_status)                \
  X(T, sonar_right_status) X(T, line_code) X(T, gps_lat_e7) X(T, gps_lon_e7) X(T, gps_quality)              \
  X(T, gps_satellites) X(T, gps_hdop) X(T, gps_age_ms) X(T, est_x_m) X(T, est_y_m) X(T, est_yaw_rad)        \
  X(T, cmd_v_m_s) X(T, cmd_yaw_rate_rad_s) X(T, pwm_left) X(T, pwm_right) X(T, dir_left) X(T, dir_right)    \
  X(T, mode) X(T, observer) X(T, failsafe) X(T, guidance_state) X(T, target_x_m) X(T, target_y_m)           \
  X(T, link_lost) X(T, link_rejected)
#define ROVER_COLUMN_SPEC(X, T) X(T, name) X(T, kind) X(T, decimals) X(T, min_raw) X(T, max_raw)

}  // namespace

void register_log(nb::module_& m) {
  auto s = m.def_submodule("log", "SD / serial log record (CSV) and 8.3 log file names");

  s.attr("LOG_PERIOD_MS") = kLogPeriodMs;
  s.attr("COLUMN_COUNT") = kColumnCount;
  s.attr("MAX_ROW_CHARS") = kMaxRowChars;
  s.attr("HEADER_CHARS") = kHeaderChars;
  s.attr("MAX_LOG_NUMBER") = kMaxLogNumber;
  s.attr("FIRST_LOG_NUMBER") = kFirstLogNumber;
  s.attr("LOG_NAME_CHARS") = kLogNameChars;

  nb::enum_<ColumnKind>(s, "ColumnKind")
      .value("unsigned", ColumnKind::kUnsigned)
      .value("integer", ColumnKind::kInteger)
      .value("real", ColumnKind::kReal);
  {
    // name is a C string: a str property rather than a plain field (the __repr__ quotes it too).
    auto cls = nb::class_<ColumnSpec>(s, "ColumnSpec",
                                      "One column of the log table; ranges in raw units (value * 10**decimals).")
                   .def_prop_ro("name", [](const ColumnSpec& c) { return std::string(c.name); })
                   .def_ro("kind", &ColumnSpec::kind)
                   .def_ro("decimals", &ColumnSpec::decimals)
                   .def_ro("min_raw", &ColumnSpec::min_raw)
                   .def_ro("max_raw", &ColumnSpec::max_raw);
    ROVER_DEF_REPR(cls, ColumnSpec, ROVER_COLUMN_SPEC);
  }
  s.def(
      "column_spec",
      [](uint8_t i) {
        if (i >= kColumnCount) throw nb::index_error("column index out of range");
        return column_spec(i);
      },
      nb::arg("i"), nb::rv_policy::copy, "Column i of the table (0 <= i < COLUMN_COUNT).");

  ROVER_BIND_STRUCT(s, LogRecord, ROVER_LOG_RECORD);

  nb::enum_<ParseStatus>(s, "ParseStatus")
      .value("ok", ParseStatus::kOk)
      .value("empty", ParseStatus::kEmpty)
      .value("too_few_columns", ParseStatus::kTooFewColumns)
      .value("too_many_columns", ParseStatus::kTooManyColumns)
      .value("bad_field", ParseStatus::kBadField);

  s.def(
      "format_header",
      []() {
        char buf[kHeaderChars + 1];
        const size_t n = format_header(buf, sizeof buf);
        return std::string(buf, n);
      },
      "The header line, ending in '\\n'.");
  s.def(
      "format_row",
      [](const LogRecord& r, size_t capacity) {
        std::vector<char> buf(capacity == 0 ? 1 : capacity);
        const size_t n = format_row(r, capacity == 0 ? nullptr : buf.data(), capacity);
        return std::string(buf.data(), n);
      },
      nb::arg("record"), nb::arg("capacity") = kMaxRowChars + 1,
      "One row ending in '\\n'; '' if it does not fit `capacity` characters (NUL included).");
  s.def(
      "parse_row",
      [](const std::string& line) -> std::tuple<ParseStatus, std::optional<LogRecord>, std::optional<uint8_t>> {
        LogRecord r;
        uint8_t col = 0;
        const ParseStatus st = parse_row(line.data(), line.size(), &r, &col);
        if (st == ParseStatus::kOk) return {st, r, std::nullopt};
        if (st == ParseStatus::kEmpty) return {st, std::nullopt, std::nullopt};
        return {st, std::nullopt, col};
      },
      nb::arg("line"), "Row -> (ParseStatus, LogRecord or None, offending column index or None).");
  s.def(
      "is_header", [](const std::string& line) { return is_header(line.data(), line.size()); }, nb::arg("line"),
      "True if the line is this format's header.");

  s.def(
      "format_log_name",
      [](uint32_t number) -> std::optional<std::string> {
        char buf[kLogNameChars + 1];
        if (!format_log_name(number, buf, sizeof buf)) return std::nullopt;
        return std::string(buf);
      },
      nb::arg("number"), "'LOGnnnnn.CSV', or None above MAX_LOG_NUMBER.");
  s.def(
      "parse_log_name",
      [](const std::string& name) -> std::optional<uint32_t> {
        uint32_t n;
        if (name.find('\0') != std::string::npos || !parse_log_name(name.c_str(), &n)) return std::nullopt;
        return n;
      },
      nb::arg("name"), "Number of a log file name, or None if it is not one.");
  s.def(
      "next_log_number",
      [](bool any_existing, uint32_t highest_existing) -> std::optional<uint32_t> {
        uint32_t n;
        if (!next_log_number(any_existing, highest_existing, &n)) return std::nullopt;
        return n;
      },
      nb::arg("any_existing"), nb::arg("highest_existing"), "Next free log number, or None when none is left.");
  nb::class_<LogNameScanner>(s, "LogNameScanner", "Collects directory entries, then names the next free log.")
      .def(nb::init<>())
      .def(
          "add", [](LogNameScanner& sc, const std::string& name) {
            return name.find('\0') == std::string::npos && sc.add(name.c_str());
          },
          nb::arg("name"))
      .def("any", &LogNameScanner::any)
      .def("highest", &LogNameScanner::highest)
      .def("next_number",
           [](const LogNameScanner& sc) -> std::optional<uint32_t> {
             uint32_t n;
             if (!sc.next_number(&n)) return std::nullopt;
             return n;
           })
      .def("next_name", [](const LogNameScanner& sc) -> std::optional<std::string> {
        char buf[kLogNameChars + 1];
        if (!sc.next_name(buf, sizeof buf)) return std::nullopt;
        return std::string(buf);
      });
}
