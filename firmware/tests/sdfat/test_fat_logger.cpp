// SPDX-License-Identifier: MIT
// FatLogger against real FAT16/FAT32 images made by mkfs.vfat, read back by mtools (mdir, mtype)
// and checked by fsck.vfat -n, including power cuts after every possible number of block writes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fat_image.h"
#include "fat_logger.h"
#include "rover/log/log_record.h"

using rover::sd::FatLogger;
using rover::sd::FatStatus;
using rover::sd::FatTimestamp;
using rover::sd::FatType;
using sdtest::MemoryDevice;
using sdtest::TempDir;
namespace fs = std::filesystem;

namespace {

#define REQUIRE_TOOLS()                                                        \
  do {                                                                         \
    if (!sdtest::Tools::get().ok()) GTEST_SKIP() << "dosfstools/mtools missing"; \
  } while (0)

// Header plus n rows of the core's log format, with changing values (rows of varying length).
std::vector<std::string> log_rows(size_t n) {
  std::vector<std::string> rows;
  char buf[rover::log::kHeaderChars + 1];
  rows.emplace_back(buf, rover::log::format_header(buf, sizeof buf));
  for (size_t i = 0; i < n; ++i) {
    rover::log::LogRecord r;
    const float t = static_cast<float>(i);
    r.t_ms = static_cast<uint32_t>(i * 50u);
    r.v_left_m_s = 0.3f * std::sin(t * 0.1f);
    r.v_right_m_s = -0.25f * std::cos(t * 0.07f);
    r.ticks_left = static_cast<int32_t>(i * 7u);
    r.ticks_right = -static_cast<int32_t>(i * 5u);
    r.yaw_rad = std::remainder(t * 0.05f, 6.2831853f);
    r.gps_lat_e7 = 483000000 + static_cast<int32_t>(i * 13u);
    r.gps_lon_e7 = -12000000 - static_cast<int32_t>(i * 17u);
    r.gps_hdop = (i % 4 == 0) ? NAN : 1.25f;
    r.gps_age_ms = (i < 10) ? 4294967295u : static_cast<uint32_t>(i * 3u);
    r.est_x_m = t * 0.01f;
    r.link_lost = static_cast<uint32_t>(i * i);
    const size_t len = rover::log::format_row(r, buf, sizeof buf);
    rows.emplace_back(buf, len);
  }
  return rows;
}

// n records of exactly len bytes each ("000123,xxxx...\n").
std::vector<std::string> fixed_rows(size_t n, size_t len) {
  std::vector<std::string> rows;
  for (size_t i = 0; i < n; ++i) {
    std::string s = std::to_string(1000000 + i).substr(1) + ",";
    s.append(len - s.size() - 1, static_cast<char>('a' + i % 26));
    s += '\n';
    rows.push_back(s);
  }
  return rows;
}

std::string joined(const std::vector<std::string>& rows, size_t count) {
  std::string s;
  for (size_t i = 0; i < count && i < rows.size(); ++i) s += rows[i];
  return s;
}

struct Session {
  FatStatus status{FatStatus::kOk};
  size_t accepted{0};
  uint32_t number{0};
};

// One "boot": mount, open the next log, append the rows until one fails.
Session log_session(MemoryDevice& dev, const std::vector<std::string>& rows,
                    const FatLogger::Params& params = FatLogger::Params()) {
  Session s;
  FatLogger fat(dev.device(), params);
  s.status = fat.mount();
  if (s.status != FatStatus::kOk) return s;
  s.status = fat.open_next_log();
  if (s.status != FatStatus::kOk) return s;
  s.number = fat.log_number();
  for (const std::string& r : rows) {
    s.status = fat.append(r.data(), static_cast<uint16_t>(r.size()));
    if (s.status != FatStatus::kOk) return s;
    ++s.accepted;
  }
  return s;
}

std::string log_file(uint32_t n) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "LOG%05u.CSV", n);
  return buf;
}

void expect_fsck_clean(const TempDir& dir, const std::vector<uint8_t>& img, uint64_t offset = 0,
                       const std::string& what = "") {
  const sdtest::RunResult r = sdtest::fsck(dir, img, offset);
  EXPECT_EQ(r.code, 0) << what << "\n" << r.output;
}

void expect_content(const sdtest::ImageFile& f, const std::string& name, const std::string& content,
                    const std::string& what = "") {
  const sdtest::RunResult r = sdtest::mtype(f, name);
  EXPECT_EQ(r.code, 0) << what << " mtype " << name;
  EXPECT_EQ(r.output.size(), content.size()) << what;
  EXPECT_TRUE(r.output == content) << what << " content of " << name << " differs";
}

void expect_content(const TempDir& dir, const std::vector<uint8_t>& img, const std::string& name,
                    const std::string& content, uint64_t offset = 0, const std::string& what = "") {
  expect_content(sdtest::export_image(dir, img, offset), name, content, what);
}

