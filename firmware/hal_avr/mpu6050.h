// SPDX-License-Identifier: MIT
#pragma once
// MPU6050 gyro z over I2C (register map RM-MPU-6000A rev 4.2), as a non-blocking state machine:
// probe 0x68/0x69 (WHO_AM_I), device reset, wait, configure (clock PLL-X, DLPF, sample rate, full
// scale), then read GYRO_ZOUT every period_us. Lock-up handling (the seed's MPU6050 locked the I2C
// bus and then repeated its last sample): fail_limit failed reads in a row ask for a bus recovery
// and re-initialise the chip; freeze_limit identical samples in a row (a live gyro's noise moves it
// by a few LSB) reset the chip. rover::sensing::Gyro flags the frozen samples to the heading fusion
// meanwhile (its freeze_samples is below freeze_limit), so no frozen rate is ever trusted.
// Portable: it only queues transfers (twi.h) and is given the time.
#include <stdint.h>

#include "hal_avr/twi_engine.h"
#include "rover/sensing/gyro.h"

namespace rover {
namespace hal {

struct Mpu6050Params {
  /// Full-scale range written to GYRO_CONFIG (take it from the board's GyroParams).
  sensing::GyroRange range{sensing::GyroRange::k250Dps};
  /// CONFIG.DLPF_CFG: 3 = 44 Hz gyro bandwidth (1 kHz internal rate), enough for a 50 Hz loop.
  uint8_t dlpf_cfg{3};
  /// SMPLRT_DIV: output rate 1 kHz / (1 + div); 9 = 100 Hz.
  uint8_t sample_div{9};
  /// Read period [us] (100 Hz, the rate the simulator's sensor suite assumes).
  uint32_t period_us{10000};
  /// Failed reads in a row that trigger bus recovery and re-initialisation.
  uint8_t fail_limit{3};
  /// Identical samples in a row that trigger a chip reset (0.5 s at 100 Hz).
  uint16_t freeze_limit{50};
  /// Wait after PWR_MGMT_1.DEVICE_RESET before configuring (datasheet: 100 ms) [us].
  uint32_t reset_wait_us{100000};
  /// Wait before probing again when no chip answered [us].
  uint32_t retry_us{500000};
};

/// Where the driver is.
enum class Mpu6050State : uint8_t {
  kOff = 0,        ///< begin() not called
  kProbe = 1,      ///< looking for the chip
  kBackoff = 2,    ///< no chip answered: waiting retry_us
  kReset = 3,      ///< device reset written, waiting reset_wait_us
  kConfigure = 4,  ///< writing the configuration registers
  kRunning = 5,    ///< reading samples
};

/// Health counters.
struct Mpu6050Counters {
  uint32_t samples{0};
  uint16_t read_errors{0};
  uint16_t reinits{0};
  uint16_t freezes{0};
  uint16_t recoveries{0};
};

class Mpu6050 {
 public:
  static constexpr uint8_t kAddressLow = 0x68;   ///< AD0 low
  static constexpr uint8_t kAddressHigh = 0x69;  ///< AD0 high

  explicit Mpu6050(const Mpu6050Params& params = Mpu6050Params()) : _params(params) {}

  /// Start probing at now_us [us].
  void begin(uint32_t now_us);
  /// Advance; true when a new raw gyro z sample [LSB] was read (written to *raw_z).
  bool service(uint32_t now_us, int16_t* raw_z);

  Mpu6050State state() const { return _state; }
  bool running() const { return _state == Mpu6050State::kRunning; }
  /// Address that answered (0 before), and its WHO_AM_I (0x68 for an MPU6050; clones differ).
  uint8_t address() const { return _address; }
  uint8_t who_am_i() const { return _who; }
  const Mpu6050Counters& counters() const { return _counters; }
  const Mpu6050Params& params() const { return _params; }

 private:
  /// Transfer bookkeeping shared by the states: none outstanding, queued, or set up but refused.
  enum class Io : uint8_t { kNone, kQueued, kUnqueued };
  void start(uint8_t address, uint8_t tx_len, uint8_t rx_len);
  void probe();
  void enter_reset(uint32_t now_us);
  void enter_backoff(uint32_t now_us);
  void reinit(uint32_t now_us, bool recover_bus);
  bool on_done(uint32_t now_us, int16_t* raw_z);
  void on_idle(uint32_t now_us);
  void write_config_step();

  Mpu6050Params _params;
  Mpu6050State _state{Mpu6050State::kOff};
  TwiTransfer _xfer;
  uint8_t _tx[2]{};
  uint8_t _rx[2]{};
  Io _io{Io::kNone};
  uint8_t _address{0};
  uint8_t _probe_index{0};
  uint8_t _who{0};
  uint8_t _step{0};
  uint32_t _since_us{0};
  uint32_t _next_read_us{0};
  uint8_t _fails{0};
  bool _have_last{false};
  int16_t _last_raw{0};
  uint16_t _repeats{0};
  Mpu6050Counters _counters;
};

}  // namespace hal
}  // namespace rover
