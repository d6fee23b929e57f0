// SPDX-License-Identifier: MIT
#include "fat_logger.h"

#include <string.h>

#include "rover/log/log_name.h"
#include "rover/util/byte_codec.h"

namespace rover {
namespace sd {
namespace {

// Boot sector, FSInfo and directory entry layouts (FAT spec 1.03, sections 3, 5 and 6).
constexpr uint16_t kSignatureOffset = 510;
constexpr uint16_t kPartitionTableOffset = 446;
constexpr uint32_t kFsInfoLead = 0x41615252u;
constexpr uint32_t kFsInfoStruct = 0x61417272u;
constexpr uint32_t kFsInfoTrail = 0xAA550000u;
constexpr uint16_t kFsInfoFreeCount = 488;
constexpr uint16_t kFsInfoNextFree = 492;
constexpr uint32_t kUnknown = 0xFFFFFFFFu;

constexpr uint8_t kDirEntrySize = 32;
constexpr uint8_t kEntriesPerBlock = kBlockSize / kDirEntrySize;
constexpr uint8_t kEntryEnd = 0x00;
constexpr uint8_t kEntryDeleted = 0xE5;
constexpr uint8_t kEntryKanjiE5 = 0x05;
constexpr uint8_t kDirAttr = 11;
constexpr uint8_t kDirCrtTime = 14;
constexpr uint8_t kDirCrtDate = 16;
constexpr uint8_t kDirAccDate = 18;
constexpr uint8_t kDirClusterHigh = 20;
constexpr uint8_t kDirWrtTime = 22;
constexpr uint8_t kDirWrtDate = 24;
constexpr uint8_t kDirClusterLow = 26;
constexpr uint8_t kDirFileSize = 28;
constexpr uint8_t kAttrVolumeId = 0x08;
constexpr uint8_t kAttrDirectory = 0x10;
constexpr uint8_t kAttrArchive = 0x20;
constexpr uint8_t kAttrLongNameMask = 0x3F;
constexpr uint8_t kAttrLongName = 0x0F;

constexpr uint32_t kFat16Eoc = 0xFFFFu;
constexpr uint32_t kFat16Bad = 0xFFF7u;
constexpr uint32_t kFat32Mask = 0x0FFFFFFFu;
constexpr uint32_t kFat32Eoc = 0x0FFFFFFFu;
constexpr uint32_t kFat32Bad = 0x0FFFFFF7u;
constexpr uint32_t kMinFat16Clusters = 4085;   // below: FAT12
constexpr uint32_t kMaxFat16Clusters = 65524;
constexpr uint32_t kMaxFat32Clusters = 0x0FFFFFF5u;
// A repair step undoes one FAT or directory change; our own cuts need at most three.
constexpr uint8_t kMaxRepairSteps = 16;

bool is_power_of_two(uint32_t v) { return v != 0 && (v & (v - 1)) == 0; }

uint8_t log2_of(uint32_t v) {
  uint8_t n = 0;
  while (v > 1) {
    v >>= 1;
    ++n;
  }
  return n;
}

// FNV-1a: compares two FAT sectors with one buffer (read one, hash, read the other, hash).
uint32_t hash_block(const uint8_t* b) {
  uint32_t h = 2166136261u;
  for (uint16_t i = 0; i < kBlockSize; ++i) h = (h ^ b[i]) * 16777619u;
  return h;
}

// Partition types that can hold FAT16/FAT32 (FAT12 0x01 too, rejected later as unsupported).
bool is_fat_partition(uint8_t type) {
  switch (type) {
    case 0x01: case 0x04: case 0x06: case 0x0B: case 0x0C: case 0x0E:
    case 0x11: case 0x14: case 0x16: case 0x1B: case 0x1C: case 0x1E:
      return true;
    default:
      return false;
  }
}

bool has_jump(const uint8_t* b) { return (b[0] == 0xEB && b[2] == 0x90) || b[0] == 0xE9; }

// Sector 0 of a superfloppy: a jump, a sector size and a media byte (parse_bpb checks the rest).
// An MBR does not pass: its code starts without a jump, or (GRUB: EB 63 90) leaves the BPB zero.
bool looks_like_boot_sector(const uint8_t* b) {
  const uint16_t bps = util::get_u16(b + 11);
  return has_jump(b) && bps >= 512 && bps <= 4096 && is_power_of_two(bps) && (b[21] == 0xF0 || b[21] >= 0xF8);
}

// "NAME    EXT" -> "NAME.EXT" (13 bytes with the NUL); a deleted-looking 0x05 lead is 0xE5.
void short_name(const uint8_t* entry, char* out) {
  uint8_t n = 0;
  uint8_t base_end = 8;
  while (base_end > 0 && entry[base_end - 1] == ' ') --base_end;
  for (uint8_t i = 0; i < base_end; ++i) {
    const uint8_t c = (i == 0 && entry[0] == kEntryKanjiE5) ? kEntryDeleted : entry[i];
    out[n++] = static_cast<char>(c);
  }
  uint8_t ext_end = 11;
  while (ext_end > 8 && entry[ext_end - 1] == ' ') --ext_end;
  if (ext_end > 8) {
    out[n++] = '.';
    for (uint8_t i = 8; i < ext_end; ++i) out[n++] = static_cast<char>(entry[i]);
  }
  out[n] = '\0';
}

uint8_t clamp_u8(uint8_t v, uint8_t lo, uint8_t hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace

uint16_t fat_date(const FatTimestamp& ts) {
  const uint16_t year = ts.year < 1980 ? 1980 : (ts.year > 2107 ? 2107 : ts.year);
  return static_cast<uint16_t>(((year - 1980u) << 9) | (clamp_u8(ts.month, 1, 12) << 5) |
                               clamp_u8(ts.day, 1, 31));
}

uint16_t fat_time(const FatTimestamp& ts) {
  return static_cast<uint16_t>((clamp_u8(ts.hour, 0, 23) << 11) | (clamp_u8(ts.minute, 0, 59) << 5) |
                               (clamp_u8(ts.second, 0, 59) >> 1));
}

// What one pass over the root directory learns.
struct FatLogger::ScanResult {
  log::LogNameScanner names;
  bool have_slot{false};      // a free (deleted or never used) entry
  uint8_t slot_index{0};
  uint32_t slot_lba{0};
  bool have_newest{false};    // the highest-numbered LOGnnnnn.CSV regular file
  uint8_t newest_index{0};
  uint32_t newest_number{0};
  uint32_t newest_lba{0};
  uint32_t newest_start{0};
  uint32_t newest_size{0};
  uint32_t root_last{0};      // FAT32: last cluster of the root chain (valid when !have_slot)
};

FatStatus FatLogger::finish(FatStatus s) {
  _status = s;
  return s;
}

FatStatus FatLogger::io_error() {
  // The card state is unknown after a failed transfer: stop, and let mount() look again.
  _dropped += _staged_records + (_pend != nullptr ? 1u : 0u);  // queued, never to be committed
  reset_queue();
  _type = FatType::kNone;
  _open = false;
  _buf_valid = false;
  return finish(FatStatus::kIoError);
}

bool FatLogger::load(uint32_t lba) {
  if (_buf_valid && _buf_lba == lba) return true;
  _buf_valid = false;
  if (_dev.read_block == nullptr || !_dev.read_block(_dev.context, lba, _buf)) return false;
  _buf_lba = lba;
  _buf_valid = true;
  return true;
}

bool FatLogger::store(uint32_t lba) {
  if (_dev.write_block == nullptr || !_dev.write_block(_dev.context, lba, _buf)) {
    _buf_valid = false;
    return false;
  }
  _buf_lba = lba;
  _buf_valid = true;
  return true;
}

uint32_t FatLogger::cluster_lba(uint32_t cluster) const {
  return _data_lba + ((cluster - 2u) << _cluster_shift);
}

uint32_t FatLogger::clusters_for(uint32_t size) const {
  return size == 0 ? 0u : ((size - 1u) >> (9u + _cluster_shift)) + 1u;
}

bool FatLogger::is_next(uint32_t value) const { return value >= 2 && value < _cluster_count + 2u; }

bool FatLogger::is_eoc(uint32_t value) const {
  return _type == FatType::kFat16 ? value >= 0xFFF8u : value >= 0x0FFFFFF8u;
}

uint32_t FatLogger::eoc() const { return _type == FatType::kFat16 ? kFat16Eoc : kFat32Eoc; }

// ---------------------------------------------------------------------------------------------
// Volume

FatStatus FatLogger::mount() {
  if (_open) sync();  // best effort (queued records, the size): the card may be why mount() is called
  reset_queue();
  _type = FatType::kNone;
  _open = false;
  _buf_valid = false;
  _disk_full = false;
  _consistent = true;
  _alloc_hint = 2;
  _size = 0;
  FatStatus s = parse_volume();
  if (s != FatStatus::kOk) {
    _type = FatType::kNone;
    return s == FatStatus::kIoError ? io_error() : finish(s);
  }
  _consistent = false;  // until the repairs are done
  s = repair_root();
  ScanResult scan;
  if (s == FatStatus::kOk) s = scan_root(&scan);
  if (s == FatStatus::kOk) s = repair_log(scan);
  if (s == FatStatus::kOk) s = invalidate_free_count();
  if (s != FatStatus::kOk) return io_error();
  _consistent = true;
  return finish(FatStatus::kOk);
}

FatStatus FatLogger::parse_volume() {
  if (!load(0)) return FatStatus::kIoError;
  if (util::get_u16(_buf + kSignatureOffset) != 0xAA55u) return FatStatus::kNoFileSystem;
  if (looks_like_boot_sector(_buf)) return parse_bpb(0, 0);
  // MBR: copy the candidates out, parse_bpb() reuses the buffer.
  uint32_t start[4];
  uint32_t count[4];
  uint8_t n = 0;
  bool gpt = false;
  for (uint8_t i = 0; i < 4; ++i) {
    const uint8_t* e = _buf + kPartitionTableOffset + 16u * i;
    if (e[0] != 0x00 && e[0] != 0x80) return FatStatus::kNoFileSystem;  // not a partition table
    if (e[4] == 0xEE) gpt = true;
    if (!is_fat_partition(e[4]) || util::get_u32(e + 8) == 0 || util::get_u32(e + 12) == 0) continue;
    start[n] = util::get_u32(e + 8);
    count[n] = util::get_u32(e + 12);
    ++n;
  }
  FatStatus result = gpt ? FatStatus::kUnsupported : FatStatus::kNoFileSystem;
  for (uint8_t i = 0; i < n; ++i) {
    const FatStatus s = parse_bpb(start[i], count[i]);
    if (s == FatStatus::kOk || s == FatStatus::kIoError) return s;
    if (result == FatStatus::kNoFileSystem) result = s;
  }
  return result;
}

FatStatus FatLogger::parse_bpb(uint32_t volume_lba, uint32_t volume_sectors) {
  if (!load(volume_lba)) return FatStatus::kIoError;
  const uint8_t* b = _buf;
  if (util::get_u16(b + kSignatureOffset) != 0xAA55u) return FatStatus::kNoFileSystem;
  if (util::get_u32(b + 3) == 0x41465845u || util::get_u32(b + 3) == 0x5346544Eu) {  // "EXFA"T, "NTFS" OEM names
    return FatStatus::kUnsupported;
  }
  if (!has_jump(b)) return FatStatus::kNoFileSystem;
  const uint16_t bytes_per_sector = util::get_u16(b + 11);
  const uint8_t sectors_per_cluster = b[13];
  const uint16_t reserved = util::get_u16(b + 14);
  const uint8_t fats = b[16];
  const uint16_t root_entries = util::get_u16(b + 17);
  const uint16_t total16 = util::get_u16(b + 19);
  const uint16_t fat_size16 = util::get_u16(b + 22);
  const uint32_t total32 = util::get_u32(b + 32);
  if (bytes_per_sector != kBlockSize) {
    return (bytes_per_sector > kBlockSize && bytes_per_sector <= 4096 && is_power_of_two(bytes_per_sector))
               ? FatStatus::kUnsupported
               : FatStatus::kBadBootSector;
  }
  if (!is_power_of_two(sectors_per_cluster) || reserved == 0 || fats == 0 || fats > 4) {
    return FatStatus::kBadBootSector;
  }
  const uint32_t total = total16 != 0 ? total16 : total32;
  if (total == 0 || (volume_sectors != 0 && total > volume_sectors) || total > ~volume_lba) {
    return FatStatus::kBadBootSector;
  }
  const bool fat32 = fat_size16 == 0;
  const uint32_t fat_size = fat32 ? util::get_u32(b + 36) : fat_size16;
  if (fat_size == 0 || fat_size > total) return FatStatus::kBadBootSector;
  uint32_t root_cluster = 0;
  uint16_t fsinfo = 0;
  uint16_t ext_flags = 0;
  if (fat32) {
    if (root_entries != 0 || total16 != 0) return FatStatus::kBadBootSector;
    if (util::get_u16(b + 42) != 0) return FatStatus::kUnsupported;  // FAT32 version
    ext_flags = util::get_u16(b + 40);
    root_cluster = util::get_u32(b + 44);
    fsinfo = util::get_u16(b + 48);
  } else if (root_entries == 0) {
    return FatStatus::kBadBootSector;
  }
  const uint32_t root_sectors = (static_cast<uint32_t>(root_entries) * kDirEntrySize + kBlockSize - 1u) / kBlockSize;
  if (fat_size >= total / fats) return FatStatus::kBadBootSector;  // also keeps the sums below in range
  const uint32_t fat_total = static_cast<uint32_t>(fats) * fat_size;
  if (total - fat_total <= reserved + root_sectors) return FatStatus::kBadBootSector;
  const uint32_t meta = reserved + fat_total + root_sectors;
  const uint8_t shift = log2_of(sectors_per_cluster);
  const uint32_t clusters = (total - meta) >> shift;
  const uint32_t entries_per_sector = fat32 ? kBlockSize / 4u : kBlockSize / 2u;
  if (!fat32) {
    if (clusters < kMinFat16Clusters) return FatStatus::kUnsupported;  // FAT12
    if (clusters > kMaxFat16Clusters) return FatStatus::kBadBootSector;
  } else if (clusters == 0 || clusters > kMaxFat32Clusters || root_cluster < 2 || root_cluster >= clusters + 2u) {
    return FatStatus::kBadBootSector;
  }
  if (fat_size < (clusters + 2u + entries_per_sector - 1u) / entries_per_sector) {
    return FatStatus::kBadBootSector;
  }
  _cluster_shift = shift;
  _fat_sectors = fat_size;
  _fat_copies_total = fats;
  _fat_lba = volume_lba + reserved;
  _fat_copies = fats;
  if (fat32 && (ext_flags & 0x80u) != 0) {
    // Mirroring off: only the active FAT is used (and written).
    const uint8_t active = static_cast<uint8_t>(ext_flags & 0x0Fu);
    if (active >= fats) return FatStatus::kBadBootSector;
    _fat_lba += static_cast<uint32_t>(active) * fat_size;
    _fat_copies = 1;
  }
  _root_lba = volume_lba + reserved + static_cast<uint32_t>(fats) * fat_size;
  _root_sectors = static_cast<uint16_t>(root_sectors);
  _root_cluster = root_cluster;
  _data_lba = _root_lba + root_sectors;
  _cluster_count = clusters;
  _fsinfo_lba = (fat32 && fsinfo >= 1 && fsinfo < reserved) ? volume_lba + fsinfo : 0u;
  _type = fat32 ? FatType::kFat32 : FatType::kFat16;
  return FatStatus::kOk;
}

FatStatus FatLogger::invalidate_free_count() {
  // The free-cluster count would need one more write per allocation (another crash window, and
  // fsck checks it); "unknown" is legal and makes the OS count. The next-free hint is only read.
  if (_fsinfo_lba == 0) return FatStatus::kOk;
  if (!load(_fsinfo_lba)) return FatStatus::kIoError;
  if (util::get_u32(_buf) != kFsInfoLead || util::get_u32(_buf + 484) != kFsInfoStruct || util::get_u32(_buf + 508) != kFsInfoTrail) {
    return FatStatus::kOk;
  }
  const uint32_t next = util::get_u32(_buf + kFsInfoNextFree);
  if (_alloc_hint == 2 && is_next(next)) _alloc_hint = next;
  if (util::get_u32(_buf + kFsInfoFreeCount) == kUnknown) return FatStatus::kOk;
  util::put_u32(_buf + kFsInfoFreeCount, kUnknown);
  return store(_fsinfo_lba) ? FatStatus::kOk : FatStatus::kIoError;
}

// ---------------------------------------------------------------------------------------------
// FAT

bool FatLogger::fat_get(uint32_t cluster, uint32_t* value) {
  const uint32_t offset = _type == FatType::kFat16 ? cluster * 2u : cluster * 4u;
  if (!load(_fat_lba + offset / kBlockSize)) return false;
  const uint8_t* p = _buf + offset % kBlockSize;
  *value = _type == FatType::kFat16 ? util::get_u16(p) : (util::get_u32(p) & kFat32Mask);
  return true;
}

// Writes the changed sector to every copy: first copy first (appends: the first copy is the
// one mount() and fsck trust), or first copy last (repairs: the first copy keeps showing what is
// left to undo until every other copy has been fixed).
bool FatLogger::fat_set(uint32_t cluster, uint32_t value, bool first_copy_last) {
  const uint32_t offset = _type == FatType::kFat16 ? cluster * 2u : cluster * 4u;
  const uint32_t lba = _fat_lba + offset / kBlockSize;
  if (!load(lba)) return false;
  uint8_t* p = _buf + offset % kBlockSize;
  if (_type == FatType::kFat16) {
    util::put_u16(p, static_cast<uint16_t>(value));
  } else {
    util::put_u32(p, (util::get_u32(p) & ~kFat32Mask) | (value & kFat32Mask));  // the top 4 bits are reserved
  }
  for (uint8_t i = 0; i < _fat_copies; ++i) {
    const uint8_t copy = first_copy_last ? static_cast<uint8_t>(_fat_copies - 1u - i) : i;
    if (!store(lba + copy * _fat_sectors)) return false;
  }
  return true;
}

// from -> to -> end of chain. Same FAT sector (the usual case): one write per copy. Otherwise the
// link goes first, so a cut leaves a chain ending in a free cluster, which mount() can see.
bool FatLogger::fat_link(uint32_t from, uint32_t to) {
  const uint32_t per_sector = _type == FatType::kFat16 ? kBlockSize / 2u : kBlockSize / 4u;
  if (from / per_sector != to / per_sector) return fat_set(from, to, false) && fat_set(to, eoc(), false);
  const uint32_t offset = _type == FatType::kFat16 ? from * 2u : from * 4u;
  const uint32_t lba = _fat_lba + offset / kBlockSize;
  if (!load(lba)) return false;
  if (_type == FatType::kFat16) {
    util::put_u16(_buf + (from * 2u) % kBlockSize, static_cast<uint16_t>(to));
    util::put_u16(_buf + (to * 2u) % kBlockSize, static_cast<uint16_t>(kFat16Eoc));
  } else {
    uint8_t* pf = _buf + (from * 4u) % kBlockSize;
    uint8_t* pt = _buf + (to * 4u) % kBlockSize;
    util::put_u32(pf, (util::get_u32(pf) & ~kFat32Mask) | to);
    util::put_u32(pt, (util::get_u32(pt) & ~kFat32Mask) | kFat32Eoc);
  }
  for (uint8_t i = 0; i < _fat_copies; ++i) {
    if (!store(lba + i * _fat_sectors)) return false;
  }
  return true;
}

bool FatLogger::fat_sync_copies(uint32_t cluster) {
  if (_fat_copies < 2) return true;
  const uint32_t offset = _type == FatType::kFat16 ? cluster * 2u : cluster * 4u;
  const uint32_t lba = _fat_lba + offset / kBlockSize;
  if (!load(lba)) return false;
  const uint32_t first = hash_block(_buf);
  bool differ = false;
  for (uint8_t i = 1; i < _fat_copies && !differ; ++i) {
    if (!load(lba + i * _fat_sectors)) return false;
    differ = hash_block(_buf) != first;
  }
  if (!differ) return true;
  if (!load(lba)) return false;
  for (uint8_t i = 1; i < _fat_copies; ++i) {
    if (!store(lba + i * _fat_sectors)) return false;
  }
  return true;
}

FatStatus FatLogger::find_free(uint32_t* cluster) {
  if (_disk_full) return FatStatus::kDiskFull;
  const uint32_t end = _cluster_count + 2u;
  uint32_t c = (_alloc_hint >= 2 && _alloc_hint < end) ? _alloc_hint : 2u;
  for (uint32_t n = 0; n < _cluster_count; ++n) {
    uint32_t v;
    if (!fat_get(c, &v)) return FatStatus::kIoError;
    if (v == 0) {
      *cluster = c;
      _alloc_hint = c;
      return FatStatus::kOk;
    }
    if (++c >= end) c = 2;
  }
  _disk_full = true;  // only this logger allocates, and it never frees during a session
  return FatStatus::kDiskFull;
}

// ---------------------------------------------------------------------------------------------
// Root directory

FatStatus FatLogger::scan_root(ScanResult* out) {
  const bool fat16 = _type == FatType::kFat16;
  const uint32_t cluster_mask = (1u << _cluster_shift) - 1u;
  uint32_t cluster = _root_cluster;
  uint32_t guard = _cluster_count;
  out->root_last = cluster;
  for (uint32_t sector = 0;; ++sector) {
    if (fat16) {
      if (sector >= _root_sectors) break;
    } else if (sector != 0 && (sector & cluster_mask) == 0) {
      uint32_t next;
      if (!fat_get(cluster, &next)) return FatStatus::kIoError;
      if (!is_next(next) || --guard == 0) break;
      cluster = next;
      out->root_last = cluster;
    }
    const uint32_t lba = fat16 ? _root_lba + sector : cluster_lba(cluster) + (sector & cluster_mask);
    if (!load(lba)) return FatStatus::kIoError;
    for (uint8_t i = 0; i < kEntriesPerBlock; ++i) {
      const uint8_t* e = _buf + i * kDirEntrySize;
      if (e[0] == kEntryEnd || e[0] == kEntryDeleted) {
        if (!out->have_slot) {
          out->have_slot = true;
          out->slot_lba = lba;
          out->slot_index = i;
        }
        if (e[0] == kEntryEnd) return FatStatus::kOk;  // nothing follows the end marker
        continue;
      }
      const uint8_t attr = e[kDirAttr];
      if ((attr & kAttrLongNameMask) == kAttrLongName || (attr & kAttrVolumeId) != 0) continue;
      char name[13];
      short_name(e, name);
      uint32_t number;
      if (!log::parse_log_name(name, &number)) continue;
      out->names.add(name);  // directories too: their names are taken
      if ((attr & kAttrDirectory) == 0 && (!out->have_newest || number > out->newest_number)) {
        out->have_newest = true;
        out->newest_number = number;
        out->newest_lba = lba;
        out->newest_index = i;
        out->newest_start = (fat16 ? 0u : static_cast<uint32_t>(util::get_u16(e + kDirClusterHigh)) << 16) |
                            util::get_u16(e + kDirClusterLow);
        out->newest_size = util::get_u32(e + kDirFileSize);
      }
    }
  }
  return FatStatus::kOk;
}

// FAT32 root growth writes FAT copy 1 before the others (fat_link); after a cut, make the chain
// end cleanly and the copies agree on its last two entries.
FatStatus FatLogger::repair_root() {
  if (_type != FatType::kFat32) return FatStatus::kOk;
  uint32_t prev = 0;
  uint32_t cur = _root_cluster;
  for (uint32_t guard = _cluster_count; guard > 0; --guard) {
    uint32_t v;
    if (!fat_get(cur, &v)) return FatStatus::kIoError;
    if (is_next(v)) {
      prev = cur;
      cur = v;
      continue;
    }
    if (!is_eoc(v)) {
      if (v == 0 || v == kFat32Bad) {
        if (prev == 0) return FatStatus::kOk;  // broken root: beyond this logger, fsck's job
        if (!fat_set(prev, eoc(), true)) return FatStatus::kIoError;
        cur = prev;
        prev = 0;
      } else if (!fat_set(cur, eoc(), true)) {
        return FatStatus::kIoError;
      }
    }
    break;
  }
  if (!fat_sync_copies(cur)) return FatStatus::kIoError;
  if (prev != 0 && !fat_sync_copies(prev)) return FatStatus::kIoError;
  return FatStatus::kOk;
}

// The newest log is the only file this logger may have left half-extended. Walk its chain the way
// fsck does and undo one change per step (first-copy-last), until chain and size agree.
FatStatus FatLogger::repair_log(const ScanResult& scan) {
  if (!scan.have_newest) return FatStatus::kOk;
  uint32_t start = scan.newest_start;
  uint32_t size = scan.newest_size;
  uint32_t tail = 0;
  for (uint8_t step = 0; step < kMaxRepairSteps; ++step) {
    const uint32_t needed = clusters_for(size);
    uint32_t count = 0;
    uint32_t tail_value = 0;
    tail = 0;
    if (is_next(start)) {
      uint32_t cur = start;
      for (;;) {
        uint32_t v;
        if (!fat_get(cur, &v)) return FatStatus::kIoError;
        if (v == 0 || v == (_type == FatType::kFat16 ? kFat16Bad : kFat32Bad)) break;  // cur not in chain
        tail = cur;
        tail_value = v;
        if (++count > _cluster_count) return FatStatus::kOk;  // a loop: leave it to fsck
        if (!is_next(v)) break;
        cur = v;
      }
    }
    if (count > needed) {
      if (!fat_set(tail, 0, true)) return FatStatus::kIoError;  // free the extra cluster at the end
      continue;
    }
    if (count > 0 && !is_eoc(tail_value)) {
      if (!fat_set(tail, eoc(), true)) return FatStatus::kIoError;  // links to a free cluster: end here
      continue;
    }
    if (count < needed || (count == 0 && start != 0)) {
      // A start cluster that is not allocated, or a size beyond the chain: fsck's answer.
      if (count == 0) start = 0;
      const uint32_t chain_bytes_max = count << (9u + _cluster_shift);
      if (count < needed) size = count == 0 ? 0u : chain_bytes_max;
      if (!load(scan.newest_lba)) return FatStatus::kIoError;
      uint8_t* e = _buf + scan.newest_index * kDirEntrySize;
      util::put_u16(e + kDirClusterHigh, _type == FatType::kFat32 ? static_cast<uint16_t>(start >> 16) : 0u);
      util::put_u16(e + kDirClusterLow, static_cast<uint16_t>(start));
      util::put_u32(e + kDirFileSize, size);
      if (!store(scan.newest_lba)) return FatStatus::kIoError;
      continue;
    }
    break;
  }
  if (tail != 0) _alloc_hint = tail + 1u;  // the free space usually starts after the newest log
  return FatStatus::kOk;
}

FatStatus FatLogger::extend_root(uint32_t last_cluster, uint32_t* dir_lba) {
  uint32_t c;
  const FatStatus s = find_free(&c);
  if (s != FatStatus::kOk) return s == FatStatus::kDiskFull ? FatStatus::kDirectoryFull : s;
  // Zero the cluster while it is still free (invisible), then link it.
  memset(_buf, 0, kBlockSize);
  _buf_valid = false;
  const uint32_t lba = cluster_lba(c);
  for (uint32_t i = 0; i < (1u << _cluster_shift); ++i) {
    if (!store(lba + i)) return FatStatus::kIoError;
  }
  _consistent = false;
  if (!fat_link(last_cluster, c)) return FatStatus::kIoError;
  _consistent = true;
  _alloc_hint = c + 1u;
  *dir_lba = lba;
  return FatStatus::kOk;
}

// ---------------------------------------------------------------------------------------------
// Log file

FatStatus FatLogger::open_next_log() {
  if (!mounted()) return finish(FatStatus::kNotMounted);
  if (_open && sync() != FatStatus::kOk) return _status;
  _open = false;
  ScanResult scan;
  FatStatus s = scan_root(&scan);
  if (s != FatStatus::kOk) return io_error();
  char name[log::kLogNameChars + 1];
  uint32_t number;
  if (!scan.names.next_number(&number) || !scan.names.next_name(name, sizeof name)) {
    return finish(FatStatus::kNoLogName);
  }
  uint32_t free_cluster;
  s = find_free(&free_cluster);  // only a check: a log that cannot take one record is not created
  if (s != FatStatus::kOk) return s == FatStatus::kIoError ? io_error() : finish(s);
  uint32_t lba = scan.slot_lba;
  uint8_t index = scan.slot_index;
  if (!scan.have_slot) {
    if (_type == FatType::kFat16) return finish(FatStatus::kDirectoryFull);
    s = extend_root(scan.root_last, &lba);
    if (s != FatStatus::kOk) return s == FatStatus::kIoError ? io_error() : finish(s);
    index = 0;
  }
  _date = fat_date(_params.timestamp);
  _time = fat_time(_params.timestamp);
  if (!load(lba)) return io_error();
  uint8_t* e = _buf + index * kDirEntrySize;
  memset(e, 0, kDirEntrySize);
  memcpy(e, name, 8);       // "LOGnnnnn"
  memcpy(e + 8, name + 9, 3);  // "CSV"
  e[kDirAttr] = kAttrArchive;
  util::put_u16(e + kDirCrtTime, _time);
  util::put_u16(e + kDirCrtDate, _date);
  util::put_u16(e + kDirAccDate, _date);
  util::put_u16(e + kDirWrtTime, _time);
  util::put_u16(e + kDirWrtDate, _date);
  if (!store(lba)) return io_error();
  _open = true;
  _dir_lba = lba;
  _dir_index = index;
  _first_cluster = 0;
  _last_cluster = 0;
  _size = 0;
  _unsynced = 0;
  _log_number = number;
  _records = 0;
  _dropped = 0;
  reset_queue();
  return finish(FatStatus::kOk);
}

// The open log's entry in _buf (which holds _dir_lba): start cluster, size, modification time.
void FatLogger::fill_dir_entry(uint32_t size) {
  uint8_t* e = _buf + _dir_index * kDirEntrySize;
  util::put_u16(e + kDirClusterHigh, _type == FatType::kFat32 ? static_cast<uint16_t>(_first_cluster >> 16) : 0u);
  util::put_u16(e + kDirClusterLow, static_cast<uint16_t>(_first_cluster));
  util::put_u32(e + kDirFileSize, size);
  util::put_u16(e + kDirWrtTime, _time);
  util::put_u16(e + kDirWrtDate, _date);
  util::put_u16(e + kDirAccDate, _date);
}

FatStatus FatLogger::write_dir_entry() {
  if (!load(_dir_lba)) return FatStatus::kIoError;
  fill_dir_entry(_size);
  return store(_dir_lba) ? FatStatus::kOk : FatStatus::kIoError;
}

// First FAT copy's sector holding cluster's entry.
uint32_t FatLogger::fat_entry_lba(uint32_t cluster) const {
  return _fat_lba + (_type == FatType::kFat16 ? cluster * 2u : cluster * 4u) / kBlockSize;
}

// Set cluster's entry in _buf, which holds that FAT sector (any copy).
void FatLogger::put_fat_entry(uint32_t cluster, uint32_t value) {
  if (_type == FatType::kFat16) {
    util::put_u16(_buf + (cluster * 2u) % kBlockSize, static_cast<uint16_t>(value));
  } else {
    uint8_t* p = _buf + (cluster * 4u) % kBlockSize;
    util::put_u32(p, (util::get_u32(p) & ~kFat32Mask) | (value & kFat32Mask));  // the top 4 bits are reserved
  }
}

FatStatus FatLogger::append(const char* data, uint16_t len) {
  if (!mounted()) return finish(FatStatus::kNotMounted);
  if (!_open) return finish(FatStatus::kNoFile);
  if (!idle()) {  // queued records go first, in order
    const FatStatus q = flush();
    if (q == FatStatus::kIoError) return q;
  }
  _role = kRoleOther;  // idle: the queue needs nothing in _buf, which this append reuses
  _fresh = 0;          // a cluster found ahead is still free: find_free() below finds it again
  _scanned = 0;
  if (len == 0) return finish(FatStatus::kOk);
  if (len > kMaxAppendBytes) return finish(FatStatus::kTooLong);
  if (_size > 0xFFFFFFFFu - len) return finish(FatStatus::kFileFull);
  const uint8_t cluster_bits = static_cast<uint8_t>(9u + _cluster_shift);
  const uint32_t have = clusters_for(_size);
  uint32_t fresh = 0;
  if (clusters_for(_size + len) > have) {  // len <= 512 <= cluster size: at most one new cluster
    const FatStatus s = find_free(&fresh);
    if (s != FatStatus::kOk) return s == FatStatus::kIoError ? io_error() : finish(s);
  }

  // 1. Data, beyond the recorded size: a cut here leaves the file as it was.
  uint32_t pos = _size;
  uint16_t done = 0;
  while (done < len) {
    const uint32_t cluster = (pos >> cluster_bits) < have ? _last_cluster : fresh;
    const uint32_t lba = cluster_lba(cluster) + ((pos >> 9) & ((1u << _cluster_shift) - 1u));
    const uint16_t offset = static_cast<uint16_t>(pos & (kBlockSize - 1u));
    if (offset == 0) {
      memset(_buf, 0, kBlockSize);
      _buf_valid = false;
    } else if (!load(lba)) {
      return io_error();
    }
    uint16_t n = static_cast<uint16_t>(kBlockSize - offset);
    if (n > len - done) n = static_cast<uint16_t>(len - done);
    memcpy(_buf + offset, data + done, n);
    if (!store(lba)) return io_error();
    pos += n;
    done = static_cast<uint16_t>(done + n);
  }

  // 2. FAT, only when the record reaches a new cluster.
  if (fresh != 0) {
    _consistent = false;
    if (have == 0) {
      // The directory entry names the cluster before the FAT does, so that a cut between the
      // two leaves a trace (start cluster, size 0) for mount() instead of a lost cluster.
      _first_cluster = fresh;
      if (write_dir_entry() != FatStatus::kOk) return io_error();
      if (!fat_set(fresh, eoc(), false)) return io_error();
    } else if (!fat_link(_last_cluster, fresh)) {
      return io_error();
    }
    _last_cluster = fresh;
    _alloc_hint = fresh + 1u;
  }
  _size += len;

  // 3. Directory entry: the size that makes the record part of the file.
  const uint8_t every = _params.sync_every == 0 ? 1u : _params.sync_every;
  if (fresh != 0 || ++_unsynced >= every) {
    _consistent = true;  // once this write lands the card is clean again
    if (write_dir_entry() != FatStatus::kOk) return io_error();
    _unsynced = 0;
  }
  ++_records;
  _end = _size;  // the queue carries on behind this record
  _written_to = _size;
  return finish(FatStatus::kOk);
}

FatStatus FatLogger::sync() {
  if (!mounted()) return finish(FatStatus::kNotMounted);
  if (!_open) return finish(FatStatus::kNoFile);
  if (!idle()) {
    const FatStatus q = flush();
    if (q == FatStatus::kIoError) return q;
  }
  if (_unsynced == 0) return finish(FatStatus::kOk);
  if (write_dir_entry() != FatStatus::kOk) return io_error();
  _unsynced = 0;
  return finish(FatStatus::kOk);
}

void FatLogger::set_timestamp(const FatTimestamp& ts) {
  _params.timestamp = ts;
  _date = fat_date(ts);
  _time = fat_time(ts);
}

}  // namespace sd
}  // namespace rover
