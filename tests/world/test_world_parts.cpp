// Unit tests of the world process's parts that need no DDS traffic: the inbox of commands, the
// command gate, the latency book, and the notices from DDS threads.
#include "command_gate.hpp"
#include "inbox.hpp"
#include "latency_book.hpp"
#include "notices.hpp"

#include "herd/dds/topics.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace herd::world {
namespace {

msg::Command command(int agent, std::uint64_t tick, std::uint64_t seq = 1) {
  msg::Command c;
  c.agent(agent);
  c.tick(tick);
  c.seq(seq);
  return c;
}

CommandGate::Guid guid(std::uint8_t participant, std::uint8_t entity) {
  CommandGate::Guid g;
  g.guidPrefix.value[0] = participant;
  g.entityId.value[3] = entity;
  return g;
}

TEST(Inbox, WaitsForEveryAgentItExpectsAndNoLonger) {
  Inbox inbox(3);
  inbox.expect(7, {true, true, false});
  std::thread agent([&] {
    inbox.deliver(command(0, 7));
    inbox.deliver(command(1, 7));
  });
  const auto start = std::chrono::steady_clock::now();
  inbox.wait_all(start + std::chrono::seconds(10));
  agent.join();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  const auto got = inbox.take_expected();
  EXPECT_TRUE(got[0] && got[1]);
  EXPECT_FALSE(got[2]);
}

TEST(Inbox, ACommandForATickNotPublishedIsNeitherTakenNorLateButCountedAndReportedOnce) {
  Inbox inbox(2);
  inbox.expect(5, {true, true});
  inbox.deliver(command(1, 1005));
  inbox.deliver(command(1, 1006));
  EXPECT_FALSE(inbox.take_expected()[1]);
  EXPECT_TRUE(inbox.take_late().empty());
  EXPECT_FALSE(inbox.take_newest()[1]);
  const auto wrong = inbox.take_wrong_ticks();
  ASSERT_EQ(wrong.size(), 1u);
  EXPECT_EQ(wrong[0].agent, 1);
  EXPECT_EQ(wrong[0].tagged, 1005u);
  EXPECT_EQ(wrong[0].published, 5u);
  EXPECT_EQ(inbox.link_counts()[1].wrong_tick, 2u);
  EXPECT_TRUE(inbox.take_wrong_ticks().empty());
}

TEST(Inbox, ACommandForAnEarlierTickIsLateAndAHelloIsNoCommand) {
  Inbox inbox(2);
  inbox.expect(5, {true, true});
  inbox.deliver(command(1, 4));
  inbox.hello(0);
  const auto late = inbox.take_late();
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0].command.tick(), 4u);
  EXPECT_EQ(inbox.take_hellos(), (std::vector<bool>{true, false}));
  EXPECT_EQ(inbox.take_hellos(), (std::vector<bool>{false, false}));
  EXPECT_FALSE(inbox.take_expected()[0]);
}

TEST(Inbox, AnAbandonedAgentIsNotWaitedFor) {
  Inbox inbox(2);
  inbox.expect(0, {true, true});
  inbox.deliver(command(0, 0));
  inbox.abandon(1);
  const auto start = std::chrono::steady_clock::now();
  inbox.wait_all(start + std::chrono::seconds(10));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

// An agent whose command writer left: what it wrote before (realtime's newest), or what arrives
// from it after, is no command of a live agent. A writer matched again brings it back.
TEST(Inbox, WhatAnAgentWroteBeforeItLeftIsNotTakenAfter) {
  Inbox inbox(2);
  inbox.expect(3, {true, true});
  inbox.deliver(command(1, 3, 1));
  inbox.abandon(1);
  EXPECT_FALSE(inbox.take_newest()[1]);
  inbox.deliver(command(1, 3, 2));  // delivered after its writer was reported gone
  EXPECT_FALSE(inbox.take_newest()[1]);
  EXPECT_EQ(inbox.link_counts()[1].commands.received(), 2u);  // counted all the same
  inbox.rejoined(1);
  inbox.deliver(command(1, 3, 3));
  EXPECT_TRUE(inbox.take_newest()[1]);
}

TEST(Inbox, CountsGapsInTheCommandStream) {
  Inbox inbox(1);
  inbox.expect(0, {true});
  inbox.deliver(command(0, 0, 1));
  inbox.deliver(command(0, 1, 3));
  EXPECT_EQ(inbox.link_counts()[0].commands.lost(), 1u);
}

TEST(CommandGate, OnlyTheParticipantThatSaidHelloMayCommand) {
  CommandGate gate(2, true);
  gate.hello(1, guid(1, 1));
  EXPECT_TRUE(gate.admit(1, command(1, 0), guid(1, 2)));   // another writer of the same participant
  EXPECT_FALSE(gate.admit(1, command(1, 0), guid(9, 2)));  // another participant
  EXPECT_FALSE(gate.admit(1, command(0, 0), guid(1, 2)));  // names another agent on this topic
  const auto reports = gate.take_reports(true);
  EXPECT_FALSE(reports.empty());
}

TEST(LatencyBook, LeavesTheWarmUpOutAndCountsOverruns) {
  LatencyBook book(2);
  book.answered(LatencyBook::kWarmupTicks - 1, 1000.0, 1.0);
  book.answered(LatencyBook::kWarmupTicks, 200.0, 1.0);
  EXPECT_EQ(book.rtt_us().size(), 1u);
  book.tick_started(LatencyBook::kWarmupTicks, 5000.0, 10000.0);  // half a period late: overrun
  book.tick_started(LatencyBook::kWarmupTicks + 1, 100.0, 10000.0);
  EXPECT_EQ(book.ticks_overrun(), 1u);
  EXPECT_DOUBLE_EQ(book.summary()["rtt_us"]["p50"].get<double>(), 200.0);
  EXPECT_DOUBLE_EQ(book.realtime_summary(0.01)["overrun_ratio"].get<double>(), 0.5);
}

TEST(Notices, OneTakeMovesEveryKindBehindWhatWasTakenBefore) {
  Notices notices;
  notices.liveliness(2, false);
  notices.refused(3, 1);
  Notices::Batch told;
  notices.take(told);
  told.refused.clear();  // the startup handles the hellos only; the liveliness waits
  msg::FaultNotice f;
  f.process("sheep-1");
  notices.fault(f);
  notices.unknown(9);
  notices.liveliness(2, true);
  notices.take(told);
  ASSERT_EQ(told.liveliness.size(), 2u);
  EXPECT_FALSE(told.liveliness[0].alive);
  EXPECT_TRUE(told.liveliness[1].alive);
  ASSERT_EQ(told.faults.size(), 1u);
  EXPECT_EQ(told.faults[0].process(), "sheep-1");
  EXPECT_TRUE(told.refused.empty());
  EXPECT_EQ(told.unknown, std::deque<int>{9});
  Notices::Batch again;
  notices.take(again);  // nothing is told twice
  EXPECT_TRUE(again.liveliness.empty() && again.faults.empty() && again.refused.empty() && again.unknown.empty());
}

}  // namespace
}  // namespace herd::world
