// SPDX-License-Identifier: MIT
#pragma once
// The storage seen by the FAT logger: 512-byte blocks addressed by LBA. A plain struct of function
// pointers rather than a virtual base, so that no vtable lands in AVR RAM and the FAT code compiles
// once (no template) for the SD card, the host's image files, and the tests' power-cut devices.
#include <stdint.h>

namespace rover {
namespace sd {

/// Size of one block (sector) [bytes]; the only sector size the logger supports.
constexpr uint16_t kBlockSize = 512;

/// Answer of BlockDevice::poll_ready.
enum class DeviceReady : int8_t {
  kReady = 0,   ///< the next read/write starts at once
  kBusy = 1,    ///< still programming the last write: a read/write now would wait
  kFailed = -1, ///< busy for longer than the device's timeout, or not initialised
};

/// A block device: context is passed back to every function unchanged. The last two are
/// optional (null): the FAT logger's queued appends (FatLogger::queue/poll) use them to never wait
/// for the device and to keep staged records in the block buffer while a sector is reloaded.
struct BlockDevice {
  void* context{nullptr};
  /// Read block lba into block[kBlockSize]; false on any error.
  bool (*read_block)(void* context, uint32_t lba, uint8_t* block){nullptr};
  /// Write block[kBlockSize] to lba; true only once the device accepted the whole block.
  bool (*write_block)(void* context, uint32_t lba, const uint8_t* block){nullptr};
  /// Without waiting: can a read/write start now? Null: always kReady.
  DeviceReady (*poll_ready)(void* context){nullptr};
  /// Read block lba but store only its first n (<= kBlockSize) bytes into block; block[n..] is left
  /// untouched. Null: the logger reads whole blocks only.
  bool (*read_prefix)(void* context, uint32_t lba, uint8_t* block, uint16_t n){nullptr};
};

}  // namespace sd
}  // namespace rover