uint32_t get32(const std::vector<uint8_t>& img, size_t off) {
  return static_cast<uint32_t>(img[off]) | (static_cast<uint32_t>(img[off + 1]) << 8) |
         (static_cast<uint32_t>(img[off + 2]) << 16) | (static_cast<uint32_t>(img[off + 3]) << 24);
}

// --- power cuts --------------------------------------------------------------------------------

struct CutReport {
  size_t cut_points{0};
  size_t dirty_points{0};       // fsck -n found something to repair (allocation windows)
  size_t dirty_unflagged{0};    // ... while the logger said the card was consistent (must be 0)
};

// Replays one boot (mount, open, rows) with the card losing power after k writes, for every k up
// to the number of writes of the uncut boot (step > 1 thins the sweep). After each cut: the log
// holds exactly the accepted rows, fsck is clean unless the logger was inside a cluster
// allocation, and the next boot repairs the card (fsck clean) and logs into a new file.
CutReport power_cut_sweep(const TempDir& dir, const std::vector<uint8_t>& base, const std::vector<std::string>& rows,
                          uint32_t number, uint64_t offset = 0, size_t step = 1) {
  CutReport report;
  MemoryDevice reference(base);
  const Session full = log_session(reference, rows);
  EXPECT_EQ(full.status, FatStatus::kOk);
  EXPECT_EQ(full.number, number);
  const std::vector<std::string> next_rows = fixed_rows(3, 40);
  for (size_t k = 0; k < reference.writes; k += step) {
    const std::string what = "cut after " + std::to_string(k) + " writes";
    MemoryDevice dev(base);
    dev.writes_left = static_cast<long>(k);
    FatLogger fat(dev.device());
    std::vector<bool> consistent;
    dev.on_write = [&](uint32_t) { consistent.push_back(fat.card_consistent()); };
    size_t accepted = 0;
    bool opened = false;
    FatStatus s = fat.mount();
    if (s == FatStatus::kOk) s = fat.open_next_log();
    if (s == FatStatus::kOk) {
      opened = true;
      for (const std::string& r : rows) {
        s = fat.append(r.data(), static_cast<uint16_t>(r.size()));
        if (s != FatStatus::kOk) break;
        ++accepted;
      }
    }
    EXPECT_EQ(s, FatStatus::kIoError) << what;
    ++report.cut_points;

    const bool flagged_consistent = consistent.empty() || consistent.back();
    const sdtest::Exported cut = sdtest::export_for_checks(dir, dev.image, offset);
    const sdtest::RunResult check = sdtest::fsck_file(cut.fsck_path);
    if (check.code != 0) {
      ++report.dirty_points;
      if (std::getenv("SDFAT_VERBOSE") != nullptr) std::printf("%s:\n%s\n", what.c_str(), check.output.c_str());
      if (flagged_consistent) {
        ++report.dirty_unflagged;
        ADD_FAILURE() << what << ": fsck not clean outside an allocation window\n" << check.output;
      }
    }
    const sdtest::RunResult listing = sdtest::mdir(cut.file);
    const bool exists = listing.output.find("LOG" + std::to_string(100000 + number).substr(1)) != std::string::npos;
    if (opened) {
      EXPECT_TRUE(exists) << what << "\n" << listing.output;
      expect_content(cut.file, log_file(number), joined(rows, accepted), what);
    }

    // Next boot: repair, then a new file.
    MemoryDevice dev2(std::move(dev.image));
    const Session next = log_session(dev2, next_rows);
    EXPECT_EQ(next.status, FatStatus::kOk) << what;
    EXPECT_EQ(next.number, exists ? number + 1 : number) << what;
    const sdtest::Exported rebooted = sdtest::export_for_checks(dir, dev2.image, offset);
    const sdtest::RunResult recheck = sdtest::fsck_file(rebooted.fsck_path);
    EXPECT_EQ(recheck.code, 0) << what << ", after the next boot\n" << recheck.output;
    if (exists) expect_content(rebooted.file, log_file(number), joined(rows, accepted), what + " (rebooted)");
    expect_content(rebooted.file, log_file(next.number), joined(next_rows, 3), what + " (next log)");
    if (::testing::Test::HasFailure()) break;  // one failing cut is enough output
  }
  std::printf("[  sweep   ] %zu cut points, %zu inside an allocation window (fsck -n not clean, repaired "
              "by the next mount)\n", report.cut_points, report.dirty_points);
  return report;
}

}  // namespace

// --- basic logging ---------------------------------------------------------------------------

TEST(FatLogger, Fat16LogReadsBackWithMtools) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice dev(sdtest::make_fat(dir, "-F 16 -s 2", 8192));
  ASSERT_FALSE(dev.image.empty());
  const std::vector<std::string> rows = log_rows(300);
  FatLogger fat(dev.device());
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  EXPECT_EQ(fat.fat_type(), FatType::kFat16);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  EXPECT_EQ(fat.log_number(), 1u);
  for (const std::string& r : rows) ASSERT_EQ(fat.append(r.data(), static_cast<uint16_t>(r.size())), FatStatus::kOk);
  EXPECT_EQ(fat.file_size(), joined(rows, rows.size()).size());
  const sdtest::ImageFile f = sdtest::export_image(dir, dev.image);
  const sdtest::RunResult listing = sdtest::mdir(f);
  EXPECT_NE(listing.output.find("LOG00001 CSV"), std::string::npos) << listing.output;
  EXPECT_NE(listing.output.find(std::to_string(fat.file_size())), std::string::npos) << listing.output;
  expect_content(dir, dev.image, "LOG00001.CSV", joined(rows, rows.size()));
  expect_fsck_clean(dir, dev.image);
}

