// SPDX-License-Identifier: MIT
// TwiEngine / TwiWatch: the TWI interrupt's state machine driven through the datasheet's status
// sequences, and the loop-side timeouts.
#include <gtest/gtest.h>

#include "hal_avr/twi_engine.h"

using namespace rover::hal;

namespace {

constexpr uint8_t kBase = kTwcrTwint | kTwcrTwen | kTwcrTwie;

TwiTransfer write_of(uint8_t addr, const uint8_t* data, uint8_t n) {
  TwiTransfer t;
  t.set(addr, data, n, nullptr, 0);
  return t;
}

}  // namespace

TEST(TwiEngine, WriteTransferSendsAddressThenBytesThenStop) {
  TwiEngine e;
  const uint8_t data[2] = {0x6B, 0x01};
  TwiTransfer t = write_of(0x68, data, 2);
  ASSERT_TRUE(e.submit(&t));
  EXPECT_EQ(t.status(), TwiResult::kPending);
  EXPECT_EQ(e.kick(), kBase | kTwcrTwsta);
  EXPECT_EQ(e.kick(), 0) << "one transfer on the bus at a time";
  TwiStep s = e.on_status(twsr::kStart, 0);
  EXPECT_TRUE(s.load);
  EXPECT_EQ(s.data, 0xD0);  // 0x68 << 1, write
  s = e.on_status(twsr::kMtSlaAck, 0);
  EXPECT_TRUE(s.load);
  EXPECT_EQ(s.data, 0x6B);
  s = e.on_status(twsr::kMtDataAck, 0);
  EXPECT_EQ(s.data, 0x01);
  s = e.on_status(twsr::kMtDataAck, 0);
  EXPECT_FALSE(s.load);
  EXPECT_EQ(s.twcr, kBase | kTwcrTwsto);
  EXPECT_EQ(t.status(), TwiResult::kOk);
  EXPECT_FALSE(e.master_active());
  EXPECT_EQ(e.counters().transfers_ok, 1);
}

TEST(TwiEngine, RegisterReadUsesRepeatedStartAndNacksTheLastByte) {
  TwiEngine e;
  const uint8_t reg = 0x47;
  uint8_t rx[2] = {0, 0};
  TwiTransfer t;
  t.set(0x68, &reg, 1, rx, 2);
  ASSERT_TRUE(e.submit(&t));
  ASSERT_NE(e.kick(), 0);
  EXPECT_EQ(e.on_status(twsr::kStart, 0).data, 0xD0);
  EXPECT_EQ(e.on_status(twsr::kMtSlaAck, 0).data, 0x47);
  TwiStep s = e.on_status(twsr::kMtDataAck, 0);
  EXPECT_EQ(s.twcr, kBase | kTwcrTwsta) << "repeated START after the register byte";
  s = e.on_status(twsr::kRepeatedStart, 0);
  EXPECT_EQ(s.data, 0xD1);  // read
  s = e.on_status(twsr::kMrSlaAck, 0);
  EXPECT_TRUE(s.twcr & kTwcrTwea) << "ACK the first of two bytes";
  s = e.on_status(twsr::kMrDataAck, 0x12);
  EXPECT_FALSE(s.twcr & kTwcrTwea) << "NACK the last byte";
  s = e.on_status(twsr::kMrDataNack, 0x34);
  EXPECT_TRUE(s.twcr & kTwcrTwsto);
  EXPECT_EQ(t.status(), TwiResult::kOk);
  EXPECT_EQ(t.received(), 2);
  EXPECT_EQ(rx[0], 0x12);
  EXPECT_EQ(rx[1], 0x34);
}

TEST(TwiEngine, SingleByteReadNacksAtOnce) {
  TwiEngine e;
  uint8_t rx = 0;
  TwiTransfer t;
  t.set(0x08, nullptr, 0, &rx, 1);
  ASSERT_TRUE(e.submit(&t));
  e.kick();
  EXPECT_EQ(e.on_status(twsr::kStart, 0).data, 0x11) << "no write part: SLA+R straight away";
  EXPECT_FALSE(e.on_status(twsr::kMrSlaAck, 0).twcr & kTwcrTwea);
  e.on_status(twsr::kMrDataNack, 0x5A);
  EXPECT_EQ(rx, 0x5A);
  EXPECT_EQ(t.status(), TwiResult::kOk);
}

