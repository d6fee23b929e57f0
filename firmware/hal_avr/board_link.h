// SPDX-License-Identifier: MIT
#pragma once
// The board-to-board link of docs/protocol.md, both transports, both ends.
//   I2C (default): the sensor board is the master; every control tick it writes the SensorFrame
//   (and a GpsFrame after a new fix), each as one transfer to the motor board at link::kI2cAddress,
//   then reads the 29-byte StatusFrame back. The motor board is the slave: the TWI interrupt
//   collects each write into a mailbox, the loop hands them to MotorBoard::tick(), and reads are
//   answered from a copy of the last status frame the loop encoded (never rewritten during a read,
//   so never torn).
//   UART: 0x00-delimited COBS packets (rover/link/uart_framer.h) on Serial2 at 115200 8N1 both
//   ways; the motor board sends its status frame after each control step without being asked.
// A transport failure (NACK, timeout, full queue or TX buffer) is counted here and the frame is
// dropped; it is never passed on as a frame (docs/protocol.md: a transport error, not a reject).
#include <stdint.h>

#include "hal_avr/hal_settings.h"
#include "hal_avr/twi_engine.h"
#include "rover/app/motor_board.h"
#include "rover/app/sensor_board.h"
#include "rover/link/frame_codec.h"
#include "rover/link/uart_framer.h"

namespace rover {
namespace hal {

/// Transport-level counters of one board's link.
struct LinkTransportCounters {
  uint32_t frames_sent{0};      ///< frames handed to the transport and completed (I2C ACKed / UART queued)
  uint16_t send_errors{0};      ///< I2C NACK / timeout / bus error on a frame write
  uint16_t send_dropped{0};     ///< not sent: no transfer slot / TX room (motor I2C: replaced unread)
  uint32_t frames_received{0};  ///< status frames read (sensor) / frames received (motor)
  uint16_t receive_errors{0};   ///< I2C status read failed (sensor) / frames lost in the mailbox (motor)
};

/// Sensor board end (I2C master or UART).
class SensorLink {
 public:
  SensorLink() {}
  /// Pick the transport (once, in setup). I2C: the sketch starts the TWI (shared with the sensors).
  void begin(LinkTransport transport);
  /// Send one encoded frame (sensor or GPS) to the motor board.
  void send(const uint8_t* frame, uint8_t len);
  /// I2C: queue the status read behind this tick's writes (UART: the motor board sends it anyway).
  void request_status();
  /// Collect what arrived since the last call into in->status_bytes / status_size (the bytes stay
  /// valid until the next call).
  void service(uint32_t now_us, app::SensorInputs* in);

  LinkTransport transport() const { return _transport; }
  const LinkTransportCounters& counters() const { return _counters; }

 private:
  struct I2c {
    TwiTransfer write[2];
    uint8_t write_buf[2][link::kMaxFrameSize];
    bool write_counted[2]{true, true};
    TwiTransfer read;
    uint8_t read_buf[link::kStatusFrameSize];
    bool read_waiting{false};
  };
  void collect_writes();

  LinkTransport _transport{LinkTransport::kI2c};
  bool _started{false};
  // One transport per boot: its state shares the RAM of the other's (constructed in begin()).
  union Parts {
    Parts() {}
    ~Parts() {}
    I2c i2c;
    link::UartDeframer uart;
  } _p;
  uint8_t _status[link::kUartMaxPacketSize]{};
  uint8_t _status_size{0};
  LinkTransportCounters _counters;
};

/// Motor board end (I2C slave or UART).
class MotorLink {
 public:
  MotorLink() {}
  /// I2C: starts the TWI as slave at link::kI2cAddress. UART: Serial2.
  void begin(LinkTransport transport);
  /// Move the frames received since the last call into *in.
  void service(uint32_t now_us, app::MotorInputs* in);
  /// Make `frame` the answer to the next status read (I2C) / send it (UART). I2C: `frame` must stay
  /// valid until the next call (MotorOutputs::status_frame does), since a read in progress defers
  /// the copy to a later service().
  void publish_status(const uint8_t* frame, uint8_t len);

  LinkTransport transport() const { return _transport; }
  const LinkTransportCounters& counters() const { return _counters; }

 private:
  struct I2c {
    TwiSlaveMailbox mailbox;
    uint8_t reply[link::kStatusFrameSize];
    /// Frame to publish once no master read is in progress (nullptr: nothing pending).
    const uint8_t* pending{nullptr};
    uint8_t pending_len{0};
  };
  void try_publish();

  LinkTransport _transport{LinkTransport::kI2c};
  bool _started{false};
  union Parts {
    Parts() {}
    ~Parts() {}
    I2c i2c;
    link::UartDeframer uart;
  } _p;
  LinkTransportCounters _counters;
};

}  // namespace hal
}  // namespace rover
