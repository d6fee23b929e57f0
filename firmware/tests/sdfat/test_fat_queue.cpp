// SPDX-License-Identifier: MIT
// FatLogger's queued appends (queue + poll): never a transfer while the device is busy, at most one
// block transfer per poll, records in order, drops counted when records come faster than the card
// takes them, the same images as append() when nothing is dropped, and the same power-cut
// guarantee for what was committed (mtools content, fsck.vfat -n, repair at the next mount).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "fake_sd_card.h"
#include "fat_image.h"
#include "fat_logger.h"
#include "rover/log/log_record.h"
#include "sd_card.h"

using rover::sd::BlockDevice;
using rover::sd::DeviceReady;
using rover::sd::FatLogger;
using rover::sd::FatStatus;
using sdtest::MemoryDevice;
using sdtest::TempDir;

namespace {

#define REQUIRE_TOOLS()                                                          \
  do {                                                                           \
    if (!sdtest::Tools::get().ok()) GTEST_SKIP() << "dosfstools/mtools missing"; \
  } while (0)

// The core's CSV rows (varying length, ~150-200 bytes), after the header.
std::vector<std::string> csv_rows(size_t n) {
  std::vector<std::string> rows;
  char buf[rover::log::kHeaderChars + 1];
  rows.emplace_back(buf, rover::log::format_header(buf, sizeof buf));
  for (size_t i = 0; i < n; ++i) {
    rover::log::LogRecord r;
    const float t = static_cast<float>(i);
    r.t_ms = static_cast<uint32_t>(i * 50u);
    r.v_left_m_s = 0.3f * std::sin(t * 0.1f);
    r.yaw_rad = std::remainder(t * 0.05f, 6.2831853f);
    r.gps_lat_e7 = 483000000 + static_cast<int32_t>(i * 13u);
    r.gps_hdop = (i % 4 == 0) ? NAN : 1.25f;
    r.link_lost = static_cast<uint32_t>(i * i);
    rows.emplace_back(buf, rover::log::format_row(r, buf, sizeof buf));
  }
  return rows;
}

// n records of exactly len bytes ("000123,xxxx...\n").
std::vector<std::string> same_size_rows(size_t n, size_t len) {
  std::vector<std::string> rows;
  for (size_t i = 0; i < n; ++i) {
    std::string s = std::to_string(1000000 + i).substr(1) + ",";
    s.append(len - s.size() - 1, static_cast<char>('a' + i % 26));
    s += '\n';
    rows.push_back(s);
  }
  return rows;
}

std::string concat(const std::vector<std::string>& rows, size_t count) {
  std::string s;
  for (size_t i = 0; i < count && i < rows.size(); ++i) s += rows[i];
  return s;
}

std::string content_of(const TempDir& dir, const std::vector<uint8_t>& img, const std::string& name) {
  const sdtest::ImageFile f = sdtest::export_image(dir, img);
  return sdtest::mtype(f, name).output;
}

void expect_clean(const TempDir& dir, const std::vector<uint8_t>& img, const std::string& what = "") {
  const sdtest::RunResult r = sdtest::fsck(dir, img);
  EXPECT_EQ(r.code, 0) << what << "\n" << r.output;
}

// A MemoryDevice behind a card that stays busy for busy_after(i) polls after its i-th write (the
// test's clock: begin_poll() before every poll() is one tick). Counts transfers started while busy
// (must never happen) and the most transfers in one poll (at most 1).
struct BusyDevice {
  MemoryDevice* mem;
  std::function<int(size_t)> busy_after = [](size_t) { return 0; };
  bool prefix_reads{true};
  size_t now{0};
  size_t busy_until{0};
  size_t writes{0};
  size_t busy_polls{0};
  int transfers_while_busy{0};
  int transfers_this_poll{0};
  int max_transfers_per_poll{0};

