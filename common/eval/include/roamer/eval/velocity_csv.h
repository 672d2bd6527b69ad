#pragma once
// Body-frame velocity time series from CSV files with a header row; columns are found by name, so
// extra columns are fine.
//   truth (simulator):
//   t_s,vx_world,vy_world,vz_world,vx_body,vy_body,vz_body,wx_body,wy_body,wz_body estimate
//   (runner):  t_s,v_fwd_mps,v_lat_mps,v_vert_mps[,...]
// Body frame = IMU frame: x forward, y left, z up (roamer/core/measurements.h).
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::eval {

struct VelocitySample {
  int64_t stamp_ns = 0;            ///< sample time [ns]
  Vec3 v_body_mps = Vec3::Zero();  ///< forward, lateral (left), vertical (up), body frame [m/s]
};

struct CsvReadReport {
  size_t rows = 0;                                     ///< data rows (header excluded)
  std::vector<std::pair<size_t, std::string>> errors;  ///< (1-based line, reason), skipped rows
};

/// Reads time column `time_col` [s] and the three velocity columns named in `cols` (x, y, z).
/// A missing file or column is an error; a malformed row is skipped and reported.
Result<std::vector<VelocitySample>> ReadVelocityCsv(const std::string& path,
                                                    const std::string& time_col,
                                                    const std::array<std::string, 3>& cols,
                                                    CsvReadReport* report = nullptr);
/// The simulator's truth_velocity.csv (vx_body, vy_body, vz_body).
Result<std::vector<VelocitySample>> ReadTruthVelocityCsv(const std::string& path,
                                                         CsvReadReport* report = nullptr);
/// An estimate's velocity.csv (v_fwd_mps, v_lat_mps, v_vert_mps).
Result<std::vector<VelocitySample>> ReadEstimateVelocityCsv(const std::string& path,
                                                            CsvReadReport* report = nullptr);

}  // namespace roamer::eval
