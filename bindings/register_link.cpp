// SPDX-License-Identifier: MIT
// Bindings of firmware/core link (board-to-board frames, CRC-16, sequence monitor, UART COBS
// framing) as megarover._core.link. Translation only: Python tools decode and encode frames with
// this codec, never with struct.pack. Enum values drop the C++ `k` and are snake_case
// (kBadCrc -> bad_crc); constants are UPPER_CASE (kSensorFrameSize -> SENSOR_FRAME_SIZE); byte
// buffers are `bytes`; a decoder returns (DecodeStatus, frame or None).
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "helpers.h"
#include "register.h"
#include "rover/link/frame_codec.h"
#include "rover/link/frames.h"
#include "rover/link/link_monitor.h"
#include "rover/link/uart_framer.h"
#include "rover/util/crc16.h"

namespace nb = nanobind;
using megarover_bindings::bytes_ptr;
using namespace rover::link;

namespace {

// One field list per struct drives its attributes and __repr__ (helpers.h).
#define ROVER_SENSOR_FRAME(X, T)                                                                          \
  X(T, seq) X(T, t_ms) X(T, v_left_m_s) X(T, v_right_m_s) X(T, ticks_left) X(T, ticks_right)              \
  X(T, yaw_rate_rad_s) X(T, yaw_rad) X(T, compass_yaw_rad) X(T, compass_valid) X(T, gyro_valid)           \
  X(T, sonar_left_m) X(T, sonar_middle_m) X(T, sonar_right_m) X(T, sonar_left_status)                     \
  X(T, sonar_middle_status) X(T, sonar_right_status) X(T, line_code)
#define ROVER_GPS_FRAME(X, T) \
  X(T, seq) X(T, t_ms) X(T, lat_e7) X(T, lon_e7) X(T, quality) X(T, satellites) X(T, hdop) X(T, age_ms)
#define ROVER_STATUS_FRAME(X, T)                                                                         \
  X(T, seq) X(T, ack_seq) X(T, t_ms) X(T, x_m) X(T, y_m) X(T, yaw_rad) X(T, v_cmd_m_s)                   \
  X(T, yaw_rate_cmd_rad_s) X(T, pwm_left) X(T, pwm_right) X(T, dir_left) X(T, dir_right) X(T, mode)      \
  X(T, observer) X(T, failsafe) X(T, guidance_state) X(T, target_x_m) X(T, target_y_m)
#define ROVER_LINK_COUNTERS(X, T) \
  X(T, ok) X(T, lost) X(T, duplicates) X(T, bad_length) X(T, bad_crc) X(T, bad_version) X(T, bad_type) X(T, bad_value)
#define ROVER_UART_COUNTERS(X, T) X(T, packets) X(T, overflows) X(T, malformed)

// encode_*_frame() -> bytes; the C++ 0 return (undefined enum value) becomes ValueError.
template <typename Frame, size_t (*Encode)(const Frame&, uint8_t*, size_t)>
nb::bytes encode_frame(const Frame& f) {
  uint8_t buf[kMaxFrameSize];
  const size_t n = Encode(f, buf, sizeof buf);
  if (n == 0) throw std::invalid_argument("frame holds an undefined enum value or line_code > 7");
  return nb::bytes(reinterpret_cast<const char*>(buf), n);
}

template <typename Frame, DecodeStatus (*Decode)(const uint8_t*, size_t, Frame*)>
std::tuple<DecodeStatus, std::optional<Frame>> decode_frame(const nb::bytes& data) {
  Frame f;
  const DecodeStatus st = Decode(bytes_ptr(data), data.size(), &f);
  if (st != DecodeStatus::kOk) return {st, std::nullopt};
  return {st, f};
}

}  // namespace

