#pragma once
// A dataset folder: one simulated (or recorded) drive. Layout and conventions are documented in
// common/dataset/README.md. OpenDataset() verifies the manifest before anything reads the data:
// every listed file must exist with the listed size and FNV-1a-64 checksum, and every required
// file must be listed, so a truncated copy or an edited file is rejected with a clear reason.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "roamer/core/status.h"

namespace roamer::dataset {

constexpr int kDatasetFormatVersion = 1;
constexpr const char* kDatasetFormatName = "roamer-dataset";

/// File names inside a dataset folder.
struct DatasetPaths {
  std::string dir;
  std::string manifest;            ///< manifest.yaml
  std::string imu_candump;         ///< imu.candump (candump -L lines, Xsens MTi CAN messages)
  std::string lidar_tum;           ///< lidar_odometry.tum (T_odom_lidar at the LiDAR rate)
  std::string truth_tum;           ///< truth.tum (T_world_imu at the IMU sample instants)
  std::string truth_velocity_csv;  ///< truth_velocity.csv
  std::string scenario_yaml;       ///< scenario.yaml (verbatim copy of the scenario file)
  std::string vehicle_yaml;        ///< vehicle.yaml (verbatim copy of the vehicle file)
  std::string radar_yaml;          ///< radar.yaml (radar scene seed, parameters, scene file)
  std::string radar_scene_bin;     ///< radar_scene.bin (RadarScene::Write format), if present
  // Imported recordings (origin "import", tools/import):
  std::string imu_samples;         ///< imu_samples.log (estimator input log I lines, SI, IMU frame)
  std::string radar_points;        ///< radar_points.csv (point-cloud radar scans, radar_points.h)
  std::string import_map;          ///< import_map.yaml (verbatim copy of the mapping file)
  /// The standard names under `dir`.
  static DatasetPaths In(const std::string& dir);
};

/// Where a dataset came from: "simulation" (roamer_sim) or "import" (roamer_import).
constexpr const char* kOriginSimulation = "simulation";
constexpr const char* kOriginImport = "import";

/// The names of the files a dataset of this origin must list (relative to its folder). An
/// imported recording needs only the IMU and the vehicle; LiDAR, radar and truth are optional.
std::vector<std::string> RequiredDatasetFiles(const std::string& origin = kOriginSimulation);

struct ManifestFile {
  std::string name;         ///< relative to the dataset folder
  uint64_t size_bytes = 0;
  uint64_t fnv1a64 = 0;
};

struct DatasetManifest {
  int format_version = kDatasetFormatVersion;
  std::string origin = kOriginSimulation;  ///< "simulation" | "import" (absent = simulation)
  /// Import facts in file order (source file, its size and checksum, format, topics, …).
  std::vector<std::pair<std::string, std::string>> import_info;
  std::string generator;            ///< e.g. "roamer_sim 0.1.0"
  std::string scenario_name;
  uint64_t seed = 0;
  int64_t t0_ns = 0;                ///< host epoch of drive start [ns]
  double duration_s = 0.0;          ///< drive length [s]
  // IMU / CAN
  double imu_rate_hz = 0.0;
  std::string imu_iface = "can0";
  uint64_t imu_samples = 0;
  uint64_t imu_frames = 0;
  // LiDAR odometry
  double lidar_rate_hz = 0.0;
  double lidar_latency_mean_s = 0.0;   ///< publish = sample stamp + latency (replay delays)
  double lidar_latency_jitter_s = 0.0; ///< uniform ± half width [s]
  uint64_t lidar_samples = 0;
  std::vector<double> lidar_outlier_t_s;           ///< scans with a registration jump [s since t0]
  std::vector<std::string> lidar_degradations;     ///< "name kind t_start_s t_end_s"
  /// The scenario's calibration_error, i.e. truth minus vehicle.yaml (roamer/sim/calibration_error.h):
  /// radar_roll_deg, radar_pitch_deg, radar_yaw_deg, radar_time_offset_s, radar_time_drift_s_per_s,
  /// lidar_time_offset_s, lidar_time_drift_s_per_s. Empty (and absent from the file) when the
  /// truth is the nominal calibration.
  std::map<std::string, double> calibration_truth;
  /// Scenario statistics (distance_m, top_speed_mps, duration_s, rest_share, …).
  std::map<std::string, double> stats;
  std::vector<ManifestFile> files;
};

/// The manifest as YAML text (deterministic: fixed order and number formats).
std::string FormatManifest(const DatasetManifest& m);
/// Parses and checks a manifest (format name/version, required keys, file entries).
Result<DatasetManifest> ParseManifest(const std::string& yaml_text, const std::string& origin);

class Dataset {
 public:
  const DatasetPaths& paths() const { return paths_; }
  const DatasetManifest& manifest() const { return manifest_; }
  uint64_t seed() const { return manifest_.seed; }
  int64_t t0_ns() const { return manifest_.t0_ns; }
  double duration_s() const { return manifest_.duration_s; }
  const std::string& scenario_name() const { return manifest_.scenario_name; }
  /// Path of the scenario copy (load with roamer::config::LoadScenarioFile).
  const std::string& scenario_path() const { return paths_.scenario_yaml; }
  /// Path of the vehicle copy (load with roamer::config::LoadVehicleFile).
  const std::string& vehicle_path() const { return paths_.vehicle_yaml; }
  bool imported() const { return manifest_.origin == kOriginImport; }
  /// True when the manifest lists `name` (a file of the folder).
  bool HasFile(const std::string& name) const;

 private:
  friend Result<Dataset> OpenDataset(const std::string& dir);
  DatasetPaths paths_;
  DatasetManifest manifest_;
};

/// Reads and verifies the dataset in `dir` (see the file comment).
Result<Dataset> OpenDataset(const std::string& dir);

/// Checks each listed file's size and checksum; an error names the first mismatch.
Status VerifyDatasetFiles(const std::string& dir, const DatasetManifest& m);

}  // namespace roamer::dataset
