#include "roamer/formats/tum.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace roamer::formats {

Status ParseTumLine(const std::string& line, TumPose* out, bool* is_data, double unit_tol) {
  *is_data = false;
  size_t i = line.find_first_not_of(" \t\r");
  if (i == std::string::npos || line[i] == '#') return Status::Ok();
  double v[8];
  const char* s = line.c_str() + i;
  int n = 0;
  while (*s) {
    while (*s == ' ' || *s == '\t' || *s == '\r' || *s == ',') ++s;
    if (!*s) break;
    if (n == 8) return Status::Error("more than 8 fields");
    char* end = nullptr;
    errno = 0;
    v[n] = std::strtod(s, &end);
    if (end == s || errno == ERANGE) return Status::Error("field " + std::to_string(n + 1) + " is not a number");
    if (*end && *end != ' ' && *end != '\t' && *end != '\r' && *end != ',')
      return Status::Error("field " + std::to_string(n + 1) + " is not a number");
    ++n;
    s = end;
  }
  if (n != 8) return Status::Error("expected 8 fields (t x y z qx qy qz qw), got " + std::to_string(n));
  for (int k = 0; k < 8; ++k)
    if (!std::isfinite(v[k])) return Status::Error("non-finite value in field " + std::to_string(k + 1));
  if (v[0] < 0.0) return Status::Error("negative time");
  // An odometry position is metres from its start: beyond 1e7 m (a quarter of the Earth's
  // circumference) it is a corrupt line, not a drive.
  for (int k = 1; k <= 3; ++k)
    if (std::abs(v[k]) > 1e7) return Status::Error("position field " + std::to_string(k + 1) + " beyond 1e7 m");
  // Stamps are int64 nanoseconds: 9.2e9 s (year 2262) is the last one that fits.
  if (v[0] >= 9.2e9) return Status::Error("time beyond the int64 nanosecond range (year 2262)");
  Quat q(v[7], v[4], v[5], v[6]);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > unit_tol) return Status::Error("quaternion not unit (norm " + std::to_string(norm) + ")");
  out->stamp_ns = static_cast<int64_t>(std::llround(v[0] * 1e9));
  out->pose = Pose3::FromQuat(q, Vec3(v[1], v[2], v[3]));
  *is_data = true;
  return Status::Ok();
}

std::string FormatTumLine(const TumPose& p) {
  const Quat q = p.pose.q();
  char buf[256];
  const int64_t sec = p.stamp_ns / 1'000'000'000;
  const int64_t nsec = p.stamp_ns % 1'000'000'000;
  std::snprintf(buf, sizeof buf, "%lld.%09lld %.6f %.6f %.6f %.9f %.9f %.9f %.9f",
                static_cast<long long>(sec), static_cast<long long>(nsec), p.pose.p.x(),
                p.pose.p.y(), p.pose.p.z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}

Result<std::vector<TumPose>> ReadTumFile(const std::string& path, TumReadReport* report) {
  std::ifstream in(path);
  if (!in) return Result<std::vector<TumPose>>::Error(path + ": cannot open");
  std::vector<TumPose> poses;
  TumReadReport local;
  TumReadReport& rep = report ? *report : local;
  std::string line;
  while (std::getline(in, line)) {
    ++rep.lines;
    TumPose p;
    bool is_data = false;
    Status s = ParseTumLine(line, &p, &is_data);
    if (!s) {
      rep.errors.emplace_back(rep.lines, s.reason);
      continue;
    }
    if (is_data) poses.push_back(p);
  }
  rep.poses = poses.size();
  return Result<std::vector<TumPose>>::Ok(std::move(poses));
}

Status WriteTumFile(const std::string& path, const std::vector<TumPose>& poses) {
  std::ofstream out(path);
  if (!out) return Status::Error(path + ": cannot open for writing");
  out << "# t x y z qx qy qz qw\n";
  for (const auto& p : poses) out << FormatTumLine(p) << "\n";
  out.flush();
  if (!out) return Status::Error(path + ": write failed");
  return Status::Ok();
}

}  // namespace roamer::formats
