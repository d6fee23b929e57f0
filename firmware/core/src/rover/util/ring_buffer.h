// SPDX-License-Identifier: MIT
#pragma once
// Fixed-capacity FIFO (capacity in the type, no heap). Safe for one producer in an ISR and one
// consumer in the loop only if the caller guards push/pop with interrupts disabled on AVR.
#include <stddef.h>
#include <stdint.h>

namespace rover {
namespace util {

template <typename T, uint16_t N>
class RingBuffer {
  static_assert(N > 0, "capacity must be positive");

 public:
  /// Append; when full the item is refused (returns false) and counted in dropped().
  bool push(const T& item) {
    if (_count == N) {
      if (_dropped != UINT16_MAX) ++_dropped;
      return false;
    }
    _items[(_head + _count) % N] = item;
    ++_count;
    return true;
  }
  /// Remove the oldest item into *out; false when empty.
  bool pop(T* out) {
    if (_count == 0) return false;
    *out = _items[_head];
    _head = static_cast<uint16_t>((_head + 1u) % N);
    --_count;
    return true;
  }
  /// Oldest item (index 0) .. newest (size()-1); requires i < size().
  const T& at(uint16_t i) const { return _items[(_head + i) % N]; }
  const T& newest() const { return at(static_cast<uint16_t>(_count - 1u)); }
  uint16_t size() const { return _count; }
  bool empty() const { return _count == 0; }
  bool full() const { return _count == N; }
  static constexpr uint16_t capacity() { return N; }
  uint16_t dropped() const { return _dropped; }
  void clear() { _head = 0; _count = 0; }

 private:
  T _items[N]{};
  uint16_t _head{0};
  uint16_t _count{0};
  uint16_t _dropped{0};
};

}  // namespace util
}  // namespace rover