TEST(FatLogger, Fat32LogReadsBackWithMtools) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice dev(sdtest::make_fat(dir, "-F 32 -s 1", 34000));
  ASSERT_FALSE(dev.image.empty());
  const std::vector<std::string> rows = log_rows(400);
  const Session s = log_session(dev, rows);
  ASSERT_EQ(s.status, FatStatus::kOk);
  expect_content(dir, dev.image, "LOG00001.CSV", joined(rows, rows.size()));
  expect_fsck_clean(dir, dev.image);
  FatLogger probe(dev.device());
  ASSERT_EQ(probe.mount(), FatStatus::kOk);
  EXPECT_EQ(probe.fat_type(), FatType::kFat32);
}

// (FAT32 with 32 KiB clusters needs a >= 2 GiB image to be standard; FAT16 covers that size.)
TEST(FatLogger, ClusterSizesFromOneSectorTo32KiB) {
  REQUIRE_TOOLS();
  TempDir dir;
  const std::vector<std::string> rows = log_rows(250);
  struct Case {
    const char* options;
    unsigned kib;
  };
  for (const Case c : {Case{"-F 16 -s 1", 4096}, Case{"-F 16 -s 2", 8192}, Case{"-F 16 -s 16", 40000},
                       Case{"-F 16 -s 64", 140000}, Case{"-F 32 -s 8", 270000}}) {
    MemoryDevice dev(sdtest::make_fat(dir, c.options, c.kib));
    ASSERT_FALSE(dev.image.empty()) << c.options;
    const Session s = log_session(dev, rows);
    ASSERT_EQ(s.status, FatStatus::kOk) << c.options;
    expect_content(dir, dev.image, "LOG00001.CSV", joined(rows, rows.size()), 0, c.options);
    expect_fsck_clean(dir, dev.image, 0, c.options);
  }
}

TEST(FatLogger, MbrPartitionedCards) {
  REQUIRE_TOOLS();
  TempDir dir;
  const std::vector<std::string> rows = log_rows(120);
  struct Case {
    const char* options;
    uint8_t type;
    unsigned kib;
  };
  for (const Case c : {Case{"-F 16", 0x06, 30000}, Case{"-F 32 -s 1", 0x0C, 36000}}) {
    constexpr uint32_t kStart = 2048;
    const uint32_t sectors = c.kib * 2u;
    std::vector<uint8_t> img((kStart + sectors) * 512ull, 0);
    const fs::path p = dir.file("part.img");
    sdtest::save_image(img, p);
    const sdtest::RunResult r = sdtest::run(sdtest::Tools::get().mkfs + " " + c.options + " --invariant -h 2048 --offset=2048 " +
                                            sdtest::quote(p.string()) + " " + std::to_string(c.kib));
    ASSERT_EQ(r.code, 0) << r.output;
    img = sdtest::load_image(p);
    sdtest::write_mbr(img, c.type, kStart, sectors);
    MemoryDevice dev(img);
    const Session s = log_session(dev, rows);
    ASSERT_EQ(s.status, FatStatus::kOk) << c.options;
    expect_content(dir, dev.image, "LOG00001.CSV", joined(rows, rows.size()), kStart * 512ull, c.options);
    expect_fsck_clean(dir, dev.image, kStart * 512ull, c.options);
    // The partition table itself is untouched.
    for (size_t i = 0; i < 512; ++i) ASSERT_EQ(dev.image[i], img[i]) << c.options;
  }
}

TEST(FatLogger, NewFileEveryBoot) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice dev(sdtest::make_fat(dir, "-F 16 -s 1", 4096));
  std::vector<std::vector<std::string>> boots;
  for (uint32_t boot = 1; boot <= 5; ++boot) {
    boots.push_back(fixed_rows(10 + boot * 7, 33 + boot));
    const Session s = log_session(dev, boots.back());
    ASSERT_EQ(s.status, FatStatus::kOk);
    EXPECT_EQ(s.number, boot);
  }
  const sdtest::RunResult listing = sdtest::mdir(sdtest::export_image(dir, dev.image));
  for (uint32_t boot = 1; boot <= 5; ++boot) {
    EXPECT_NE(listing.output.find("LOG0000" + std::to_string(boot) + " CSV"), std::string::npos) << listing.output;
    expect_content(dir, dev.image, log_file(boot), joined(boots[boot - 1], boots[boot - 1].size()));
  }
  expect_fsck_clean(dir, dev.image);
}