TEST(TwiEngine, AddressNackEndsTheTransferAndChainsTheNext) {
  TwiEngine e;
  const uint8_t a = 1;
  const uint8_t b = 2;
  TwiTransfer t1 = write_of(0x27, &a, 1);
  TwiTransfer t2 = write_of(0x3F, &b, 1);
  ASSERT_TRUE(e.submit(&t1));
  ASSERT_TRUE(e.submit(&t2));
  e.kick();
  e.on_status(twsr::kStart, 0);
  const TwiStep s = e.on_status(twsr::kMtSlaNack, 0);
  EXPECT_EQ(t1.status(), TwiResult::kAddressNack);
  EXPECT_EQ(s.twcr, kBase | kTwcrTwsto | kTwcrTwsta) << "STOP then START in one write";
  EXPECT_EQ(t2.status(), TwiResult::kPending);
  EXPECT_EQ(e.on_status(twsr::kStart, 0).data, 0x7E);
  e.on_status(twsr::kMtSlaAck, 0);
  e.on_status(twsr::kMtDataAck, 0);
  EXPECT_EQ(t2.status(), TwiResult::kOk);
  EXPECT_EQ(e.counters().address_nacks, 1);
}

TEST(TwiEngine, DataNackArbitrationLossAndBusError) {
  TwiEngine e;
  const uint8_t d[2] = {1, 2};
  TwiTransfer t = write_of(0x1E, d, 2);
  e.submit(&t);
  e.kick();
  e.on_status(twsr::kStart, 0);
  e.on_status(twsr::kMtSlaAck, 0);
  EXPECT_TRUE(e.on_status(twsr::kMtDataNack, 0).twcr & kTwcrTwsto);
  EXPECT_EQ(t.status(), TwiResult::kDataNack);

  e.submit(&t);
  e.kick();
  e.on_status(twsr::kStart, 0);
  const TwiStep lost = e.on_status(twsr::kArbitrationLost, 0);
  EXPECT_EQ(t.status(), TwiResult::kArbitrationLost);
  EXPECT_FALSE(lost.twcr & kTwcrTwsto) << "a master that lost arbitration sends no STOP";

  e.submit(&t);
  e.kick();
  const TwiStep err = e.on_status(twsr::kBusError, 0);
  EXPECT_EQ(t.status(), TwiResult::kBusError);
  EXPECT_TRUE(err.twcr & kTwcrTwsto) << "TWSTO releases the lines after a bus error";
  EXPECT_FALSE(e.master_active());
}

TEST(TwiEngine, RefusesAFullQueueAPendingDescriptorAndAnEmptyTransfer) {
  TwiEngine e;
  const uint8_t d = 0;
  TwiTransfer t[TwiEngine::kQueueSize + 1];
  for (uint8_t i = 0; i < TwiEngine::kQueueSize; ++i) {
    t[i] = write_of(0x20, &d, 1);
    ASSERT_TRUE(e.submit(&t[i])) << i;
  }
  t[TwiEngine::kQueueSize] = write_of(0x20, &d, 1);
  EXPECT_FALSE(e.submit(&t[TwiEngine::kQueueSize]));
  EXPECT_FALSE(e.submit(&t[0])) << "already pending";
  TwiEngine e2;
  TwiTransfer empty;
  EXPECT_FALSE(e2.submit(&empty));
  EXPECT_FALSE(e2.submit(nullptr));
}

TEST(TwiEngine, AbortCurrentMarksTimeoutAndFreesTheBus) {
  TwiEngine e;
  const uint8_t d = 0;
  TwiTransfer t = write_of(0x68, &d, 1);
  e.submit(&t);
  e.kick();
  e.on_status(twsr::kStart, 0);
  e.abort_current(TwiResult::kTimeout);
  EXPECT_EQ(t.status(), TwiResult::kTimeout);
  EXPECT_FALSE(e.master_active());
  EXPECT_EQ(e.counters().timeouts, 1);
  // A late interrupt after the reset must not touch the aborted descriptor.
  e.on_status(twsr::kMtSlaAck, 0);
  EXPECT_EQ(t.status(), TwiResult::kTimeout);
}

