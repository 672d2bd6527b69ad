#pragma once
// Output writers for the offline runner and tests: the estimate as a TUM trajectory
// (roamer/formats/tum.h; T_world_imu) and as a CSV of velocity in world and body frames, biases
// and mode:
//   t_s,vx_world,vy_world,vz_world,v_fwd_mps,v_lat_mps,v_vert_mps,bax,bay,baz,bgx,bgy,bgz,mode
// t_s is the absolute sample time in seconds (as in TUM), body = IMU frame (x fwd, y left, z up).
//
// Header-only on purpose: roamer_estimation does not link roamer_formats (the core library has no
// file I/O); a consumer of this header links roamer_formats.
#include <cstdio>
#include <fstream>
#include <string>

#include "roamer/core/status.h"
#include "roamer/estimation/estimator_state.h"
#include "roamer/formats/tum.h"

namespace roamer::estimation {

inline const char* kEstimateCsvHeader =
    "t_s,vx_world,vy_world,vz_world,v_fwd_mps,v_lat_mps,v_vert_mps,bax,bay,baz,bgx,bgy,bgz,mode";

/// One CSV row (no newline) for a state.
inline std::string FormatEstimateCsvRow(const EstimatorState& s) {
  const Vec3 vb = s.v_imu_mps();
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "%.9f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.7f,%.7f,%.7f,%.8f,%.8f,%.8f,%s",
                static_cast<double>(s.stamp_ns) * 1e-9, s.v_world_mps.x(), s.v_world_mps.y(),
                s.v_world_mps.z(), vb.x(), vb.y(), vb.z(), s.accel_bias_mps2.x(),
                s.accel_bias_mps2.y(), s.accel_bias_mps2.z(), s.gyro_bias_radps.x(),
                s.gyro_bias_radps.y(), s.gyro_bias_radps.z(), ToString(s.mode));
  return buf;
}

/// Streams states to a TUM file and a CSV file (either path may be empty: not written).
class EstimateWriter {
 public:
  Status Open(const std::string& tum_path, const std::string& csv_path) {
    if (!tum_path.empty()) {
      tum_.open(tum_path);
      if (!tum_) return Status::Error("cannot open '" + tum_path + "' for writing");
      tum_ << "# t x y z qx qy qz qw  (T_world_imu, roamer fixed-lag smoother)\n";
    }
    if (!csv_path.empty()) {
      csv_.open(csv_path);
      if (!csv_) return Status::Error("cannot open '" + csv_path + "' for writing");
      csv_ << kEstimateCsvHeader << '\n';
    }
    return Status::Ok();
  }
  void Write(const EstimatorState& s) {
    if (tum_.is_open()) {
      formats::TumPose p;
      p.stamp_ns = s.stamp_ns;
      p.pose = s.T_world_imu;
      tum_ << formats::FormatTumLine(p) << '\n';
    }
    if (csv_.is_open()) csv_ << FormatEstimateCsvRow(s) << '\n';
    ++rows_;
  }
  /// Flushes and closes; reports a write error (e.g. disk full).
  Status Close() {
    bool ok = true;
    if (tum_.is_open()) {
      tum_.flush();
      ok &= static_cast<bool>(tum_);
      tum_.close();
    }
    if (csv_.is_open()) {
      csv_.flush();
      ok &= static_cast<bool>(csv_);
      csv_.close();
    }
    return ok ? Status::Ok() : Status::Error("write error on estimate output");
  }
  size_t rows() const { return rows_; }

 private:
  std::ofstream tum_, csv_;
  size_t rows_ = 0;
};

}  // namespace roamer::estimation
