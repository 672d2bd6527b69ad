#include "roamer/eval/velocity_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "roamer/core/time.h"

namespace roamer::eval {

namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  for (auto& s : out) {  // trim blanks around a field
    const size_t a = s.find_first_not_of(" \t");
    const size_t b = s.find_last_not_of(" \t");
    s = a == std::string::npos ? "" : s.substr(a, b - a + 1);
  }
  return out;
}

bool ParseDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE;
}

}  // namespace

Result<std::vector<VelocitySample>> ReadVelocityCsv(const std::string& path,
                                                    const std::string& time_col,
                                                    const std::array<std::string, 3>& cols,
                                                    CsvReadReport* report) {
  using R = Result<std::vector<VelocitySample>>;
  std::ifstream in(path);
  if (!in) return R::Error(path + ": cannot open");
  CsvReadReport local;
  CsvReadReport& rep = report ? *report : local;
  std::string line;
  size_t line_no = 0;
  // Header: the first line that is neither blank nor a '#' comment.
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    const size_t i = line.find_first_not_of(" \t\r");
    if (i == std::string::npos || line[i] == '#') continue;
    header = SplitCsv(line);
    break;
  }
  if (header.empty()) return R::Error(path + ": no header row");
  auto find = [&](const std::string& name) -> int {
    for (size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    return -1;
  };
  std::array<int, 4> idx{find(time_col), find(cols[0]), find(cols[1]), find(cols[2])};
  const std::array<std::string, 4> names{time_col, cols[0], cols[1], cols[2]};
  for (int k = 0; k < 4; ++k)
    if (idx[k] < 0) return R::Error(path + ": header has no column '" + names[k] + "'");

  std::vector<VelocitySample> out;
  while (std::getline(in, line)) {
    ++line_no;
    const size_t i = line.find_first_not_of(" \t\r");
    if (i == std::string::npos || line[i] == '#') continue;
    ++rep.rows;
    const std::vector<std::string> f = SplitCsv(line);
    if (f.size() != header.size()) {
      rep.errors.emplace_back(line_no, "expected " + std::to_string(header.size()) +
                                           " fields, got " + std::to_string(f.size()));
      continue;
    }
    double v[4];
    bool ok = true;
    for (int k = 0; k < 4 && ok; ++k) {
      if (!ParseDouble(f[idx[k]], &v[k]) || !std::isfinite(v[k])) {
        rep.errors.emplace_back(line_no, "column '" + names[k] + "': not a finite number");
        ok = false;
      }
    }
    if (!ok) continue;
    VelocitySample s;
    s.stamp_ns = SecondsToNs(v[0]);
    s.v_body_mps = Vec3(v[1], v[2], v[3]);
    out.push_back(s);
  }
  return R::Ok(std::move(out));
}

Result<std::vector<VelocitySample>> ReadTruthVelocityCsv(const std::string& path,
                                                         CsvReadReport* report) {
  return ReadVelocityCsv(path, "t_s", {"vx_body", "vy_body", "vz_body"}, report);
}

Result<std::vector<VelocitySample>> ReadEstimateVelocityCsv(const std::string& path,
                                                            CsvReadReport* report) {
  return ReadVelocityCsv(path, "t_s", {"v_fwd_mps", "v_lat_mps", "v_vert_mps"}, report);
}

}  // namespace roamer::eval
