// SPDX-License-Identifier: MIT
// SdCard (SPI-mode SD driver) against an emulated card: initialisation sequence and clock, SDHC
// block vs SDSC byte addressing, timeouts and error paths, CRC mode, and the FAT logger on top.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "fake_sd_card.h"
#include "fat_image.h"
#include "fat_logger.h"
#include "sd_card.h"

using rover::sd::SdCard;
using rover::sd::SdCardType;
using rover::sd::SdError;
using sdtest::FakeSdCard;

namespace {

using Card = SdCard<FakeSdCard>;

std::vector<uint8_t> pattern_image(size_t blocks) {
  std::vector<uint8_t> img(blocks * 512);
  for (size_t i = 0; i < img.size(); ++i) img[i] = static_cast<uint8_t>((i * 7u) ^ (i >> 9));
  return img;
}

bool has(const std::vector<uint8_t>& v, uint8_t x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace

TEST(SdCard, InitialisesSdhcAtSlowClockWithBlockAddressing) {
  std::vector<uint8_t> img = pattern_image(64);
  FakeSdCard fake(&img, {});
  Card card(fake);
  ASSERT_TRUE(card.begin());
  EXPECT_EQ(card.type(), SdCardType::kSdV2Hc);
  EXPECT_EQ(card.error(), SdError::kNone);
  EXPECT_GE(fake.clocks_before_cmd0 * 8, 74);  // power-up clocks with CS high
  EXPECT_EQ(fake.fast_init_commands, 0);       // everything up to ACMD41 done at <= 400 kHz
  EXPECT_EQ(fake.crc_errors, 0);                // CRC7 right on every command
  ASSERT_FALSE(fake.commands.empty());
  EXPECT_EQ(fake.commands.front(), 0);
  EXPECT_TRUE(has(fake.commands, 8));
  EXPECT_TRUE(has(fake.commands, 58));
  EXPECT_FALSE(has(fake.commands, 16));  // SDHC blocks are always 512 bytes
  EXPECT_NE(card.ocr() & rover::sd::kOcrCcs, 0u);

  uint8_t block[512];
  ASSERT_TRUE(card.read_block(5, block));
  EXPECT_TRUE(std::equal(block, block + 512, img.begin() + 5 * 512));
  for (int i = 0; i < 512; ++i) block[i] = static_cast<uint8_t>(255 - i % 256);
  ASSERT_TRUE(card.write_block(63, block));
  EXPECT_TRUE(std::equal(block, block + 512, img.begin() + 63 * 512));
  EXPECT_FALSE(card.read_block(64, block));  // beyond the card: address error
  EXPECT_EQ(card.error(), SdError::kReadCommand);
}

TEST(SdCard, StandardCapacityCardsUseByteAddresses) {
  for (const FakeSdCard::Kind kind : {FakeSdCard::Kind::kSdscV2, FakeSdCard::Kind::kSdscV1}) {
    std::vector<uint8_t> img = pattern_image(32);
    FakeSdCard::Options o;
    o.kind = kind;
    FakeSdCard fake(&img, o);
    Card card(fake);
    ASSERT_TRUE(card.begin());
    EXPECT_EQ(card.type(), kind == FakeSdCard::Kind::kSdscV1 ? SdCardType::kSdV1 : SdCardType::kSdV2Sc);
    EXPECT_TRUE(has(fake.commands, 16));  // block length 512
    EXPECT_EQ(has(fake.commands, 58), kind == FakeSdCard::Kind::kSdscV2);
    EXPECT_EQ(fake.crc_errors, 0);
    uint8_t block[512];
    ASSERT_TRUE(card.read_block(17, block));
    EXPECT_TRUE(std::equal(block, block + 512, img.begin() + 17 * 512));
    std::fill(block, block + 512, 0x5A);
    ASSERT_TRUE(card.write_block(3, block));
    EXPECT_TRUE(std::all_of(img.begin() + 3 * 512, img.begin() + 4 * 512, [](uint8_t b) { return b == 0x5A; }));
    EXPECT_FALSE(card.read_block(0x800000u, block));  // byte address would overflow 32 bits
    EXPECT_EQ(card.error(), SdError::kBadAddress);
  }
}

TEST(SdCard, InitFailuresAreBoundedAndNamed) {
  std::vector<uint8_t> img = pattern_image(8);
  struct Case {
    FakeSdCard::Kind kind;
    bool never_ready;
    SdError error;
  };
  for (const Case c : {Case{FakeSdCard::Kind::kAbsent, false, SdError::kNoCard},
                       Case{FakeSdCard::Kind::kMisoLow, false, SdError::kNoCard},
                       Case{FakeSdCard::Kind::kMmc, false, SdError::kAcmd41Timeout},
                       Case{FakeSdCard::Kind::kSdhc, true, SdError::kAcmd41Timeout}}) {
    FakeSdCard::Options o;
    o.kind = c.kind;
    o.never_ready = c.never_ready;
    FakeSdCard fake(&img, o);
    Card card(fake);
    EXPECT_FALSE(card.begin());
    EXPECT_EQ(card.error(), c.error);
    EXPECT_EQ(card.type(), SdCardType::kNone);
    if (c.never_ready) {
      EXPECT_GE(fake.now_ms(), 1500u);  // waited the full ACMD41 time
      EXPECT_LE(fake.now_ms(), 1600u);
    } else if (c.kind != FakeSdCard::Kind::kMmc) {
      EXPECT_LE(fake.now_ms(), 5u);  // no card: fails at once
    }
    uint8_t block[512];
    EXPECT_FALSE(card.read_block(0, block));
    EXPECT_EQ(card.error(), SdError::kNotInitialized);
    EXPECT_FALSE(card.write_block(0, block));
  }
}

TEST(SdCard, ReadAndWriteErrorsTimeOut) {
  std::vector<uint8_t> img = pattern_image(8);
  uint8_t block[512] = {};
  {
    FakeSdCard::Options o;
    o.read_never_ready = true;
    FakeSdCard fake(&img, o);
    Card card(fake);
    ASSERT_TRUE(card.begin());
    const uint32_t t0 = fake.now_ms();
    EXPECT_FALSE(card.read_block(1, block));
    EXPECT_EQ(card.error(), SdError::kReadToken);
    EXPECT_GE(fake.now_ms() - t0, 300u);
  }
  {
    FakeSdCard::Options o;
    o.read_error_token = true;
    FakeSdCard fake(&img, o);
    Card card(fake);
    ASSERT_TRUE(card.begin());
    EXPECT_FALSE(card.read_block(1, block));
    EXPECT_EQ(card.error(), SdError::kReadToken);
    EXPECT_EQ(card.last_response(), 0x08);
  }
  {
    FakeSdCard::Options o;
    o.reject_writes = true;
    FakeSdCard fake(&img, o);
    Card card(fake);
    ASSERT_TRUE(card.begin());
    EXPECT_FALSE(card.write_block(1, block));
    EXPECT_EQ(card.error(), SdError::kWriteRejected);
    EXPECT_EQ(card.last_response(), rover::sd::kDataWriteError);
  }
  {
    FakeSdCard::Options o;
    o.write_busy_forever = true;
    FakeSdCard fake(&img, o);
    Card card(fake);
    ASSERT_TRUE(card.begin());
    const uint32_t t0 = fake.now_ms();
    EXPECT_FALSE(card.write_block(1, block));
    EXPECT_EQ(card.error(), SdError::kBusyTimeout);
    EXPECT_GE(fake.now_ms() - t0, 600u);
    EXPECT_FALSE(card.read_block(1, block));  // still busy: the command times out too
  }
}

TEST(SdCard, CrcModeChecksDataBlocks) {
  std::vector<uint8_t> img = pattern_image(8);
  Card::Params p;
  p.use_crc = true;
  {
    FakeSdCard fake(&img, {});
    Card card(fake, p);
    ASSERT_TRUE(card.begin());
    EXPECT_TRUE(fake.crc_mode);
    uint8_t block[512];
    ASSERT_TRUE(card.read_block(2, block));
    EXPECT_TRUE(std::equal(block, block + 512, img.begin() + 2 * 512));
    block[0] ^= 0xFF;
    ASSERT_TRUE(card.write_block(2, block));  // the card checks our CRC16
    EXPECT_EQ(img[2 * 512], block[0]);
  }
  {
    FakeSdCard::Options o;
    o.corrupt_read_crc = true;
    FakeSdCard fake(&img, o);
    Card card(fake, p);
    ASSERT_TRUE(card.begin());
    uint8_t block[512];
    EXPECT_FALSE(card.read_block(2, block));
    EXPECT_EQ(card.error(), SdError::kReadCrc);
  }
}

TEST(SdCard, DeferredWriteBusyKeepsOrder) {
  std::vector<uint8_t> img = pattern_image(8);
  FakeSdCard::Options o;
  o.write_busy = 400;
  Card::Params p;
  p.defer_write_busy = true;
  FakeSdCard fake(&img, o);
  Card card(fake, p);
  ASSERT_TRUE(card.begin());
  uint8_t block[512];
  std::fill(block, block + 512, 0x11);
  ASSERT_TRUE(card.write_block(4, block));
  std::fill(block, block + 512, 0x22);
  ASSERT_TRUE(card.write_block(5, block));  // waits for the first write's busy before CMD24
  ASSERT_TRUE(card.read_block(4, block));
  EXPECT_EQ(block[0], 0x11);
  ASSERT_TRUE(card.read_block(5, block));
  EXPECT_EQ(block[0], 0x22);
  ASSERT_TRUE(card.write_block(6, block));
  EXPECT_TRUE(card.wait_ready());
}

TEST(SdCard, FatLoggerOnEmulatedCards) {
  if (!sdtest::Tools::get().ok()) GTEST_SKIP() << "dosfstools/mtools missing";
  sdtest::TempDir dir;
  for (const FakeSdCard::Kind kind : {FakeSdCard::Kind::kSdhc, FakeSdCard::Kind::kSdscV2, FakeSdCard::Kind::kSdscV1}) {
    std::vector<uint8_t> img = sdtest::make_fat(dir, "-F 16 -s 2", 8192);
    ASSERT_FALSE(img.empty());
    FakeSdCard::Options o;
    o.kind = kind;
    FakeSdCard fake(&img, o);
    Card card(fake);
    ASSERT_TRUE(card.begin());
    rover::sd::FatLogger fat(card.block_device());
    ASSERT_EQ(fat.mount(), rover::sd::FatStatus::kOk);
    ASSERT_EQ(fat.open_next_log(), rover::sd::FatStatus::kOk);
    std::string all;
    for (int i = 0; i < 150; ++i) {
      const std::string row = std::to_string(i * 50) + ",0.123,-0.456," + std::to_string(i * i) + "\n";
      ASSERT_EQ(fat.append(row.data(), static_cast<uint16_t>(row.size())), rover::sd::FatStatus::kOk);
      all += row;
    }
    EXPECT_EQ(fake.crc_errors, 0);
    const sdtest::ImageFile f = sdtest::export_image(dir, img);
    const sdtest::RunResult content = sdtest::mtype(f, "LOG00001.CSV");
    EXPECT_TRUE(content.output == all);
    const sdtest::RunResult check = sdtest::fsck(dir, img);
    EXPECT_EQ(check.code, 0) << check.output;
  }
}

TEST(SdCard, ReinitialisesAfterDeferredWrite) {
  std::vector<uint8_t> img = pattern_image(8);
  FakeSdCard::Options o;
  o.write_busy = 300;
  Card::Params p;
  p.defer_write_busy = true;
  FakeSdCard fake(&img, o);
  Card card(fake, p);
  ASSERT_TRUE(card.begin());
  uint8_t block[512] = {};
  ASSERT_TRUE(card.write_block(1, block));  // still programming
  ASSERT_TRUE(card.begin());                // waits for it, then CMD0 works at once
  EXPECT_EQ(fake.begins, 2);
  ASSERT_TRUE(card.read_block(1, block));
}

TEST(SdCard, PrefixReadKeepsTheRestOfTheBuffer) {
  std::vector<uint8_t> img = pattern_image(8);
  for (const bool crc : {false, true}) {
    Card::Params p;
    p.use_crc = crc;
    FakeSdCard fake(&img, {});
    Card card(fake, p);
    ASSERT_TRUE(card.begin());
    uint8_t block[512];
    std::fill(block, block + 512, 0xA5);
    ASSERT_TRUE(card.read_block_prefix(3, block, 100));
    EXPECT_TRUE(std::equal(block, block + 100, img.begin() + 3 * 512));
    EXPECT_TRUE(std::all_of(block + 100, block + 512, [](uint8_t b) { return b == 0xA5; }));
    ASSERT_TRUE(card.read_block_prefix(4, block, 0));  // the whole block clocked past
    EXPECT_EQ(block[0], img[3 * 512]);
    ASSERT_TRUE(card.read_block(5, block));  // and the card is in step afterwards
    EXPECT_TRUE(std::equal(block, block + 512, img.begin() + 5 * 512));
  }
  {
    FakeSdCard::Options o;
    o.corrupt_read_crc = true;
    Card::Params p;
    p.use_crc = true;
    FakeSdCard fake(&img, o);
    Card card(fake, p);
    ASSERT_TRUE(card.begin());
    uint8_t block[512];
    EXPECT_FALSE(card.read_block_prefix(2, block, 10));  // CRC over all 512 bytes
    EXPECT_EQ(card.error(), SdError::kReadCrc);
  }
}

TEST(SdCard, PollReadySeesDeferredBusyWithoutWaiting) {
  std::vector<uint8_t> img = pattern_image(8);
  FakeSdCard::Options o;
  o.write_busy = 50;
  Card::Params p;
  p.defer_write_busy = true;
  FakeSdCard fake(&img, o);
  Card card(fake, p);
  EXPECT_EQ(card.poll_ready(), rover::sd::DeviceReady::kFailed);  // before begin()
  ASSERT_TRUE(card.begin());
  EXPECT_EQ(card.poll_ready(), rover::sd::DeviceReady::kReady);
  uint8_t block[512] = {};
  ASSERT_TRUE(card.write_block(1, block));
  int busy = 0;
  for (;;) {
    const uint64_t before = fake.bytes();
    const rover::sd::DeviceReady r = card.poll_ready();
    EXPECT_LE(fake.bytes() - before, 2u);  // one look: CS low, one byte, CS high, one byte
    if (r != rover::sd::DeviceReady::kBusy) {
      EXPECT_EQ(r, rover::sd::DeviceReady::kReady);
      break;
    }
    ++busy;
    ASSERT_LT(busy, 1000);
  }
  EXPECT_EQ(busy, 50);
  const uint64_t before = fake.bytes();
  ASSERT_TRUE(card.read_block(1, block));  // no busy bytes left to wait through
  EXPECT_LE(fake.bytes() - before, 540u);
}

TEST(SdCard, PollReadyTimesOutOnACardThatStaysBusy) {
  std::vector<uint8_t> img = pattern_image(8);
  FakeSdCard::Options o;
  o.write_busy_forever = true;
  Card::Params p;
  p.defer_write_busy = true;
  FakeSdCard fake(&img, o);
  Card card(fake, p);
  ASSERT_TRUE(card.begin());
  uint8_t block[512] = {};
  ASSERT_TRUE(card.write_block(1, block));
  const uint32_t t0 = fake.now_ms();
  rover::sd::DeviceReady r = rover::sd::DeviceReady::kBusy;
  while (r == rover::sd::DeviceReady::kBusy && fake.now_ms() - t0 < 2000) r = card.poll_ready();
  EXPECT_EQ(r, rover::sd::DeviceReady::kFailed);
  EXPECT_EQ(card.error(), SdError::kBusyTimeout);
  EXPECT_GE(fake.now_ms() - t0, 600u);
  EXPECT_LE(fake.now_ms() - t0, 610u);
}
