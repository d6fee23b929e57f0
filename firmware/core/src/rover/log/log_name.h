// SPDX-License-Identifier: MIT
#pragma once
// 8.3 file names of the SD logs: LOG00000.CSV .. LOG99999.CSV (FAT16 short names, seed II.B).
// At power-up the sensor board lists the card's root, feeds every name to a LogNameScanner, and
// opens the next free number, so no log is ever appended to or overwritten.
#include <stddef.h>
#include <stdint.h>

namespace rover {
namespace log {

/// Largest log number (five digits after "LOG").
constexpr uint32_t kMaxLogNumber = 99999;
/// Length of a log name ("LOG00042.CSV"), excluding the NUL.
constexpr size_t kLogNameChars = 12;

/// Write "LOGnnnnn.CSV" for number <= kMaxLogNumber; false (buf set to "" when it has room)
/// if the number is too large or capacity (counting the NUL) is below kLogNameChars + 1.
bool format_log_name(uint32_t number, char* buf, size_t capacity);

/// Number of a log name: exactly "LOG", five digits, ".CSV", letters in either case (FAT keeps
/// short names upper case; a Linux vfat mount may show them lower case). False for anything else.
bool parse_log_name(const char* name, uint32_t* number);

/// First number used on an empty card (LOG00001.CSV).
constexpr uint32_t kFirstLogNumber = 1;

/// Next free number: highest existing + 1, or kFirstLogNumber when there is none; false when the
/// highest is already kMaxLogNumber (no five-digit name is left).
bool next_log_number(bool any_existing, uint32_t highest_existing, uint32_t* next);

/// Collects the directory's names one at a time, then tells the next free log name.
class LogNameScanner {
 public:
  /// Offer one directory entry; names that are not log names are ignored. True if it was one.
  bool add(const char* name);
  /// True once a log name was seen.
  bool any() const { return _any; }
  /// Highest log number seen (meaningful when any()).
  uint32_t highest() const { return _highest; }
  /// Next free number; false when none is left.
  bool next_number(uint32_t* next) const { return next_log_number(_any, _highest, next); }
  /// Next free name into buf (capacity >= kLogNameChars + 1); false when none is left or buf too small.
  bool next_name(char* buf, size_t capacity) const;

 private:
  uint32_t _highest{0};
  bool _any{false};
};

}  // namespace log
}  // namespace rover
