// SPDX-License-Identifier: MIT
#pragma once
// Append-only CSV logger on a FAT16 / FAT32 volume (Microsoft "FAT: General Overview of On-Disk
// Format" 1.03): one new root-directory file LOGnnnnn.CSV per boot (rover/log/log_name.h), grown
// one record at a time. Portable C++ (no Arduino), no heap, ONE 512-byte sector buffer; the card
// is reached through a BlockDevice. docs/sd-logger.md explains the design.
//
// Power-cut rule: every append writes data sectors first (beyond the file size, so invisible),
// then - only when a cluster is added - the FAT (first copy, then the others), then the directory
// entry's size. A cut therefore loses at most the record being appended. The only moments at which
// the card is not fsck-clean are the FAT writes of a cluster allocation (fsck would see a cluster
// chain one cluster longer than the size, or FAT copies that differ); mount() finds and repairs
// exactly that on the next boot, before a new log is opened.
//
// Two ways to append: append() does the whole record at once (4+ block transfers, waiting for the
// card), while queue() + poll() never wait: queue() only keeps a pointer to the record, and each
// poll() copies what fits into the block buffer and does at most one block transfer, none while
// the card is still programming. The same write order holds for both (fat_logger_queue.cpp).
#include <stddef.h>
#include <stdint.h>

#include "block_device.h"

namespace rover {
namespace sd {

/// Largest single append [bytes] (one record; a log row is <= 268, the header 474).
constexpr uint16_t kMaxAppendBytes = kBlockSize;

/// Outcome of a logger operation.
enum class FatStatus : uint8_t {
  kOk = 0,
  kIoError = 1,         ///< a block read/write failed: the logger stops until mount() again
  kNoFileSystem = 2,    ///< no FAT boot sector at LBA 0 nor in a primary MBR partition
  kUnsupported = 3,     ///< FAT12, exFAT/NTFS, sector size != 512, FAT32 version != 0
  kBadBootSector = 4,   ///< BPB fields inconsistent (sizes, counts, FAT too small, ...)
  kNotMounted = 5,      ///< operation needs a successful mount()
  kNoFile = 6,          ///< append/sync before open_next_log()
  kNoLogName = 7,       ///< LOG99999.CSV exists: no five-digit name left
  kDirectoryFull = 8,   ///< no free root entry (FAT16 fixed root; FAT32 root cannot grow)
  kDiskFull = 9,        ///< no free cluster: the record was not written, the card is unchanged
  kFileFull = 10,       ///< the file would exceed 4 GiB - 1
  kTooLong = 11,        ///< append longer than kMaxAppendBytes
};

/// FAT variant of the mounted volume.
enum class FatType : uint8_t { kNone = 0, kFat16 = 16, kFat32 = 32 };

/// Local date and time stamped on new files (FAT keeps 2-second resolution, years 1980..2107).
struct FatTimestamp {
  uint16_t year{2024};
  uint8_t month{1};   ///< 1..12
  uint8_t day{1};     ///< 1..31
  uint8_t hour{0};    ///< 0..23
  uint8_t minute{0};  ///< 0..59
  uint8_t second{0};  ///< 0..59
};
/// FAT date word of ts (fields clamped to their ranges).
uint16_t fat_date(const FatTimestamp& ts);
/// FAT time word of ts (fields clamped to their ranges).
uint16_t fat_time(const FatTimestamp& ts);

/// The logger: mount(), open_next_log(), then append() per record.
class FatLogger {
 public:
  struct Params {
    /// Write the directory entry (file size) every this many appends (1 = every record, so a
    /// power cut loses at most the record in progress; N loses at most N). An append that adds a
    /// cluster always writes it. 0 is treated as 1.
    uint8_t sync_every{1};
    /// Creation / modification time of new logs (a fixed date unless the sketch knows the time).
    FatTimestamp timestamp{};
  };

  /// The device is copied (a BlockDevice is a small handle).
  explicit FatLogger(const BlockDevice& device) : _dev(device) {}
  FatLogger(const BlockDevice& device, const Params& params) : _dev(device), _params(params) {}

  /// Find and check the volume (superfloppy or first FAT partition of the MBR), repair the tail
  /// of the newest log left by a power cut, mark the FAT32 free count unknown. Closes any open
  /// log (syncing it first if it can).
  FatStatus mount();
  /// Create the next free LOGnnnnn.CSV (empty) in the root directory and make it the open log
  /// (an open one is synced and closed); fails with kDiskFull (creating nothing) if no cluster is free.
  FatStatus open_next_log();
  /// Append len bytes (<= kMaxAppendBytes) to the open log; kOk means written (and, per
  /// Params::sync_every, committed). On kDiskFull / kFileFull nothing was written.
  FatStatus append(const char* data, uint16_t len);
  /// Write the directory entry now if appends are pending (only useful with sync_every > 1).
  FatStatus sync();
  /// Modification time written with the next directory entry update (e.g. once GPS time is known).
  void set_timestamp(const FatTimestamp& ts);

