#pragma once
// XsensAssembler: groups decoded Xsens CAN frames into complete samples.
//
// The MTi sends each output sample as a burst of frames that starts with SampleTime, whose id
// (0x005) has the highest priority of the set, so CAN arbitration never delays it behind frames of
// its own group. Hence:
//   - a SampleTime frame opens a group (and closes the previous one);
//   - every other frame belongs to the open group, in any order (within-group reordering is normal:
//     the sensor's transmit mailboxes and the bus arbitration reorder by id);
//   - a group is emitted as soon as every configured message is in, exactly once;
//   - a group still incomplete when the next SampleTime arrives is dropped, never half-published.
// A frame whose message the open group already holds is a duplicate if its payload is identical
// (ignored) and a conflict otherwise: then the group cannot be trusted (a frame from another group
// crossed the SampleTime boundary or the bus corrupted one), so it is dropped if not yet emitted.
// GroupCounter jumps between emitted groups count the groups lost before they reached us.
#include <array>
#include <cstdint>
#include <optional>

#include "roamer/can/can_frame.h"
#include "roamer/can/xsens.h"

namespace roamer::can {

/// Why frames or samples were dropped, and what was seen (monotonic counts since construction).
struct XsensCounters {
  uint64_t frames = 0;              ///< frames pushed
  uint64_t data_frames = 0;         ///< frames that carried a configured Xsens message
  uint64_t samples = 0;             ///< complete samples emitted
  uint64_t unknown_id = 0;          ///< data frames with an id not in the configuration
  uint64_t non_data_frames = 0;     ///< error, remote or CAN FD frames (not Xsens data)
  uint64_t wrong_dlc = 0;           ///< configured id with the wrong payload length
  uint64_t duplicate_frames = 0;    ///< identical repeat of a message already in the group
  uint64_t conflicting_frames = 0;  ///< different payload for a message already in the group
  uint64_t orphan_frames = 0;  ///< data frames with no open group (before the first SampleTime)
  uint64_t incomplete_samples = 0;  ///< groups dropped because a message was missing
  uint64_t conflicted_samples = 0;  ///< groups dropped because of a conflicting frame
  uint64_t duplicate_groups = 0;  ///< complete groups repeating the previous GroupCounter (dropped)
  uint64_t lost_groups = 0;       ///< groups never seen at all (GroupCounter jumps)
  uint64_t counter_restarts = 0;  ///< GroupCounter went backwards (sensor restart)
  /// Missing messages in dropped groups, indexed by XsensMessage.
  std::array<uint64_t, 10> missing_by_message{};
};

/// A complete sample and the host receive stamp of its SampleTime frame.
struct AssembledSample {
  XsensSample sample;
  int64_t receive_stamp_ns = 0;  ///< receive time of the group's SampleTime frame [ns, host]
};

class XsensAssembler {
 public:
  /// `cfg` must be valid (XsensCanConfig::Validate()).
  explicit XsensAssembler(const XsensCanConfig& cfg);

  /// Feeds one received frame; returns the sample it completed, if any.
  std::optional<AssembledSample> Push(const TimedFrame& f);
  /// Ends the stream: an open incomplete group is counted as dropped.
  void Flush();

  const XsensCounters& counters() const { return counters_; }

 private:
  void CloseGroup();
  uint32_t Bit(XsensMessage m) const { return 1u << static_cast<unsigned>(m); }

  XsensCanConfig cfg_;
  uint32_t required_mask_ = 0;
  XsensCounters counters_;

  bool open_ = false;        // a SampleTime opened the current group
  bool emitted_ = false;     // the current group was emitted
  bool conflicted_ = false;  // the current group saw a conflicting frame
  uint32_t have_mask_ = 0;
  XsensSample sample_;
  int64_t receive_stamp_ns_ = 0;
  std::array<CanFrame, 10> frames_{};  // payload of each message in the current group

  bool have_last_counter_ = false;
  uint16_t last_counter_ = 0;
  uint64_t dropped_since_emit_ = 0;
};

}  // namespace roamer::can