TEST(FatLogger, NumbersAfterExistingLogsAndKeepsOtherFiles) {
  REQUIRE_TOOLS();
  TempDir dir;
  std::vector<uint8_t> img = sdtest::make_fat(dir, "-F 16 -s 2", 8192);
  sdtest::ImageFile f = sdtest::export_image(dir, img);
  ASSERT_TRUE(sdtest::mcopy_in(dir, f, "README.TXT", "read me\n"));
  ASSERT_TRUE(sdtest::mcopy_in(dir, f, "log00041.csv", "old log\n"));  // lower case: vfat shows it so
  ASSERT_TRUE(sdtest::mcopy_in(dir, f, "A long file name.txt", std::string(3000, 'x')));
  ASSERT_TRUE(sdtest::mcopy_in(dir, f, "LOG00007.CSV", "older\n"));
  MemoryDevice dev(sdtest::load_image(f.path));
  const std::vector<std::string> rows = log_rows(20);
  const Session s = log_session(dev, rows);
  ASSERT_EQ(s.status, FatStatus::kOk);
  EXPECT_EQ(s.number, 42u);
  expect_content(dir, dev.image, "LOG00042.CSV", joined(rows, rows.size()));
  expect_content(dir, dev.image, "README.TXT", "read me\n");
  expect_content(dir, dev.image, "LOG00041.CSV", "old log\n");
  expect_content(dir, dev.image, "A long file name.txt", std::string(3000, 'x'));
  expect_fsck_clean(dir, dev.image);
}

TEST(FatLogger, ReusesDeletedDirectoryEntry) {
  REQUIRE_TOOLS();
  TempDir dir;
  std::vector<uint8_t> img = sdtest::make_fat(dir, "-F 16 -s 1 -r 16", 4096);
  sdtest::ImageFile f = sdtest::export_image(dir, img);
  for (int i = 0; i < 16; ++i) ASSERT_TRUE(sdtest::mcopy_in(dir, f, "F" + std::to_string(i) + ".TXT", "x"));
  ASSERT_TRUE(sdtest::mdel(f, "F3.TXT"));
  MemoryDevice dev(sdtest::load_image(f.path));
  const Session s = log_session(dev, fixed_rows(5, 50));
  ASSERT_EQ(s.status, FatStatus::kOk);
  expect_content(dir, dev.image, "LOG00001.CSV", joined(fixed_rows(5, 50), 5));
  expect_content(dir, dev.image, "F4.TXT", "x");
  expect_fsck_clean(dir, dev.image);
}

TEST(FatLogger, RecordsOnClusterBoundaries) {
  REQUIRE_TOOLS();
  TempDir dir;
  // 2 KiB clusters: 256-byte records end exactly on sector and cluster ends; 300-byte and
  // 511/512-byte records straddle them at every possible offset.
  for (const size_t len : {size_t{256}, size_t{300}, size_t{511}, size_t{512}, size_t{1}, size_t{37}}) {
    MemoryDevice dev(sdtest::make_fat(dir, "-F 16 -s 4", 12000));
    const size_t n = len == 1 ? 5000 : (len < 100 ? 400 : 40);
    const std::vector<std::string> rows = fixed_rows(n, len < 8 ? 8 : len);
    const Session s = log_session(dev, rows);
    ASSERT_EQ(s.status, FatStatus::kOk) << len;
    expect_content(dir, dev.image, "LOG00001.CSV", joined(rows, rows.size()), 0, std::to_string(len));
    expect_fsck_clean(dir, dev.image, 0, std::to_string(len));
  }
}

TEST(FatLogger, BlockOperationsPerRecord) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice dev(sdtest::make_fat(dir, "-F 16 -s 16", 40000));  // 8 KiB clusters
  FatLogger fat(dev.device());
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  const std::string row(200, 'r');
  ASSERT_EQ(fat.append(row.data(), 200), FatStatus::kOk);  // first cluster
  const size_t r0 = dev.reads;
  const size_t w0 = dev.writes;
  // Within a cluster: data sector (read + write, or write alone when a sector starts) + entry.
  for (int i = 0; i < 100; ++i) ASSERT_EQ(fat.append(row.data(), 200), FatStatus::kOk);
  // 100 x 200 bytes: 40 records straddle a sector end (one more write), 3 cluster allocations
  // (FAT read, two FAT copies, free-cluster search).
  EXPECT_LE(dev.writes - w0, 100u * 2u + 40u + 3u * 2u);
  EXPECT_LE(dev.reads - r0, 100u * 2u + 3u * 3u);
  // With sync_every = 10 the data sector stays in the buffer: ~1 write per record.
  FatLogger::Params p;
  p.sync_every = 10;
  FatLogger fast(dev.device(), p);
  ASSERT_EQ(fast.mount(), FatStatus::kOk);
  ASSERT_EQ(fast.open_next_log(), FatStatus::kOk);
  ASSERT_EQ(fast.append(row.data(), 200), FatStatus::kOk);
  const size_t r1 = dev.reads;
  const size_t w1 = dev.writes;
  for (int i = 0; i < 100; ++i) ASSERT_EQ(fast.append(row.data(), 200), FatStatus::kOk);
  EXPECT_LE(dev.writes - w1, 100u + 40u + 10u + 3u * 3u);
  EXPECT_LE(dev.reads - r1, 10u * 2u + 3u * 3u);
}

