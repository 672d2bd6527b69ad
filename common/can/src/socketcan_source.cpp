#include "roamer/can/socketcan_source.h"

#include "roamer/can/param_tables.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <thread>

#include "roamer/core/time.h"

namespace roamer::can {
namespace {

std::string ErrnoText(int e) {
  const char* name = "";
  switch (e) {
    case EAFNOSUPPORT:
      name = "EAFNOSUPPORT";
      break;
    case ENETDOWN:
      name = "ENETDOWN";
      break;
    case ENODEV:
      name = "ENODEV";
      break;
    case ENXIO:
      name = "ENXIO";
      break;
    case EPERM:
      name = "EPERM";
      break;
    case EACCES:
      name = "EACCES";
      break;
    case EPROTONOSUPPORT:
      name = "EPROTONOSUPPORT";
      break;
    default:
      break;
  }
  std::string s = std::strerror(e);
  if (*name) s += std::string(" (") + name + ")";
  return s;
}

bool IsInterfaceGone(int e) {
  return e == ENETDOWN || e == ENODEV || e == ENXIO || e == ENETUNREACH;
}

}  // namespace

Status SocketCanParams::Validate() const {
  if (Status s = CheckRanges(SocketCanParamTable(), *this); !s) return s;
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    return Status::Error("interface: must have 1.." + std::to_string(IFNAMSIZ - 1) + " characters");
  }
  const uint32_t max_id = extended_ids ? CAN_EFF_MASK : CAN_SFF_MASK;
  for (uint32_t id : ids) {
    if (id > max_id) return Status::Error("filter id " + std::to_string(id) + " out of range");
  }
  if (!(reconnect_max_s >= reconnect_min_s)) return Status::Error("reconnect_max_s: must be >= reconnect_min_s");
  return Status::Ok();
}

std::vector<RawFilter> BuildRawFilters(const SocketCanParams& p) {
  std::vector<RawFilter> f;
  for (uint32_t id : p.ids) {
    RawFilter r;
    // The mask includes the EFF and RTR flags: an exact match on the id length and on "data
    // frame", so 0x034 does not also pass 29-bit 0x00000034 or a remote request for 0x034.
    if (p.extended_ids) {
      r.can_id = (id & CAN_EFF_MASK) | CAN_EFF_FLAG;
      r.can_mask = CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    } else {
      r.can_id = id & CAN_SFF_MASK;
      r.can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    f.push_back(r);
  }
  return f;
}

SocketCanSource::SocketCanSource(SocketCanParams p) : p_(std::move(p)) {}

SocketCanSource::~SocketCanSource() { Close(); }

void SocketCanSource::Close() {
  if (epoll_fd_ >= 0) ::close(epoll_fd_);
  if (fd_ >= 0) ::close(fd_);
  epoll_fd_ = -1;
  fd_ = -1;
  have_ovfl_ = false;
}

int64_t SocketCanSource::MonotonicNs() const { return MonotonicNowNs(); }

Status SocketCanSource::Open() {
  Close();
  open_errno_ = 0;
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    open_errno_ = e;
    std::string why = "socket(AF_CAN, SOCK_RAW, CAN_RAW): " + ErrnoText(e);
    if (e == EAFNOSUPPORT) why += ": this kernel has no SocketCAN support (load can, can_raw)";
    return Status::Error(why);
  }
  fd_ = fd;
  auto fail = [&](const std::string& what) {
    const int e = errno;
    open_errno_ = e;
    Close();
    return Status::Error(what + ": " + ErrnoText(e));
  };
  const auto filters = BuildRawFilters(p_);
  if (!filters.empty()) {
    std::vector<can_filter> kf(filters.size());
    for (size_t i = 0; i < filters.size(); ++i) {
      kf[i].can_id = filters[i].can_id;
      kf[i].can_mask = filters[i].can_mask;
    }
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, kf.data(),
                   static_cast<socklen_t>(kf.size() * sizeof(can_filter))) < 0) {
      return fail("setsockopt(CAN_RAW_FILTER)");
    }
  }
  if (p_.receive_error_frames) {
    const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL |
                                    CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK | CAN_ERR_BUSOFF |
                                    CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
      return fail("setsockopt(CAN_RAW_ERR_FILTER)");
    }
  }
  const int on = 1;
  if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) < 0) {
    return fail("setsockopt(SO_TIMESTAMPNS)");
  }
  if (setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) < 0) {
    return fail("setsockopt(SO_RXQ_OVFL)");
  }
  if (p_.receive_buffer_bytes > 0 &&
      setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &p_.receive_buffer_bytes,
                 sizeof(p_.receive_buffer_bytes)) < 0) {
    return fail("setsockopt(SO_RCVBUF)");
  }
  const unsigned ifindex = if_nametoindex(p_.interface.c_str());
  if (ifindex == 0) return fail("interface '" + p_.interface + "' not found");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(ifindex);
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    return fail("bind to '" + p_.interface + "'");
  }
  epoll_fd_ = epoll_create1(EPOLL_CLOEXEC);
  if (epoll_fd_ < 0) return fail("epoll_create1");
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = fd_;
  if (epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd_, &ev) < 0) return fail("epoll_ctl");
  return Status::Ok();
}

