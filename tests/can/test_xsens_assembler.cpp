// Grouping Xsens frames into samples: complete groups in any order are emitted once; missing,
// duplicated, conflicting, mis-sized and unknown frames are counted; nothing is half-published.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "can_test_util.h"
#include "roamer/can/xsens_assembler.h"

namespace roamer::can {
namespace {

using testing::MakeSample;
using testing::Timed;

std::vector<AssembledSample> PushAll(XsensAssembler& a, const std::vector<TimedFrame>& frames) {
  std::vector<AssembledSample> out;
  for (const TimedFrame& f : frames) {
    if (auto s = a.Push(f)) out.push_back(*s);
  }
  return out;
}

TEST(XsensAssembler, CompleteGroupsAreEmittedOnceWithTheSampleTimeStamp) {
  const XsensCanConfig cfg;
  XsensAssembler a(cfg);
  std::vector<TimedFrame> frames;
  for (uint32_t k = 0; k < 10; ++k) {
    const auto t = Timed(EncodeXsensSample(MakeSample(k), cfg), 1'000'000'000 + k * 2'500'000LL);
    frames.insert(frames.end(), t.begin(), t.end());
  }
  const auto out = PushAll(a, frames);
  ASSERT_EQ(out.size(), 10u);
  for (uint32_t k = 0; k < 10; ++k) {
    EXPECT_EQ(out[k].sample.sample_time_ticks, MakeSample(k).sample_time_ticks);
    EXPECT_EQ(out[k].sample.group_counter, k);
    EXPECT_EQ(out[k].receive_stamp_ns, 1'000'000'000 + k * 2'500'000LL);
    EXPECT_NEAR(out[k].sample.accel_mps2.x(), MakeSample(k).accel_mps2.x(), 0.5 / 256);
  }
  EXPECT_EQ(a.counters().frames, 50u);
  EXPECT_EQ(a.counters().samples, 10u);
  EXPECT_EQ(a.counters().incomplete_samples + a.counters().lost_groups, 0u);
}

TEST(XsensAssembler, ReorderedFramesWithinAGroupAreFine) {
  const XsensCanConfig cfg;
  XsensAssembler a(cfg);
  std::mt19937 rng(7);
  std::vector<AssembledSample> out;
  for (uint32_t k = 0; k < 200; ++k) {
    auto t = Timed(EncodeXsensSample(MakeSample(k), cfg), k * 2'500'000LL);
    std::shuffle(t.begin() + 1, t.end(), rng);  // SampleTime leads; the rest in any order
    const auto o = PushAll(a, t);
    out.insert(out.end(), o.begin(), o.end());
  }
  ASSERT_EQ(out.size(), 200u);
  for (uint32_t k = 0; k < 200; ++k) {
    const XsensSample want = MakeSample(k);
    EXPECT_EQ(out[k].sample.group_counter, k);
    EXPECT_LE((out[k].sample.gyro_radps - want.gyro_radps).cwiseAbs().maxCoeff(), 0.5 / 512);
    EXPECT_LE((out[k].sample.accel_mps2 - want.accel_mps2).cwiseAbs().maxCoeff(), 0.5 / 256);
  }
}

TEST(XsensAssembler, DroppedFrameDropsItsSampleAndIsCounted) {
  const XsensCanConfig cfg;
  XsensAssembler a(cfg);
  std::vector<TimedFrame> frames;
  for (uint32_t k = 0; k < 6; ++k) {
    auto t = Timed(EncodeXsensSample(MakeSample(k), cfg), k * 2'500'000LL);
    if (k == 2) t.erase(t.begin() + 4);  // lose Acceleration of sample 2
    if (k == 4) t.erase(t.begin() + 3);  // lose RateOfTurn of sample 4
    frames.insert(frames.end(), t.begin(), t.end());
  }
  const auto out = PushAll(a, frames);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].sample.group_counter, 0);
  EXPECT_EQ(out[1].sample.group_counter, 1);
  EXPECT_EQ(out[2].sample.group_counter, 3);
  EXPECT_EQ(out[3].sample.group_counter, 5);
  const XsensCounters& c = a.counters();
  EXPECT_EQ(c.incomplete_samples, 2u);
  EXPECT_EQ(c.missing_by_message[static_cast<int>(XsensMessage::kAcceleration)], 1u);
  EXPECT_EQ(c.missing_by_message[static_cast<int>(XsensMessage::kRateOfTurn)], 1u);
  // The counter jumps (1→3, 3→5) are explained by our own drops: no group was lost on the bus.
  EXPECT_EQ(c.lost_groups, 0u);
}

TEST(XsensAssembler, LostSampleTimeAttachesNothingToTheWrongGroup) {
  const XsensCanConfig cfg;
  XsensAssembler a(cfg);
  std::vector<TimedFrame> frames;
  for (uint32_t k = 0; k < 4; ++k) {
    auto t = Timed(EncodeXsensSample(MakeSample(k), cfg), k * 2'500'000LL);
    if (k == 1) t.erase(t.begin());  // SampleTime of sample 1 lost
    frames.insert(frames.end(), t.begin(), t.end());
  }
  const auto out = PushAll(a, frames);
  // Sample 0 was emitted before sample 1's frames arrived; they conflict with it and are counted.
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].sample.group_counter, 0);
  EXPECT_EQ(out[1].sample.group_counter, 2);
  EXPECT_EQ(out[1].sample.sample_time_ticks, MakeSample(2).sample_time_ticks);
  EXPECT_EQ(out[2].sample.group_counter, 3);
  EXPECT_GE(a.counters().conflicting_frames, 2u);  // GroupCounter, RoT, Acc differ (status equal)
  EXPECT_EQ(a.counters().lost_groups, 1u);         // counter 0 → 2
}

