// SPDX-License-Identifier: MIT
// FatLogger's queued appends: queue() stages records without I/O, poll() moves them on by at most
// one block transfer and never while the card is busy. docs/sd-logger.md, "Queued appends".
//
// The queue is the block buffer itself. Between two transfers _buf holds the file's current last
// sector, and a queued record is copied into that sector's free tail by the next poll(), before it
// looks at the card. After a
// commit, _buf holds the directory sector, which is on the card and no longer needed. The next
// record is then copied straight into the tail (kRoleTail), and the bytes before it are read back
// from the card later with a prefix read (BlockDevice::read_prefix). A record that does not fit
// stays where the caller keeps it (_pend, zero-copy) until the sector has been written. The
// caller's buffer is rewritten only with the next record, so a record still pending then is
// dropped, and its bytes already staged are rolled back.
//
// Write order, as append(): data sectors (beyond the committed size: invisible), then, only for a
// new cluster, the FAT (first copy first; a file's first cluster is named in its directory entry
// before the FAT takes it), then the directory entry's size. A commit covers every whole record
// written so far. Nothing is staged beyond the cluster after the last committed one, so at most
// one cluster (_fresh) is ever outside the FAT, and at most two sectors are uncommitted.
#include <string.h>

#include "fat_logger.h"
#include "rover/util/byte_codec.h"

