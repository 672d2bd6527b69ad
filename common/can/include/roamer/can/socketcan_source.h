#pragma once
// SocketCanSource: frames from a Linux SocketCAN interface (CAN_RAW).
//
// - Kernel filters pass only the configured ids; each mask includes CAN_EFF_FLAG and CAN_RTR_FLAG
//   so an 11-bit filter does not also pass the 29-bit id with the same number, nor remote frames.
// - Receive stamps come from the kernel (SO_TIMESTAMPNS, SCM_TIMESTAMPNS in recvmsg's control
//   data): the driver's receive time, not our scheduling time; user-space time only as fallback.
// - Error frames are enabled (CAN_RAW_ERR_FILTER) and counted (bus-off, controller, protocol).
// - Socket drops are reported by SO_RXQ_OVFL (a cumulative count in each message's cmsg).
// - Read() waits in epoll with a timeout, so the caller can stop.
// - When the interface goes down (ENETDOWN, ENODEV, ENXIO) the socket is closed and re-opened
//   with exponential backoff until the interface is back.
// This kernel may lack AF_CAN (socket() fails with EAFNOSUPPORT): that is a fatal ReadResult.
#include <cstdint>
#include <string>
#include <vector>

#include "roamer/can/frame_source.h"
#include "roamer/core/status.h"

struct can_filter;

namespace roamer::can {

struct SocketCanParams {
  std::string interface = "can0";    ///< SocketCAN interface name
  std::vector<uint32_t> ids;         ///< ids to receive (empty: all)
  bool extended_ids = false;         ///< the ids are 29-bit
  bool receive_error_frames = true;  ///< enable error frames (CAN_RAW_ERR_FILTER)
  int receive_buffer_bytes = 0;      ///< SO_RCVBUF (0: kernel default) [bytes]
  double reconnect_min_s = 0.1;      ///< first re-open delay after the interface went down [s]
  double reconnect_max_s = 5.0;      ///< backoff cap [s]

  Status Validate() const;
};

/// Kernel filter entry (can_id, can_mask) as the kernel wants it (flags included).
struct RawFilter {
  uint32_t can_id = 0;
  uint32_t can_mask = 0;
};
/// The CAN_RAW_FILTER list for the params (one exact-match filter per id).
std::vector<RawFilter> BuildRawFilters(const SocketCanParams& p);

class SocketCanSource : public CanFrameSource {
 public:
  explicit SocketCanSource(SocketCanParams p);
  ~SocketCanSource() override;
  SocketCanSource(const SocketCanSource&) = delete;
  SocketCanSource& operator=(const SocketCanSource&) = delete;

  /// Opens the socket now; Read() also opens lazily. kFatal-worthy errors are returned here too.
  Status Open();

  ReadResult Read(std::vector<TimedFrame>* out, int timeout_ms) override;
  const SourceCounters& counters() const override { return counters_; }
  std::vector<std::string> TakeMessages() override;
  std::string Describe() const override;

 private:
  void Close();
  void InterfaceLost(const std::string& why);
  int64_t MonotonicNs() const;

  SocketCanParams p_;
  SourceCounters counters_;
  std::vector<std::string> messages_;
  int fd_ = -1;
  int epoll_fd_ = -1;
  int open_errno_ = 0;        // errno of the last failed Open()
  bool down_ = false;         // lost the interface; reopening with backoff
  int64_t next_open_ns_ = 0;  // monotonic time of the next re-open attempt
  double backoff_s_ = 0.0;
  bool have_ovfl_ = false;
  uint32_t last_ovfl_ = 0;
};

}  // namespace roamer::can
