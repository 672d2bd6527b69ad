// The recorder's per-topic table and CDR codec, without DDS: the bytes are Fast DDS' wire format
// (encapsulation CDR_LE), decode back to the same values, and bad bytes are errors.
#include <gtest/gtest.h>

#include "roamer/mcap/idl_resolve.h"
#include "roamer_msgs/EstimatorStatusPubSubTypes.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "topic_registry.h"

using namespace roamer;

TEST(TopicRegistry, EightTopicsWithFlattenedSchemas) {
  ASSERT_EQ(record::KnownTopics().size(), 8u);
  const record::TopicInfo* imu = record::FindTopic("roamer/imu");
  ASSERT_NE(imu, nullptr);
  EXPECT_EQ(imu->type_name, "roamer::msg::Imu");
  EXPECT_EQ(record::FindTopic("roamer/state_smoothed")->type_name, "roamer::msg::State");
  EXPECT_EQ(record::FindTopic("roamer/health")->type_name, "roamer::msg::ServiceHealth");
  EXPECT_EQ(record::FindTopic("roamer/estimator_status")->type_name, "roamer::msg::EstimatorStatus");
  EXPECT_EQ(record::FindTopic("nope"), nullptr);
  for (const auto& t : record::KnownTopics()) {
    auto text = record::SchemaText(t);
    ASSERT_TRUE(text) << t.topic << ": " << text.reason;
    EXPECT_EQ(text->find("#include"), std::string::npos);
    // The embedded text is the source file's, flattened.
    auto from_disk = mcap::ResolveIdlIncludes(
        t.idl_file, mcap::DirectoryIdlLoader(std::string(ROAMER_SOURCE_DIR) + "/idl"));
    ASSERT_TRUE(from_disk);
    EXPECT_EQ(*text, *from_disk) << t.topic;
    // The schema name's last component is a struct of the text.
    const std::string leaf = t.type_name.substr(t.type_name.rfind(':') + 1);
    EXPECT_NE(text->find("struct " + leaf + " {"), std::string::npos) << t.type_name;
  }
}

TEST(CdrCodec, ImuRoundTripWithEncapsulationHeader) {
  msg::Imu m;
  m.header().stamp_ns(123456789012345LL);
  m.header().seq(42);
  m.header().frame_id("imu");
  m.accel_mps2({1.5, -2.5, 9.81});
  auto cdr = record::EncodeCdr<msg::ImuPubSubType>(m);
  ASSERT_TRUE(cdr) << cdr.reason;
  ASSERT_GE(cdr->size(), 4u);
  EXPECT_EQ((*cdr)[0], 0x00);  // CDR_LE encapsulation
  EXPECT_EQ((*cdr)[1], 0x01);
  msg::Imu back;
  ASSERT_TRUE(record::DecodeCdr<msg::ImuPubSubType>(cdr->data(), cdr->size(), &back));
  EXPECT_EQ(back.header().stamp_ns(), 123456789012345LL);
  EXPECT_EQ(back.header().seq(), 42u);
  EXPECT_EQ(back.header().frame_id(), "imu");
  EXPECT_EQ(back.accel_mps2()[2], 9.81);
  // The type-erased entry points agree.
  auto via_table = record::FindTopic("roamer/imu")->encode(&m);
  ASSERT_TRUE(via_table);
  EXPECT_EQ(*via_table, *cdr);
  EXPECT_TRUE(record::FindTopic("roamer/imu")->validate(cdr->data(), cdr->size()));
}

TEST(CdrCodec, EstimatorStatusRoundTrip) {
  msg::EstimatorStatus m;
  m.header().stamp_ns(5);
  m.degradation(msg::DEGRADATION_SKIP_SOLVES);
  msg::SensorFusion radar;
  radar.sensor("radar");
  radar.test_ratio(1.25f);
  radar.rejected(7);
  m.sensors().push_back(radar);
  m.behind_s(0.5f);
  m.calibration_flags(msg::CALIBRATION_RADAR_TIME_OFFSET | msg::CALIBRATION_RADAR_YAW_HELD);
  m.radar_time_offset_s(0.025f);
  m.radar_rotation_z_rad(0.035f);
  m.lidar_time_offset_sigma_s(0.002f);
  auto cdr = record::FindTopic("roamer/estimator_status")->encode(&m);
  ASSERT_TRUE(cdr) << cdr.reason;
  msg::EstimatorStatus back;
  ASSERT_TRUE(record::DecodeCdr<msg::EstimatorStatusPubSubType>(cdr->data(), cdr->size(), &back));
  ASSERT_EQ(back.sensors().size(), 1u);
  EXPECT_EQ(back.sensors()[0].sensor(), "radar");
  EXPECT_EQ(back.sensors()[0].test_ratio(), 1.25f);
  EXPECT_EQ(back.sensors()[0].rejected(), 7u);
  EXPECT_EQ(back.degradation(), msg::DEGRADATION_SKIP_SOLVES);
  EXPECT_EQ(back.behind_s(), 0.5f);
  EXPECT_EQ(back.calibration_flags(), msg::CALIBRATION_RADAR_TIME_OFFSET | msg::CALIBRATION_RADAR_YAW_HELD);
  EXPECT_EQ(back.radar_time_offset_s(), 0.025f);
  EXPECT_EQ(back.radar_rotation_z_rad(), 0.035f);
  EXPECT_EQ(back.lidar_time_offset_sigma_s(), 0.002f);
  EXPECT_FALSE(record::FindTopic("roamer/estimator_status")->validate(cdr->data(), 3));
}

TEST(CdrCodec, TruncatedOrForeignBytesAreErrorsNotCrashes) {
  msg::ServiceHealth h;
  h.service("radar_driver");
  msg::Counter c;
  c.name("rx_frames");
  c.value(5);
  h.counters({c, c, c});
  auto cdr = record::EncodeCdr<msg::ServiceHealthPubSubType>(h);
  ASSERT_TRUE(cdr);
  const auto* info = record::FindTopic("roamer/health");
  for (size_t n = 0; n < cdr->size(); ++n)
    EXPECT_FALSE(info->validate(cdr->data(), n)) << "prefix of " << n << " bytes decoded";
  std::vector<uint8_t> foreign = *cdr;
  foreign[1] = 0x07;  // not a plain CDR encapsulation
  EXPECT_FALSE(info->validate(foreign.data(), foreign.size()));
  // Huge lengths (string or sequence) at every aligned position: an error or a decode, never a
  // crash, a huge allocation or a read past the end (valgrind-clean).
  int rejected = 0;
  for (size_t at = 4; at + 4 <= cdr->size(); at += 4) {
    std::vector<uint8_t> bad = *cdr;
    bad[at] = 0xF0;
    bad[at + 1] = bad[at + 2] = bad[at + 3] = 0xFF;
    if (!info->validate(bad.data(), bad.size())) ++rejected;
  }
  EXPECT_GT(rejected, 0);
}
