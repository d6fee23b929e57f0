// SPDX-License-Identifier: MIT
// HalSettings EEPROM image and boot_config(): which configuration a board boots with.
#include <gtest/gtest.h>
#include <string.h>

#include "hal_avr/boot_config.h"
#include "hal_avr/hal_settings.h"
#include "rover/util/flash.h"

using namespace rover::hal;
using rover::app::BoardConfig;
using rover::app::ConfigStatus;

TEST(HalSettings, RoundTripsAndRejectsBlankOrCorruptImages) {
  HalSettings s;
  s.link = LinkTransport::kUart;
  uint8_t img[kHalSettingsSize];
  ASSERT_EQ(encode_hal_settings(s, img, sizeof img), kHalSettingsSize);
  HalSettings out;
  out.link = LinkTransport::kI2c;
  ASSERT_TRUE(decode_hal_settings(img, sizeof img, &out));
  EXPECT_EQ(out.link, LinkTransport::kUart);
  uint8_t blank[kHalSettingsSize];
  memset(blank, 0xFF, sizeof blank);
  EXPECT_FALSE(decode_hal_settings(blank, sizeof blank, &out));
  for (size_t i = 0; i < kHalSettingsSize; ++i) {
    uint8_t bad[kHalSettingsSize];
    memcpy(bad, img, sizeof bad);
    bad[i] ^= 0x04;
    EXPECT_FALSE(decode_hal_settings(bad, sizeof bad, &out)) << "byte " << i;
  }
  EXPECT_EQ(encode_hal_settings(s, img, kHalSettingsSize - 1), 0u);
  EXPECT_EQ(HalSettings().link, static_cast<LinkTransport>(ROVER_LINK_DEFAULT));
}

TEST(HalSettings, ParsesTransportNames) {
  LinkTransport t = LinkTransport::kI2c;
  EXPECT_TRUE(parse_link_transport("UART", 4, &t));
  EXPECT_EQ(t, LinkTransport::kUart);
  EXPECT_TRUE(parse_link_transport("i2c", 3, &t));
  EXPECT_EQ(t, LinkTransport::kI2c);
  EXPECT_FALSE(parse_link_transport("i2", 2, &t));
  EXPECT_FALSE(parse_link_transport("uarts", 5, &t));
  EXPECT_STREQ(link_transport_name(LinkTransport::kUart), "uart");
}

TEST(HalSettings, FlashNamesAreTheRamNames) {
  for (unsigned v = 0; v < 4; ++v) {
    const LinkTransport t = static_cast<LinkTransport>(v);
    EXPECT_STREQ(link_transport_name_flash(t), link_transport_name(t)) << v;
  }
  EXPECT_STREQ(link_transport_name(static_cast<LinkTransport>(7)), "i2c");
}

TEST(BootConfig, UsesAValidEepromImage) {
  BoardConfig stored;
  stored.mode = rover::link::Mode::kLine;
  stored.observer = rover::link::ObserverKind::kEkf;
  uint8_t img[rover::app::kConfigSize];
  ASSERT_EQ(rover::app::encode_config(stored, img, sizeof img), sizeof img);
  BoardConfig out;
  const BootStatus b = boot_config(img, sizeof img, "mode target\n", &out);
  EXPECT_EQ(b.stored, ConfigStatus::kOk);
  EXPECT_EQ(out.mode, rover::link::Mode::kLine) << "the default commands apply only without an image";
  EXPECT_EQ(out.observer, rover::link::ObserverKind::kEkf);
}

TEST(BootConfig, BlankEepromGivesTheDefaultsPlusTheDefaultCommands) {
  uint8_t blank[rover::app::kConfigSize];
  memset(blank, 0xFF, sizeof blank);
  BoardConfig out;
  out.target_x_m = 99.0f;  // whatever was there is replaced
  BootStatus b = boot_config(blank, sizeof blank, "", &out);
  EXPECT_EQ(b.stored, ConfigStatus::kBadMagic);
  EXPECT_EQ(b.bad_default_lines, 0);
  EXPECT_EQ(memcmp(&out, &rover::util::kFlashDefault<BoardConfig>, sizeof out), 0);
  EXPECT_FLOAT_EQ(out.target_x_m, BoardConfig().target_x_m);

  b = boot_config(blank, sizeof blank, "mode line\nobserver kf\n\nbogus words\ntarget 2.5 -1", &out);
  EXPECT_EQ(b.bad_default_lines, 1) << "only 'bogus words' fails; the empty line is skipped";
  EXPECT_EQ(out.mode, rover::link::Mode::kLine);
  EXPECT_EQ(out.observer, rover::link::ObserverKind::kKalman);
  EXPECT_FLOAT_EQ(out.target_x_m, 2.5f);
  EXPECT_FLOAT_EQ(out.target_y_m, -1.0f);
}

TEST(BootConfig, CorruptImageFallsBackToDefaults) {
  uint8_t img[rover::app::kConfigSize];
  ASSERT_EQ(rover::app::encode_config(BoardConfig(), img, sizeof img), sizeof img);
  img[10] ^= 0x01;
  BoardConfig out;
  const BootStatus b = boot_config(img, sizeof img, nullptr, &out);
  EXPECT_EQ(b.stored, ConfigStatus::kBadCrc);
  EXPECT_EQ(out.mode, BoardConfig().mode);
}