// --- limits and errors -------------------------------------------------------------------------

TEST(FatLogger, NearlyFullDiskFailsCleanly) {
  REQUIRE_TOOLS();
  TempDir dir;
  std::vector<uint8_t> img = sdtest::make_fat(dir, "-F 16 -s 1", 4096);
  sdtest::ImageFile f = sdtest::export_image(dir, img);
  // Leave 6 free clusters of 512 bytes for the log.
  MemoryDevice measure(img);
  FatLogger m(measure.device());
  ASSERT_EQ(m.mount(), FatStatus::kOk);
  const size_t filler = static_cast<size_t>(m.cluster_count() - 6u) * 512u;
  ASSERT_TRUE(sdtest::mcopy_in(dir, f, "FILLER.BIN", std::string(filler, 'F')));
  MemoryDevice dev(sdtest::load_image(f.path));
  const std::vector<std::string> rows = fixed_rows(100, 100);
  const Session s = log_session(dev, rows);
  EXPECT_EQ(s.status, FatStatus::kDiskFull);
  EXPECT_EQ(s.accepted, 30u);  // 6 clusters x 512 bytes / 100-byte rows
  expect_content(dir, dev.image, "LOG00001.CSV", joined(rows, s.accepted));
  expect_fsck_clean(dir, dev.image);
  // Further appends keep failing the same way without touching the card.
  {
    FatLogger fat(dev.device());
    ASSERT_EQ(fat.mount(), FatStatus::kOk);
    // The disk is full now: no new (empty) log is created.
    EXPECT_EQ(fat.open_next_log(), FatStatus::kDiskFull);
    const size_t w = dev.writes;
    EXPECT_EQ(fat.append("x\n", 2), FatStatus::kNoFile);
    EXPECT_EQ(dev.writes, w);
  }
  const sdtest::RunResult listing = sdtest::mdir(sdtest::export_image(dir, dev.image));
  EXPECT_EQ(listing.output.find("LOG00002"), std::string::npos) << listing.output;
  expect_content(dir, dev.image, "FILLER.BIN", std::string(filler, 'F'));
  expect_fsck_clean(dir, dev.image);
}

TEST(FatLogger, DiskFullMidRecordWritesNothing) {
  REQUIRE_TOOLS();
  TempDir dir;
  std::vector<uint8_t> img = sdtest::make_fat(dir, "-F 16 -s 1", 4096);
  MemoryDevice measure(img);
  FatLogger m(measure.device());
  ASSERT_EQ(m.mount(), FatStatus::kOk);
  sdtest::ImageFile f = sdtest::export_image(dir, img);
  ASSERT_TRUE(sdtest::mcopy_in(dir, f, "FILLER.BIN", std::string((m.cluster_count() - 1u) * 512u, 'F')));
  MemoryDevice dev(sdtest::load_image(f.path));
  FatLogger fat(dev.device());
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  const std::string a(400, 'a');
  ASSERT_EQ(fat.append(a.data(), 400), FatStatus::kOk);
  const std::vector<uint8_t> snapshot = dev.image;
  EXPECT_EQ(fat.append(a.data(), 200), FatStatus::kDiskFull);  // would need a second cluster
  EXPECT_TRUE(dev.image == snapshot);
  EXPECT_EQ(fat.append(a.data(), 112), FatStatus::kOk);  // still fits the first cluster
  EXPECT_EQ(fat.append("b", 1), FatStatus::kDiskFull);
  expect_content(dir, dev.image, "LOG00001.CSV", std::string(512, 'a'));
  expect_fsck_clean(dir, dev.image);
}

TEST(FatLogger, Fat16RootDirectoryFull) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice dev(sdtest::make_fat(dir, "-F 16 -s 1 -r 16", 4096));
  for (uint32_t i = 1; i <= 16; ++i) ASSERT_EQ(log_session(dev, fixed_rows(2, 20)).status, FatStatus::kOk) << i;
  EXPECT_EQ(log_session(dev, fixed_rows(2, 20)).status, FatStatus::kDirectoryFull);
  expect_fsck_clean(dir, dev.image);
}

TEST(FatLogger, Fat32RootDirectoryGrows) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice dev(sdtest::make_fat(dir, "-F 32 -s 1", 34000));  // 16 entries per root cluster
  for (uint32_t i = 1; i <= 40; ++i) {
    const Session s = log_session(dev, fixed_rows(3, 30 + i));
    ASSERT_EQ(s.status, FatStatus::kOk) << i;
    ASSERT_EQ(s.number, i);
  }
  for (uint32_t i = 1; i <= 40; i += 13) expect_content(dir, dev.image, log_file(i), joined(fixed_rows(3, 30 + i), 3));
  expect_content(dir, dev.image, log_file(40), joined(fixed_rows(3, 70), 3));
  expect_fsck_clean(dir, dev.image);
}