  explicit BusyDevice(MemoryDevice* m) : mem(m) {}
  BlockDevice device() {
    BlockDevice d;
    d.context = this;
    d.read_block = [](void* c, uint32_t lba, uint8_t* b) {
      return self(c)->transfer() && MemoryDevice::read(self(c)->mem, lba, b);
    };
    d.write_block = [](void* c, uint32_t lba, const uint8_t* b) {
      BusyDevice* s = self(c);
      if (!s->transfer() || !MemoryDevice::write(s->mem, lba, b)) return false;
      s->busy_until = s->now + static_cast<size_t>(s->busy_after(s->writes++));
      return true;
    };
    d.poll_ready = [](void* c) {
      BusyDevice* s = self(c);
      if (s->busy()) {
        ++s->busy_polls;
        return DeviceReady::kBusy;
      }
      return DeviceReady::kReady;
    };
    if (prefix_reads) {
      d.read_prefix = [](void* c, uint32_t lba, uint8_t* b, uint16_t n) {
        return self(c)->transfer() && MemoryDevice::read_prefix(self(c)->mem, lba, b, n);
      };
    }
    return d;
  }
  bool busy() const { return now < busy_until; }
  /// Call before each poll(): one tick of the clock.
  void begin_poll() {
    ++now;
    transfers_this_poll = 0;
  }
  void stall(size_t polls) { busy_until = now + polls; }
  void reset_counters() {
    busy_until = 0;
    transfers_while_busy = 0;
    max_transfers_per_poll = 0;
  }

 private:
  static BusyDevice* self(void* c) { return static_cast<BusyDevice*>(c); }
  bool transfer() {
    if (busy()) ++transfers_while_busy;
    max_transfers_per_poll = std::max(max_transfers_per_poll, ++transfers_this_poll);
    return true;
  }
};

// What a queued run kept: the rows not dropped, in order, and how it ended.
struct QueueRun {
  std::vector<std::string> kept;
  size_t queued{0};
  FatStatus status{FatStatus::kOk};
  size_t polls{0};
};

// The sketch's pattern: every `period` polls a new row is written into ONE row buffer (like
// SensorOutputs::log_line) and queued; then polls until idle. poll() is the caller's (device
// bookkeeping around fat.poll()). Stops at the first kIoError.
QueueRun queue_rows(FatLogger& fat, const std::vector<std::string>& rows, int period,
                    const std::function<FatStatus()>& poll) {
  QueueRun run;
  std::vector<char> line(rover::sd::kMaxAppendBytes + 1);
  uint32_t dropped = fat.records_dropped();
  auto forget_dropped = [&] {  // a drop is always the newest queued row (the pending one)
    for (; dropped < fat.records_dropped(); ++dropped) {
      if (!run.kept.empty()) run.kept.pop_back();
    }
  };
  for (const std::string& row : rows) {
    std::copy(row.begin(), row.end(), line.begin());
    const FatStatus s = fat.queue(line.data(), static_cast<uint16_t>(row.size()));
    ++run.queued;
    if (s != FatStatus::kOk && s != FatStatus::kFileFull) {
      run.status = s;
      return run;
    }
    forget_dropped();
    if (s == FatStatus::kOk) run.kept.push_back(row);
    dropped = fat.records_dropped();
    for (int k = 0; k < period; ++k) {
      const FatStatus p = poll();
      ++run.polls;
      forget_dropped();
      if (p == FatStatus::kIoError) {
        run.status = p;
        return run;
      }
    }
  }
  for (size_t guard = 0; !fat.idle() && guard < 1000000; ++guard) {
    const FatStatus p = poll();
    ++run.polls;
    forget_dropped();
    if (p == FatStatus::kIoError) {
      run.status = p;
      return run;
    }
  }
  EXPECT_TRUE(fat.idle());
  return run;
}

QueueRun queue_rows(FatLogger& fat, const std::vector<std::string>& rows, int period) {
  return queue_rows(fat, rows, period, [&] { return fat.poll(); });
}

// One boot with append() for every row, for comparison.
std::vector<uint8_t> appended_image(std::vector<uint8_t> base, const std::vector<std::string>& rows) {
  MemoryDevice dev(std::move(base));
  FatLogger fat(dev.device());
  EXPECT_EQ(fat.mount(), FatStatus::kOk);
  EXPECT_EQ(fat.open_next_log(), FatStatus::kOk);
  for (const std::string& r : rows) EXPECT_EQ(fat.append(r.data(), static_cast<uint16_t>(r.size())), FatStatus::kOk);
  return dev.image;
}

}  // namespace