TEST(TwiEngine, SlaveReceiveDeliversTheFrameAtStop) {
  TwiEngine e;
  TwiSlaveMailbox box;
  e.enable_slave(&box);
  EXPECT_TRUE(e.idle_twcr() & kTwcrTwea);
  EXPECT_TRUE(e.on_status(twsr::kSrSlaAck, 0).twcr & kTwcrTwea);
  EXPECT_TRUE(e.slave_active());
  for (uint8_t i = 0; i < 5; ++i)
    EXPECT_TRUE(e.on_status(twsr::kSrDataAck, static_cast<uint8_t>(10 + i)).twcr & kTwcrTwea);
  EXPECT_EQ(box.size(), 0) << "nothing before STOP";
  e.on_status(twsr::kSrStop, 0);
  EXPECT_FALSE(e.slave_active());
  const TwiFrame* f = box.front();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->size, 5);
  EXPECT_EQ(f->bytes[0], 10);
  EXPECT_EQ(f->bytes[4], 14);
  box.drop();
  EXPECT_EQ(box.front(), nullptr);
  EXPECT_EQ(e.counters().slave_frames, 1);
}

TEST(TwiEngine, SlaveOverlongWriteKeepsItsFullLength) {
  TwiEngine e;
  TwiSlaveMailbox box;
  e.enable_slave(&box);
  e.on_status(twsr::kSrSlaAck, 0);
  for (uint8_t i = 0; i < 40; ++i) e.on_status(twsr::kSrDataAck, i);
  e.on_status(twsr::kSrStop, 0);
  const TwiFrame* f = box.front();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->size, 40) << "the receiver must see it is too long";
  EXPECT_EQ(f->bytes[kTwiFrameCapacity - 1], kTwiFrameCapacity - 1);
}

TEST(TwiEngine, SlaveMailboxFullDropsAndCounts) {
  TwiEngine e;
  TwiSlaveMailbox box;
  e.enable_slave(&box);
  for (uint8_t k = 0; k < TwiSlaveMailbox::kFrames + 1; ++k) {
    e.on_status(twsr::kSrSlaAck, 0);
    e.on_status(twsr::kSrDataAck, k);
    e.on_status(twsr::kSrStop, 0);
  }
  EXPECT_EQ(box.size(), TwiSlaveMailbox::kFrames);
  EXPECT_EQ(box.dropped(), 1);
  ASSERT_NE(box.front(), nullptr);
  EXPECT_EQ(box.front()->bytes[0], 0) << "oldest first";
}

TEST(TwiEngine, SlaveFrameReadInPlaceIsNotOverwrittenByTheNextWrite) {
  TwiEngine e;
  TwiSlaveMailbox box;
  e.enable_slave(&box);
  auto write = [&e](uint8_t first, uint8_t n) {
    e.on_status(twsr::kSrSlaAck, 0);
    for (uint8_t i = 0; i < n; ++i) e.on_status(twsr::kSrDataAck, static_cast<uint8_t>(first + i));
    e.on_status(twsr::kSrStop, 0);
  };
  write(10, 3);
  const TwiFrame* f = box.front();
  ASSERT_NE(f, nullptr);
  // The next writes arrive (in the interrupt) while the loop still reads the first in place.
  write(20, 4);
  write(30, 5);
  EXPECT_EQ(box.dropped(), 1) << "the third found no free slot";
  EXPECT_EQ(box.front(), f);
  EXPECT_EQ(f->size, 3);
  EXPECT_EQ(f->bytes[0], 10);
  EXPECT_EQ(f->bytes[2], 12);
  box.drop();
  ASSERT_NE(box.front(), nullptr);
  EXPECT_EQ(box.front()->size, 4);
  EXPECT_EQ(box.front()->bytes[0], 20);
  box.drop();
  EXPECT_EQ(box.front(), nullptr);
  box.drop();  // empty: nothing to free
  EXPECT_EQ(box.size(), 0);
  write(40, 1);
  ASSERT_NE(box.front(), nullptr);
  EXPECT_EQ(box.front()->bytes[0], 40);
}

TEST(TwiEngine, SlaveTransmitAnswersFromThePublishedReply) {
  TwiEngine e;
  TwiSlaveMailbox box;
  e.enable_slave(&box);
  const uint8_t reply[3] = {0xA1, 0xB2, 0xC3};
  e.set_slave_reply(reply, 3);
  TwiStep s = e.on_status(twsr::kStSlaAck, 0);
  EXPECT_TRUE(s.load);
  EXPECT_EQ(s.data, 0xA1);
  EXPECT_TRUE(s.twcr & kTwcrTwea) << "more bytes follow";
  EXPECT_TRUE(e.slave_reply_busy(reply));
  s = e.on_status(twsr::kStDataAck, 0);
  EXPECT_EQ(s.data, 0xB2);
  s = e.on_status(twsr::kStDataAck, 0);
  EXPECT_EQ(s.data, 0xC3);
  EXPECT_FALSE(s.twcr & kTwcrTwea) << "last byte: expect the master's NACK";
  e.on_status(twsr::kStDataNack, 0);
  EXPECT_FALSE(e.slave_reply_busy(reply));
  EXPECT_TRUE(e.on_status(twsr::kNoInfo, 0).twcr & kTwcrTwint);
}

