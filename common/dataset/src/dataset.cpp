#include "roamer/dataset/dataset.h"

#include <fstream>
#include <set>
#include <sstream>

#include "roamer/dataset/checksum.h"

namespace roamer::dataset {

DatasetPaths DatasetPaths::In(const std::string& dir) {
  DatasetPaths p;
  p.dir = dir;
  const std::string d = dir.empty() || dir.back() == '/' ? dir : dir + "/";
  p.manifest = d + "manifest.yaml";
  p.imu_candump = d + "imu.candump";
  p.lidar_tum = d + "lidar_odometry.tum";
  p.truth_tum = d + "truth.tum";
  p.truth_velocity_csv = d + "truth_velocity.csv";
  p.scenario_yaml = d + "scenario.yaml";
  p.vehicle_yaml = d + "vehicle.yaml";
  p.radar_yaml = d + "radar.yaml";
  p.radar_scene_bin = d + "radar_scene.bin";
  p.imu_samples = d + "imu_samples.log";
  p.radar_points = d + "radar_points.csv";
  p.import_map = d + "import_map.yaml";
  return p;
}

std::vector<std::string> RequiredDatasetFiles(const std::string& origin) {
  if (origin == kOriginImport) return {"imu_samples.log", "vehicle.yaml", "import_map.yaml"};
  return {"imu.candump", "lidar_odometry.tum", "truth.tum", "truth_velocity.csv",
          "scenario.yaml", "vehicle.yaml", "radar.yaml"};
}

Status VerifyDatasetFiles(const std::string& dir, const DatasetManifest& m) {
  const std::string d = dir.empty() || dir.back() == '/' ? dir : dir + "/";
  std::set<std::string> listed;
  for (const ManifestFile& f : m.files) {
    if (f.name.empty() || f.name.find('/') != std::string::npos || f.name == "manifest.yaml" || f.name[0] == '.')
      return Status::Error("manifest: invalid file name '" + f.name + "'");
    if (!listed.insert(f.name).second) return Status::Error("manifest: file '" + f.name + "' listed twice");
  }
  if (m.origin != kOriginSimulation && m.origin != kOriginImport)
    return Status::Error("manifest: origin '" + m.origin + "' is neither simulation nor import");
  for (const std::string& req : RequiredDatasetFiles(m.origin))
    if (!listed.count(req)) return Status::Error("manifest: required file '" + req + "' is not listed");
  for (const ManifestFile& f : m.files) {
    const Result<FileDigest> dg = DigestFile(d + f.name);
    if (!dg) return Status::Error(d + f.name + ": listed in the manifest but missing or unreadable");
    if (dg->size_bytes != f.size_bytes)
      return Status::Error(d + f.name + ": size " + std::to_string(dg->size_bytes) + " bytes, manifest says " +
                           std::to_string(f.size_bytes) + (dg->size_bytes < f.size_bytes ? " (truncated)" : ""));
    if (dg->fnv1a64 != f.fnv1a64)
      return Status::Error(d + f.name + ": checksum " + FormatHex64(dg->fnv1a64) + " does not match the manifest's " +
                           FormatHex64(f.fnv1a64) + " (file corrupted or edited)");
  }
  return Status::Ok();
}

bool Dataset::HasFile(const std::string& name) const {
  for (const ManifestFile& f : manifest_.files)
    if (f.name == name) return true;
  return false;
}

Result<Dataset> OpenDataset(const std::string& dir) {
  Dataset ds;
  ds.paths_ = DatasetPaths::In(dir);
  std::ifstream in(ds.paths_.manifest, std::ios::binary);
  if (!in) return Result<Dataset>::Error(ds.paths_.manifest + ": cannot open (not a dataset folder?)");
  std::stringstream ss;
  ss << in.rdbuf();
  Result<DatasetManifest> m = ParseManifest(ss.str(), ds.paths_.manifest);
  if (!m) return Result<Dataset>::Error(m.reason);
  if (Status s = VerifyDatasetFiles(dir, *m); !s) return Result<Dataset>::Error(s.reason);
  ds.manifest_ = std::move(*m);
  return Result<Dataset>::Ok(std::move(ds));
}

}  // namespace roamer::dataset
