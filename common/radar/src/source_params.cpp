#include "roamer/radar/source_params.h"

#include <cmath>

namespace roamer::radar {

const char* ToString(BeamSourceKind k) {
  switch (k) {
    case BeamSourceKind::kSimulation: return "simulation";
    case BeamSourceKind::kBeamFile: return "beam_file";
    case BeamSourceKind::kTcp: return "tcp";
    case BeamSourceKind::kPointCloud: return "pointcloud";
  }
  return "unknown";
}

bool ParseBeamSourceKind(const std::string& s, BeamSourceKind* out) {
  for (BeamSourceKind k :
       {BeamSourceKind::kSimulation, BeamSourceKind::kBeamFile, BeamSourceKind::kTcp, BeamSourceKind::kPointCloud}) {
    if (s == ToString(k)) {
      *out = k;
      return true;
    }
  }
  return false;
}

Status RadarSourceParams::Validate() const {
  if (!std::isfinite(rate_factor) || rate_factor < 0.0)
    return Status::Error("source.rate_factor must be >= 0 (0 = as fast as possible)");
  if ((kind == BeamSourceKind::kSimulation || kind == BeamSourceKind::kPointCloud) && dataset_dir.empty())
    return Status::Error(std::string("source.dataset_dir is required for kind ") + ToString(kind));
  if (kind == BeamSourceKind::kBeamFile && beam_file.empty())
    return Status::Error("source.beam_file is required for kind beam_file");
  if (kind == BeamSourceKind::kTcp && (tcp_port < 0 || tcp_port > 65535))
    return Status::Error("source.tcp_port must be in [0, 65535]");
  return Status::Ok();
}

}  // namespace roamer::radar
