#include "roamer/dataset/truth_velocity.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace roamer::dataset {

const char* TruthVelocityHeader() {
  return "t_s,vx_world,vy_world,vz_world,vx_body,vy_body,vz_body,wx_body,wy_body,wz_body";
}

std::string FormatTruthVelocityLine(const TruthVelocityRow& r) {
  char buf[512];
  const long long sec = r.stamp_ns / 1'000'000'000LL, nsec = r.stamp_ns % 1'000'000'000LL;
  std::snprintf(buf, sizeof buf, "%lld.%09lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f", sec, nsec,
                r.v_world_mps.x(), r.v_world_mps.y(), r.v_world_mps.z(), r.v_body_mps.x(), r.v_body_mps.y(),
                r.v_body_mps.z(), r.omega_body_radps.x(), r.omega_body_radps.y(), r.omega_body_radps.z());
  return buf;
}

bool ParseEpochSeconds(const std::string& s, int64_t* ns) {
  if (s.empty() || s.size() > 32) return false;
  size_t i = 0;
  int64_t sec = 0;
  size_t int_digits = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
    if (++int_digits > 10) return false;
    sec = sec * 10 + (s[i] - '0');
    ++i;
  }
  if (int_digits == 0) return false;
  int64_t frac = 0;
  int frac_digits = 0;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
      if (++frac_digits > 9) return false;
      frac = frac * 10 + (s[i] - '0');
      ++i;
    }
  }
  if (i != s.size()) return false;
  for (int k = frac_digits; k < 9; ++k) frac *= 10;
  *ns = sec * 1'000'000'000LL + frac;
  return true;
}

Status ParseTruthVelocityLine(const std::string& line, TruthVelocityRow* out) {
  std::string fields[10];
  size_t n = 0, start = 0;
  std::string l = line;
  while (!l.empty() && (l.back() == '\r' || l.back() == ' ')) l.pop_back();
  for (size_t i = 0; i <= l.size(); ++i) {
    if (i == l.size() || l[i] == ',') {
      if (n == 10) return Status::Error("more than 10 fields");
      fields[n++] = l.substr(start, i - start);
      start = i + 1;
    }
  }
  if (n != 10) return Status::Error("expected 10 fields, got " + std::to_string(n));
  if (!ParseEpochSeconds(fields[0], &out->stamp_ns)) return Status::Error("t_s '" + fields[0] + "' is not epoch seconds");
  double v[9];
  for (int k = 0; k < 9; ++k) {
    const std::string& f = fields[k + 1];
    char* end = nullptr;
    errno = 0;
    v[k] = std::strtod(f.c_str(), &end);
    if (f.empty() || end != f.c_str() + f.size() || errno == ERANGE || !std::isfinite(v[k]))
      return Status::Error("field " + std::to_string(k + 2) + " ('" + f + "') is not a finite number");
  }
  out->v_world_mps = Vec3(v[0], v[1], v[2]);
  out->v_body_mps = Vec3(v[3], v[4], v[5]);
  out->omega_body_radps = Vec3(v[6], v[7], v[8]);
  return Status::Ok();
}

Result<std::vector<TruthVelocityRow>> ReadTruthVelocityFile(const std::string& path) {
  using R = Result<std::vector<TruthVelocityRow>>;
  std::ifstream in(path);
  if (!in) return R::Error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) return R::Error(path + ": empty file (no header)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != TruthVelocityHeader()) return R::Error(path + ":1: unexpected header '" + line + "'");
  std::vector<TruthVelocityRow> rows;
  size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    TruthVelocityRow r;
    if (Status s = ParseTruthVelocityLine(line, &r); !s)
      return R::Error(path + ":" + std::to_string(lineno) + ": " + s.reason);
    if (!rows.empty() && r.stamp_ns <= rows.back().stamp_ns)
      return R::Error(path + ":" + std::to_string(lineno) + ": stamp not after the previous row");
    rows.push_back(r);
  }
  return R::Ok(std::move(rows));
}

}  // namespace roamer::dataset
