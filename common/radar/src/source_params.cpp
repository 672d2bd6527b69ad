#include "roamer/radar/source_params.h"

#include <cmath>

namespace roamer::radar {

const char* ToString(BeamSourceKind k) { return EnumName(k); }

bool ParseBeamSourceKind(const std::string& s, BeamSourceKind* out) { return EnumFromName(s, out); }

const ParamTable<RadarSourceParams>& RadarSourceParamTable() {
  using P = RadarSourceParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, kind, "kind", "", Range::Any(), "where beams come from"),
      ROAMER_PARAM(P, rate_factor, "rate_factor", "", Range::Closed(0, 1000), "simulation, beam_file: 1 real time (beam stamps), 2 twice as fast, 0 as fast as possible"),
      ROAMER_PARAM(P, start_offset_s, "start_offset_s", "s", Range::Closed(0, 1e6), "simulation: skip the beams of the drive's first seconds"),
      ROAMER_PARAM(P, start_at_unix_s, "start_at_unix_s", "s", Range::Closed(0, 9.2e9), "host time at which drive time start_offset_s (beam_file: the first beam) is due; 0: when the replay starts"),
      ROAMER_PARAM(P, dataset_dir, "dataset_dir", "", Range::Any(), "simulation, pointcloud: dataset folder (relative: to the config file)"),
      ROAMER_PARAM(P, beam_file, "beam_file", "", Range::Any(), "beam_file: the .rbeam file (relative: to the config file)"),
      ROAMER_PARAM(P, start_beam, "start_beam", "", Range::Closed(0, 1e15), "simulation, beam_file: first beam index"),
      ROAMER_PARAM(P, max_beams, "max_beams", "", Range::Closed(0, 1e15), "simulation, beam_file: stop after this many (0: all)"),
      ROAMER_PARAM(P, stop_at_end, "stop_at_end", "", Range::Any(), "finite sources: stop the service when done"),
      ROAMER_PARAM(P, restamp_to_now, "restamp_to_now", "", Range::Any(), "replace stamps by host time at emission (live demo)"),
      ROAMER_PARAM(P, tcp_bind_address, "tcp_bind_address", "", Range::Any(), "tcp: listen address"),
      ROAMER_PARAM(P, tcp_port, "tcp_port", "", Range::Closed(0, 65535), "tcp: listen port (0: any free port, logged)"),
      ROAMER_PARAM(P, tcp_idle_timeout_s, "tcp_idle_timeout_s", "s", Range::OpenClosed(0, 3600), "tcp: a client silent this long is disconnected (it cannot hold the single connection)"),
  };
  return t;
}

Status RadarSourceParams::Validate() const {
  if (Status s = CheckRanges(RadarSourceParamTable(), *this); !s) return Status::Error("source." + s.reason);
  if ((kind == BeamSourceKind::kSimulation || kind == BeamSourceKind::kPointCloud) && dataset_dir.empty())
    return Status::Error(std::string("source.dataset_dir: required for kind ") + ToString(kind));
  if (kind == BeamSourceKind::kBeamFile && beam_file.empty())
    return Status::Error("source.beam_file: required for kind beam_file");
  return Status::Ok();
}

}  // namespace roamer::radar