TEST(FatQueue, SameImageAsAppendWhenNothingIsDropped) {
  REQUIRE_TOOLS();
  TempDir dir;
  struct Geometry {
    const char* mkfs;
    unsigned kib;
  };
  const std::vector<std::string> rows = csv_rows(150);
  for (const Geometry g : {Geometry{"-F 16 -s 1", 4096}, Geometry{"-F 16 -s 16", 40000},
                           Geometry{"-F 32 -s 1", 34000}, Geometry{"-F 32 -s 8", 270000}}) {
    const std::vector<uint8_t> base = sdtest::make_fat(dir, g.mkfs, g.kib);
    ASSERT_FALSE(base.empty()) << g.mkfs;
    const std::vector<uint8_t> expected = appended_image(base, rows);
    size_t writes[2] = {0, 0};
    for (const bool stalls : {false, true}) {
      // Each row on its own; or a card that stalls for 45 polls after every 11th write, so that a
      // row comes in while the one before waits for its commit and both share it.
      const std::string what = std::string(g.mkfs) + (stalls ? ", stalling card" : "");
      MemoryDevice mem(base);
      BusyDevice dev(&mem);
      dev.busy_after = [stalls](size_t i) { return stalls && i % 11 == 10 ? 45 : 0; };
      FatLogger fat(dev.device());
      ASSERT_EQ(fat.mount(), FatStatus::kOk);
      ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
      const QueueRun run = queue_rows(fat, rows, 40, [&] {
        dev.begin_poll();
        return fat.poll();
      });
      EXPECT_EQ(run.status, FatStatus::kOk) << what;
      EXPECT_EQ(fat.records_dropped(), 0u) << what;
      EXPECT_EQ(fat.records_written(), rows.size()) << what;
      EXPECT_EQ(fat.file_size(), concat(rows, rows.size()).size()) << what;
      EXPECT_TRUE(mem.image == expected) << what << ": image differs from append()'s";
      writes[stalls] = mem.writes;
    }
    EXPECT_LT(writes[1], writes[0]) << g.mkfs << ": rows sharing a commit save directory writes";
    expect_clean(dir, expected, g.mkfs);
    EXPECT_TRUE(content_of(dir, expected, "LOG00001.CSV") == concat(rows, rows.size())) << g.mkfs;
  }
}

TEST(FatQueue, NeverTransfersWhileBusyAndAtMostOneBlockPerPoll) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice mem(sdtest::make_fat(dir, "-F 16 -s 2", 8192));
  BusyDevice dev(&mem);
  // 3 polls busy after each write, 40 after every 10th (the harness card: 0.8 ms, 8 ms every 100th).
  dev.busy_after = [](size_t i) { return i % 10 == 9 ? 40 : 3; };
  FatLogger fat(dev.device());
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  dev.reset_counters();
  const std::vector<std::string> rows = csv_rows(120);
  const QueueRun run = queue_rows(fat, rows, 60, [&] {
    dev.begin_poll();
    return fat.poll();
  });
  EXPECT_EQ(run.status, FatStatus::kOk);
  EXPECT_EQ(dev.transfers_while_busy, 0);
  EXPECT_EQ(dev.max_transfers_per_poll, 1);
  EXPECT_GT(dev.busy_polls, rows.size());  // the card was busy often, and nobody waited for it
  EXPECT_EQ(fat.records_dropped(), 0u);
  EXPECT_EQ(fat.records_written(), rows.size());
  expect_clean(dir, mem.image);
  EXPECT_TRUE(content_of(dir, mem.image, "LOG00001.CSV") == concat(rows, rows.size()));
}

