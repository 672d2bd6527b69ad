#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "roamer/dataset/checksum.h"
#include "roamer/dataset/dataset.h"

namespace roamer::dataset {
namespace {

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

struct ParseError {
  std::string why;
};

YAML::Node Need(const YAML::Node& n, const std::string& key, const std::string& path) {
  if (!n.IsMap()) throw ParseError{"'" + path + "' is not a map"};
  const YAML::Node& cn = n;
  YAML::Node v = cn[key];
  if (!v.IsDefined() || v.IsNull()) throw ParseError{"missing key '" + (path.empty() ? key : path + "." + key) + "'"};
  return v;
}

template <typename T>
T As(const YAML::Node& n, const std::string& key, const std::string& path) {
  const YAML::Node v = Need(n, key, path);
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    throw ParseError{"key '" + (path.empty() ? key : path + "." + key) + "' has a wrong type"};
  }
}

}  // namespace

std::string FormatManifest(const DatasetManifest& m) {
  std::ostringstream o;
  o << "# ROAMER dataset manifest (layout: common/dataset/README.md).\n"
    << "# Checksums: FNV-1a 64 over every byte of the file (offset 0xcbf29ce484222325, prime 0x100000001b3).\n";
  o << "format: " << kDatasetFormatName << "\n";
  o << "format_version: " << m.format_version << "\n";
  if (m.origin != kOriginSimulation) o << "origin: " << m.origin << "\n";
  o << "generator: " << Quote(m.generator) << "\n";
  o << "scenario: " << Quote(m.scenario_name) << "\n";
  o << "scenario_file: scenario.yaml\n";
  o << "vehicle_file: vehicle.yaml\n";
  o << "seed: " << m.seed << "\n";
  o << "t0_ns: " << m.t0_ns << "\n";
  o << "duration_s: " << Num(m.duration_s) << "\n";
  o << "imu:\n";
  o << "  rate_hz: " << Num(m.imu_rate_hz) << "\n";
  o << "  iface: " << Quote(m.imu_iface) << "\n";
  o << "  samples: " << m.imu_samples << "\n";
  o << "  frames: " << m.imu_frames << "\n";
  o << "lidar:\n";
  o << "  rate_hz: " << Num(m.lidar_rate_hz) << "\n";
  o << "  pose: T_odom_lidar   # odometry frame = LiDAR frame at the first scan\n";
  o << "  stamp: sample_time   # publish time = stamp + latency\n";
  o << "  latency_mean_s: " << Num(m.lidar_latency_mean_s) << "\n";
  o << "  latency_jitter_s: " << Num(m.lidar_latency_jitter_s) << "   # uniform in ±jitter\n";
  o << "  samples: " << m.lidar_samples << "\n";
  o << "  outlier_t_s: [";
  for (size_t i = 0; i < m.lidar_outlier_t_s.size(); ++i) o << (i ? ", " : "") << Num(m.lidar_outlier_t_s[i]);
  o << "]\n";
  o << "  degradations: [";
  for (size_t i = 0; i < m.lidar_degradations.size(); ++i) o << (i ? ", " : "") << Quote(m.lidar_degradations[i]);
  o << "]\n";
  if (!m.calibration_truth.empty()) {
    o << "calibration_truth:   # truth minus vehicle.yaml; a stamp t was taken at t - offset(t)\n";
    for (const auto& [k, v] : m.calibration_truth) o << "  " << k << ": " << Num(v) << "\n";
  }
  o << "stats:\n";
  for (const auto& [k, v] : m.stats) o << "  " << k << ": " << Num(v) << "\n";
  if (!m.import_info.empty()) {
    o << "import:\n";
    for (const auto& [k, v] : m.import_info) o << "  " << k << ": " << Quote(v) << "\n";
  }
  o << "files:\n";
  for (const ManifestFile& f : m.files)
    o << "  - {name: " << f.name << ", size_bytes: " << f.size_bytes << ", fnv1a64: \"" << FormatHex64(f.fnv1a64)
      << "\"}\n";
  return o.str();
}