void register_link(nb::module_& m) {
  auto s = m.def_submodule("link", "Board-to-board frames: encode/decode, version, sequence, CRC-16, UART framing");

  s.attr("PROTOCOL_VERSION") = kProtocolVersion;
  s.attr("I2C_ADDRESS") = kI2cAddress;
  s.attr("WIRE_BUFFER_SIZE") = kWireBufferSize;
  s.attr("HEADER_SIZE") = kHeaderSize;
  s.attr("CRC_SIZE") = kCrcSize;
  s.attr("SENSOR_FRAME_SIZE") = kSensorFrameSize;
  s.attr("GPS_FRAME_SIZE") = kGpsFrameSize;
  s.attr("STATUS_FRAME_SIZE") = kStatusFrameSize;
  s.attr("MAX_FRAME_SIZE") = kMaxFrameSize;
  s.attr("MAX_FRAME_SIZE_HD5") = kMaxFrameSizeHd5;
  s.attr("DECODE_STATUS_COUNT") = kDecodeStatusCount;
  s.attr("UART_MAX_ENCODED_SIZE") = kUartMaxEncodedSize;
  s.attr("UART_MAX_PACKET_SIZE") = kUartMaxPacketSize;

  nb::enum_<FrameType>(s, "FrameType")
      .value("sensor", FrameType::kSensor)
      .value("gps", FrameType::kGps)
      .value("status", FrameType::kStatus);
  nb::enum_<SonarStatus>(s, "SonarStatus")
      .value("ok", SonarStatus::kOk)
      .value("no_echo", SonarStatus::kNoEcho)
      .value("too_close", SonarStatus::kTooClose)
      .value("too_far", SonarStatus::kTooFar)
      .value("timeout", SonarStatus::kTimeout);
  nb::enum_<MotorDirection>(s, "MotorDirection")
      .value("release", MotorDirection::kRelease)
      .value("forward", MotorDirection::kForward)
      .value("backward", MotorDirection::kBackward)
      .value("brake", MotorDirection::kBrake);
  nb::enum_<Mode>(s, "Mode").value("target", Mode::kTarget).value("line", Mode::kLine);
  nb::enum_<ObserverKind>(s, "ObserverKind")
      .value("dead_reckoning", ObserverKind::kDeadReckoning)
      .value("kalman", ObserverKind::kKalman)
      .value("ekf", ObserverKind::kEkf)
      .value("locator", ObserverKind::kLocator);
  nb::enum_<DecodeStatus>(s, "DecodeStatus")
      .value("ok", DecodeStatus::kOk)
      .value("bad_length", DecodeStatus::kBadLength)
      .value("bad_crc", DecodeStatus::kBadCrc)
      .value("bad_version", DecodeStatus::kBadVersion)
      .value("bad_type", DecodeStatus::kBadType)
      .value("bad_value", DecodeStatus::kBadValue);

  ROVER_BIND_STRUCT(s, SensorFrame, ROVER_SENSOR_FRAME);
  ROVER_BIND_STRUCT(s, GpsFrame, ROVER_GPS_FRAME);
  ROVER_BIND_STRUCT(s, StatusFrame, ROVER_STATUS_FRAME);

  s.def("decode_status_name", &decode_status_name, nb::arg("status"), "Short name: 'ok', 'bad_crc', ...");
  s.def("frame_size", &frame_size, nb::arg("type"), "Encoded size of a frame type byte [bytes]; 0 if unknown.");
  s.def("encode_sensor_frame", &encode_frame<SensorFrame, encode_sensor_frame>, nb::arg("frame"),
        "SensorFrame -> its 31 wire bytes.");
  s.def("encode_gps_frame", &encode_frame<GpsFrame, encode_gps_frame>, nb::arg("frame"),
        "GpsFrame -> its 22 wire bytes.");
  s.def("encode_status_frame", &encode_frame<StatusFrame, encode_status_frame>, nb::arg("frame"),
        "StatusFrame -> its 29 wire bytes.");
  s.def("decode_sensor_frame", &decode_frame<SensorFrame, decode_sensor_frame>, nb::arg("data"),
        "bytes -> (DecodeStatus, SensorFrame or None).");
  s.def("decode_gps_frame", &decode_frame<GpsFrame, decode_gps_frame>, nb::arg("data"),
        "bytes -> (DecodeStatus, GpsFrame or None).");
  s.def("decode_status_frame", &decode_frame<StatusFrame, decode_status_frame>, nb::arg("data"),
        "bytes -> (DecodeStatus, StatusFrame or None).");
  s.def(
      "check_frame",
      [](const nb::bytes& data) -> std::tuple<DecodeStatus, std::optional<FrameType>, std::optional<uint8_t>> {
        FrameType type;
        uint8_t seq;
        const DecodeStatus st = check_frame(bytes_ptr(data), data.size(), &type, &seq);
        if (st != DecodeStatus::kOk) return {st, std::nullopt, std::nullopt};
        return {st, type, seq};
      },
      nb::arg("data"), "Validate a received frame: (DecodeStatus, FrameType or None, seq or None).");
  s.def("encode_angle", &encode_angle, nb::arg("yaw_rad"), "Yaw [rad] -> int16 binary angle (pi/32768 rad).");
  s.def("decode_angle", &decode_angle, nb::arg("raw"), "int16 binary angle -> yaw in (-pi, pi] [rad].");
  s.def("tick_delta", &tick_delta, nb::arg("now"), nb::arg("before"),
        "Signed edges between two 16-bit ticks_* samples, across the wrap.");
  s.def(
      "crc16", [](const nb::bytes& data) { return rover::util::crc16(bytes_ptr(data), data.size()); },
      nb::arg("data"),
      "Frame CRC-16 (poly 0xC107, init 0xFFFF, no reflection, xorout 0) of the bytes; sent high byte first.");

  ROVER_BIND_STRUCT_RO(s, LinkCounters, ROVER_LINK_COUNTERS).def("rejected", &LinkCounters::rejected);
  nb::class_<LinkMonitor>(s, "LinkMonitor", "Receiver-side counts: accepted, lost (sequence gaps), rejects by reason.")
      .def(nb::init<>())
      .def("record", &LinkMonitor::record, nb::arg("status"), nb::arg("seq"))
      .def("counters", &LinkMonitor::counters, nb::rv_policy::copy)
      .def("has_seq", &LinkMonitor::has_seq)
      .def("last_seq", &LinkMonitor::last_seq)
      .def("count", &LinkMonitor::count, nb::arg("status"))
      .def("reset", &LinkMonitor::reset);

  s.def(
      "cobs_encode",
      [](const nb::bytes& data) {
        std::string out(cobs_max_encoded_size(data.size()), '\0');
        const size_t n = cobs_encode(bytes_ptr(data), data.size(), reinterpret_cast<uint8_t*>(out.data()), out.size());
        return nb::bytes(out.data(), n);
      },
      nb::arg("data"), "COBS encoding of the bytes (no delimiters).");
  s.def(
      "uart_encode_frame",
      [](const nb::bytes& frame) {
        std::string out(cobs_max_encoded_size(frame.size()) + 2, '\0');
        const size_t n =
            uart_encode_frame(bytes_ptr(frame), frame.size(), reinterpret_cast<uint8_t*>(out.data()), out.size());
        return nb::bytes(out.data(), n);
      },
      nb::arg("frame"), "0x00 + COBS(frame) + 0x00, as sent on the UART link.");
  ROVER_BIND_STRUCT_RO(s, UartDeframerCounters, ROVER_UART_COUNTERS);
  nb::class_<UartDeframer>(s, "UartDeframer", "Streaming COBS decoder: push received bytes one at a time.")
      .def(nb::init<>())
      .def("push", &UartDeframer::push, nb::arg("byte"), "Feed one byte; True when it completed a packet.")
      .def(
          "packet",
          [](const UartDeframer& d) {
            return nb::bytes(reinterpret_cast<const char*>(d.packet()), d.packet_size());
          },
          "The last completed packet (valid until the next push).")
      .def("packet_size", &UartDeframer::packet_size)
      .def("counters", &UartDeframer::counters, nb::rv_policy::copy)
      .def("reset", &UartDeframer::reset);
}
