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
  if (!std::isfinite(rate_factor) || rate_factor < 0.0 || rate_factor > 1000.0)
    return Status::Error("source.rate_factor must be in [0, 1000] (0 = as fast as possible)");
  if ((kind == BeamSourceKind::kSimulation || kind == BeamSourceKind::kPointCloud) && dataset_dir.empty())
    return Status::Error(std::string("source.dataset_dir is required for kind ") + ToString(kind));
  if (kind == BeamSourceKind::kBeamFile && beam_file.empty())
    return Status::Error("source.beam_file is required for kind beam_file");
  if (kind == BeamSourceKind::kTcp && (tcp_port < 0 || tcp_port > 65535))
    return Status::Error("source.tcp_port must be in [0, 65535]");
  if (!(tcp_idle_timeout_s > 0.0 && tcp_idle_timeout_s <= 3600.0))
    return Status::Error("source.tcp_idle_timeout_s must be in (0, 3600]");
  if (!(start_offset_s >= 0.0 && start_offset_s <= 1e6)) return Status::Error("source.start_offset_s must be in [0, 1e6]");
  if (!(start_at_unix_s >= 0.0 && start_at_unix_s <= 9.2e9))
    return Status::Error("source.start_at_unix_s must be in [0, 9.2e9] (0 = now)");
  return Status::Ok();
}

}  // namespace roamer::radar