TEST(FatLogger, NoNameLeftAfterLog99999) {
  REQUIRE_TOOLS();
  TempDir dir;
  std::vector<uint8_t> img = sdtest::make_fat(dir, "-F 16 -s 2", 8192);
  sdtest::ImageFile f = sdtest::export_image(dir, img);
  ASSERT_TRUE(sdtest::mcopy_in(dir, f, "LOG99999.CSV", "last\n"));
  MemoryDevice dev(sdtest::load_image(f.path));
  EXPECT_EQ(log_session(dev, {}).status, FatStatus::kNoLogName);
}

TEST(FatLogger, Fat32FreeCountMarkedUnknown) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice dev(sdtest::make_fat(dir, "-F 32 -s 1", 34000));
  EXPECT_NE(get32(dev.image, 512 + 488), 0xFFFFFFFFu);
  ASSERT_EQ(log_session(dev, log_rows(50)).status, FatStatus::kOk);
  EXPECT_EQ(get32(dev.image, 512 + 488), 0xFFFFFFFFu);
  const sdtest::RunResult r = sdtest::fsck(dir, dev.image);
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST(FatLogger, SingleFatCopy) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice dev(sdtest::make_fat(dir, "-F 16 -f 1 -s 1", 4096));
  const std::vector<std::string> rows = log_rows(60);
  ASSERT_EQ(log_session(dev, rows).status, FatStatus::kOk);
  expect_content(dir, dev.image, "LOG00001.CSV", joined(rows, rows.size()));
  expect_fsck_clean(dir, dev.image);
}

TEST(FatLogger, TimestampInDirectoryEntry) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice dev(sdtest::make_fat(dir, "-F 16 -s 2", 8192));
  FatLogger::Params p;
  p.timestamp = FatTimestamp{2025, 6, 30, 12, 34, 56};
  FatLogger fat(dev.device(), p);
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  ASSERT_EQ(fat.append("a\n", 2), FatStatus::kOk);
  std::string listing = sdtest::mdir(sdtest::export_image(dir, dev.image)).output;
  EXPECT_NE(listing.find("2025-06-30  12:34"), std::string::npos) << listing;
  fat.set_timestamp(FatTimestamp{2026, 1, 2, 3, 4, 0});
  ASSERT_EQ(fat.append("b\n", 2), FatStatus::kOk);
  listing = sdtest::mdir(sdtest::export_image(dir, dev.image)).output;
  EXPECT_NE(listing.find("2026-01-02   3:04"), std::string::npos) << listing;
  EXPECT_EQ(rover::sd::fat_date(FatTimestamp{1970, 0, 40, 0, 0, 0}), (0u << 9) | (1u << 5) | 31u);
  EXPECT_EQ(rover::sd::fat_time(FatTimestamp{2024, 1, 1, 25, 61, 59}), (23u << 11) | (59u << 5) | 29u);
}

TEST(FatLogger, SyncEveryNRecords) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice dev(sdtest::make_fat(dir, "-F 16 -s 4", 16000));
  FatLogger::Params p;
  p.sync_every = 4;
  FatLogger fat(dev.device(), p);
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  const std::vector<std::string> rows = fixed_rows(10, 50);
  for (size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(fat.append(rows[i].data(), 50), FatStatus::kOk);
    // On the card: the first record (it allocated the first cluster), then 4 more at a time.
    const size_t on_card = 1 + (i / 4) * 4;
    expect_content(dir, dev.image, "LOG00001.CSV", joined(rows, on_card), 0, std::to_string(i));
  }
  ASSERT_EQ(fat.sync(), FatStatus::kOk);
  expect_content(dir, dev.image, "LOG00001.CSV", joined(rows, rows.size()));
  // Opening the next log commits what is pending in the current one.
  ASSERT_EQ(fat.append("tail\n", 5), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  EXPECT_EQ(fat.log_number(), 2u);
  expect_content(dir, dev.image, "LOG00001.CSV", joined(rows, rows.size()) + "tail\n");
  expect_fsck_clean(dir, dev.image);
}