Result<DatasetManifest> ParseManifest(const std::string& text, const std::string& origin) {
  using R = Result<DatasetManifest>;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return R::Error(origin + ": YAML syntax error (truncated manifest?): " + e.what());
  }
  DatasetManifest m;
  try {
    if (As<std::string>(root, "format", "") != kDatasetFormatName)
      throw ParseError{"not a roamer dataset manifest (format is not '" + std::string(kDatasetFormatName) + "')"};
    m.format_version = As<int>(root, "format_version", "");
    if (m.format_version != kDatasetFormatVersion)
      throw ParseError{"format_version " + std::to_string(m.format_version) + " not supported (reader is " +
                       std::to_string(kDatasetFormatVersion) + ")"};
    if (root["origin"]) m.origin = As<std::string>(root, "origin", "");
    if (const YAML::Node imp = root["import"]; imp) {
      if (!imp.IsMap()) throw ParseError{"'import' is not a map"};
      for (const auto& kv : imp) m.import_info.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
    }
    m.generator = As<std::string>(root, "generator", "");
    m.scenario_name = As<std::string>(root, "scenario", "");
    m.seed = As<uint64_t>(root, "seed", "");
    m.t0_ns = As<int64_t>(root, "t0_ns", "");
    m.duration_s = As<double>(root, "duration_s", "");
    if (m.t0_ns <= 0) throw ParseError{"t0_ns must be positive"};
    if (!(m.duration_s > 0.0 && std::isfinite(m.duration_s))) throw ParseError{"duration_s must be positive"};
    const YAML::Node imu = Need(root, "imu", "");
    m.imu_rate_hz = As<double>(imu, "rate_hz", "imu");
    m.imu_iface = As<std::string>(imu, "iface", "imu");
    m.imu_samples = As<uint64_t>(imu, "samples", "imu");
    m.imu_frames = As<uint64_t>(imu, "frames", "imu");
    const YAML::Node lidar = Need(root, "lidar", "");
    m.lidar_rate_hz = As<double>(lidar, "rate_hz", "lidar");
    m.lidar_latency_mean_s = As<double>(lidar, "latency_mean_s", "lidar");
    m.lidar_latency_jitter_s = As<double>(lidar, "latency_jitter_s", "lidar");
    m.lidar_samples = As<uint64_t>(lidar, "samples", "lidar");
    m.lidar_outlier_t_s = As<std::vector<double>>(lidar, "outlier_t_s", "lidar");
    m.lidar_degradations = As<std::vector<std::string>>(lidar, "degradations", "lidar");
    if (const YAML::Node cal = root["calibration_truth"]; cal) {
      if (!cal.IsMap()) throw ParseError{"'calibration_truth' is not a map"};
      for (const auto& kv : cal)
        m.calibration_truth[kv.first.as<std::string>()] = As<double>(cal, kv.first.as<std::string>(), "calibration_truth");
    }
    const YAML::Node stats = Need(root, "stats", "");
    if (!stats.IsMap()) throw ParseError{"'stats' is not a map"};
    for (const auto& kv : stats) m.stats[kv.first.as<std::string>()] = As<double>(stats, kv.first.as<std::string>(), "stats");
    const YAML::Node files = Need(root, "files", "");
    if (!files.IsSequence()) throw ParseError{"'files' is not a list"};
    for (size_t i = 0; i < files.size(); ++i) {
      const std::string path = "files[" + std::to_string(i) + "]";
      ManifestFile f;
      f.name = As<std::string>(files[i], "name", path);
      f.size_bytes = As<uint64_t>(files[i], "size_bytes", path);
      if (!ParseHex64(As<std::string>(files[i], "fnv1a64", path), &f.fnv1a64))
        throw ParseError{path + ".fnv1a64 is not 0x + 16 hex digits"};
      m.files.push_back(f);
    }
  } catch (const ParseError& e) {
    return R::Error(origin + ": " + e.why);
  } catch (const YAML::Exception& e) {
    return R::Error(origin + ": " + e.what());
  }
  return R::Ok(std::move(m));
}

}  // namespace roamer::dataset
