#pragma once
// truth_velocity.csv: the exact velocities of the IMU at IMU rate.
//   t_s,vx_world,vy_world,vz_world,vx_body,vy_body,vz_body,wx_body,wy_body,wz_body
// t_s absolute host epoch seconds with 9 decimals (parsed exactly into ns, never via double);
// world = W (x east, y north, z up) [m/s]; body = IMU frame [m/s]; w = angular rate of the IMU
// frame w.r.t. W, in the IMU frame [rad/s].
#include <cstdint>
#include <string>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::dataset {

struct TruthVelocityRow {
  int64_t stamp_ns = 0;                 ///< host epoch [ns]
  Vec3 v_world_mps = Vec3::Zero();      ///< velocity in W [m/s]
  Vec3 v_body_mps = Vec3::Zero();       ///< velocity in the IMU frame [m/s]
  Vec3 omega_body_radps = Vec3::Zero(); ///< body rate in the IMU frame [rad/s]
};

/// The header line (no newline).
const char* TruthVelocityHeader();
/// One data line (no newline); velocities with 9 decimals.
std::string FormatTruthVelocityLine(const TruthVelocityRow& r);
/// Parses one data line; the reason names the field that is wrong.
Status ParseTruthVelocityLine(const std::string& line, TruthVelocityRow* out);
/// Parses "<sec>.<up to 9 digits>" into ns exactly.
bool ParseEpochSeconds(const std::string& s, int64_t* ns);

/// Reads a whole file strictly: wrong header, a malformed row or non-increasing stamps are
/// errors naming the line (a verified dataset never has them).
Result<std::vector<TruthVelocityRow>> ReadTruthVelocityFile(const std::string& path);

}  // namespace roamer::dataset
