// SPDX-License-Identifier: MIT
#include "fake_twi_bus.h"

namespace fake {

bool RegisterDevice::write(const uint8_t* data, size_t n) {
  if (nack) return false;
  if (n == 0) return true;
  pointer = data[0];
  for (size_t i = 1; i < n; ++i) {
    regs[pointer] = data[i];
    writes.emplace_back(pointer, data[i]);
    pointer = static_cast<uint8_t>(pointer + 1);
  }
  return true;
}

bool RegisterDevice::read(uint8_t* data, size_t n) {
  if (nack) return false;
  for (size_t i = 0; i < n; ++i) {
    on_read(pointer);
    data[i] = regs[pointer];
    pointer = static_cast<uint8_t>(pointer + 1);
  }
  return true;
}

Bus& Bus::get() {
  static Bus bus;
  return bus;
}

void Bus::reset() {
  _devices.clear();
  _held.clear();
  refuse = false;
  hold = false;
  force = rover::hal::TwiResult::kIdle;
  recoveries = 0;
  log.clear();
}

bool Bus::submit(rover::hal::TwiTransfer* t) {
  using rover::hal::TwiResult;
  if (refuse || t == nullptr || t->result == TwiResult::kPending || (t->tx_len == 0 && t->rx_len == 0)) return false;
  t->result = TwiResult::kPending;
  t->rx_count = 0;
  if (hold) {
    _held.push_back(t);
  } else {
    run(t);
  }
  return true;
}

void Bus::complete_all() {
  std::vector<rover::hal::TwiTransfer*> held;
  held.swap(_held);
  for (rover::hal::TwiTransfer* t : held) run(t);
}

void Bus::run(rover::hal::TwiTransfer* t) {
  using rover::hal::TwiResult;
  Record r{t->address, std::vector<uint8_t>(t->tx, t->tx + t->tx_len), t->rx_len, TwiResult::kOk};
  auto it = _devices.find(t->address);
  if (force != TwiResult::kIdle) {
    r.result = force;
  } else if (it == _devices.end()) {
    r.result = TwiResult::kAddressNack;
  } else {
    if (t->tx_len > 0 && !it->second->write(t->tx, t->tx_len)) r.result = TwiResult::kDataNack;
    if (r.result == TwiResult::kOk && t->rx_len > 0) {
      if (it->second->read(t->rx, t->rx_len)) {
        t->rx_count = t->rx_len;
      } else {
        r.result = TwiResult::kAddressNack;
      }
    }
  }
  t->result = r.result;
  log.push_back(r);
}

}  // namespace fake

namespace rover {
namespace hal {
bool twi_submit(TwiTransfer* t) { return fake::Bus::get().submit(t); }
void twi_request_recovery() { ++fake::Bus::get().recoveries; }
}  // namespace hal
}  // namespace rover
