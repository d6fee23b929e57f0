// SPDX-License-Identifier: MIT
#pragma once
// The compass chip of a GY-271 breakout: Honeywell HMC5883L (0x1E, identification "H43") or its
// common replacement QST QMC5883L (0x0D, chip id 0xFF), detected at boot; both deliver raw x, y, z
// in the same sensor axes, so rover::sensing::Compass needs only the chip's gain (lsb_per_ut()).
// HMC5883L: 8-sample average, 15 Hz, +-1.3 Ga (1090 LSB/G), data X, Z, Y big-endian, -4096 on
// overflow. QMC5883L: continuous, 50 Hz, OSR 512, +-8 G (3000 LSB/G), data X, Y, Z little-endian
// plus a status byte whose OVL bit is reported as overflow_raw on every axis (at +-8 G, -4096 LSB
// is 1.4 G, which the Earth's field never reaches). Non-blocking like the other I2C drivers;
// fail_limit failed reads in a row re-run detection.
#include <stdint.h>

#include "hal_avr/twi_engine.h"

namespace rover {
namespace hal {

/// Detected chip.
enum class MagChip : uint8_t { kNone = 0, kHmc5883l = 1, kQmc5883l = 2 };

/// Short name ("none", "hmc5883l", "qmc5883l"); the firmware prints the flash twin.
const char* mag_chip_name(MagChip chip);
const char* mag_chip_name_flash(MagChip chip);
/// Gain of the chip as configured here [LSB/uT] (sensing::CompassParams::lsb_per_ut).
float mag_lsb_per_ut(MagChip chip);

/// HMC5883L data registers 0x03..0x08 (X, Z, Y, each MSB first) -> x, y, z [LSB].
void hmc5883l_decode(const uint8_t* b, int16_t* x, int16_t* y, int16_t* z);
/// QMC5883L registers 0x00..0x06 (X, Y, Z LSB first, then status) -> x, y, z [LSB]; overflow (OVL)
/// reports overflow_raw on every axis. Returns the DRDY bit (false: the same sample as last time).
bool qmc5883l_decode(const uint8_t* b, int16_t overflow_raw, int16_t* x, int16_t* y, int16_t* z);

struct MagnetometerParams {
  /// Read period [us] (15 Hz, the HMC5883L's output rate here and the simulator's compass rate).
  uint32_t period_us{66667};
  /// Failed reads in a row that restart detection.
  uint8_t fail_limit{3};
  /// Wait before detecting again when no chip answered [us].
  uint32_t retry_us{1000000};
  /// Raw value reported for an overflow (sensing::CompassParams::overflow_raw).
  int16_t overflow_raw{-4096};
};

struct MagnetometerCounters {
  uint32_t samples{0};
  uint16_t read_errors{0};
  uint16_t detections{0};
};

class Magnetometer {
 public:
  static constexpr uint8_t kHmcAddress = 0x1E;
  static constexpr uint8_t kQmcAddress = 0x0D;

  explicit Magnetometer(const MagnetometerParams& params = MagnetometerParams()) : _params(params) {}

  /// Start detection at now_us [us].
  void begin(uint32_t now_us);
  /// Advance; true when a new raw sample was read into *x, *y, *z [LSB, sensor axes].
  bool service(uint32_t now_us, int16_t* x, int16_t* y, int16_t* z);

  MagChip chip() const { return _chip; }
  /// Detection finished (a chip was found, or both were tried once).
  bool detected_once() const { return _tried; }
  bool running() const { return _state == State::kRunning; }
  const MagnetometerCounters& counters() const { return _counters; }

 private:
  enum class State : uint8_t { kOff, kProbeHmc, kProbeQmc, kBackoff, kConfigure, kRunning };
  enum class Io : uint8_t { kNone, kQueued, kUnqueued };
  void start(uint8_t address, uint8_t tx_len, uint8_t rx_len);
  bool on_done(uint32_t now_us, int16_t* x, int16_t* y, int16_t* z);
  void on_idle(uint32_t now_us);
  void restart_detection(uint32_t now_us);

  MagnetometerParams _params;
  State _state{State::kOff};
  MagChip _chip{MagChip::kNone};
  bool _tried{false};
  TwiTransfer _xfer;
  uint8_t _tx[2]{};
  uint8_t _rx[7]{};
  Io _io{Io::kNone};
  uint8_t _step{0};
  uint8_t _fails{0};
  uint32_t _since_us{0};
  uint32_t _next_read_us{0};
  MagnetometerCounters _counters;
};

}  // namespace hal
}  // namespace rover
