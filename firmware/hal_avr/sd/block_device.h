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

/// A block device: context is passed back to both functions unchanged.
struct BlockDevice {
  void* context{nullptr};
  /// Read block lba into block[kBlockSize]; false on any error.
  bool (*read_block)(void* context, uint32_t lba, uint8_t* block){nullptr};
  /// Write block[kBlockSize] to lba; true only once the device accepted the whole block.
  bool (*write_block)(void* context, uint32_t lba, const uint8_t* block){nullptr};
};

}  // namespace sd
}  // namespace rover
