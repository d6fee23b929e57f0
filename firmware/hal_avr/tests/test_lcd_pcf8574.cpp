// SPDX-License-Identifier: MIT
// LcdPcf8574 against a simulated PCF8574 + HD44780: the expander bit layout, the 4-bit
// initialisation by instruction with its waits, and incremental refresh of changed characters.
#include <gtest/gtest.h>

#include <string>

#include "fake_twi_bus.h"
#include "hal_avr/lcd_pcf8574.h"

using namespace rover::hal;

namespace {

uint32_t g_now_us = 0;

// HD44780 behind a PCF8574: latches D7..D4 on every falling edge of E.
struct FakeLcd : fake::Device {
  uint8_t port{0};
  bool four_bit{false};
  bool have_high{false};
  uint8_t high{0};
  uint8_t addr{0};
  char ddram[0x80];
  struct Op {
    bool rs;
    uint8_t value;
    uint32_t t_us;
  };
  std::vector<Op> ops;
  int transfers{0};
  FakeLcd() { std::fill(ddram, ddram + sizeof ddram, ' '); }

  bool write(const uint8_t* data, size_t n) override {
    ++transfers;
    for (size_t i = 0; i < n; ++i) {
      const bool e_fell = (port & kLcdEnable) && !(data[i] & kLcdEnable);
      const uint8_t latched = port;  // data and RS as they were while E was high
      port = data[i];
      if (e_fell) nibble(static_cast<uint8_t>(latched >> 4), (latched & kLcdRs) != 0);
    }
    return true;
  }
  bool read(uint8_t*, size_t) override { return false; }

  void nibble(uint8_t v, bool rs) {
    if (!four_bit) {
      exec(rs, static_cast<uint8_t>(v << 4));
      return;
    }
    if (!have_high) {
      high = v;
      have_high = true;
      return;
    }
    have_high = false;
    exec(rs, static_cast<uint8_t>((high << 4) | v));
  }
  void exec(bool rs, uint8_t v) {
    ops.push_back({rs, v, g_now_us});
    if (rs) {
      ddram[addr & 0x7F] = static_cast<char>(v);
      addr = static_cast<uint8_t>(addr + 1);
    } else if (v & 0x80) {
      addr = static_cast<uint8_t>(v & 0x7F);
    } else if (v == 0x01) {
      std::fill(ddram, ddram + sizeof ddram, ' ');
      addr = 0;
    } else if ((v & 0xF0) == 0x20 && !four_bit) {
      four_bit = true;
    }
  }
  std::string line(int row) const { return std::string(ddram + (row == 0 ? 0x00 : 0x40), 16); }
};

class LcdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fake::Bus::get().reset();
    g_now_us = 0;
  }
  void TearDown() override { fake::Bus::get().reset(); }
  void run(LcdPcf8574* lcd, uint32_t until_us, uint32_t step_us = 500) {
    for (; g_now_us < until_us; g_now_us += step_us) lcd->service(g_now_us);
  }
};

}  // namespace

TEST(LcdEncode, ExpanderBitsOfANibbleAndAByte) {
  uint8_t b[5] = {};
  lcd_encode_nibble(0x3, false, true, b);
  EXPECT_EQ(b[0], 0x38);                 // D7..D4 = 0011, backlight, E low
  EXPECT_EQ(b[1], 0x3C);                 // E high
  EXPECT_EQ(b[2], 0x38);                 // E low: latched
  lcd_encode_byte('A', true, false, b);  // 0x41, RS = data
  EXPECT_EQ(b[0], 0x41);
  EXPECT_EQ(b[1], 0x45);
  EXPECT_EQ(b[2], 0x41);
  EXPECT_EQ(b[3], 0x15);  // low nibble 1 with E high
  EXPECT_EQ(b[4], 0x11);
}

TEST_F(LcdTest, InitialisesBy4BitInstructionWithTheDatasheetWaits) {
  FakeLcd dev;
  fake::Bus::get().attach(0x27, &dev);
  LcdPcf8574 lcd;
  lcd.begin(0);
  run(&lcd, 100000, 100);
  ASSERT_TRUE(lcd.ready());
  EXPECT_EQ(lcd.address(), 0x27);
  ASSERT_GE(dev.ops.size(), 9u);
  const uint8_t expected[9] = {0x30, 0x30, 0x30, 0x20, 0x28, 0x08, 0x01, 0x06, 0x0C};
  for (int i = 0; i < 9; ++i) {
    EXPECT_FALSE(dev.ops[i].rs) << i;
    EXPECT_EQ(dev.ops[i].value, expected[i]) << i;
  }
  EXPECT_GE(dev.ops[0].t_us, 50000u) << "power-on wait";
  EXPECT_GE(dev.ops[1].t_us - dev.ops[0].t_us, 4500u);
  EXPECT_GE(dev.ops[2].t_us - dev.ops[1].t_us, 150u);
  EXPECT_GE(dev.ops[7].t_us - dev.ops[6].t_us, 2000u) << "clear takes 1.52 ms";
}

TEST_F(LcdTest, ProbesForAPcf8574aAddress) {
  FakeLcd dev;
  fake::Bus::get().attach(0x3F, &dev);
  LcdPcf8574 lcd;
  lcd.begin(0);
  run(&lcd, 100000, 100);
  EXPECT_TRUE(lcd.ready());
  EXPECT_EQ(lcd.address(), 0x3F);
}

TEST_F(LcdTest, ShowsTextAndRewritesOnlyWhatChanged) {
  FakeLcd dev;
  fake::Bus::get().attach(0x27, &dev);
  LcdPcf8574 lcd;
  lcd.begin(0);
  lcd.set_text("TGT DR attract", "1.2,0.5 d2.75");
  run(&lcd, 200000);
  EXPECT_TRUE(lcd.up_to_date());
  EXPECT_EQ(dev.line(0), "TGT DR attract  ");
  EXPECT_EQ(dev.line(1), "1.2,0.5 d2.75   ");
  EXPECT_EQ(std::string(lcd.shown(0)), dev.line(0));
  const int before = dev.transfers;
  lcd.set_text("TGT DR attract", "1.3,0.5 d2.74");
  run(&lcd, 300000);
  EXPECT_EQ(dev.line(1), "1.3,0.5 d2.74   ");
  EXPECT_EQ(dev.transfers - before, 4) << "two cursor moves + two characters";
  lcd.set_text("TGT DR attract", "1.3,0.5 d2.74");
  const int idle = dev.transfers;
  run(&lcd, 400000);
  EXPECT_EQ(dev.transfers, idle) << "nothing changed, nothing sent";
}

TEST_F(LcdTest, ReplacesNonPrintableCharactersAndStartsOverAfterAFailure) {
  FakeLcd dev;
  fake::Bus::get().attach(0x27, &dev);
  LcdPcf8574 lcd;
  lcd.begin(0);
  lcd.set_text("a\tb", nullptr);
  run(&lcd, 200000);
  EXPECT_EQ(dev.line(0), "a?b             ");
  fake::Bus::get().detach(0x27);  // unplugged
  lcd.set_text("x", "y");
  run(&lcd, 210000);
  EXPECT_FALSE(lcd.ready());
  EXPECT_GE(lcd.failures(), 1);
  FakeLcd again;
  fake::Bus::get().attach(0x27, &again);
  run(&lcd, 2500000);
  EXPECT_TRUE(lcd.ready());
  EXPECT_EQ(again.line(0), "x               ");
  EXPECT_EQ(again.line(1), "y               ");
}
