#include "roamer/lidar/udp_source.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <string>

#include "roamer/lidar/datagram.h"
#include "roamer/lidar/tum_file_source.h"

namespace roamer::lidar {

Result<std::unique_ptr<UdpPoseSource>> UdpPoseSource::Open(const LidarUdpSourceParams& params) {
  using R = Result<std::unique_ptr<UdpPoseSource>>;
  if (Status s = params.Validate(); !s) return R::Error(s.reason);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return R::Error(std::string("udp: socket(): ") + std::strerror(errno));
  // No SO_REUSEADDR / SO_REUSEPORT: on Linux either lets a second UDP socket bind the same
  // port, and two bridges would then split (or steal) the datagrams unnoticed. The second bind
  // fails with EADDRINUSE instead (UDP has no TIME_WAIT, so a restart needs no reuse).
  const int rcvbuf = params.receive_buffer_bytes;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(params.port));
  ::inet_pton(AF_INET, params.bind_address.c_str(), &addr.sin_addr);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd);
    return R::Error("udp: bind " + params.bind_address + ":" + std::to_string(params.port) + ": " +
                    std::strerror(err) +
                    (err == EADDRINUSE ? " (another LiDAR bridge, or another program, owns the port)" : ""));
  }
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  return R::Ok(std::unique_ptr<UdpPoseSource>(new UdpPoseSource(params, fd, ntohs(addr.sin_port))));
}

UdpPoseSource::UdpPoseSource(const LidarUdpSourceParams& params, int fd, int port)
    : params_(params), fd_(fd), bound_port_(port) {}

UdpPoseSource::~UdpPoseSource() {
  if (fd_ >= 0) ::close(fd_);
}

std::string UdpPoseSource::Describe() const {
  return "udp " + params_.bind_address + ":" + std::to_string(bound_port_);
}

PollStatus UdpPoseSource::Next(LidarPoseSample* out, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int n = ::poll(&p, 1, std::max(timeout_ms, 0));
  if (n < 0) {
    if (errno == EINTR) return PollStatus::kTimeout;  // a signal: let the caller check stop
    stats_.last_error = std::string("udp: poll(): ") + std::strerror(errno);
    return PollStatus::kError;
  }
  if (n == 0) return PollStatus::kTimeout;
  // One byte more than the largest valid datagram; MSG_TRUNC makes recv report the real size
  // of an oversized datagram so it is rejected rather than silently cut.
  std::array<uint8_t, kDatagramSizeWithCov + 1> buf{};
  const ssize_t got = ::recv(fd_, buf.data(), buf.size(), MSG_TRUNC | MSG_DONTWAIT);
  if (got < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return PollStatus::kTimeout;
    stats_.last_error = std::string("udp: recv(): ") + std::strerror(errno);
    return PollStatus::kError;
  }
  ++stats_.inputs;
  const size_t size = static_cast<size_t>(got);
  const DatagramError e =
      size > buf.size() ? DatagramError::kWrongSize : DecodeLidarDatagram(buf.data(), size, out);
  if (e != DatagramError::kNone) {
    ++stats_.rejected[ToString(e)];
    stats_.last_error = "udp: datagram of " + std::to_string(size) + " bytes: " + ToString(e);
    return PollStatus::kRejected;
  }
  ++stats_.poses;
  return PollStatus::kPose;
}

Result<std::unique_ptr<PoseSource>> OpenPoseSource(const LidarSourceParams& params) {
  using R = Result<std::unique_ptr<PoseSource>>;
  if (params.type == LidarSourceType::kRos2Odometry)
    return R::Error("source ros2_odometry needs a DDS participant: the service opens it");
  if (params.type == LidarSourceType::kUdp) {
    auto r = UdpPoseSource::Open(params.udp);
    if (!r) return R::Error(r.reason);
    return R::Ok(std::move(*r));
  }
  auto r = TumFileSource::Open(params.file);
  if (!r) return R::Error(r.reason);
  return R::Ok(std::move(*r));
}

}  // namespace roamer::lidar
