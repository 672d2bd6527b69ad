#pragma once
// UdpPoseSource: receives one pose per datagram (format in roamer/lidar/datagram.h) on an IPv4
// address and port; malformed datagrams are dropped and counted by reason.
#include <memory>

#include "roamer/core/status.h"
#include "roamer/lidar/pose_source.h"
#include "roamer/lidar/source_params.h"

namespace roamer::lidar {

class UdpPoseSource : public PoseSource {
 public:
  static Result<std::unique_ptr<UdpPoseSource>> Open(const LidarUdpSourceParams& params);
  ~UdpPoseSource() override;
  UdpPoseSource(const UdpPoseSource&) = delete;
  UdpPoseSource& operator=(const UdpPoseSource&) = delete;

  PollStatus Next(LidarPoseSample* out, int timeout_ms) override;
  const SourceStats& stats() const override { return stats_; }
  std::string Describe() const override;
  /// The port actually bound (useful with port 0).
  int bound_port() const { return bound_port_; }

 private:
  UdpPoseSource(const LidarUdpSourceParams& params, int fd, int port);
  LidarUdpSourceParams params_;
  int fd_ = -1;
  int bound_port_ = 0;
  SourceStats stats_;
};

/// Opens the configured source.
Result<std::unique_ptr<PoseSource>> OpenPoseSource(const LidarSourceParams& params);

}  // namespace roamer::lidar
