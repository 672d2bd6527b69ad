#pragma once
// TUM trajectory format: one pose per line, "t x y z qx qy qz qw", t in seconds (absolute),
// '#' starts a comment. The de-facto output of LiDAR-inertial odometry and of evaluation tools
// (evo's `tum` format).
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::formats {

struct TumPose {
  int64_t stamp_ns = 0;
  Pose3 pose;  ///< T_frame_body (e.g. T_odom_lidar or T_world_imu)
};

/// Parses one TUM line. Returns ok with `*is_data=false` for blank/comment lines; an error with a
/// reason (non-numeric field, wrong field count, NaN, non-unit quaternion beyond `unit_tol`).
Status ParseTumLine(const std::string& line, TumPose* out, bool* is_data, double unit_tol = 1e-3);

/// Formats one pose as a TUM line (no newline), 9 decimals for time, 6 for position, 9 for q.
std::string FormatTumLine(const TumPose& p);

struct TumReadReport {
  size_t lines = 0;
  size_t poses = 0;
  std::vector<std::pair<size_t, std::string>> errors;  ///< (1-based line, reason)
};

/// Reads a whole file. Malformed lines are skipped and reported; a missing file is an error.
Result<std::vector<TumPose>> ReadTumFile(const std::string& path, TumReadReport* report = nullptr);
Status WriteTumFile(const std::string& path, const std::vector<TumPose>& poses);

}  // namespace roamer::formats