namespace rover {
namespace sd {
namespace {

constexpr uint8_t kNotLoaded = 0xFF;
constexpr uint32_t kSectorMask = kBlockSize - 1u;


}  // namespace

void FatLogger::reset_queue() {
  _pend = nullptr;
  _pend_len = 0;
  _pend_pos = 0;
  _tail_from = 0;
  _role = kRoleOther;
  _commit_step = kStepNone;
  _commit_copy = kNotLoaded;
  _dirty = false;
  _rewritten = false;
  _staged_records = 0;
  _commit_records = 0;
  _end = _size;
  _written_to = _size;
  _data_sector = 0;
  _fresh = 0;
  _scanned = 0;
}

bool FatLogger::idle() const {
  return _pend == nullptr && _commit_step == kStepNone && !_dirty && _written_to <= _size;
}

// The staged bytes lie beyond the committed size, so a sector is in the last committed cluster or,
// one past it, in _fresh once that has been found; nothing is staged further out.
bool FatLogger::cluster_known(uint32_t sector) const {
  const uint32_t k = sector >> _cluster_shift;
  const uint32_t have = clusters_for(_size);
  return k < have || (k == have && _fresh != 0);
}

uint32_t FatLogger::file_sector_lba(uint32_t sector) const {
  const uint32_t cluster = (sector >> _cluster_shift) < clusters_for(_size) ? _last_cluster : _fresh;
  return cluster_lba(cluster) + (sector & ((1u << _cluster_shift) - 1u));
}

FatStatus FatLogger::queue(const char* data, uint16_t len) {
  if (!mounted()) return finish(FatStatus::kNotMounted);
  if (!_open) return finish(FatStatus::kNoFile);
  if (len == 0) return finish(FatStatus::kOk);
  if (len > kMaxAppendBytes) return finish(FatStatus::kTooLong);
  drop_pending();  // the caller may have rewritten its bytes for this record
  if (_end > 0xFFFFFFFFu - len) {
    ++_dropped;
    return finish(FatStatus::kFileFull);
  }
  _pend = data;  // copied by the next poll(): this call stays as short as a pointer store
  _pend_len = len;
  _pend_pos = 0;
  return finish(FatStatus::kOk);
}

// Copy what can go into _buf now (no I/O): into the sector it holds, or into a sector that needs
// nothing from the card before its staged bytes (a new one, or any one with prefix reads).
void FatLogger::stage() {
  while (_pend != nullptr) {
    if (_role == kRoleHeld) return;  // a commit owns _buf
    if (_rewritten && _role == kRoleData && !_dirty) return;  // commit first: no starving it
    if (_role != kRoleOther && _end - (_data_sector << 9) == kBlockSize) {
      if (_role == kRoleTail || _dirty) return;  // written first
      if (!cluster_known(_end >> 9)) return;      // keep it (a drop may come back to it)
      _role = kRoleOther;  // on the card: on to the next sector
    }
    if (_role == kRoleOther) {
      const uint16_t off = static_cast<uint16_t>(_end & kSectorMask);
      if (!cluster_known(_end >> 9)) return;                    // poll() finds a free cluster first
      if (off != 0 && _dev.read_prefix == nullptr) return;      // poll() reads the sector first
      _data_sector = _end >> 9;
      _buf_valid = false;
      _dirty = false;
      if (off == 0) {
        _role = kRoleData;  // a new sector: nothing before the record (the write zeroes after it)
      } else {
        _tail_from = off;
        _role = kRoleTail;
      }
    }
    const uint16_t off = static_cast<uint16_t>(_end - (_data_sector << 9));
    uint16_t n = static_cast<uint16_t>(kBlockSize - off);
    const uint16_t left = static_cast<uint16_t>(_pend_len - _pend_pos);
    if (n > left) n = left;
    memcpy(_buf + off, _pend + _pend_pos, n);
    _buf_valid = false;
    _dirty = true;
    _end += n;
    _pend_pos = static_cast<uint16_t>(_pend_pos + n);
    if (_pend_pos == _pend_len) {
      _pend = nullptr;
      _pend_len = 0;
      _pend_pos = 0;
      ++_staged_records;
    }
  }
}

// The pending record's bytes are gone: forget it and the part of it already staged. That part
// lies beyond every commit (written or not), so the card needs nothing undone.
void FatLogger::drop_pending() {
  if (_pend == nullptr) return;
  ++_dropped;
  const uint16_t staged = _pend_pos;
  _pend = nullptr;
  _pend_len = 0;
  _pend_pos = 0;
  if (staged == 0) return;
  _end -= staged;
  if (_role != kRoleData && _role != kRoleTail) return;
  if ((_end >> 9) != _data_sector || (_role == kRoleTail && _end - (_data_sector << 9) == _tail_from)) {
    // _buf held only the record's second sector, or only the record: what comes next is staged
    // as after a commit (the sector before _end is on the card).
    _role = kRoleOther;
    _dirty = false;
  }
}

FatStatus FatLogger::poll() {
  if (!mounted()) return FatStatus::kNotMounted;
  if (!_open) return FatStatus::kNoFile;
  stage();  // first, and even while the device is busy: a staged record survives the next queue()
  if (idle() && !prefetch_due()) return FatStatus::kOk;
  if (_dev.poll_ready != nullptr) {
    const DeviceReady r = _dev.poll_ready(_dev.context);
    if (r == DeviceReady::kBusy) return FatStatus::kOk;
    if (r != DeviceReady::kReady) return io_error();
  }
  return step();
}

FatStatus FatLogger::flush() {
  if (!mounted()) return FatStatus::kNotMounted;
  if (!_open) return FatStatus::kNoFile;
  while (_open && !idle()) poll();  // ends: every poll moves on, or the device times out
  return _open ? FatStatus::kOk : FatStatus::kIoError;
}

// One transfer at most; the transitions without I/O in between run in the same call.
FatStatus FatLogger::step() {
  for (uint8_t pass = 0; pass < 4; ++pass) {
    if (_commit_step != kStepNone) return commit_step();
    if (_role == kRoleTail) {  // bring back the bytes before the staged ones
      if (!_dev.read_prefix(_dev.context, file_sector_lba(_data_sector), _buf, _tail_from)) return io_error();
      _role = kRoleData;
      return FatStatus::kOk;
    }
    if (_role == kRoleData && _dirty) {
      // Zeros after the data, as append() leaves them (and no old directory bytes in the slack).
      const uint16_t used = static_cast<uint16_t>(_end - (_data_sector << 9));
      memset(_buf + used, 0, kBlockSize - used);
      if (!store(file_sector_lba(_data_sector))) return io_error();
      _rewritten = _written_to > _size;  // the commit was due already: it comes next
      _dirty = false;
      _written_to = _end - _pend_pos;  // the records before the pending one are complete
      _commit_records = _staged_records;
      stage();  // the rest of a record that filled the sector goes into the next one at once
      return FatStatus::kOk;
    }
    if (_written_to > _size) {
      start_commit();
      continue;
    }
    if (_pend == nullptr) return prefetch_due() ? find_free_step() : FatStatus::kOk;
    // The pending record waits for the next sector, for a cluster, or for its sector to be read.
    if (_role == kRoleData && _end - (_data_sector << 9) == kBlockSize) _role = kRoleOther;
    if (_role == kRoleOther) {
      if (!cluster_known(_end >> 9)) return find_free_step();
      if ((_end & kSectorMask) != 0 && _dev.read_prefix == nullptr) {
        _data_sector = _end >> 9;  // no prefix reads: the whole sector first, then the record
        if (!load(file_sector_lba(_data_sector))) return io_error();
        _role = kRoleData;
        _dirty = false;
        stage();
        return FatStatus::kOk;
      }
    }
    const uint32_t before = _end;
    stage();
    if (_end == before) return FatStatus::kOk;
  }
  return FatStatus::kOk;
}

// One FAT sector of the search for a free cluster per call, from the allocation hint on.
FatStatus FatLogger::find_free_step() {
  const uint32_t end = _cluster_count + 2u;
  const bool fat16 = _type == FatType::kFat16;
  const uint32_t per_sector = fat16 ? kBlockSize / 2u : kBlockSize / 4u;
  uint32_t c = (_alloc_hint >= 2 && _alloc_hint < end) ? _alloc_hint : 2u;
  if (!_disk_full) {
    if (!load(fat_entry_lba(c))) return io_error();
    for (;;) {
      const uint8_t* p = _buf + (fat16 ? (c * 2u) % kBlockSize : (c * 4u) % kBlockSize);
      const uint32_t v = fat16 ? util::get_u16(p) : (util::get_u32(p) & 0x0FFFFFFFu);
      if (v == 0) {
        _fresh = c;
        _alloc_hint = c;
        _scanned = 0;
        stage();
        return FatStatus::kOk;
      }
      ++_scanned;
      if (++c >= end) c = 2;
      if (_scanned >= _cluster_count || c % per_sector == 0 || c == 2) break;
    }
    _alloc_hint = c;
    if (_scanned < _cluster_count) return FatStatus::kOk;
    _disk_full = true;  // only this logger allocates, and it never frees during a session
  }
  _scanned = 0;
  if (_pend == nullptr) return FatStatus::kOk;  // a look ahead (prefetch_due): nobody lost a record
  drop_pending();
  return finish(FatStatus::kDiskFull);
}

// Idle, and the file's last cluster has no room for one more record of the largest size: look for
// the next cluster now, while _buf holds nothing the queue needs, so that a record crossing into
// it later does not wait for the search (one FAT read per poll).
bool FatLogger::prefetch_due() const {
  if (_fresh != 0 || _disk_full || _role != kRoleOther || !idle()) return false;
  const uint32_t room = (clusters_for(_size) << (9u + _cluster_shift)) - _size;
  return room < kMaxAppendBytes;
}

void FatLogger::start_commit() {
  const uint32_t have = clusters_for(_size);
  _commit_copy = kNotLoaded;
  if (clusters_for(_written_to) <= have) {
    _commit_step = kStepDir;
  } else if (have == 0) {
    _first_cluster = _fresh;
    _commit_step = kStepDirStart;
  } else {
    _commit_step = fat_entry_lba(_last_cluster) == fat_entry_lba(_fresh) ? kStepLinkBoth : kStepLinkFrom;
  }
}

// A step loads its sector (one read, unless _buf has it) and changes it, then stores it to every
// copy (one write per call).
FatStatus FatLogger::commit_step() {
  const bool dir = _commit_step == kStepDirStart || _commit_step == kStepDir;
  const uint32_t lba = dir ? _dir_lba : fat_entry_lba(_commit_step == kStepLinkTo ? _fresh : _last_cluster);
  if (_commit_copy == kNotLoaded) {
    const bool cached = _buf_valid && _buf_lba == lba;
    if (!load(lba)) return io_error();
    switch (_commit_step) {
      case kStepDirStart: fill_dir_entry(_size); break;
      case kStepLinkFrom: put_fat_entry(_last_cluster, _fresh); break;
      case kStepLinkTo: put_fat_entry(_fresh, eoc()); break;
      case kStepLinkBoth:
        put_fat_entry(_last_cluster, _fresh);
        put_fat_entry(_fresh, eoc());
        break;
      default: fill_dir_entry(_written_to); break;
    }
    _buf_valid = false;
    _role = kRoleHeld;
    _commit_copy = 0;
    if (!cached) return FatStatus::kOk;
  }
  // A cut after any write but the size's leaves what mount() (or fsck) repairs.
  _consistent = _commit_step == kStepDir;
  if (!store(lba + _commit_copy * _fat_sectors)) return io_error();
  if (++_commit_copy < (dir ? 1u : _fat_copies)) return FatStatus::kOk;
  _commit_copy = kNotLoaded;
  switch (_commit_step) {
    case kStepDirStart:
    case kStepLinkFrom: _commit_step = kStepLinkTo; return FatStatus::kOk;
    case kStepLinkTo:
    case kStepLinkBoth: _commit_step = kStepDir; return FatStatus::kOk;
    default: break;
  }
  if (clusters_for(_written_to) > clusters_for(_size)) {
    _last_cluster = _fresh;
    _alloc_hint = _fresh + 1u;
    _fresh = 0;
  }
  _size = _written_to;
  _unsynced = 0;
  _records += _commit_records;
  _staged_records = static_cast<uint16_t>(_staged_records - _commit_records);
  _commit_records = 0;
  _commit_step = kStepNone;
  _rewritten = false;
  _role = kRoleOther;
  stage();  // a record that came during the commit (no I/O)
  return FatStatus::kOk;
}

}  // namespace sd
}  // namespace rover
