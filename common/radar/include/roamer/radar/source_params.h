#pragma once
// Where the radar driver's beams come from (the sources themselves live in the service layer:
// services/radar_driver/beam_source.h). Plain Params: in-class defaults + Validate().
#include <cstdint>
#include <string>

#include "roamer/core/param_table.h"
#include "roamer/core/status.h"

namespace roamer::radar {

enum class BeamSourceKind : uint8_t {
  kSimulation = 0,  ///< synthesise beams from a simulated-drive dataset (roamer_sim)
  kBeamFile = 1,    ///< replay a .rbeam file (roamer/formats/beam_file.h)
  kTcp = 2,         ///< beam records over TCP from an adapter (services/radar_driver/README.md)
  /// Doppler point-cloud scans of a dataset (radar_points.csv of an imported recording, or
  /// rendered from a simulated dataset's scene), through the point-cloud front-end.
  kPointCloud = 3,
};
}  // namespace roamer::radar

namespace roamer {
template <>
struct EnumNames<radar::BeamSourceKind> {
  static constexpr std::pair<radar::BeamSourceKind, const char*> kValues[] = {
      {radar::BeamSourceKind::kSimulation, "simulation"},
      {radar::BeamSourceKind::kBeamFile, "beam_file"},
      {radar::BeamSourceKind::kTcp, "tcp"},
      {radar::BeamSourceKind::kPointCloud, "pointcloud"}};
};
}  // namespace roamer

namespace roamer::radar {

const char* ToString(BeamSourceKind k);
bool ParseBeamSourceKind(const std::string& s, BeamSourceKind* out);

struct RadarSourceParams {
  BeamSourceKind kind = BeamSourceKind::kSimulation;
  /// Replay pacing for simulation and beam_file: 1 = real time (beam stamps), 2 = twice as
  /// fast, 0 = as fast as possible.
  double rate_factor = 1.0;
  std::string dataset_dir;        ///< simulation, pointcloud: dataset folder (OpenDataset)
  std::string beam_file;          ///< beam_file: path of the .rbeam file
  uint64_t start_beam = 0;        ///< simulation/beam_file: first beam index
  double start_offset_s = 0.0;    ///< simulation: skip the beams of the drive's first seconds [s]
  /// Host (realtime) time at which, for simulation, drive time start_offset_s is due (as the IMU
  /// and LiDAR replays anchor their offset), for beam_file the first replayed beam; 0 = when the
  /// replay starts. Replays given one anchor stay in step (demo, fault tests).
  double start_at_unix_s = 0.0;
  uint64_t max_beams = 0;         ///< simulation/beam_file: stop after this many (0 = all)
  bool stop_at_end = true;        ///< finite sources: stop the service when done
  bool restamp_to_now = false;    ///< replace stamps by host time at emission (live demo)
  std::string tcp_bind_address = "127.0.0.1";  ///< tcp: listen address
  int tcp_port = 5601;            ///< tcp: listen port (0 = any free port, logged)
  /// tcp: a client that sends nothing for this long is disconnected, so that a stalled adapter
  /// cannot hold the (single) connection [s], in (0, 3600].
  double tcp_idle_timeout_s = 5.0;
  Status Validate() const;
};

/// The radar driver file's `source:` map (keys relative to it).
const ParamTable<RadarSourceParams>& RadarSourceParamTable();

}  // namespace roamer::radar