TEST(XsensAssembler, DuplicatedFramesAreIgnoredAndCounted) {
  const XsensCanConfig cfg;
  XsensAssembler a(cfg);
  std::vector<TimedFrame> frames;
  for (uint32_t k = 0; k < 5; ++k) {
    auto t = Timed(EncodeXsensSample(MakeSample(k), cfg), k * 2'500'000LL);
    if (k == 1) t.insert(t.begin() + 1, t[0]);  // SampleTime twice
    if (k == 3) t.push_back(t[4]);              // Acceleration twice (after completion)
    if (k == 4) t.insert(t.begin() + 3, t[2]);  // StatusWord twice (before completion)
    frames.insert(frames.end(), t.begin(), t.end());
  }
  const auto out = PushAll(a, frames);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(a.counters().duplicate_frames, 3u);
  EXPECT_EQ(a.counters().conflicting_frames, 0u);
}

TEST(XsensAssembler, ConflictBeforeCompletionDropsTheGroup) {
  const XsensCanConfig cfg;
  XsensAssembler a(cfg);
  auto t0 = Timed(EncodeXsensSample(MakeSample(0), cfg), 0);
  auto t1 = Timed(EncodeXsensSample(MakeSample(1), cfg), 2'500'000);
  auto t2 = Timed(EncodeXsensSample(MakeSample(2), cfg), 5'000'000);
  // Group 1 receives sample 7's RateOfTurn before its own: two different RateOfTurn payloads.
  auto bogus = Timed(EncodeXsensSample(MakeSample(7), cfg), 2'600'000)[3];
  t1.insert(t1.begin() + 2, bogus);
  std::vector<TimedFrame> frames = t0;
  frames.insert(frames.end(), t1.begin(), t1.end());
  frames.insert(frames.end(), t2.begin(), t2.end());
  const auto out = PushAll(a, frames);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].sample.group_counter, 0);
  EXPECT_EQ(out[1].sample.group_counter, 2);
  EXPECT_EQ(a.counters().conflicting_frames, 1u);
  EXPECT_EQ(a.counters().conflicted_samples, 1u);
}

