#include "printers.h"

#include <cstdio>

namespace roamer::topic {

namespace {
std::string Head(const msg::MessageHeader& h) {
  char b[128];
  std::snprintf(b, sizeof b, "stamp=%.6f seq=%u frame=%s lat_ms=%.3f", h.stamp_ns() * 1e-9, h.seq(),
                h.frame_id().c_str(), (h.publish_stamp_ns() - h.stamp_ns()) * 1e-6);
  return b;
}
template <size_t N>
std::string Arr(const std::array<double, N>& a, const char* fmt = "%.4f") {
  std::string s = "[";
  char b[48];
  for (size_t i = 0; i < N; ++i) {
    std::snprintf(b, sizeof b, fmt, a[i]);
    s += (i ? ", " : "") + std::string(b);
  }
  return s + "]";
}
const char* ModeName(uint8_t m) {
  switch (m) {
    case msg::MODE_INITIALISING: return "INITIALISING";
    case msg::MODE_IMU_ONLY: return "IMU_ONLY";
    case msg::MODE_LI: return "LI";
    case msg::MODE_RI: return "RI";
    case msg::MODE_LRI: return "LRI";
  }
  return "?";
}
const char* SensorStateName(uint8_t s) {
  switch (s) {
    case msg::SENSOR_OK: return "ok";
    case msg::SENSOR_DEGRADED: return "degraded";
    case msg::SENSOR_DROPOUT: return "dropout";
    case msg::SENSOR_RECOVERING: return "recovering";
    case msg::SENSOR_UNKNOWN: return "unknown";
    case msg::SENSOR_LATE: return "late";
  }
  return "?";
}
}  // namespace

std::string Print(const msg::Imu& m) {
  return Head(m.header()) + " accel_mps2=" + Arr(m.accel_mps2()) + " gyro_radps=" + Arr(m.gyro_radps()) +
         " status=" + std::to_string(m.status());
}

std::string Print(const msg::RadarVelocity& m) {
  char b[256];
  std::snprintf(b, sizeof b, " az_deg=%.1f el_deg=%.1f v_d=%.3f v_fwd=%.3f bin=%d votes=%u px=%u valid=%d reason=%u proc_ms=%.3f",
                m.azimuth_rad() * 57.29578, m.elevation_rad() * 57.29578, m.radial_speed_mps(),
                m.forward_speed_mps(), m.doppler_bin(), m.votes(), m.pixels_with_detections(), m.valid() ? 1 : 0,
                m.reject_reason(), m.processing_time_ms());
  return Head(m.header()) + b;
}

std::string Print(const msg::LidarOdometry& m) {
  char b[128];
  std::snprintf(b, sizeof b, " prev=%.6f chain=%u quality=%.2f", m.stamp_prev_ns() * 1e-9, m.chain_id(), m.quality());
  return Head(m.header()) + b + " p_m=" + Arr(m.p_prev_curr_m()) + " q_xyzw=" + Arr(m.q_prev_curr_xyzw(), "%.6f");
}

std::string Print(const msg::State& m) {
  return Head(m.header()) + " mode=" + ModeName(m.mode()) + " flags=" + std::to_string(m.flags()) +
         " p_m=" + Arr(m.p_world_imu_m(), "%.3f") + " v_body_mps=" + Arr(m.v_body_mps(), "%.3f") +
         " q_xyzw=" + Arr(m.q_world_imu_xyzw(), "%.5f");
}

std::string Print(const msg::SensorStatus& m) {
  std::string s = Head(m.header());
  for (const auto& st : m.sensors()) {
    char b[256];
    std::snprintf(b, sizeof b, " | %s=%s since=%.3f rate=%.1fHz stale=%.3fs (%s)", st.sensor().c_str(),
                  SensorStateName(st.state()), st.since_ns() * 1e-9, st.rate_hz(), st.staleness_s(),
                  st.reason().c_str());
    s += b;
  }
  return s;
}

std::string Print(const msg::ServiceHealth& m) {
  char b[256];
  std::snprintf(b, sizeof b, " service=%s pid=%u state=%u uptime=%.1fs detail='%s'", m.service().c_str(), m.pid(),
                m.state(), m.uptime_s(), m.detail().c_str());
  std::string s = Head(m.header()) + b;
  for (const auto& r : m.rates()) {
    std::snprintf(b, sizeof b, " %s=%.1fHz", r.name().c_str(), r.hz());
    s += b;
  }
  for (const auto& c : m.counters()) s += " " + c.name().to_string() + "=" + std::to_string(c.value());
  return s;
}

std::string Print(const msg::EstimatorStatus& m) {
  static const char* kLevels[] = {"nominal", "fewer_iterations", "skip_solves", "decimate_radar"};
  char b[320];
  std::snprintf(b, sizeof b,
                " mode=%s flags=%u degradation=%s solves=%u skipped=%u solve_ms p50=%.2f max=%.2f iter mean=%.1f max=%u"
                " nodes=%u pending=%u backlog=%u behind=%.3fs queue_dropped=%llu",
                ModeName(m.mode()), m.flags(), m.degradation() < 4 ? kLevels[m.degradation()] : "?", m.solves(),
                m.skipped_solves(), m.solve_time_p50_ms(), m.solve_time_max_ms(), m.iterations_mean(),
                m.iterations_max(), m.window_nodes(), m.pending_measurements(), m.input_backlog(), m.behind_s(),
                static_cast<unsigned long long>(m.queue_dropped()));
  std::string s = Head(m.header()) + b;
  for (const auto& f : m.sensors()) {
    std::snprintf(b, sizeof b, " | %s ratio=%.2f max=%.2f fused=%u rejected=%u too_late=%u decimated=%u since_fused=%.3fs",
                  f.sensor().c_str(), f.test_ratio(), f.test_ratio_max(), f.fused(), f.rejected(), f.too_late(),
                  f.decimated(), f.since_fused_s());
    s += b;
  }
  return s;
}

}  // namespace roamer::topic
