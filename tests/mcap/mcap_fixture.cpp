// mcap_fixture OUT.mcap OUT_expected.json
// Writes a small recording of all seven ROAMER topics exactly as roamer_record does (omgidl
// schemas from the embedded IDL, Fast DDS CDR payloads), without DDS, and a JSON list of the field
// values each message must decode to. tests/mcap/js/check_mcap.js decodes the file with Foxglove's
// own libraries (@mcap/core, @foxglove/omgidl-parser, @foxglove/omgidl-serialization) and
// compares; the DDS round-trip test replays it and compares the recording with it.
#include <cinttypes>
#include <fstream>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "roamer/mcap/writer.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"
#include "roamer_msgs/RadarVelocityPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"
#include "topic_registry.h"

using namespace roamer;
using namespace roamer::msg;

namespace {

struct Field {
  std::string path, kind, value;  // kind: int, float, str
};

std::string Int(int64_t v) { return std::to_string(v); }
std::string Uint(uint64_t v) { return std::to_string(v); }
std::string Flt(double v) {
  char b[40];
  std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}

void SetHeader(MessageHeader* h, int64_t stamp, uint32_t seq, const char* frame,
               std::vector<Field>* f) {
  h->stamp_ns(stamp);
  h->publish_stamp_ns(stamp + 250000);
  h->seq(seq);
  h->frame_id(frame);
  f->push_back({"header.stamp_ns", "int", Int(stamp)});
  f->push_back({"header.publish_stamp_ns", "int", Int(stamp + 250000)});
  f->push_back({"header.seq", "int", Uint(seq)});
  f->push_back({"header.frame_id", "str", frame});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: mcap_fixture OUT.mcap OUT_expected.json\n");
    return 2;
  }
  mcap::WriterOptions wo;
  wo.chunk_size_bytes = 2048;  // several chunks even for this small file
  auto w = mcap::McapWriter::OpenFile(argv[1], wo);
  if (!w) {
    std::fprintf(stderr, "%s\n", w.reason.c_str());
    return 1;
  }
  std::map<std::string, uint16_t> schema_ids, channel_ids;
  for (const auto& t : record::KnownTopics()) {
    if (!schema_ids.count(t.type_name)) {
      auto text = record::SchemaText(t);
      if (!text) {
        std::fprintf(stderr, "%s\n", text.reason.c_str());
        return 1;
      }
      schema_ids[t.type_name] = *(*w)->AddSchema(t.type_name, "omgidl", *text);
    }
    channel_ids[t.topic] = *(*w)->AddChannel(schema_ids[t.type_name], t.topic, "cdr");
  }
  // The expected decodings; 64-bit times as strings (JavaScript numbers hold 53 bits).
  nlohmann::json expected = nlohmann::json::array();
  const int64_t t0 = 1765700000000000000LL;
  auto emit = [&](const std::string& topic, const void* msg, int64_t stamp, uint32_t seq,
                  int64_t log_time, const std::vector<Field>& fields) {
    const record::TopicInfo* info = record::FindTopic(topic);
    auto cdr = info->encode(msg);
    if (!cdr) {
      std::fprintf(stderr, "%s: %s\n", topic.c_str(), cdr.reason.c_str());
      std::exit(1);
    }
    mcap::OutgoingMessage m{
        channel_ids[topic],           seq,         static_cast<uint64_t>(log_time),
        static_cast<uint64_t>(stamp), cdr->data(), cdr->size()};
    if (!(*w)->WriteMessage(m)) std::exit(1);
    nlohmann::json entry = {{"topic", topic},
                            {"log_time", std::to_string(log_time)},
                            {"publish_time", std::to_string(stamp)},
                            {"sequence", seq},
                            {"fields", nlohmann::json::array()}};
    for (const Field& field : fields) entry["fields"].push_back({field.path, field.kind, field.value});
    expected.push_back(std::move(entry));
  };

