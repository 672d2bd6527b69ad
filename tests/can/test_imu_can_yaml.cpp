// Loader of config/imu_can_reader.yaml: round trip against the committed file and a fixture, and
// clear errors naming the key for bad files.
#include <gtest/gtest.h>

#include "roamer/config/imu_can_yaml.h"

namespace roamer::config {
namespace {

const char* kFixture = R"(
source: candump
xsens:
  extended_id: true
  ids:
    sample_time: 0x18FF0005
    group_counter: 0x18FF0006
    status_word: 0x18FF0011
    rate_of_turn: 0x18FF0032
    acceleration: 419364916
    temperature: 0x18FF0051
  accel_lsb_mps2: 0.001
  gyro_lsb_radps: 0.0005
  temperature_lsb_degc: 0.01
  sample_time_tick_s: 1.0e-4
  output_rate_hz: 200.0
clock:
  window_s: 10.0
  latency_s: 0.0005
socketcan:
  interface: vcan3
candump:
  path: /tmp/x.candump
  rate_factor: 0.0
  start_offset_s: 2.5
  stop_at_end: false
)";

TEST(ImuCanYaml, CommittedFileLoadsWithTheDocumentedDefaults) {
  const ImuCanReaderParams p =
      LoadImuCanReaderFile(std::string(ROAMER_CONFIG_DIR) + "/imu_can_reader.yaml");
  const can::XsensCanConfig d;
  EXPECT_EQ(p.source, config::ImuSource::kSocketCan);
  EXPECT_EQ(p.xsens.sample_time_id, d.sample_time_id);
  EXPECT_EQ(p.xsens.group_counter_id, d.group_counter_id);
  EXPECT_EQ(p.xsens.status_word_id, d.status_word_id);
  EXPECT_EQ(p.xsens.rate_of_turn_id, d.rate_of_turn_id);
  EXPECT_EQ(p.xsens.acceleration_id, d.acceleration_id);
  EXPECT_FALSE(p.xsens.delta_v_id || p.xsens.delta_q_id || p.xsens.free_acceleration_id ||
               p.xsens.temperature_id);
  EXPECT_EQ(p.xsens.accel_lsb_mps2, d.accel_lsb_mps2);
  EXPECT_EQ(p.xsens.gyro_lsb_radps, d.gyro_lsb_radps);
  EXPECT_EQ(p.xsens.sample_time_tick_s, d.sample_time_tick_s);
  EXPECT_EQ(p.xsens.output_rate_hz, d.output_rate_hz);
  EXPECT_EQ(p.clock.window_s, can::SensorClockParams{}.window_s);
  EXPECT_EQ(p.socketcan.interface, "can0");
  EXPECT_EQ(p.socketcan.ids.size(), 5u);
  EXPECT_TRUE(p.stop_at_end);
}

TEST(ImuCanYaml, FixtureRoundTrip) {
  const ParamReader r = ParamReader::FromString(kFixture, "fixture");
  const ImuCanReaderParams p = LoadImuCanReader(r);
  r.Finish();
  EXPECT_EQ(p.source, config::ImuSource::kCandump);
  EXPECT_TRUE(p.xsens.extended_id);
  EXPECT_EQ(p.xsens.sample_time_id, 0x18FF0005u);
  EXPECT_EQ(p.xsens.acceleration_id, 419364916u);
  ASSERT_TRUE(p.xsens.temperature_id);
  EXPECT_EQ(*p.xsens.temperature_id, 0x18FF0051u);
  EXPECT_FALSE(p.xsens.delta_v_id);
  EXPECT_EQ(p.xsens.temperature_lsb_degc, 0.01);
  EXPECT_EQ(p.xsens.output_rate_hz, 200.0);
  EXPECT_EQ(p.clock.window_s, 10.0);
  EXPECT_EQ(p.clock.latency_s, 0.0005);
  EXPECT_EQ(p.socketcan.interface, "vcan3");
  EXPECT_TRUE(p.socketcan.extended_ids);
  EXPECT_EQ(p.socketcan.ids.size(), 6u);
  EXPECT_EQ(p.candump.path, "/tmp/x.candump");
  EXPECT_EQ(p.candump.rate_factor, 0.0);
  EXPECT_EQ(p.candump.start_offset_s, 2.5);
  EXPECT_FALSE(p.stop_at_end);
  // Every effective value is listed for the start-up log.
  const std::string eff = FormatEffective(r);
  EXPECT_NE(eff.find("xsens.ids.sample_time"), std::string::npos) << eff;
  EXPECT_NE(eff.find("clock.bin_s"), std::string::npos) << eff;
}

std::string ErrorOf(const std::string& yaml) {
  try {
    const ParamReader r = ParamReader::FromString(yaml, "bad.yaml");
    LoadImuCanReader(r);
    r.Finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(ImuCanYaml, BadFilesNameTheKey) {
  EXPECT_EQ(ErrorOf(kFixture), "");
  std::string e = ErrorOf(Replace(kFixture, "  window_s: 10.0", "  window_sec: 10.0"));
  EXPECT_NE(e.find("clock.window_sec"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "sample_time: 0x18FF0005", "sample_time: 0xZZ"));
  EXPECT_NE(e.find("xsens.ids.sample_time"), std::string::npos) << e;
  EXPECT_NE(e.find("0xZZ"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "extended_id: true", "extended_id: false"));  // ids > 11 bits
  EXPECT_NE(e.find("xsens"), std::string::npos) << e;
  EXPECT_NE(e.find("11-bit"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "source: candump", "source: serial"));
  EXPECT_NE(e.find("'source'"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "  rate_factor: 0.0", "  rate_factor: -1.0"));
  EXPECT_NE(e.find("rate_factor"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "  output_rate_hz: 200.0\n", ""));
  EXPECT_NE(e.find("xsens.output_rate_hz"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "  latency_s: 0.0005", "  latency_s: 5"));
  EXPECT_NE(e.find("latency_s"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "sample_time: 0x18FF0005", "sample_time: -5"));
  EXPECT_NE(e.find("key 'xsens.ids.sample_time': expected a CAN id"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "sample_time: 0x18FF0005", "sample_time: 0x20000000"));  // 30 bits
  EXPECT_NE(e.find("key 'xsens.ids.sample_time'"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "temperature: 0x18FF0051", "temperature: 0x18FF0011"));
  EXPECT_NE(e.find("key 'xsens.ids.temperature': 0x18FF0011 is also ids.status_word"), std::string::npos) << e;
}

// GIVEN CAN ids in either notation, and an optional id stated as none WHEN loaded THEN the same
// ids; the effective values keep the file's text.
TEST(ImuCanYaml, CanIdsInHexOrDecimal) {
  const ParamReader r = ParamReader::FromString(Replace(kFixture, "temperature: 0x18FF0051", "temperature: none"), "f.yaml");
  const ImuCanReaderParams p = LoadImuCanReader(r);
  EXPECT_EQ(p.xsens.acceleration_id, 0x18FF0034u);  // written as 419364916
  EXPECT_EQ(p.xsens.sample_time_id, 0x18FF0005u);
  EXPECT_FALSE(p.xsens.temperature_id.has_value());
  EXPECT_EQ(p.socketcan.ids.size(), 5u);
  const std::string eff = FormatEffective(r);
  EXPECT_NE(eff.find("xsens.ids.sample_time = '0x18FF0005'"), std::string::npos) << eff;
}

}  // namespace
}  // namespace roamer::config