TEST(FatLogger, RejectsWhatItCannotUse) {
  REQUIRE_TOOLS();
  TempDir dir;
  auto mount_status = [](std::vector<uint8_t> img) {
    MemoryDevice dev(std::move(img));
    FatLogger fat(dev.device());
    return fat.mount();
  };
  EXPECT_EQ(mount_status(std::vector<uint8_t>(1 << 20, 0)), FatStatus::kNoFileSystem);
  EXPECT_EQ(mount_status(std::vector<uint8_t>()), FatStatus::kIoError);
  EXPECT_EQ(mount_status(sdtest::make_fat(dir, "-F 12", 2048)), FatStatus::kUnsupported);
  EXPECT_EQ(mount_status(sdtest::make_fat(dir, "-F 16 -S 4096", 65536)), FatStatus::kUnsupported);

  const std::vector<uint8_t> good = sdtest::make_fat(dir, "-F 16 -s 2", 8192);
  ASSERT_EQ(mount_status(good), FatStatus::kOk);
  auto patched = [&](size_t off, uint8_t v) {
    std::vector<uint8_t> img = good;
    img[off] = v;
    return img;
  };
  EXPECT_EQ(mount_status(patched(13, 3)), FatStatus::kBadBootSector);   // sectors per cluster
  EXPECT_EQ(mount_status(patched(16, 0)), FatStatus::kBadBootSector);   // no FAT
  EXPECT_EQ(mount_status(patched(22, 2)), FatStatus::kBadBootSector);   // FAT too small for the clusters
  EXPECT_EQ(mount_status(patched(510, 0)), FatStatus::kNoFileSystem);   // signature
  {
    std::vector<uint8_t> img = good;
    img[19] = 0xFF;  // total sectors beyond ... fine for the BPB, but
    img[20] = 0xFF;  // makes a FAT16 with more clusters than its FAT holds
    EXPECT_EQ(mount_status(img), FatStatus::kBadBootSector);
  }
  {
    std::vector<uint8_t> img = good;
    std::memcpy(img.data() + 3, "EXFAT   ", 8);
    EXPECT_EQ(mount_status(img), FatStatus::kUnsupported);
  }
  {
    std::vector<uint8_t> img(1 << 20, 0);
    sdtest::write_mbr(img, 0x83, 2048, 4096);  // a Linux partition only
    EXPECT_EQ(mount_status(img), FatStatus::kNoFileSystem);
    sdtest::write_mbr(img, 0xEE, 1, 4096);  // GPT
    EXPECT_EQ(mount_status(img), FatStatus::kUnsupported);
  }
  // FAT32 with a root cluster outside the volume.
  std::vector<uint8_t> f32 = sdtest::make_fat(dir, "-F 32 -s 1", 34000);
  ASSERT_EQ(mount_status(f32), FatStatus::kOk);
  f32[44 + 3] = 0x7F;
  EXPECT_EQ(mount_status(f32), FatStatus::kBadBootSector);
}

TEST(FatLogger, ApiMisuseAndIoErrors) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice dev(sdtest::make_fat(dir, "-F 16 -s 2", 8192));
  FatLogger fat(dev.device());
  EXPECT_EQ(fat.append("x", 1), FatStatus::kNotMounted);
  EXPECT_EQ(fat.open_next_log(), FatStatus::kNotMounted);
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  EXPECT_EQ(fat.append("x", 1), FatStatus::kNoFile);
  EXPECT_EQ(fat.sync(), FatStatus::kNoFile);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  EXPECT_EQ(fat.append("", 0), FatStatus::kOk);
  const std::string big(rover::sd::kMaxAppendBytes + 1, 'x');
  EXPECT_EQ(fat.append(big.data(), static_cast<uint16_t>(big.size())), FatStatus::kTooLong);
  EXPECT_EQ(fat.append(big.data(), rover::sd::kMaxAppendBytes), FatStatus::kOk);
  dev.writes_left = 0;
  EXPECT_EQ(fat.append("y\n", 2), FatStatus::kIoError);
  EXPECT_FALSE(fat.mounted());
  EXPECT_EQ(fat.append("y\n", 2), FatStatus::kNotMounted);
  dev.writes_left = -1;
  dev.fail_reads = true;
  EXPECT_EQ(fat.mount(), FatStatus::kIoError);
  dev.fail_reads = false;
  ASSERT_EQ(fat.mount(), FatStatus::kOk);
  ASSERT_EQ(fat.open_next_log(), FatStatus::kOk);
  EXPECT_EQ(fat.log_number(), 2u);
  expect_content(dir, dev.image, "LOG00001.CSV", std::string(rover::sd::kMaxAppendBytes, 'x'));
  expect_fsck_clean(dir, dev.image);
}

// --- power cuts --------------------------------------------------------------------------------

TEST(FatLogger, PowerCutAtEveryWriteFat16) {
  REQUIRE_TOOLS();
  TempDir dir;
  // 512-byte clusters: a cluster allocation every second record or so.
  const std::vector<uint8_t> base = sdtest::make_fat(dir, "-F 16 -s 1", 4096);
  const CutReport r = power_cut_sweep(dir, base, log_rows(30), 1);
  EXPECT_GT(r.cut_points, 60u);
  EXPECT_GT(r.dirty_points, 0u);  // the allocation windows exist, and are repaired
  EXPECT_EQ(r.dirty_unflagged, 0u);
}

TEST(FatLogger, PowerCutAtEveryWriteFat32WithEarlierLogs) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice prep(sdtest::make_fat(dir, "-F 32 -s 1", 34000));
  ASSERT_EQ(log_session(prep, log_rows(5)).status, FatStatus::kOk);
  ASSERT_EQ(log_session(prep, log_rows(9)).status, FatStatus::kOk);
  const CutReport r = power_cut_sweep(dir, prep.image, log_rows(30), 3, 0, 2);
  EXPECT_GT(r.cut_points, 40u);
  EXPECT_EQ(r.dirty_unflagged, 0u);
  expect_content(dir, prep.image, "LOG00002.CSV", joined(log_rows(9), 10));
}