  for (uint32_t i = 0; i < 6; ++i) {
    const int64_t stamp = t0 + i * 2500000LL;
    const int64_t log_time = stamp + 400000;
    {
      Imu m;
      std::vector<Field> f;
      SetHeader(&m.header(), stamp, i, "imu", &f);
      m.accel_mps2({0.1 * i, -0.25, 9.80665});
      m.gyro_radps({0.01, -0.02 * i, 1e-9});
      m.sensor_sample_time(100000 + i);
      m.status(0x80000005u);
      for (int k = 0; k < 3; ++k) {
        f.push_back({"accel_mps2." + std::to_string(k), "float", Flt(m.accel_mps2()[k])});
        f.push_back({"gyro_radps." + std::to_string(k), "float", Flt(m.gyro_radps()[k])});
      }
      f.push_back({"sensor_sample_time", "int", Uint(100000 + i)});
      f.push_back({"status", "int", Uint(0x80000005u)});
      emit("roamer/imu", &m, stamp, i, log_time, f);
    }
    {
      RadarVelocity m;
      std::vector<Field> f;
      SetHeader(&m.header(), stamp + 1, i, "radar", &f);
      m.azimuth_rad(-0.0087 * i);
      m.elevation_rad(-0.0436);
      m.radial_speed_mps(-3.5 - 0.01 * i);
      m.forward_speed_mps(3.5 + 0.01 * i);
      m.doppler_bin(i % 2 ? -1 : 17);
      m.votes(static_cast<uint16_t>(9 + i));
      m.pixels_with_detections(12);
      m.valid(i % 2 == 0);
      m.reject_reason(i % 2 ? RADAR_NO_CONSENSUS : RADAR_OK);
      m.processing_time_ms(0.75f);
      f.push_back({"azimuth_rad", "float", Flt(m.azimuth_rad())});
      f.push_back({"radial_speed_mps", "float", Flt(m.radial_speed_mps())});
      f.push_back({"doppler_bin", "int", Int(m.doppler_bin())});
      f.push_back({"votes", "int", Uint(m.votes())});
      f.push_back({"valid", "bool", m.valid() ? "true" : "false"});
      f.push_back({"reject_reason", "int", Uint(m.reject_reason())});
      f.push_back({"processing_time_ms", "float", Flt(0.75)});
      emit("roamer/radar_velocity", &m, stamp + 1, i, log_time + 1, f);
    }
    if (i % 2 == 0) {
      LidarOdometry m;
      std::vector<Field> f;
      SetHeader(&m.header(), stamp + 2, i / 2, "imu", &f);
      m.stamp_prev_ns(stamp - 100000000LL);
      m.chain_id(3);
      m.p_prev_curr_m({1.0, -0.5 * i, 0.01});
      m.q_prev_curr_xyzw({0.0, 0.0, 0.38268343236508978, 0.92387953251128674});
      std::array<double, 36> cov{};
      for (int k = 0; k < 6; ++k) cov[k * 7] = 1e-4 * (k + 1);
      m.covariance(cov);
      m.quality(0.5f);
      f.push_back({"stamp_prev_ns", "int", Int(stamp - 100000000LL)});
      f.push_back({"chain_id", "int", "3"});
      f.push_back({"p_prev_curr_m.1", "float", Flt(-0.5 * i)});
      f.push_back({"q_prev_curr_xyzw.3", "float", Flt(0.92387953251128674)});
      f.push_back({"covariance.35", "float", Flt(6e-4)});
      f.push_back({"quality", "float", "0.5"});
      emit("roamer/lidar_odometry", &m, stamp + 2, i / 2, log_time + 2, f);
    }
    for (const char* topic : {"roamer/state", "roamer/state_smoothed"}) {
      State m;
      std::vector<Field> f;
      SetHeader(&m.header(), stamp + 3, i, "world", &f);
      m.p_world_imu_m({10.0 + i, -20.0, 0.5});
      m.q_world_imu_xyzw({0.0, 0.0, 0.0, 1.0});
      m.v_world_mps({5.0, 0.1 * i, 0.0});
      m.v_body_mps({5.0, 0.1 * i, -0.01});
      m.mode(MODE_LRI);
      m.flags(STATE_FLAG_LIDAR_DROPOUT | STATE_FLAG_SMOOTHED);
      std::array<double, 9> vc{};
      vc[8] = 0.25;
      m.velocity_covariance(vc);
      f.push_back({"p_world_imu_m.0", "float", Flt(10.0 + i)});
      f.push_back({"v_body_mps.1", "float", Flt(0.1 * i)});
      f.push_back({"v_body_mps.2", "float", Flt(-0.01)});
      f.push_back({"velocity_covariance.8", "float", "0.25"});
      f.push_back({"mode", "int", Uint(MODE_LRI)});
      f.push_back({"flags", "int", Uint(STATE_FLAG_LIDAR_DROPOUT | STATE_FLAG_SMOOTHED)});
      emit(topic, &m, stamp + 3, i, log_time + 3, f);
    }
    {
      SensorStatus m;
      std::vector<Field> f;
      SetHeader(&m.header(), stamp + 4, i, "", &f);
      SensorState a;
      a.sensor("lidar");
      a.state(SENSOR_DROPOUT);
      a.since_ns(stamp - 500000000LL);
      a.reason("no scan for 0.5 s");
      a.rate_hz(0.0f);
      a.staleness_s(0.5f);
      SensorState b;
      b.sensor("radar");
      b.state(SENSOR_OK);
      b.rate_hz(62.5f);
      m.sensors({a, b});
      f.push_back({"sensors.0.sensor", "str", "lidar"});
      f.push_back({"sensors.0.state", "int", Uint(SENSOR_DROPOUT)});
      f.push_back({"sensors.0.since_ns", "int", Int(stamp - 500000000LL)});
      f.push_back({"sensors.0.reason", "str", "no scan for 0.5 s"});
      f.push_back({"sensors.0.staleness_s", "float", "0.5"});
      f.push_back({"sensors.1.sensor", "str", "radar"});
      f.push_back({"sensors.1.rate_hz", "float", "62.5"});
      emit("roamer/sensor_status", &m, stamp + 4, i, log_time + 4, f);
    }
    {
      ServiceHealth m;
      std::vector<Field> f;
      SetHeader(&m.header(), stamp + 5, i, "", &f);
      m.service("radar_driver");
      m.pid(4242);
      m.state(SERVICE_RUNNING);
      m.detail("");
      m.uptime_s(12.5 + i);
      Rate r;
      r.name("beam_hz");
      r.hz(63.25f);
      m.rates({r});
      Counter c1, c2;
      c1.name("rx_frames");
      c1.value(1000000000000ull + i);
      c2.name("beams_rejected_no_consensus");
      c2.value(7);
      m.counters({c1, c2});
      f.push_back({"service", "str", "radar_driver"});
      f.push_back({"pid", "int", "4242"});
      f.push_back({"uptime_s", "float", Flt(12.5 + i)});
      f.push_back({"rates.0.name", "str", "beam_hz"});
      f.push_back({"rates.0.hz", "float", "63.25"});
      f.push_back({"counters.0.value", "int", Uint(1000000000000ull + i)});
      f.push_back({"counters.1.name", "str", "beams_rejected_no_consensus"});
      emit("roamer/health", &m, stamp + 5, i, log_time + 5, f);
    }
  }
  std::ofstream js(argv[2]);
  js << expected.dump(2) << "\n";
  if (!js) {
    std::fprintf(stderr, "%s: cannot write\n", argv[2]);
    return 1;
  }
  if (Status s = (*w)->Close(); !s) {
    std::fprintf(stderr, "%s\n", s.reason.c_str());
    return 1;
  }
  return 0;
}
