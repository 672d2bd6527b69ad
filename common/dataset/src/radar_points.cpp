#include "roamer/dataset/radar_points.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace roamer::dataset {

const char* RadarPointsHeader() { return "t_ns,scan,x_m,y_m,z_m,radial_speed_mps,snr_db"; }

Status WriteRadarPointsFile(const std::string& path, const std::vector<RadarPointCloud>& scans) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return Status::Error(path + ": cannot open for writing");
  std::fprintf(f, "%s\n", RadarPointsHeader());
  for (const RadarPointCloud& s : scans) {
    if (s.points.empty()) std::fprintf(f, "%lld,%u,,,,,\n", static_cast<long long>(s.stamp_ns), s.seq);
    for (const RadarDetection& d : s.points)
      std::fprintf(f, "%lld,%u,%.9g,%.9g,%.9g,%.9g,%.9g\n", static_cast<long long>(s.stamp_ns), s.seq, d.p_radar_m.x(),
                   d.p_radar_m.y(), d.p_radar_m.z(), d.radial_speed_mps, d.snr_db);
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) return Status::Error(path + ": write failed");
  return Status::Ok();
}

Result<std::vector<RadarPointCloud>> ReadRadarPointsFile(const std::string& path) {
  using R = Result<std::vector<RadarPointCloud>>;
  std::ifstream in(path);
  if (!in) return R::Error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line != RadarPointsHeader())
    return R::Error(path + ":1: header is not '" + std::string(RadarPointsHeader()) + "'");
  std::vector<RadarPointCloud> out;
  size_t n = 1;
  while (std::getline(in, line)) {
    ++n;
    const std::string where = path + ":" + std::to_string(n) + ": ";
    std::vector<std::string> f;
    size_t a = 0;
    while (true) {
      const size_t c = line.find(',', a);
      f.push_back(line.substr(a, c == std::string::npos ? std::string::npos : c - a));
      if (c == std::string::npos) break;
      a = c + 1;
    }
    if (f.size() != 7) return R::Error(where + "expected 7 fields, got " + std::to_string(f.size()));
    char* end = nullptr;
    errno = 0;
    const long long t = std::strtoll(f[0].c_str(), &end, 10);
    if (f[0].empty() || *end || errno) return R::Error(where + "t_ns is not an integer");
    const unsigned long seq = std::strtoul(f[1].c_str(), &end, 10);
    if (f[1].empty() || *end || errno || seq > 0xFFFFFFFFul) return R::Error(where + "scan is not an unsigned integer");
    if (out.empty() || out.back().seq != seq) {
      if (!out.empty() && (seq < out.back().seq || t < out.back().stamp_ns))
        return R::Error(where + "scan " + std::to_string(seq) + " goes back in scan number or time");
      RadarPointCloud s;
      s.stamp_ns = t;
      s.seq = static_cast<uint32_t>(seq);
      out.push_back(s);
    } else if (out.back().stamp_ns != t) {
      return R::Error(where + "scan " + std::to_string(seq) + " has two stamps");
    }
    bool empty = true;
    for (int k = 2; k < 7; ++k) empty &= f[k].empty();
    if (empty) continue;
    double v[5];
    for (int k = 0; k < 5; ++k) {
      errno = 0;
      v[k] = std::strtod(f[k + 2].c_str(), &end);
      if (f[k + 2].empty() || *end || errno == ERANGE || !std::isfinite(v[k]))
        return R::Error(where + "field " + std::to_string(k + 3) + " is not a finite number");
    }
    RadarDetection d;
    d.p_radar_m = Vec3(v[0], v[1], v[2]);
    d.radial_speed_mps = v[3];
    d.snr_db = v[4];
    out.back().points.push_back(d);
  }
  return R::Ok(std::move(out));
}

}  // namespace roamer::dataset
