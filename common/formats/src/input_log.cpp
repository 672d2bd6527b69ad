#include "roamer/formats/input_log.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace roamer::formats {

namespace {

void Put(std::string* s, double v) {
  char b[40];
  std::snprintf(b, sizeof b, " %.17g", v);
  *s += b;
}
void Put(std::string* s, int64_t v) { *s += " " + std::to_string(v); }
// Position then the rotation matrix row-major: a quaternion would not round-trip bit-exactly.
void PutPose(std::string* s, const Pose3& T) {
  for (int k = 0; k < 3; ++k) Put(s, T.p[k]);
  for (int k = 0; k < 9; ++k) Put(s, T.R(k / 3, k % 3));
}

struct Fields {
  std::vector<std::string> f;
  size_t i = 1;
  bool ok = true;
  double D() {
    if (i >= f.size()) { ok = false; return 0.0; }
    char* end = nullptr;
    const double v = std::strtod(f[i].c_str(), &end);
    if (*end) ok = false;
    ++i;
    return v;
  }
  int64_t L() {
    if (i >= f.size()) { ok = false; return 0; }
    char* end = nullptr;
    const long long v = std::strtoll(f[i].c_str(), &end, 10);
    if (*end) ok = false;
    ++i;
    return v;
  }
  Pose3 Pose() {
    Pose3 T;
    for (int k = 0; k < 3; ++k) T.p[k] = D();
    for (int k = 0; k < 9; ++k) T.R(k / 3, k % 3) = D();
    return T;
  }
};

}  // namespace

std::string FormatInputEvent(const InputEvent& e) {
  std::string s;
  if (const auto* m = std::get_if<ImuSample>(&e)) {
    s = "I";
    Put(&s, m->stamp_ns);
    Put(&s, static_cast<int64_t>(m->seq));
    for (int k = 0; k < 3; ++k) Put(&s, m->accel_mps2[k]);
    for (int k = 0; k < 3; ++k) Put(&s, m->gyro_radps[k]);
    Put(&s, static_cast<int64_t>(m->status));
  } else if (const auto* m = std::get_if<LidarOdometryMeasurement>(&e)) {
    s = "L";
    Put(&s, m->stamp_prev_ns);
    Put(&s, m->stamp_ns);
    Put(&s, static_cast<int64_t>(m->seq));
    Put(&s, static_cast<int64_t>(m->chain_id));
    PutPose(&s, m->T_prev_curr);
    for (int k = 0; k < 36; ++k) Put(&s, m->covariance(k / 6, k % 6));
    Put(&s, static_cast<double>(m->quality));
  } else if (const auto* m = std::get_if<RadarVelocityMeasurement>(&e)) {
    s = "R";
    Put(&s, m->stamp_ns);
    Put(&s, static_cast<int64_t>(m->seq));
    for (double v : {m->azimuth_rad, m->elevation_rad, m->radial_speed_mps, m->forward_speed_mps}) Put(&s, v);
    Put(&s, static_cast<int64_t>(m->doppler_bin));
    Put(&s, static_cast<int64_t>(m->votes));
    Put(&s, static_cast<int64_t>(m->pixels_with_detections));
    Put(&s, static_cast<int64_t>(m->valid));
    Put(&s, static_cast<int64_t>(m->reason));
  } else if (const auto* m = std::get_if<SensorStatusEvent>(&e)) {
    s = "A";
    Put(&s, static_cast<int64_t>(m->kind));
    Put(&s, static_cast<int64_t>(m->value));
    Put(&s, m->stamp_ns);
  } else if (const auto* m = std::get_if<PriorStateEvent>(&e)) {
    s = "P";
    Put(&s, m->stamp_ns);
    PutPose(&s, m->T_world_imu);
    for (const Vec3* v : {&m->v_world_mps, &m->accel_bias_mps2, &m->gyro_bias_radps})
      for (int k = 0; k < 3; ++k) Put(&s, (*v)[k]);
    Put(&s, m->gravity_mps2);
    for (int k = 0; k < 36; ++k) Put(&s, m->pose_covariance_rot_pos(k / 6, k % 6));
    for (int k = 0; k < 9; ++k) Put(&s, m->velocity_covariance_world(k / 3, k % 3));
  } else if (const auto* m = std::get_if<LoadEvent>(&e)) {
    s = "D";
    Put(&s, static_cast<int64_t>(m->backlog));
    Put(&s, m->behind_s);
  }
  return s;
}

