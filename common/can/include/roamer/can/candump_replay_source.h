#pragma once
// CandumpReplaySource: frames from a candump log, replayed
//   - as fast as possible (rate_factor 0), or
//   - paced on the host's monotonic clock at rate_factor × real time (1 = real time),
// starting at log time start_offset_s after the first frame (earlier lines are skipped) and, if
// duration_s > 0, ending duration_s of log time later.
// Frames keep their logged stamps unless restamp_to_now shifts them (by one constant, so the
// sensor-to-host relation of the recording is preserved) to start at the host's current time.
// Lines that do not parse are counted and reported with file name and line number; they never
// stop the replay. Blank lines are ignored.
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "roamer/can/frame_source.h"
#include "roamer/core/status.h"

namespace roamer::can {

struct CandumpReplayParams {
  std::string path;                 ///< candump log file
  double rate_factor = 1.0;         ///< replay speed (1 real time, 2 twice as fast, 0 unpaced) [1]
  double start_offset_s = 0.0;      ///< skip the log's first seconds [s]
  /// Host (realtime) time at which the log time first_stamp + start_offset_s is due; 0 = when
  /// the replay starts. Several replays given the same anchor stay in step (demo, fault tests).
  double start_at_unix_s = 0.0;
  double duration_s = 0.0;          ///< replay only this much log time after the start (0: all) [s]
  bool restamp_to_now = false;      ///< shift stamps so the first replayed frame is "now"
  size_t max_reported_errors = 50;  ///< parse errors reported one by one (all are counted)

  Status Validate() const;
};

class CandumpReplaySource : public CanFrameSource {
 public:
  explicit CandumpReplaySource(CandumpReplayParams p);
  /// Opens the file; returns why not (missing, unreadable).
  Status Open();

  ReadResult Read(std::vector<TimedFrame>* out, int timeout_ms) override;
  const SourceCounters& counters() const override { return counters_; }
  std::vector<std::string> TakeMessages() override;
  std::string Describe() const override;

  /// Lines read so far (including skipped and bad ones).
  uint64_t lines() const { return line_no_; }

 private:
  bool NextFrame();  // reads the next good line into pending_; false at end of file

  CandumpReplayParams p_;
  SourceCounters counters_;
  std::vector<std::string> messages_;
  std::ifstream in_;
  bool open_ = false;
  bool eof_ = false;
  uint64_t line_no_ = 0;
  bool have_pending_ = false;
  TimedFrame pending_;
  bool started_ = false;
  int64_t first_log_ns_ = 0;   // stamp of the log's first frame
  int64_t start_log_ns_ = 0;   // first replayed log stamp
  int64_t start_mono_ns_ = 0;  // monotonic time the replay started
  int64_t restamp_shift_ns_ = 0;
  int64_t last_log_ns_ = 0;
  bool have_first_ = false;
};

}  // namespace roamer::can