TEST(FatQueue, RecordsWaitInTheBufferWhileTheCardIsBusyAndGoOutInOrder) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice mem(sdtest::make_fat(dir, "-F 16 -s 2", 8192));
  BusyDevice dev(&mem);
  FatLogger fat(dev.device());
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  dev.reset_counters();
  const std::vector<std::string> rows = same_size_rows(3, 100);
  std::vector<char> line(512);
  // Row 0 from an empty file: written and committed, the card then stays busy.
  std::copy(rows[0].begin(), rows[0].end(), line.begin());
  ASSERT_EQ(fat.queue(line.data(), 100), FatStatus::kOk);
  for (int i = 0; i < 20 && !fat.idle(); ++i) {
    dev.begin_poll();
    fat.poll();
  }
  ASSERT_TRUE(fat.idle());
  dev.reset_counters();
  dev.stall(1000);
  // Rows 1 and 2 while it is busy: both fit in the buffer's tail, where the next poll copies them.
  for (size_t i = 1; i < 3; ++i) {
    std::copy(rows[i].begin(), rows[i].end(), line.begin());
    ASSERT_EQ(fat.queue(line.data(), 100), FatStatus::kOk);
    for (int k = 0; k < 300; ++k) {
      dev.begin_poll();
      ASSERT_EQ(fat.poll(), FatStatus::kOk);
    }
  }
  EXPECT_EQ(dev.transfers_while_busy, 0);
  const size_t writes_before = dev.writes;
  std::fill(line.begin(), line.end(), '#');  // the caller's buffer no longer matters
  EXPECT_FALSE(fat.idle());
  EXPECT_EQ(fat.records_written(), 1u);
  // Once free: sector prefix read, one data write, one directory write for both rows.
  size_t polls = 0;
  while (!fat.idle() && polls < 2000) {
    dev.begin_poll();
    ASSERT_EQ(fat.poll(), FatStatus::kOk);
    ++polls;
  }
  EXPECT_TRUE(fat.idle());
  EXPECT_EQ(dev.writes - writes_before, 2u);
  EXPECT_EQ(dev.max_transfers_per_poll, 1);
  EXPECT_EQ(fat.records_written(), 3u);
  EXPECT_EQ(fat.records_dropped(), 0u);
  EXPECT_TRUE(content_of(dir, mem.image, "LOG00001.CSV") == concat(rows, 3));
  expect_clean(dir, mem.image);
}

TEST(FatQueue, DropsAndCountsRecordsWhenTheCardStallsLonger) {
  REQUIRE_TOOLS();
  TempDir dir;
  for (const bool prefix : {true, false}) {
    MemoryDevice mem(sdtest::make_fat(dir, "-F 16 -s 1", 4096));
    BusyDevice dev(&mem);
    dev.prefix_reads = prefix;
    // A row every 20 polls; the card stalls for 150 polls (7-8 rows) after writes 30 and 61.
    dev.busy_after = [](size_t i) { return (i == 30 || i == 61) ? 150 : 2; };
    FatLogger fat(dev.device());
    ASSERT_EQ(fat.mount(), FatStatus::kOk);
    ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
    dev.reset_counters();
    const std::vector<std::string> rows = csv_rows(80);
    const QueueRun run = queue_rows(fat, rows, 20, [&] {
      dev.begin_poll();
      return fat.poll();
    });
    const std::string what = prefix ? "prefix reads" : "whole-block reads";
    EXPECT_EQ(run.status, FatStatus::kOk) << what;
    EXPECT_EQ(dev.transfers_while_busy, 0) << what;
    EXPECT_EQ(dev.max_transfers_per_poll, 1) << what;
    std::printf("[  stalls  ] %s: 2 stalls of 7.5 row periods, %u rows dropped, %u written\n", what.c_str(),
                fat.records_dropped(), fat.records_written());
    EXPECT_GT(fat.records_dropped(), 0u) << what;
    EXPECT_LT(fat.records_dropped(), 14u) << what;  // at least one row held through each stall
    EXPECT_EQ(fat.records_written() + fat.records_dropped(), rows.size()) << what;
    EXPECT_EQ(run.kept.size(), fat.records_written()) << what;
    // The rows kept are whole and in order: no bytes of a dropped (overwritten) row.
    EXPECT_TRUE(content_of(dir, mem.image, "LOG00001.CSV") == concat(run.kept, run.kept.size())) << what;
    expect_clean(dir, mem.image, what);
  }
}

TEST(FatQueue, RowsFasterThanTheCardAreDroppedNotBlocked) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice mem(sdtest::make_fat(dir, "-F 32 -s 1", 34000));
  FatLogger fat(mem.device());
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  const std::vector<std::string> rows = csv_rows(300);
  const QueueRun run = queue_rows(fat, rows, 2);  // two polls per row: ~4-5 needed
  EXPECT_EQ(run.status, FatStatus::kOk);
  EXPECT_GT(fat.records_dropped(), 60u);
  EXPECT_GT(fat.records_written(), 100u);
  EXPECT_EQ(fat.records_written() + fat.records_dropped(), rows.size());
  EXPECT_TRUE(content_of(dir, mem.image, "LOG00001.CSV") == concat(run.kept, run.kept.size()));
  expect_clean(dir, mem.image);
}

