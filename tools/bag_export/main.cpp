// roamer_bag_export: writes a dataset folder as a ROS 1 bag (v2.0) or a ROS 2 MCAP bag.
//   roamer_bag_export --dataset DIR --out FILE [--format ros1|mcap] [--compression none|bz2|lz4|zstd]
// Prints a JSON summary (message counts, bytes) on stdout.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "exporter.h"

int main(int argc, char** argv) {
  roamer::bag_export::ExportOptions o;
  std::string format = "mcap", config_dir = ROAMER_DEFAULT_CONFIG_DIR;
  CLI::App app{"Export a ROAMER dataset as a ROS 1 bag or a ROS 2 MCAP bag"};
  app.add_option("--dataset", o.dataset_dir, "dataset folder (roamer_sim or roamer_import)")->required();
  app.add_option("--out", o.out_file, "bag file to write")->required();
  app.add_option("--format", format, "ros1 (.bag) or mcap (ROS 2)")->check(CLI::IsMember({"ros1", "mcap"}));
  app.add_option("--compression", o.compression, "ros1: none|bz2|lz4; mcap: none|zstd|lz4");
  app.add_option("--config-dir", config_dir, "config folder (imu_can_reader.yaml decodes the candump log)");
  CLI11_PARSE(app, argc, argv);
  o.format = format == "ros1" ? roamer::bag::BagFormat::kRos1Bag : roamer::bag::BagFormat::kMcapRos2;
  o.imu_config = config_dir + "/imu_can_reader.yaml";
  const auto r = roamer::bag_export::ExportDataset(o);
  if (!r) {
    std::fprintf(stderr, "roamer_bag_export: %s\n", r.reason.c_str());
    return 1;
  }
  nlohmann::json j = {{"out", o.out_file},           {"format", format},           {"compression", o.compression},
                      {"imu", r->imu},               {"lidar_odometry", r->lidar}, {"radar_scans", r->radar_scans},
                      {"radar_points", r->radar_points}, {"truth_poses", r->truth_poses},
                      {"truth_twists", r->truth_twists}, {"bytes", r->bytes}};
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}