void SocketCanSource::InterfaceLost(const std::string& why) {
  Close();
  if (!down_) {
    ++counters_.interface_down;
    messages_.push_back(p_.interface + ": " + why + "; re-opening with backoff");
  }
  down_ = true;
  backoff_s_ =
      backoff_s_ <= 0.0 ? p_.reconnect_min_s : std::min(backoff_s_ * 2.0, p_.reconnect_max_s);
  next_open_ns_ = MonotonicNs() + static_cast<int64_t>(backoff_s_ * 1e9);
}

ReadResult SocketCanSource::Read(std::vector<TimedFrame>* out, int timeout_ms) {
  if (fd_ < 0) {
    const int64_t now = MonotonicNs();
    if (now < next_open_ns_) {
      const int64_t wait_ns = std::min<int64_t>(next_open_ns_ - now, timeout_ms * 1'000'000LL);
      std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
      if (MonotonicNs() < next_open_ns_) return {ReadOutcome::kTimeout, ""};
    }
    const Status st = Open();
    if (!st) {
      if (IsInterfaceGone(open_errno_)) {
        InterfaceLost(st.reason);
        return {ReadOutcome::kTimeout, ""};
      }
      return {ReadOutcome::kFatal, st.reason};
    }
    if (down_) {
      ++counters_.reconnects;
      messages_.push_back(p_.interface + ": re-opened");
    }
    down_ = false;
    backoff_s_ = 0.0;
  }

  epoll_event ev{};
  const int n = epoll_wait(epoll_fd_, &ev, 1, timeout_ms);
  if (n < 0) {
    if (errno == EINTR) return {ReadOutcome::kTimeout, ""};
    return {ReadOutcome::kFatal, "epoll_wait: " + ErrnoText(errno)};
  }
  if (n == 0) return {ReadOutcome::kTimeout, ""};

  const size_t before = out->size();
  // Drain what is queued, bounded so one call cannot starve the caller's stop check.
  for (int i = 0; i < 512; ++i) {
    can_frame kf{};
    char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(uint32_t)) + 64];
    iovec iov{&kf, sizeof(kf)};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    const ssize_t nbytes = recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (nbytes < 0) {
      const int e = errno;
      if (e == EINTR) continue;
      if (e == EAGAIN || e == EWOULDBLOCK) break;
      if (IsInterfaceGone(e)) {
        InterfaceLost("recvmsg: " + ErrnoText(e));
        break;
      }
      return {ReadOutcome::kFatal, "recvmsg: " + ErrnoText(e)};
    }
    if (static_cast<size_t>(nbytes) != sizeof(can_frame)) continue;  // not a classic frame
    int64_t stamp_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
        stamp_ns = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        uint32_t dropped = 0;
        std::memcpy(&dropped, CMSG_DATA(c), sizeof(dropped));
        // Cumulative since the socket opened: count the increase.
        if (have_ovfl_ && dropped >= last_ovfl_) counters_.kernel_drops += dropped - last_ovfl_;
        if (!have_ovfl_) counters_.kernel_drops += dropped;
        have_ovfl_ = true;
        last_ovfl_ = dropped;
      }
    }
    if (stamp_ns == 0) stamp_ns = RealtimeNowNs();
    TimedFrame tf;
    tf.stamp_ns = stamp_ns;
    tf.iface = p_.interface;
    CanFrame& f = tf.frame;
    if (kf.can_id & CAN_ERR_FLAG) {
      f.error = true;
      f.id = kf.can_id & CAN_ERR_MASK;
    } else if (kf.can_id & CAN_EFF_FLAG) {
      f.extended = true;
      f.id = kf.can_id & CAN_EFF_MASK;
    } else {
      f.id = kf.can_id & CAN_SFF_MASK;
    }
    f.rtr = (kf.can_id & CAN_RTR_FLAG) != 0 && !f.error;
    f.len = std::min<uint8_t>(kf.can_dlc, CAN_MAX_DLEN);
    if (!f.rtr) std::memcpy(f.data, kf.data, f.len);
    if (f.error) CountErrorFrame(f, &counters_);
    ++counters_.frames;
    out->push_back(std::move(tf));
  }
  if (ev.events & (EPOLLERR | EPOLLHUP)) {
    int err = 0;
    socklen_t len = sizeof(err);
    if (fd_ >= 0 && getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len) == 0 && err != 0) {
      if (IsInterfaceGone(err)) {
        InterfaceLost("socket error: " + ErrnoText(err));
      } else {
        return {ReadOutcome::kFatal, "socket error: " + ErrnoText(err)};
      }
    }
  }
  return {out->size() > before ? ReadOutcome::kFrames : ReadOutcome::kTimeout, ""};
}

std::vector<std::string> SocketCanSource::TakeMessages() {
  std::vector<std::string> m;
  m.swap(messages_);
  return m;
}

std::string SocketCanSource::Describe() const {
  return "SocketCAN " + p_.interface + " (" + std::to_string(p_.ids.size()) + " id filters, " +
         (p_.extended_ids ? "29-bit" : "11-bit") + ")";
}

}  // namespace roamer::can