TEST(FatQueue, BlockingCallsFlushTheQueueFirst) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice mem(sdtest::make_fat(dir, "-F 16 -s 1", 4096));
  FatLogger fat(mem.device());
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  const std::vector<std::string> rows = same_size_rows(6, 300);
  ASSERT_EQ(fat.queue(rows[0].data(), 300), FatStatus::kOk);
  ASSERT_EQ(fat.append(rows[1].data(), 300), FatStatus::kOk);  // row 0 first
  ASSERT_EQ(fat.queue(rows[2].data(), 300), FatStatus::kOk);
  fat.poll();
  ASSERT_EQ(fat.sync(), FatStatus::kOk);
  EXPECT_TRUE(fat.idle());
  EXPECT_EQ(fat.records_written(), 3u);
  ASSERT_EQ(fat.queue(rows[3].data(), 300), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);  // LOG00001 complete, then LOG00002
  ASSERT_EQ(fat.queue(rows[4].data(), 300), FatStatus::kOk);
  ASSERT_EQ(fat.queue(rows[5].data(), 300), FatStatus::kOk);  // row 4 was not staged whole: dropped
  EXPECT_EQ(fat.records_dropped(), 1u);
  ASSERT_EQ(fat.mount(), FatStatus::kOk);  // flushes LOG00002 first
  EXPECT_TRUE(content_of(dir, mem.image, "LOG00001.CSV") == concat(rows, 4));
  EXPECT_TRUE(content_of(dir, mem.image, "LOG00002.CSV") == rows[5]);
  expect_clean(dir, mem.image);
}

TEST(FatQueue, AppendAfterAClusterWasFoundAhead) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice mem(sdtest::make_fat(dir, "-F 16 -s 1", 4096));
  FatLogger fat(mem.device());
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  const std::vector<std::string> rows = same_size_rows(8, 300);
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i % 2 == 0) {
      ASSERT_EQ(fat.queue(rows[i].data(), 300), FatStatus::kOk);
      for (int k = 0; k < 30; ++k) ASSERT_EQ(fat.poll(), FatStatus::kOk);  // idle: the next cluster is looked up
      ASSERT_TRUE(fat.idle());
    } else {
      ASSERT_EQ(fat.append(rows[i].data(), 300), FatStatus::kOk);  // takes that cluster itself
    }
  }
  EXPECT_EQ(fat.records_written(), rows.size());
  EXPECT_TRUE(content_of(dir, mem.image, "LOG00001.CSV") == concat(rows, rows.size()));
  expect_clean(dir, mem.image);
}

TEST(FatQueue, DiskFullDropsTheRecordsThatNeedACluster) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice mem(sdtest::make_fat(dir, "-F 16 -s 1", 4096));
  {  // fill the volume but for 3 clusters
    FatLogger probe(mem.device());
    ASSERT_EQ(probe.mount(), FatStatus::kOk);
    const uint32_t clusters = probe.cluster_count();
    const sdtest::ImageFile f = sdtest::export_image(dir, mem.image);
    ASSERT_TRUE(sdtest::mcopy_in(dir, f, "FILL.BIN", std::string((clusters - 3) * 512u, 'f')));
    mem.image = sdtest::load_image(f.path);
  }
  FatLogger fat(mem.device());
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  const std::vector<std::string> rows = same_size_rows(10, 200);  // 3 clusters hold 7 rows
  std::vector<FatStatus> polled;
  const QueueRun run = queue_rows(fat, rows, 20, [&] {
    const FatStatus s = fat.poll();
    polled.push_back(s);
    return s;
  });
  EXPECT_EQ(run.status, FatStatus::kOk);
  EXPECT_EQ(fat.records_written(), 7u);
  EXPECT_EQ(fat.records_dropped(), 3u);
  EXPECT_NE(std::find(polled.begin(), polled.end(), FatStatus::kDiskFull), polled.end());
  EXPECT_TRUE(fat.file_open());
  EXPECT_TRUE(content_of(dir, mem.image, "LOG00001.CSV") == concat(rows, 7));
  expect_clean(dir, mem.image);
}

