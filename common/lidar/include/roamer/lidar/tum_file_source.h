#pragma once
// TumFileSource: replays a TUM pose stream ("t x y z qx qy qz qw", absolute T_{O L}) in real
// time, at a rate factor, or as fast as possible. Lines are read lazily (files may be long).
// Stamps must strictly increase: a line that goes back, or one stamped after its successor while
// the successor follows the history (a lone line in the future), is rejected and counted
// ("non_monotonic_stamp", "stamp_ahead_of_successor"); the lines around it still replay.
#include <fstream>
#include <functional>
#include <memory>
#include <optional>

#include "roamer/core/status.h"
#include "roamer/formats/tum.h"
#include "roamer/lidar/pose_source.h"
#include "roamer/lidar/source_params.h"

namespace roamer::lidar {

/// Time for the replay, injectable so tests need not sleep. Default: CLOCK_REALTIME and
/// std::this_thread::sleep_for.
struct ReplayClock {
  std::function<int64_t()> now_ns;
  std::function<void(int64_t)> sleep_ns;
  static ReplayClock System();
};

class TumFileSource : public PoseSource {
 public:
  static Result<std::unique_ptr<TumFileSource>> Open(const LidarFileSourceParams& params,
                                                     ReplayClock clock = ReplayClock::System());

  PollStatus Next(LidarPoseSample* out, int timeout_ms) override;
  const SourceStats& stats() const override { return stats_; }
  std::string Describe() const override;
  /// Host time at which pose with sample time `stamp_ns` is due (after the first pose was read).
  int64_t DueNs(int64_t stamp_ns) const;

 private:
  TumFileSource(const LidarFileSourceParams& params, ReplayClock clock);
  PollStatus ReadNext();  // fills pending_ or reports a bad line / the end
  PollStatus ReadLine(formats::TumPose* p);  // next parsed data line, or a bad line / the end
  PollStatus Reject(const std::string& reason, const std::string& why);

  LidarFileSourceParams params_;
  ReplayClock clock_;
  std::ifstream in_;
  SourceStats stats_;
  size_t line_no_ = 0;
  std::optional<formats::TumPose> pending_;
  std::optional<formats::TumPose> held_;    // read, released once the next line agrees
  std::optional<int64_t> last_released_ns_;
  std::optional<int64_t> first_stamp_ns_;   // first valid pose in the file
  std::optional<int64_t> anchor_stamp_ns_;  // first replayed pose (after start_offset_s)
  int64_t anchor_wall_ns_ = 0;
  uint32_t seq_ = 0;
  bool ended_ = false;
};

}  // namespace roamer::lidar