Status ParseInputEvent(const std::string& line, InputEvent* out) {
  Fields f;
  std::istringstream is(line);
  std::string tok;
  while (is >> tok) f.f.push_back(tok);
  if (f.f.empty()) return Status::Error("empty line");
  const std::string& t = f.f[0];
  if (t == "I") {
    if (f.f.size() != 10) return Status::Error("I: expected 10 fields");
    ImuSample m;
    m.stamp_ns = f.L();
    m.seq = static_cast<uint32_t>(f.L());
    for (int k = 0; k < 3; ++k) m.accel_mps2[k] = f.D();
    for (int k = 0; k < 3; ++k) m.gyro_radps[k] = f.D();
    m.status = static_cast<uint32_t>(f.L());
    *out = m;
  } else if (t == "L") {
    if (f.f.size() != 1 + 4 + 12 + 36 + 1) return Status::Error("L: expected 54 fields");
    LidarOdometryMeasurement m;
    m.stamp_prev_ns = f.L();
    m.stamp_ns = f.L();
    m.seq = static_cast<uint32_t>(f.L());
    m.chain_id = static_cast<uint32_t>(f.L());
    m.T_prev_curr = f.Pose();
    for (int k = 0; k < 36; ++k) m.covariance(k / 6, k % 6) = f.D();
    m.quality = static_cast<float>(f.D());
    *out = m;
  } else if (t == "R") {
    if (f.f.size() != 12) return Status::Error("R: expected 12 fields");
    RadarVelocityMeasurement m;
    m.stamp_ns = f.L();
    m.seq = static_cast<uint32_t>(f.L());
    m.azimuth_rad = f.D();
    m.elevation_rad = f.D();
    m.radial_speed_mps = f.D();
    m.forward_speed_mps = f.D();
    m.doppler_bin = static_cast<int32_t>(f.L());
    m.votes = static_cast<uint16_t>(f.L());
    m.pixels_with_detections = static_cast<uint16_t>(f.L());
    m.valid = f.L() != 0;
    m.reason = static_cast<RadarRejectReason>(f.L());
    *out = m;
  } else if (t == "A") {
    if (f.f.size() != 4) return Status::Error("A: expected 4 fields");
    SensorStatusEvent m;
    const int64_t kind = f.L();
    if (kind < 0 || kind > 2) return Status::Error("A: unknown kind");
    m.kind = static_cast<SensorStatusEvent::Kind>(kind);
    m.value = f.L() != 0;
    m.stamp_ns = f.L();
    *out = m;
  } else if (t == "P") {
    if (f.f.size() != 1 + 1 + 12 + 9 + 1 + 36 + 9) return Status::Error("P: expected 69 fields");
    PriorStateEvent m;
    m.stamp_ns = f.L();
    m.T_world_imu = f.Pose();
    for (Vec3* v : {&m.v_world_mps, &m.accel_bias_mps2, &m.gyro_bias_radps})
      for (int k = 0; k < 3; ++k) (*v)[k] = f.D();
    m.gravity_mps2 = f.D();
    for (int k = 0; k < 36; ++k) m.pose_covariance_rot_pos(k / 6, k % 6) = f.D();
    for (int k = 0; k < 9; ++k) m.velocity_covariance_world(k / 3, k % 3) = f.D();
    *out = m;
  } else if (t == "D") {
    if (f.f.size() != 3) return Status::Error("D: expected 3 fields");
    LoadEvent m;
    const int64_t backlog = f.L();
    if (backlog < 0 || backlog > 0xffffffffLL) return Status::Error("D: backlog out of range");
    m.backlog = static_cast<uint32_t>(backlog);
    m.behind_s = f.D();
    if (f.ok && !(m.behind_s >= 0.0 && m.behind_s < 1e9)) return Status::Error("D: behind_s out of range");
    *out = m;
  } else {
    return Status::Error("unknown event type '" + t + "'");
  }
  if (!f.ok) return Status::Error("malformed number in '" + t + "' event");
  return Status::Ok();
}

Status InputLogWriter::Open(const std::string& path) {
  out_.open(path);
  if (!out_) return Status::Error(path + ": cannot open for writing");
  return Status::Ok();
}
void InputLogWriter::Write(const InputEvent& e) {
  if (out_.is_open()) out_ << FormatInputEvent(e) << '\n';
}
void InputLogWriter::Close() {
  if (out_.is_open()) out_.close();
}

}  // namespace roamer::formats