TEST(FatQueue, IoErrorStopsTheLoggerAndCountsWhatWasQueued) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice mem(sdtest::make_fat(dir, "-F 16 -s 1", 4096));
  FatLogger fat(mem.device());
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  const std::vector<std::string> rows = same_size_rows(2, 100);
  ASSERT_EQ(fat.queue(rows[0].data(), 100), FatStatus::kOk);
  ASSERT_EQ(fat.flush(), FatStatus::kOk);
  mem.writes_left = 0;
  ASSERT_EQ(fat.queue(rows[1].data(), 100), FatStatus::kOk);
  FatStatus s = FatStatus::kOk;
  for (int i = 0; i < 10 && s == FatStatus::kOk; ++i) s = fat.poll();
  EXPECT_EQ(s, FatStatus::kIoError);
  EXPECT_FALSE(fat.file_open());
  EXPECT_EQ(fat.records_written(), 1u);
  EXPECT_EQ(fat.records_dropped(), 1u);
  EXPECT_EQ(fat.queue(rows[1].data(), 100), FatStatus::kNotMounted);
  EXPECT_EQ(fat.poll(), FatStatus::kNotMounted);
  EXPECT_TRUE(content_of(dir, mem.image, "LOG00001.CSV") == rows[0]);
}

TEST(FatQueue, BadCallsAreRefused) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice mem(sdtest::make_fat(dir, "-F 16 -s 1", 4096));
  FatLogger fat(mem.device());
  const char x[600] = {};
  EXPECT_EQ(fat.queue(x, 10), FatStatus::kNotMounted);
  EXPECT_EQ(fat.poll(), FatStatus::kNotMounted);
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  EXPECT_EQ(fat.queue(x, 10), FatStatus::kNoFile);
  EXPECT_EQ(fat.poll(), FatStatus::kNoFile);
  EXPECT_EQ(fat.flush(), FatStatus::kNoFile);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  EXPECT_EQ(fat.queue(x, 513), FatStatus::kTooLong);
  EXPECT_EQ(fat.queue(x, 0), FatStatus::kOk);
  EXPECT_TRUE(fat.idle());
  EXPECT_EQ(fat.records_dropped(), 0u);
}

// --- power cuts --------------------------------------------------------------------------------

namespace {

// Queued version of test_fat_logger.cpp's sweep: the card loses power after k writes, for every k
// (every step-th) of the uncut run. After each cut the log holds exactly the committed rows
// (records_written() before the cut, in order), fsck is clean unless the logger was inside a
// cluster allocation, and the next boot repairs the card and logs into a new file.
size_t queued_cut_sweep(const TempDir& dir, const std::vector<uint8_t>& base, const std::vector<std::string>& rows,
                        uint32_t number, int period, size_t step) {
  MemoryDevice reference(base);
  {
    FatLogger fat(reference.device());
    EXPECT_EQ(fat.mount(), FatStatus::kOk);
    EXPECT_EQ(fat.open_next_log(), FatStatus::kOk);
    EXPECT_EQ(fat.log_number(), number);
    EXPECT_EQ(queue_rows(fat, rows, period).status, FatStatus::kOk);
  }
  size_t dirty = 0;
  char name[16];
  std::snprintf(name, sizeof name, "LOG%05u.CSV", number);
  for (size_t k = 0; k < reference.writes; k += step) {
    const std::string what = "cut after " + std::to_string(k) + " writes";
    MemoryDevice dev(base);
    dev.writes_left = static_cast<long>(k);
    FatLogger fat(dev.device());
    std::vector<bool> consistent;
    dev.on_write = [&](uint32_t) { consistent.push_back(fat.card_consistent()); };
    QueueRun run;
    bool opened = false;
    if (fat.mount() == FatStatus::kOk && fat.open_next_log() == FatStatus::kOk) {
      opened = true;
      run = queue_rows(fat, rows, period);
      EXPECT_EQ(run.status, FatStatus::kIoError) << what;
    }
    const size_t committed = fat.records_written();
    const sdtest::Exported cut = sdtest::export_for_checks(dir, dev.image);
    if (sdtest::fsck_file(cut.fsck_path).code != 0) {
      ++dirty;
      EXPECT_FALSE(consistent.empty() || consistent.back()) << what << ": fsck not clean outside an allocation window";
    }
    const bool exists = sdtest::mdir(cut.file).output.find(std::string(name, 8)) != std::string::npos;
    if (opened) {
      EXPECT_TRUE(exists) << what;
      EXPECT_TRUE(sdtest::mtype(cut.file, name).output == concat(run.kept, committed)) << what;
    }
    // Next boot: repair, then a new file.
    MemoryDevice dev2(std::move(dev.image));
    FatLogger next(dev2.device());
    EXPECT_EQ(next.mount(), FatStatus::kOk) << what;
    EXPECT_EQ(next.open_next_log(), FatStatus::kOk) << what;
    EXPECT_EQ(next.log_number(), exists ? number + 1 : number) << what;
    const std::vector<std::string> more = same_size_rows(3, 40);
    EXPECT_EQ(queue_rows(next, more, 2).status, FatStatus::kOk) << what;
    expect_clean(dir, dev2.image, what + ", after the next boot");
    if (exists) {
      EXPECT_TRUE(content_of(dir, dev2.image, name) == concat(run.kept, committed)) << what << " (rebooted)";
    }
    if (::testing::Test::HasFailure()) break;
  }
  std::printf("[  sweep   ] %zu cut points, %zu inside an allocation window\n", (reference.writes + step - 1) / step,
              dirty);
  return dirty;
}

}  // namespace

