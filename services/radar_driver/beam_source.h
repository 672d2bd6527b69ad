#pragma once
// Beam sources of the radar driver, behind one interface:
//   SimBeamSource    beams synthesised from a simulated-drive dataset (roamer_sim, roamer_dataset)
//   FileBeamSource   a .rbeam file (roamer/formats/beam_file.h)
//   TcpBeamSource    beam records over TCP from an adapter for a real radar (README.md)
// Simulation and file sources are paced against the beams' own stamps: rate_factor 1 = real
// time, 2 = twice as fast, 0 = as fast as possible. A record that cannot be decoded is dropped
// and reported (Poll returns kDropped with the reason) so the node can count it; it never throws.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "roamer/core/radar_geometry.h"
#include "roamer/core/radar_points.h"
#include "roamer/core/status.h"
#include "roamer/core/vehicle.h"
#include "roamer/radar/source_params.h"

namespace roamer::radar_driver {

enum class PollResult {
  kBeam,     ///< *out holds the next beam
  kWait,     ///< nothing yet (timeout or not yet due): call again
  kDropped,  ///< a record arrived but was malformed (why says what); counted as kMalformed
  kEnd,      ///< a finite source is exhausted
  kNotice,   ///< no beam, but an event worth a log line (why says what): e.g. a refused client
};

class BeamSource {
 public:
  virtual ~BeamSource() = default;
  /// Waits at most `timeout_ms` for the next beam.
  virtual PollResult Poll(RadarBeam* out, int timeout_ms, std::string* why) = 0;
  /// One line for the start-up log.
  virtual std::string Describe() const = 0;
};

/// Paces beams against their stamps (shared by the finite sources).
class Pacer {
 public:
  /// anchor_stamp_ns: the beam stamp that is due at start_at_unix_s (0: the first beam asked
  /// about). A replay resumed mid-drive must anchor the drive time it resumes at, not the first
  /// beam it happens to emit, or it runs ahead of the other replays by its whole offset.
  explicit Pacer(double rate_factor, double start_at_unix_s = 0.0, int64_t anchor_stamp_ns = 0)
      : rate_factor_(rate_factor), start_at_unix_s_(start_at_unix_s), anchor_stamp_ns_(anchor_stamp_ns) {}
  /// Milliseconds until a beam with this stamp is due (≤ 0: now).
  double MsUntilDue(int64_t stamp_ns);

 private:
  double rate_factor_;
  double start_at_unix_s_ = 0.0;
  int64_t anchor_stamp_ns_ = 0;
  bool started_ = false;
  int64_t first_stamp_ns_ = 0;
  std::chrono::steady_clock::time_point first_wall_;
};

class FileBeamSource : public BeamSource {
 public:
  /// Opens the file; the error names the file and the problem.
  static Result<std::unique_ptr<FileBeamSource>> Open(const radar::RadarSourceParams& p);
  PollResult Poll(RadarBeam* out, int timeout_ms, std::string* why) override;
  std::string Describe() const override;
  ~FileBeamSource() override;
  /// The waveform the file's header declares (the node rejects a file that disagrees with
  /// vehicle.yaml: its beams would be processed with the wrong bin sizes).
  RadarWaveform waveform() const;

 private:
  FileBeamSource(const radar::RadarSourceParams& p);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class SimBeamSource : public BeamSource {
 public:
  /// Rebuilds the drive and the radar scene of the dataset in p.dataset_dir.
  static Result<std::unique_ptr<SimBeamSource>> Open(const radar::RadarSourceParams& p);
  PollResult Poll(RadarBeam* out, int timeout_ms, std::string* why) override;
  std::string Describe() const override;
  ~SimBeamSource() override;
  /// The dataset's vehicle (waveform, sweep, extrinsics) — what the beams were made with.
  const VehicleParams& vehicle() const;
  /// Radar velocity in the radar frame at the dwell centre of beam `index` (truth, for tests): at
  /// the instant the beam was taken and with the true mounting (scenario calibration_error).
  Vec3 TruthRadarVelocity(uint64_t index) const;
  /// Number of beams the drive has; the time of a beam's dwell centre since the drive start.
  uint64_t beam_count() const;
  double BeamTime(uint64_t index) const;
  /// Synthesises beam `index` directly (no pacing; for tests and tools).
  void SynthesizeBeam(uint64_t index, RadarBeam* out) const;

 private:
  SimBeamSource();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Listens on a TCP port and reads beam records (roamer/formats/beam_file.h record layout: magic
/// "BEAM", uint32 record_bytes, …, CRC-32). One client at a time: a second client that connects
/// while one is active is sent one line ("busy, one client at a time") and closed at once, so
/// it never blocks; a client silent for tcp_idle_timeout_s is disconnected, so a stalled adapter
/// cannot hold the port. A length prefix other than one record of the configured waveform, or a
/// bad magic, resynchronises the stream on the next "BEAM" (one kDropped per resync): a corrupt
/// prefix costs that record, not the ones after it. A record with a bad CRC, size or NaN is
/// dropped.
struct TcpCounters {
  uint64_t clients_accepted = 0;
  uint64_t clients_refused = 0;   ///< second clients turned away while one was connected
  uint64_t idle_disconnects = 0;  ///< clients closed after tcp_idle_timeout_s without bytes
};

class TcpBeamSource : public BeamSource {
 public:
  /// `waveform` fixes the one record size a length prefix may announce.
  static Result<std::unique_ptr<TcpBeamSource>> Open(const radar::RadarSourceParams& p,
                                                     const RadarWaveform& waveform);
  PollResult Poll(RadarBeam* out, int timeout_ms, std::string* why) override;
  std::string Describe() const override;
  ~TcpBeamSource() override;
  /// The port actually bound (differs from the configured one when that is 0).
  int port() const;
  const TcpCounters& counters() const;

 private:
  TcpBeamSource();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The source the params name (not kPointCloud: see PointCloudSource); `waveform` is the vehicle's
/// (bounds TCP record sizes).
Result<std::unique_ptr<BeamSource>> OpenBeamSource(const radar::RadarSourceParams& p,
                                                   const RadarWaveform& waveform);

/// A dataset's Doppler point-cloud scans: radar_points.csv when the manifest lists it (an imported
/// recording), else rendered from a simulated dataset's scene by sim::PointCloudRadarModel
/// (default parameters, the dataset's seed). The error names the dataset and the problem.
Result<std::vector<RadarPointCloud>> LoadDatasetPointClouds(const std::string& dataset_dir);

/// Point-cloud scans of a dataset (LoadDatasetPointClouds), paced like the simulation source:
/// start_offset_s / start_beam (= first scan) / max_beams (scans) / start_at_unix_s as for beams.
class PointCloudSource {
 public:
  static Result<std::unique_ptr<PointCloudSource>> Open(const radar::RadarSourceParams& p);
  /// kBeam: *out holds the next scan; kWait; kEnd.
  PollResult Poll(RadarPointCloud* out, int timeout_ms);
  std::string Describe() const;
  size_t scan_count() const { return scans_.size(); }

 private:
  PointCloudSource(const radar::RadarSourceParams& p) : p_(p), pacer_(p.rate_factor) {}
  radar::RadarSourceParams p_;
  std::vector<RadarPointCloud> scans_;
  size_t next_ = 0, end_ = 0;
  Pacer pacer_;
};

}  // namespace roamer::radar_driver