TEST(XsensAssembler, WrongDlcUnknownIdNonDataAndOrphansAreCounted) {
  const XsensCanConfig cfg;
  XsensAssembler a(cfg);
  std::vector<TimedFrame> frames;
  auto s0 = Timed(EncodeXsensSample(MakeSample(0), cfg), 0);
  frames.push_back(s0[4]);  // Acceleration before any SampleTime: orphan
  TimedFrame unknown{0, "can0", {}};
  unknown.frame.id = 0x123;
  unknown.frame.len = 2;
  frames.push_back(unknown);
  TimedFrame err = unknown;
  err.frame.error = true;
  err.frame.id = 0x40;
  frames.push_back(err);
  TimedFrame ext = s0[4];
  ext.frame.extended = true;  // 29-bit 0x34: not ours with an 11-bit config
  frames.push_back(ext);
  frames.insert(frames.end(), s0.begin(), s0.end());
  auto s1 = Timed(EncodeXsensSample(MakeSample(1), cfg), 2'500'000);
  s1[3].frame.len = 4;  // RateOfTurn with DLC 4
  frames.insert(frames.end(), s1.begin(), s1.end());
  auto s2 = Timed(EncodeXsensSample(MakeSample(2), cfg), 5'000'000);
  frames.insert(frames.end(), s2.begin(), s2.end());
  const auto out = PushAll(a, frames);
  ASSERT_EQ(out.size(), 2u);
  const XsensCounters& c = a.counters();
  EXPECT_EQ(c.orphan_frames, 1u);
  EXPECT_EQ(c.unknown_id, 2u);
  EXPECT_EQ(c.non_data_frames, 1u);
  EXPECT_EQ(c.wrong_dlc, 1u);
  EXPECT_EQ(c.incomplete_samples, 1u);
  EXPECT_EQ(c.missing_by_message[static_cast<int>(XsensMessage::kRateOfTurn)], 1u);
}

TEST(XsensAssembler, GroupCounterJumpsWrapsRepeatsAndRestarts) {
  const XsensCanConfig cfg;
  XsensAssembler a(cfg);
  auto push_sample = [&](uint16_t counter, uint32_t ticks) {
    XsensSample s = MakeSample(0);
    s.group_counter = counter;
    s.sample_time_ticks = ticks;
    std::optional<AssembledSample> r;
    for (const auto& f : Timed(EncodeXsensSample(s, cfg), 0)) {
      if (auto o = a.Push(f)) r = o;
    }
    return r.has_value();
  };
  EXPECT_TRUE(push_sample(65534, 100));
  EXPECT_TRUE(push_sample(65535, 125));
  EXPECT_TRUE(push_sample(0, 150));  // wrap: consecutive
  EXPECT_EQ(a.counters().lost_groups, 0u);
  EXPECT_TRUE(push_sample(4, 250));  // 1, 2, 3 never arrived
  EXPECT_EQ(a.counters().lost_groups, 3u);
  EXPECT_FALSE(push_sample(4, 275));  // same counter again: duplicate group, dropped
  EXPECT_EQ(a.counters().duplicate_groups, 1u);
  EXPECT_TRUE(push_sample(0, 10));  // sensor restart
  EXPECT_EQ(a.counters().counter_restarts, 1u);
  EXPECT_EQ(a.counters().lost_groups, 3u);
}

TEST(XsensAssembler, OptionalMessagesAreRequiredWhenConfigured) {
  XsensCanConfig cfg;
  cfg.temperature_id = 0x051;
  XsensAssembler a(cfg);
  XsensSample s = MakeSample(0);
  // No temperature in the sample: its frame is never sent, so the group never completes.
  auto out = PushAll(a, Timed(EncodeXsensSample(s, cfg), 0));
  EXPECT_TRUE(out.empty());
  s = MakeSample(1);
  s.temperature_degc = 35.0;
  out = PushAll(a, Timed(EncodeXsensSample(s, cfg), 2'500'000));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(*out[0].sample.temperature_degc, 35.0);
  EXPECT_EQ(a.counters().incomplete_samples, 1u);
  EXPECT_EQ(a.counters().missing_by_message[static_cast<int>(XsensMessage::kTemperature)], 1u);
}

TEST(XsensAssembler, FlushCountsTheOpenIncompleteGroup) {
  const XsensCanConfig cfg;
  XsensAssembler a(cfg);
  auto t = Timed(EncodeXsensSample(MakeSample(0), cfg), 0);
  t.pop_back();
  EXPECT_TRUE(PushAll(a, t).empty());
  a.Flush();
  EXPECT_EQ(a.counters().incomplete_samples, 1u);
}

}  // namespace
}  // namespace roamer::can