TEST(FatQueue, PowerCutAtEveryWriteFat16) {
  REQUIRE_TOOLS();
  TempDir dir;
  // 512-byte clusters (an allocation every few rows); 3 polls per row, so rows share commits and
  // some are dropped: every kind of state gets cut.
  const std::vector<uint8_t> base = sdtest::make_fat(dir, "-F 16 -s 1", 4096);
  EXPECT_GT(queued_cut_sweep(dir, base, csv_rows(30), 1, 3, 1), 0u);
}

TEST(FatQueue, PowerCutFat32WithEarlierLogs) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice prep(sdtest::make_fat(dir, "-F 32 -s 1", 34000));
  for (int boot = 0; boot < 2; ++boot) {
    FatLogger fat(prep.device());
    ASSERT_EQ(fat.mount(), FatStatus::kOk);
    ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
    ASSERT_EQ(queue_rows(fat, csv_rows(6), 100).status, FatStatus::kOk);
  }
  queued_cut_sweep(dir, prep.image, same_size_rows(20, 230), 3, 6, 2);
  EXPECT_TRUE(content_of(dir, prep.image, "LOG00002.CSV") == concat(csv_rows(6), 7));
}

// --- the SD card driver underneath --------------------------------------------------------------

TEST(FatQueue, OnAnEmulatedSdCardNoPollWaitsForTheCard) {
  REQUIRE_TOOLS();
  TempDir dir;
  std::vector<uint8_t> img = sdtest::make_fat(dir, "-F 16 -s 2", 8192);
  sdtest::FakeSdCard::Options o;
  o.write_busy = 400;  // bytes of busy after each write (a blocking write would clock them all)
  sdtest::FakeSdCard fake(&img, o);
  rover::sd::SdCard<sdtest::FakeSdCard>::Params p;
  p.defer_write_busy = true;
  rover::sd::SdCard<sdtest::FakeSdCard> card(fake, p);
  ASSERT_TRUE(card.begin());
  FatLogger fat(card.block_device());
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  uint64_t most = 0;
  size_t busy_polls = 0;
  const std::vector<std::string> rows = csv_rows(60);
  const QueueRun run = queue_rows(fat, rows, 4000, [&] {
    const uint64_t before = fake.bytes();
    const FatStatus s = fat.poll();
    const uint64_t n = fake.bytes() - before;
    most = std::max(most, n);
    if (n > 0 && n <= 4) ++busy_polls;
    return s;
  });
  EXPECT_EQ(run.status, FatStatus::kOk);
  EXPECT_EQ(fat.records_dropped(), 0u);
  EXPECT_EQ(fat.records_written(), rows.size());
  // One block and its command, token and CRC: never the card's 400 busy bytes on top.
  EXPECT_LE(most, 560u);
  EXPECT_GT(busy_polls, 100u);
  EXPECT_EQ(fake.crc_errors, 0);
  expect_clean(dir, img);
  EXPECT_TRUE(content_of(dir, img, "LOG00001.CSV") == concat(rows, rows.size()));
}