  // --- Queued appends (fat_logger_queue.cpp): nothing here waits for the card. -----------------
  /// Queue one record of len (1..kMaxAppendBytes) bytes, without block I/O and without copying:
  /// the next poll() copies it into the block buffer's free tail if there is room, else it waits
  /// where it is, so data must stay unchanged until the next queue() call (a row buffer rewritten
  /// only with the next row, like SensorOutputs::log_line, does). A record still waiting for its
  /// bytes to be copied when the next queue() comes is dropped (records_dropped()). kOk: queued;
  /// kTooLong, kFileFull (counted as dropped), kNotMounted, kNoFile: not queued.
  FatStatus queue(const char* data, uint16_t len);
  /// Move the queued records on by at most one block read or write (~0.7 ms of SPI at 8 MHz),
  /// and by none while the device reports busy (BlockDevice::poll_ready) or when idle. Records
  /// reach the card in order; each commit (directory entry) covers every whole record written so
  /// far. kOk; kDiskFull when a record was dropped for want of a cluster (logging goes on);
  /// kIoError when the logger stopped (as append()).
  FatStatus poll();
  /// poll() until idle() (blocking; ends at the device's busy timeout at the latest).
  FatStatus flush();
  /// Nothing queued, staged, unwritten or uncommitted.
  bool idle() const;
  /// Records of the open log made part of the file (committed) so far, by append() or queue().
  uint32_t records_written() const { return _records; }
  /// Records queue() accepted (or refused for kFileFull) that will never be written.
  uint32_t records_dropped() const { return _dropped; }

  /// True after a successful mount() (and no I/O error since).
  bool mounted() const { return _type != FatType::kNone; }
  /// True while a log is open for append.
  bool file_open() const { return _open; }
  /// FAT16 / FAT32 (kNone when not mounted).
  FatType fat_type() const { return _type; }
  /// Number of the open log (LOGnnnnn), 0 when none.
  uint32_t log_number() const { return _open ? _log_number : 0u; }
  /// Bytes appended to the open log so far.
  uint32_t file_size() const { return _size; }
  /// Cluster size of the volume [bytes].
  uint32_t bytes_per_cluster() const { return static_cast<uint32_t>(kBlockSize) << _cluster_shift; }
  /// Data clusters of the volume.
  uint32_t cluster_count() const { return _cluster_count; }
  /// Last error returned (kOk after success).
  FatStatus last_status() const { return _status; }
  /// False while the card is inside a cluster-allocation write sequence, i.e. a cut right after
  /// the block write in flight would need mount()'s repair (or fsck) - for tests and diagnostics.
  bool card_consistent() const { return _consistent; }
  /// First LBA and size [sectors] of the FAT region (all copies), for tests.
  uint32_t fat_region_lba() const { return _fat_lba; }
  uint32_t fat_region_sectors() const { return _fat_sectors * _fat_copies_total; }

 private:
  struct ScanResult;
  // What _buf holds for the queued appends.
  enum Role : uint8_t {
    kRoleOther = 0,  // nothing the queue needs (a FAT or directory sector, or nothing)
    kRoleHeld = 1,   // a FAT / directory sector loaded and changed by a commit, not stored yet
    kRoleData = 2,   // file sector _data_sector, valid from its start up to _end
    kRoleTail = 3,   // file sector _data_sector, valid only in [_tail_from, _end): reload the rest
  };
  // One read-modify-write of a commit (fat_logger_queue.cpp).
  enum CommitStep : uint8_t {
    kStepNone = 0,
    kStepDirStart = 1,  // a file's first cluster: the entry names it (size unchanged) ...
    kStepLinkFrom = 2,  // last -> fresh (entries in two FAT sectors) ...
    kStepLinkTo = 3,    // ... fresh = end of chain
    kStepLinkBoth = 4,  // both entries in one FAT sector
    kStepDir = 5,       // the size
  };