TEST(FatLogger, PowerCutWhileFat32RootGrows) {
  REQUIRE_TOOLS();
  TempDir dir;
  MemoryDevice prep(sdtest::make_fat(dir, "-F 32 -s 1", 34000));
  for (int i = 0; i < 16; ++i) ASSERT_EQ(log_session(prep, fixed_rows(1, 20)).status, FatStatus::kOk);
  const CutReport r = power_cut_sweep(dir, prep.image, fixed_rows(6, 200), 17);
  EXPECT_GT(r.cut_points, 15u);
  EXPECT_EQ(r.dirty_unflagged, 0u);
}

TEST(FatLogger, PowerCutOnMbrPartitionFat16) {
  REQUIRE_TOOLS();
  TempDir dir;
  constexpr uint32_t kStart = 63;  // old-style alignment
  const unsigned kib = 4096;
  std::vector<uint8_t> img((kStart + kib * 2u) * 512ull, 0);
  const fs::path p = dir.file("part.img");
  sdtest::save_image(img, p);
  ASSERT_EQ(sdtest::run(sdtest::Tools::get().mkfs + " -F 16 -s 1 --invariant --offset=63 " + sdtest::quote(p.string()) +
                        " " + std::to_string(kib)).code, 0);
  img = sdtest::load_image(p);
  sdtest::write_mbr(img, 0x0E, kStart, kib * 2u);
  const CutReport r = power_cut_sweep(dir, img, fixed_rows(12, 230), 1, kStart * 512ull, 2);
  EXPECT_GT(r.cut_points, 10u);
  EXPECT_EQ(r.dirty_unflagged, 0u);
}

TEST(FatLogger, PowerCutDuringRepair) {
  REQUIRE_TOOLS();
  TempDir dir;
  const std::vector<uint8_t> base = sdtest::make_fat(dir, "-F 16 -s 1", 4096);
  const std::vector<std::string> rows = fixed_rows(8, 300);
  MemoryDevice reference(base);
  ASSERT_EQ(log_session(reference, rows).status, FatStatus::kOk);
  size_t dirty_cases = 0;
  for (size_t k = 0; k < reference.writes; ++k) {
    MemoryDevice dev(base);
    dev.writes_left = static_cast<long>(k);
    const Session cut = log_session(dev, rows);
    if (sdtest::fsck(dir, dev.image).code == 0) continue;
    ++dirty_cases;
    // Repair with a second cut after j writes, for every j the repair needs; then boot fully.
    MemoryDevice count(dev.image);
    FatLogger counter(count.device());
    ASSERT_EQ(counter.mount(), FatStatus::kOk);
    for (size_t j = 0; j < count.writes; ++j) {
      MemoryDevice dev2(dev.image);
      dev2.writes_left = static_cast<long>(j);
      FatLogger fat(dev2.device());
      EXPECT_EQ(fat.mount(), FatStatus::kIoError);
      MemoryDevice dev3(dev2.image);
      FatLogger fat3(dev3.device());
      ASSERT_EQ(fat3.mount(), FatStatus::kOk);
      const std::string what = "cut " + std::to_string(k) + ", repair cut " + std::to_string(j);
      expect_fsck_clean(dir, dev3.image, 0, what);
      expect_content(dir, dev3.image, "LOG00001.CSV", joined(rows, cut.accepted), 0, what);
    }
  }
  EXPECT_GT(dirty_cases, 3u);
}

TEST(FatLogger, PowerCutWithSyncEveryFourLosesAtMostThreeAcceptedRecords) {
  REQUIRE_TOOLS();
  TempDir dir;
  const std::vector<uint8_t> base = sdtest::make_fat(dir, "-F 16 -s 2", 8192);
  const std::vector<std::string> rows = fixed_rows(24, 120);
  FatLogger::Params params;
  params.sync_every = 4;
  MemoryDevice reference(base);
  ASSERT_EQ(log_session(reference, rows, params).status, FatStatus::kOk);
  for (size_t k = 3; k < reference.writes; ++k) {  // from the first write after the file exists
    const std::string what = "cut after " + std::to_string(k) + " writes";
    MemoryDevice dev(base);
    dev.writes_left = static_cast<long>(k);
    const Session s = log_session(dev, rows, params);
    ASSERT_EQ(s.status, FatStatus::kIoError) << what;
    const sdtest::Exported cut = sdtest::export_for_checks(dir, dev.image);
    const std::string content = sdtest::mtype(cut.file, "LOG00001.CSV").output;
    ASSERT_EQ(content.size() % 120, 0u) << what;  // whole records only
    const size_t on_card = content.size() / 120;
    EXPECT_TRUE(content == joined(rows, on_card)) << what;
    EXPECT_LE(on_card, s.accepted) << what;
    EXPECT_GE(on_card + 3, s.accepted) << what;
    MemoryDevice dev2(dev.image);
    ASSERT_EQ(log_session(dev2, fixed_rows(2, 30)).status, FatStatus::kOk) << what;
    expect_fsck_clean(dir, dev2.image, 0, what + ", after the next boot");
  }
}
