// Definitions parsed from text, the generic codec against hand-made wire bytes (CDR alignment,
// ROS 1 packing), bounds on every count.
#include <gtest/gtest.h>

#include "roamer/bag/msg_codec.h"
#include "roamer/bag/msg_definition.h"
#include "roamer/bag/ros_types.h"

namespace roamer::bag {
namespace {

const char* kSmall =
    "# a comment\n"
    "uint8 KIND_A=1   # a constant: not on the wire\n"
    "uint8 a\n"
    "float64 b\n"
    "string s\n"
    "uint16[] v\n";

TEST(MsgDefinition, ParsesFieldsConstantsArraysAndSubDefinitions) {
  const std::string text =
      "Header header\nInner[2] pair\nint32[<=4] bounded\nstring<=8 name \"x\"\n"
      "================================================================================\n"
      "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
      "================================================================================\n"
      "MSG: test_pkg/msg/Inner\nfloat32 f\n";
  auto s = MessageSchema::Parse("test_pkg/msg/Outer", text, Dialect::kRos2);
  ASSERT_TRUE(s) << s.reason;
  EXPECT_EQ(s->top(), "test_pkg/Outer");
  const MessageDef& top = s->Top();
  ASSERT_EQ(top.fields.size(), 4u);
  EXPECT_EQ(top.fields[0].type, "std_msgs/Header");
  EXPECT_EQ(top.fields[1].type, "test_pkg/Inner");  // resolved in the referring package
  EXPECT_TRUE(top.fields[1].is_fixed_array);
  EXPECT_EQ(top.fields[1].fixed_size, 2u);
  EXPECT_EQ(top.fields[2].upper_bound, 4u);
  EXPECT_EQ(top.fields[3].primitive, Primitive::kString);  // default value ignored
  EXPECT_NE(s->Find("builtin_interfaces/Time"), nullptr);
}

TEST(MsgDefinition, UnknownTypeAndRecursionAreErrors) {
  auto a = MessageSchema::Parse("p/A", "Missing m\n", Dialect::kRos1);
  ASSERT_FALSE(a);
  EXPECT_NE(a.reason.find("Missing"), std::string::npos) << a.reason;
  auto b = MessageSchema::Parse("p/A", "B b\n===\nMSG: p/B\nA a\n", Dialect::kRos1);
  ASSERT_FALSE(b);
  EXPECT_NE(b.reason.find("recursive"), std::string::npos) << b.reason;
}

// CDR: primitives aligned to their size from the byte after the 4-byte encapsulation header.
TEST(MsgCodec, CdrMatchesHandMadeBytesWithAlignment) {
  auto s = MessageSchema::Parse("p/Small", kSmall, Dialect::kRos2);
  ASSERT_TRUE(s) << s.reason;
  const std::vector<uint8_t> wire = {
      0x00, 0x01, 0x00, 0x00,                          // encapsulation CDR_LE
      0x07, 0, 0, 0, 0, 0, 0, 0,                       // a, 7 bytes of padding to 8
      0, 0, 0, 0, 0, 0, 0xF8, 0x3F,                    // b = 1.5
      3, 0, 0, 0, 'h', 'i', 0,                         // s = "hi" (length includes the NUL)
      0,                                               // pad to 4
      2, 0, 0, 0, 0x34, 0x12, 0xCD, 0xAB};             // v = {0x1234, 0xABCD}
  auto v = DecodeMessage(*s, WireFormat::kCdr, wire.data(), wire.size());
  ASSERT_TRUE(v) << v.reason;
  EXPECT_EQ(v->Get("a")->u, 7u);
  EXPECT_EQ(v->Get("b")->f, 1.5);
  EXPECT_EQ(v->Get("s")->s, "hi");
  ASSERT_EQ(v->Get("v")->items.size(), 2u);
  EXPECT_EQ(v->Get("v")->items[1].u, 0xABCDu);
  std::vector<uint8_t> back;
  ASSERT_TRUE(EncodeMessage(*s, WireFormat::kCdr, *v, &back));
  EXPECT_EQ(back, wire);
}

TEST(MsgCodec, Ros1IsPackedWithoutNul) {
  auto s = MessageSchema::Parse("p/Small", kSmall, Dialect::kRos1);
  ASSERT_TRUE(s) << s.reason;
  const std::vector<uint8_t> wire = {0x07, 0, 0, 0, 0, 0, 0, 0xF8, 0x3F, 2, 0, 0, 0, 'h', 'i',
                                     2,    0, 0, 0, 0x34, 0x12, 0xCD, 0xAB};
  auto v = DecodeMessage(*s, WireFormat::kRos1, wire.data(), wire.size());
  ASSERT_TRUE(v) << v.reason;
  EXPECT_EQ(v->Get("s")->s, "hi");
  std::vector<uint8_t> back;
  ASSERT_TRUE(EncodeMessage(*s, WireFormat::kRos1, *v, &back));
  EXPECT_EQ(back, wire);
}

TEST(MsgCodec, CountsAndLengthsAreBoundedByTheBytesLeft) {
  auto s = MessageSchema::Parse("p/Small", kSmall, Dialect::kRos1);
  ASSERT_TRUE(s);
  std::vector<uint8_t> wire = {0x07, 0, 0, 0, 0, 0, 0, 0xF8, 0x3F, 0xFF, 0xFF, 0xFF, 0x7F, 'h', 'i'};
  auto v = DecodeMessage(*s, WireFormat::kRos1, wire.data(), wire.size());
  ASSERT_FALSE(v);
  EXPECT_NE(v.reason.find("field 's'"), std::string::npos) << v.reason;
  // Every truncation of a valid message is an error, never a crash.
  const std::vector<uint8_t> ok = {0x07, 0, 0, 0, 0, 0, 0, 0xF8, 0x3F, 2, 0, 0, 0, 'h', 'i', 2, 0, 0, 0, 1, 0, 2, 0};
  for (size_t n = 0; n < ok.size(); ++n) EXPECT_FALSE(DecodeMessage(*s, WireFormat::kRos1, ok.data(), n)) << n;
  EXPECT_TRUE(DecodeMessage(*s, WireFormat::kRos1, ok.data(), ok.size()));
}

TEST(RosTypes, StandardTypesRoundTripInBothWireFormats) {
  for (Dialect d : {Dialect::kRos1, Dialect::kRos2}) {
    auto def = StandardDefinition("sensor_msgs/Imu", d);
    ASSERT_TRUE(def) << def.reason;
    auto s = MessageSchema::Parse("sensor_msgs/Imu", *def, d);
    ASSERT_TRUE(s) << s.reason;
    ImuReading in;
    in.stamp_ns = 1'700'000'123'456'789LL;
    in.frame_id = "imu";
    in.angular_velocity = Vec3(0.1, -0.2, 0.3);
    in.linear_acceleration = Vec3(1.0, 2.0, 9.81);
    std::vector<uint8_t> bytes;
    const WireFormat w = d == Dialect::kRos1 ? WireFormat::kRos1 : WireFormat::kCdr;
    ASSERT_TRUE(EncodeMessage(*s, w, MakeImu(d, in, 5), &bytes));
    auto v = DecodeMessage(*s, w, bytes.data(), bytes.size());
    ASSERT_TRUE(v) << v.reason;
    auto out = ReadImu(*v);
    ASSERT_TRUE(out) << out.reason;
    EXPECT_EQ(out->stamp_ns, in.stamp_ns);
    EXPECT_EQ(out->frame_id, "imu");
    EXPECT_EQ(out->angular_velocity, in.angular_velocity);
    EXPECT_EQ(out->linear_acceleration, in.linear_acceleration);
  }
}

TEST(RosTypes, PointCloudFieldsByNameWrongNamesAndNaN) {
  const Dialect d = Dialect::kRos2;
  PointFieldNames names;
  names.doppler = "v_doppler_mps";
  names.snr = "snr_db";
  std::vector<CloudPoint> pts = {{1, 2, 3, -4, 20}, {5, 6, std::nan(""), 1, 10}, {7, 8, 9, 0.5, 12}};
  const Value cloud = MakePointCloud(d, 42, "radar", 0, pts, names);
  auto r = ReadPointCloud(cloud, names);
  ASSERT_TRUE(r) << r.reason;
  ASSERT_EQ(r->points.size(), 2u);
  EXPECT_EQ(r->non_finite, 1u);
  EXPECT_EQ(r->points[1].doppler, 0.5);
  EXPECT_EQ(r->points[0].snr, 20);
  PointFieldNames wrong = names;
  wrong.doppler = "velocity";
  auto bad = ReadPointCloud(cloud, wrong);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.reason.find("'velocity'"), std::string::npos) << bad.reason;
  EXPECT_NE(bad.reason.find("v_doppler_mps"), std::string::npos) << bad.reason;  // lists what it has
}

}  // namespace
}  // namespace roamer::bag
