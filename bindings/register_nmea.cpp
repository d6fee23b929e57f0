// SPDX-License-Identifier: MIT
// Bindings of the NMEA 0183 parser and the geodetic <-> local ENU conversion (firmware/core
// sensing) into megarover._core.sensing. Translation only. Enum values drop the C++ `k` and are
// snake_case (kGga -> gga); char fields are 1-character str ("\x00" when absent); local points
// are (x_m, y_m) tuples as in the other sensing bindings.
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include <string>
#include <tuple>

#include "helpers.h"
#include "register.h"
#include "rover/sensing/geodetic.h"
#include "rover/sensing/nmea_parser.h"

namespace nb = nanobind;
using namespace rover::sensing;

namespace {

// One field list per struct drives its attributes and __repr__ (helpers.h).
#define ROVER_GEO_POINT(X, T) X(T, lat_e7) X(T, lon_e7)
#define ROVER_GEODETIC_PARAMS(X, T) X(T, earth_radius_m) X(T, origin_lat_e7) X(T, origin_lon_e7)
#define ROVER_NMEA_TIME(X, T) X(T, hour) X(T, minute) X(T, second) X(T, millisecond) X(T, valid)
#define ROVER_NMEA_DATE(X, T) X(T, year) X(T, month) X(T, day) X(T, valid)
#define ROVER_GGA_DATA(X, T)                                                                            \
  X(T, talker) X(T, time) X(T, has_position) X(T, position) X(T, quality) X(T, satellites) X(T, hdop) \
  X(T, altitude_m) X(T, geoid_separation_m)
#define ROVER_RMC_DATA(X, T)                                                                           \
  X(T, talker) X(T, time) X(T, date) X(T, status_valid) X(T, mode) X(T, has_position) X(T, position) \
  X(T, speed_m_s) X(T, course_deg) X(T, magnetic_variation_deg)
#define ROVER_VTG_DATA(X, T) X(T, talker) X(T, course_deg) X(T, course_magnetic_deg) X(T, speed_m_s) X(T, mode)
#define ROVER_GSA_DATA(X, T) \
  X(T, talker) X(T, selection) X(T, fix_type) X(T, satellites_used) X(T, pdop) X(T, hdop) X(T, vdop) X(T, system_id)
#define ROVER_GLL_DATA(X, T) X(T, talker) X(T, time) X(T, status_valid) X(T, mode) X(T, has_position) X(T, position)
#define ROVER_GNS_DATA(X, T)                                                                                   \
  X(T, talker) X(T, time) X(T, has_position) X(T, position) X(T, quality) X(T, satellites) X(T, hdop) \
  X(T, altitude_m) X(T, geoid_separation_m)
#define ROVER_ZDA_DATA(X, T) X(T, talker) X(T, time) X(T, date)
#define ROVER_NMEA_FIX(X, T)                                                                                 \
  X(T, valid) X(T, position) X(T, time) X(T, date) X(T, quality) X(T, satellites) X(T, hdop) X(T, altitude_m) \
  X(T, speed_m_s) X(T, course_deg) X(T, position_updates) X(T, source)
#define ROVER_NMEA_COUNTERS(X, T)                                                                              \
  X(T, accepted) X(T, checksum) X(T, malformed) X(T, overlong) X(T, missing_checksum) X(T, unsupported) \
  X(T, truncated) X(T, noise_bytes)
#define ROVER_NMEA_PARSER_PARAMS(X, T) X(T, max_sentence_chars)

// The sensing submodule may already exist (register_sensing runs first in _core.cpp); reuse it.
nb::module_ sensing_module(nb::module_& m) {
  if (nb::hasattr(m, "sensing")) return nb::borrow<nb::module_>(m.attr("sensing"));
  return m.def_submodule("sensing", "Raw sensor readings -> SI (firmware/core/src/rover/sensing)");
}

void bind_geodetic(nb::module_& s) {
  s.attr("E7_PER_DEG") = kE7PerDeg;
  ROVER_BIND_STRUCT_DOC(s, GeoPoint, ROVER_GEO_POINT, "Latitude/longitude in 1e-7 deg (north, east positive).")
      .def(nb::init<int32_t, int32_t>(), nb::arg("lat_e7"), nb::arg("lon_e7"))
      .def("__eq__", [](const GeoPoint& a, const GeoPoint& b) { return a.lat_e7 == b.lat_e7 && a.lon_e7 == b.lon_e7; });
  ROVER_BIND_STRUCT_DOC(s, GeodeticParams, ROVER_GEODETIC_PARAMS,
                        "R_E [m] and origin [1e-7 deg] of the local ENU plane (MODEL.md section 12).");
  s.def("lon_diff_e7", &lon_diff_e7, nb::arg("a_lon_e7"), nb::arg("b_lon_e7"),
        "Longitude difference a - b wrapped to (-180e7, 180e7] [1e-7 deg].");
  nb::class_<GeodeticConverter>(s, "GeodeticConverter",
                                "Geodetic <-> local ENU: x = R_E cos(beta0) dlambda, y = R_E dbeta [m].")
      .def(nb::init<const GeodeticParams&>(), nb::arg("params") = GeodeticParams())
      .def("set_origin", &GeodeticConverter::set_origin, nb::arg("origin"))
      .def("origin", &GeodeticConverter::origin)
      .def(
          "to_local",
          [](const GeodeticConverter& g, const GeoPoint& p) {
            const rover::math::Vec2 v = g.to_local(p);
            return std::make_tuple(v.x, v.y);
          },
          nb::arg("point"), "Local ENU (x_m East, y_m North) of a geodetic point.")
      .def(
          "to_geodetic",
          [](const GeodeticConverter& g, float x_m, float y_m) { return g.to_geodetic(rover::math::Vec2(x_m, y_m)); },
          nb::arg("x_m"), nb::arg("y_m"), "Geodetic point of a local ENU point (nearest 1e-7 deg).")
      .def("north_m_per_e7", &GeodeticConverter::north_m_per_e7)
      .def("east_m_per_e7", &GeodeticConverter::east_m_per_e7)
      .def("params", &GeodeticConverter::params, nb::rv_policy::copy);
}

void bind_nmea(nb::module_& s) {
  nb::enum_<NmeaSentence>(s, "NmeaSentence")
      .value("none", NmeaSentence::kNone)
      .value("gga", NmeaSentence::kGga)
      .value("rmc", NmeaSentence::kRmc)
      .value("vtg", NmeaSentence::kVtg)
      .value("gsa", NmeaSentence::kGsa)
      .value("gll", NmeaSentence::kGll)
      .value("gns", NmeaSentence::kGns)
      .value("zda", NmeaSentence::kZda);
  nb::enum_<NmeaTalker>(s, "NmeaTalker")
      .value("none", NmeaTalker::kNone)
      .value("gp", NmeaTalker::kGp)
      .value("gn", NmeaTalker::kGn)
      .value("gl", NmeaTalker::kGl)
      .value("ga", NmeaTalker::kGa)
      .value("bd", NmeaTalker::kBd)
      .value("gb", NmeaTalker::kGb);

  ROVER_BIND_STRUCT_DOC(s, NmeaTime, ROVER_NMEA_TIME, "UTC time of day (valid False when the field was empty).");
  ROVER_BIND_STRUCT_DOC(s, NmeaDate, ROVER_NMEA_DATE, "UTC date (valid False when unknown).");
  ROVER_BIND_STRUCT_DOC(s, GgaData, ROVER_GGA_DATA, "GGA fix data; NaN floats for empty fields.");
  ROVER_BIND_STRUCT_DOC(s, RmcData, ROVER_RMC_DATA, "RMC recommended minimum; speed [m/s], course [deg].");
  ROVER_BIND_STRUCT_DOC(s, VtgData, ROVER_VTG_DATA, "VTG course and speed over ground.");
  ROVER_BIND_STRUCT_DOC(s, GsaData, ROVER_GSA_DATA, "GSA DOPs and active satellites.");
  ROVER_BIND_STRUCT_DOC(s, GllData, ROVER_GLL_DATA, "GLL geographic position.");
  ROVER_BIND_STRUCT_DOC(s, GnsData, ROVER_GNS_DATA, "GNS multi-constellation fix data.");
  ROVER_BIND_STRUCT_DOC(s, ZdaData, ROVER_ZDA_DATA, "ZDA UTC time and date.");
  ROVER_BIND_STRUCT_DOC(s, NmeaFix, ROVER_NMEA_FIX, "Receiver state merged from the accepted sentences.");
  ROVER_BIND_STRUCT_DOC(s, NmeaCounters, ROVER_NMEA_COUNTERS, "Accepted sentences and rejections by reason.");
  ROVER_BIND_STRUCT_DOC(s, NmeaParserParams, ROVER_NMEA_PARSER_PARAMS, "Longest accepted sentence after '$'.");

  nb::class_<NmeaParser>(s, "NmeaParser", "Byte-by-byte NMEA 0183 parser (GGA RMC VTG GSA GLL GNS ZDA).")
      .def(nb::init<const NmeaParserParams&>(), nb::arg("params") = NmeaParserParams())
      .def_ro_static("BUFFER_SIZE", &NmeaParser::kBufferSize)
      .def_ro_static("MAX_FIELDS", &NmeaParser::kMaxFields)
      .def("feed", &NmeaParser::feed, nb::arg("byte"),
           "Consume one byte (0..255); the sentence type when it completed an accepted sentence, else none.")
      .def(
          "feed_buffer",
          [](NmeaParser& p, nb::bytes data) {
            return p.feed_buffer(static_cast<const uint8_t*>(data.data()), data.size());
          },
          nb::arg("data"), "Consume bytes; returns how many sentences were accepted.")
      .def("flush", &NmeaParser::flush, "End of input: a sentence in progress counts as truncated.")
      .def("reset", &NmeaParser::reset)
      .def("counters", &NmeaParser::counters, nb::rv_policy::copy)
      .def("rejected", &NmeaParser::rejected)
      .def("fix", &NmeaParser::fix, nb::rv_policy::copy)
      .def("gga", &NmeaParser::gga, nb::rv_policy::copy)
      .def("rmc", &NmeaParser::rmc, nb::rv_policy::copy)
      .def("vtg", &NmeaParser::vtg, nb::rv_policy::copy)
      .def("gsa", &NmeaParser::gsa, nb::rv_policy::copy)
      .def("gll", &NmeaParser::gll, nb::rv_policy::copy)
      .def("gns", &NmeaParser::gns, nb::rv_policy::copy)
      .def("zda", &NmeaParser::zda, nb::rv_policy::copy)
      .def("params", &NmeaParser::params, nb::rv_policy::copy);
}

}  // namespace

void register_nmea(nb::module_& m) {
  nb::module_ s = sensing_module(m);
  bind_geodetic(s);
  bind_nmea(s);
}