TEST(TwiEngine, SlaveTransmitWithoutReplyReadsAllOnes) {
  TwiEngine e;
  TwiSlaveMailbox box;
  e.enable_slave(&box);
  EXPECT_EQ(e.on_status(twsr::kStSlaAck, 0).data, 0xFF);
  EXPECT_EQ(e.on_status(twsr::kStDataAck, 0).data, 0xFF);
}

TEST(TwiEngine, NoMasterStartWhileAddressedAsSlave) {
  TwiEngine e;
  TwiSlaveMailbox box;
  e.enable_slave(&box);
  const uint8_t d = 0;
  TwiTransfer t = write_of(0x27, &d, 1);
  e.on_status(twsr::kSrSlaAck, 0);
  ASSERT_TRUE(e.submit(&t));
  EXPECT_EQ(e.kick(), 0);
  e.on_status(twsr::kSrStop, 0);
  EXPECT_NE(e.kick(), 0);
}

TEST(TwiWatch, AbortsAMasterTransferThatOverrunsItsBudget) {
  TwiEngine e;
  TwiWatch w;
  uint8_t buf[30] = {};
  TwiTransfer t = write_of(0x08, buf, 30);
  e.submit(&t);
  e.kick();
  const uint32_t budget = w.budget_us(e.master_bytes());
  EXPECT_EQ(budget, 2000u + 32u * 180u);
  EXPECT_EQ(w.check(1000, e), TwiWatchAction::kNone);
  EXPECT_EQ(w.check(1000 + budget, e), TwiWatchAction::kNone);
  EXPECT_EQ(w.check(1001 + budget, e), TwiWatchAction::kAbortMaster);
}

TEST(TwiWatch, EachNewTransferGetsAFreshBudgetAcrossTheClockWrap) {
  TwiEngine e;
  TwiWatch w;
  const uint8_t d = 0;
  TwiTransfer t1 = write_of(0x68, &d, 1);
  TwiTransfer t2 = write_of(0x68, &d, 1);
  e.submit(&t1);
  e.submit(&t2);
  e.kick();
  const uint32_t t0 = 0xFFFFF000u;  // micros() about to wrap
  EXPECT_EQ(w.check(t0, e), TwiWatchAction::kNone);
  e.on_status(twsr::kStart, 0);
  e.on_status(twsr::kMtSlaAck, 0);
  e.on_status(twsr::kMtDataAck, 0);  // t1 done, t2 chained on the bus
  ASSERT_TRUE(e.master_active());
  EXPECT_EQ(w.check(t0 + 2000u, e), TwiWatchAction::kNone) << "t2 starts its own clock";
  EXPECT_EQ(w.check(t0 + 2000u + w.budget_us(3), e), TwiWatchAction::kNone);
  EXPECT_EQ(w.check(t0 + 2001u + w.budget_us(3), e), TwiWatchAction::kAbortMaster);
}

TEST(TwiWatch, ResetsASlaveStuckMidTransfer) {
  TwiEngine e;
  TwiSlaveMailbox box;
  e.enable_slave(&box);
  TwiWatch w;
  e.on_status(twsr::kSrSlaAck, 0);
  EXPECT_EQ(w.check(0, e), TwiWatchAction::kNone);
  EXPECT_EQ(w.check(9000, e), TwiWatchAction::kNone);
  e.on_status(twsr::kSrDataAck, 1);  // progress restarts the stall clock
  EXPECT_EQ(w.check(15000, e), TwiWatchAction::kNone);
  EXPECT_EQ(w.check(25000, e), TwiWatchAction::kNone);
  EXPECT_EQ(w.check(25001, e), TwiWatchAction::kResetSlave);
  e.reset_slave();
  EXPECT_FALSE(e.slave_active());
  EXPECT_EQ(e.counters().slave_resets, 1);
  EXPECT_EQ(box.size(), 0) << "the partial frame is not delivered";
}