  FatStatus finish(FatStatus s);
  FatStatus io_error();
  bool load(uint32_t lba);
  bool store(uint32_t lba);
  FatStatus parse_volume();
  FatStatus parse_bpb(uint32_t volume_lba, uint32_t volume_sectors);
  uint32_t cluster_lba(uint32_t cluster) const;
  bool fat_get(uint32_t cluster, uint32_t* value);
  bool fat_set(uint32_t cluster, uint32_t value, bool first_copy_last);
  bool fat_link(uint32_t from, uint32_t to);
  bool fat_sync_copies(uint32_t cluster);
  bool is_next(uint32_t value) const;
  bool is_eoc(uint32_t value) const;
  uint32_t eoc() const;
  FatStatus find_free(uint32_t* cluster);
  FatStatus scan_root(ScanResult* out);
  FatStatus repair_root();
  FatStatus repair_log(const ScanResult& scan);
  FatStatus extend_root(uint32_t last_cluster, uint32_t* dir_lba);
  FatStatus write_dir_entry();
  void fill_dir_entry(uint32_t size);
  uint32_t fat_entry_lba(uint32_t cluster) const;
  void put_fat_entry(uint32_t cluster, uint32_t value);
  // Queued appends (fat_logger_queue.cpp).
  void reset_queue();
  void stage();
  void drop_pending();
  FatStatus step();
  FatStatus find_free_step();
  bool prefetch_due() const;
  FatStatus commit_step();
  void start_commit();
  bool cluster_known(uint32_t sector) const;
  uint32_t file_sector_lba(uint32_t sector) const;
  FatStatus invalidate_free_count();
  uint32_t clusters_for(uint32_t size) const;

  BlockDevice _dev;
  Params _params{};
  uint8_t _buf[kBlockSize];  // not value-initialised: a static object is zero anyway, and it saves code
  uint32_t _buf_lba{0};
  bool _buf_valid{false};

  // Volume geometry (LBAs are absolute device blocks).
  FatType _type{FatType::kNone};
  uint8_t _cluster_shift{0};        // log2(sectors per cluster)
  uint8_t _fat_copies{0};           // copies written on each FAT change
  uint8_t _fat_copies_total{0};     // copies on the volume
  uint32_t _fat_lba{0};             // first FAT copy (read; written first or last)
  uint32_t _fat_sectors{0};         // per copy
  uint32_t _root_lba{0};            // FAT16 fixed root directory
  uint16_t _root_sectors{0};
  uint32_t _root_cluster{0};        // FAT32 root directory chain
  uint32_t _data_lba{0};
  uint32_t _cluster_count{0};
  uint32_t _fsinfo_lba{0};          // 0: none
  uint32_t _alloc_hint{2};
  bool _disk_full{false};

  // Open log.
  bool _open{false};
  bool _consistent{true};
  uint8_t _dir_index{0};
  uint8_t _unsynced{0};
  uint16_t _date{0};
  uint16_t _time{0};
  uint32_t _dir_lba{0};
  uint32_t _first_cluster{0};
  uint32_t _last_cluster{0};
  uint32_t _size{0};
  uint32_t _log_number{0};
  FatStatus _status{FatStatus::kOk};

  // Queued appends (fat_logger_queue.cpp). _size is the committed size there: what the directory
  // entry on the card says once the last commit landed. 45 bytes; the queue itself is _buf.
  const char* _pend{nullptr};  // record whose bytes are not all in _buf yet (the caller's memory)
  uint16_t _pend_len{0};
  uint16_t _pend_pos{0};       // bytes of it already copied into _buf
  uint16_t _tail_from{0};      // kRoleTail: _buf[0, _tail_from) still to be read from the card
  uint8_t _role{0};            // what _buf holds for the queue (fat_logger_queue.cpp)
  uint8_t _commit_step{0};     // 0: no commit running
  uint8_t _commit_copy{0xFF};  // copies of the step's sector stored; 0xFF: sector not loaded yet
  bool _dirty{false};          // _buf holds staged bytes that are not on the card yet
  bool _rewritten{false};      // the sector was written again while its commit was due
  uint16_t _staged_records{0};  // whole records staged but not committed
  uint16_t _commit_records{0};  // ... of which the next commit covers
  uint32_t _end{0};            // end of the staged bytes (file offset, >= _size)
  uint32_t _written_to{0};     // record boundary up to which the data is on the card (>= _size)
  uint32_t _data_sector{0};    // file sector (offset / 512) in _buf (kRoleData, kRoleTail)
  uint32_t _fresh{0};          // free cluster for the file's next cluster, not in the FAT yet
  uint32_t _scanned{0};        // clusters looked at by the free-cluster search so far
  uint32_t _records{0};
  uint32_t _dropped{0};
};

}  // namespace sd
}  // namespace rover
