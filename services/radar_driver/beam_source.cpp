#include "beam_source.h"

#include "roamer/core/time.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <thread>

#include "roamer/config/scenario_yaml.h"
#include "roamer/config/vehicle_yaml.h"
#include "roamer/dataset/dataset.h"
#include "roamer/dataset/radar_points.h"
#include "roamer/dataset/writer.h"
#include "roamer/formats/beam_file.h"
#include "roamer/sim/drive.h"
#include "roamer/sim/pointcloud_radar.h"
#include "roamer/sim/radar_beam_synthesizer.h"
#include "roamer/sim/radar_scene.h"

namespace roamer::radar_driver {

namespace {
int64_t SteadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
int64_t HostNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
// Sleeps up to `timeout_ms` towards a due time; true if the beam is due now.
bool WaitUntilDue(Pacer* pacer, int64_t stamp_ns, int timeout_ms) {
  const double ms = pacer->MsUntilDue(stamp_ns);
  if (ms <= 0.0) return true;
  const double wait = std::min<double>(ms, timeout_ms);
  std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int64_t>(wait * 1000.0)));
  return pacer->MsUntilDue(stamp_ns) <= 0.0;
}
}  // namespace

double Pacer::MsUntilDue(int64_t stamp_ns) {
  if (rate_factor_ <= 0.0) return 0.0;
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    first_stamp_ns_ = stamp_ns;
    first_wall_ = now;
    if (start_at_unix_s_ > 0.0) {
      if (anchor_stamp_ns_ != 0) first_stamp_ns_ = anchor_stamp_ns_;
      // The first beam is due at the anchor (realtime clock), mapped onto the steady clock.
      const double until_s = start_at_unix_s_ - std::chrono::duration<double>(
                                                    std::chrono::system_clock::now().time_since_epoch()).count();
      first_wall_ = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(until_s));
    } else {
      return 0.0;
    }
  }
  const double due_s = static_cast<double>(stamp_ns - first_stamp_ns_) * 1e-9 / rate_factor_;
  const double elapsed_s = std::chrono::duration<double>(now - first_wall_).count();
  return (due_s - elapsed_s) * 1e3;
}

// ---------------------------------------------------------------------------------------------
// File

struct FileBeamSource::Impl {
  radar::RadarSourceParams p;
  formats::BeamFileReader reader;
  uint64_t next = 0, end = 0;
  Pacer pacer{1.0};
  bool have_pending = false;
  RadarBeam pending;
};

FileBeamSource::FileBeamSource(const radar::RadarSourceParams& p) : impl_(new Impl) {
  impl_->p = p;
  impl_->pacer = Pacer(p.rate_factor, p.start_at_unix_s);
}
FileBeamSource::~FileBeamSource() = default;

Result<std::unique_ptr<FileBeamSource>> FileBeamSource::Open(const radar::RadarSourceParams& p) {
  std::unique_ptr<FileBeamSource> s(new FileBeamSource(p));
  if (auto st = s->impl_->reader.Open(p.beam_file); !st)
    return Result<std::unique_ptr<FileBeamSource>>::Error(st.reason);
  const uint64_t n = s->impl_->reader.info().beam_count;
  s->impl_->next = std::min(p.start_beam, n);
  s->impl_->end = p.max_beams ? std::min(n, s->impl_->next + p.max_beams) : n;
  return Result<std::unique_ptr<FileBeamSource>>::Ok(std::move(s));
}

PollResult FileBeamSource::Poll(RadarBeam* out, int timeout_ms, std::string* why) {
  Impl& m = *impl_;
  if (!m.have_pending) {
    if (m.next >= m.end) return PollResult::kEnd;
    const uint64_t i = m.next++;
    if (auto st = m.reader.Read(i, &m.pending); !st) {
      *why = st.reason;
      return PollResult::kDropped;
    }
    m.have_pending = true;
  }
  if (!WaitUntilDue(&m.pacer, m.pending.stamp_ns, timeout_ms)) return PollResult::kWait;
  m.have_pending = false;
  *out = std::move(m.pending);
  if (m.p.restamp_to_now) out->stamp_ns = HostNowNs();
  return PollResult::kBeam;
}

RadarWaveform FileBeamSource::waveform() const { return impl_->reader.Waveform(); }

std::string FileBeamSource::Describe() const {
  return "beam_file " + impl_->p.beam_file + " (" + std::to_string(impl_->reader.info().beam_count) +
         " beams, replaying " + std::to_string(impl_->next) + ".." + std::to_string(impl_->end) +
         ", rate_factor " + std::to_string(impl_->p.rate_factor) + ")";
}

// ---------------------------------------------------------------------------------------------
// Simulation

struct SimBeamSource::Impl {
  radar::RadarSourceParams p;
  VehicleParams vehicle;
  std::unique_ptr<sim::Drive> drive;
  std::unique_ptr<sim::BeamSynthesizer> synth;
  sim::CalibrationError calibration;  ///< truth minus nominal (radar rotation and time offset)
  uint64_t seed = 0, next = 0, end = 0, count = 0;
  Pacer pacer{1.0};
  std::string name;
};

SimBeamSource::SimBeamSource() : impl_(new Impl) {}
SimBeamSource::~SimBeamSource() = default;

Result<std::unique_ptr<SimBeamSource>> SimBeamSource::Open(const radar::RadarSourceParams& p) {
  using R = Result<std::unique_ptr<SimBeamSource>>;
  std::unique_ptr<SimBeamSource> s(new SimBeamSource());
  Impl& m = *s->impl_;
  m.p = p;
  auto ds = dataset::OpenDataset(p.dataset_dir);
  if (!ds) return R::Error(ds.reason);
  sim::ScenarioParams scenario;
  try {
    scenario = config::LoadScenarioFile(ds->scenario_path());
    m.vehicle = config::LoadVehicleFile(ds->vehicle_path());
  } catch (const std::exception& e) {
    return R::Error(p.dataset_dir + ": " + e.what());
  }
  auto drive = sim::Drive::Build(scenario, m.vehicle, ds->seed());
  if (!drive) return R::Error(p.dataset_dir + ": drive: " + drive.reason);
  m.drive = std::make_unique<sim::Drive>(std::move(*drive));
  sim::RadarSimParams radar_params;
  if (auto st = dataset::ApplyRadarSceneOverrides(scenario.radar_scene, &radar_params); !st)
    return R::Error(p.dataset_dir + ": " + st.reason);
  auto scene = sim::RadarScene::Read(ds->paths().radar_scene_bin);
  if (!scene) return R::Error(scene.reason);
  m.seed = ds->seed();
  // The beams see the TRUE mounting (scenario calibration_error; nominal by default) while
  // vehicle() stays the nominal file every consumer reads.
  m.calibration = scenario.calibration_error;
  VehicleParams truth_vehicle = m.vehicle;
  truth_vehicle.T_imu_radar = m.calibration.TrueImuRadar(m.vehicle.T_imu_radar);
  m.synth = std::make_unique<sim::BeamSynthesizer>(truth_vehicle, radar_params, m.drive->terrain(),
                                                   *scene, m.seed);
  if (!m.synth->status()) return R::Error("beam synthesizer: " + m.synth->status().reason);
  m.count = sim::BeamCount(m.vehicle.radar_sweep, m.drive->duration_s());
  const uint64_t offset_beam =
      static_cast<uint64_t>(std::ceil(p.start_offset_s / m.vehicle.radar_sweep.beam_period_s - 1e-9));
  m.next = std::min(std::max(p.start_beam, offset_beam), m.count);
  // start_at_unix_s is when drive time start_offset_s is due (as for the IMU and LiDAR replays).
  m.pacer = Pacer(p.rate_factor, p.start_at_unix_s, m.drive->t0_ns() + SecondsToNs(p.start_offset_s));
  m.end = p.max_beams ? std::min(m.count, m.next + p.max_beams) : m.count;
  m.name = ds->scenario_name();
  return R::Ok(std::move(s));
}

const VehicleParams& SimBeamSource::vehicle() const { return impl_->vehicle; }
uint64_t SimBeamSource::beam_count() const { return impl_->count; }

double SimBeamSource::BeamTime(uint64_t index) const {
  return sim::ScheduleBeam(impl_->vehicle.radar_sweep, index, impl_->drive->t0_ns()).t_s;
}

Vec3 SimBeamSource::TruthRadarVelocity(uint64_t index) const {
  const auto sb = sim::ScheduleBeam(impl_->vehicle.radar_sweep, index, impl_->drive->t0_ns());
  const sim::CalibrationError& c = impl_->calibration;
  return sim::RadarMotion(impl_->drive->truth().At(c.RadarTakenAt(sb.t_s, impl_->drive->duration_s())),
                          c.TrueImuRadar(impl_->vehicle.T_imu_radar))
      .v_radar_mps;
}

void SimBeamSource::SynthesizeBeam(uint64_t index, RadarBeam* out) const {
  const auto sb = sim::ScheduleBeam(impl_->vehicle.radar_sweep, index, impl_->drive->t0_ns());
  // The beam stamped t was taken at t − δt_radar (calibration_error).
  const double t_taken = impl_->calibration.RadarTakenAt(sb.t_s, impl_->drive->duration_s());
  impl_->synth->Synthesize(impl_->drive->truth().At(t_taken), index, sb.azimuth_rad,
                           sb.elevation_rad, sb.stamp_ns, out);
  out->seq = static_cast<uint32_t>(index);
}

PollResult SimBeamSource::Poll(RadarBeam* out, int timeout_ms, std::string* why) {
  Impl& m = *impl_;
  if (m.next >= m.end) return PollResult::kEnd;
  const auto sb = sim::ScheduleBeam(m.vehicle.radar_sweep, m.next, m.drive->t0_ns());
  if (!WaitUntilDue(&m.pacer, sb.stamp_ns, timeout_ms)) return PollResult::kWait;
  SynthesizeBeam(m.next, out);
  ++m.next;
  if (m.p.restamp_to_now) out->stamp_ns = HostNowNs();
  return PollResult::kBeam;
}

std::string SimBeamSource::Describe() const {
  return "simulation " + impl_->p.dataset_dir + " (scenario " + impl_->name + ", seed " +
         std::to_string(impl_->seed) + ", " + std::to_string(impl_->count) + " beams, replaying " +
         std::to_string(impl_->next) + ".." + std::to_string(impl_->end) + ", rate_factor " +
         std::to_string(impl_->p.rate_factor) + ")";
}

// ---------------------------------------------------------------------------------------------
// Point clouds

Result<std::vector<RadarPointCloud>> LoadDatasetPointClouds(const std::string& dir) {
  using R = Result<std::vector<RadarPointCloud>>;
  auto ds = dataset::OpenDataset(dir);
  if (!ds) return R::Error(ds.reason);
  if (ds->HasFile("radar_points.csv")) {
    auto r = dataset::ReadRadarPointsFile(ds->paths().radar_points);
    if (!r) return R::Error(r.reason);
    return R::Ok(std::move(*r));
  }
  if (ds->imported()) return R::Error(dir + ": imported dataset without radar_points.csv (no radar topic mapped)");
  try {
    const sim::ScenarioParams scenario = config::LoadScenarioFile(ds->scenario_path());
    const VehicleParams vehicle = config::LoadVehicleFile(ds->vehicle_path());
    auto drive = sim::Drive::Build(scenario, vehicle, ds->seed());
    if (!drive) return R::Error(dir + ": drive: " + drive.reason);
    auto scene = sim::RadarScene::Read(ds->paths().radar_scene_bin);
    if (!scene) return R::Error(scene.reason);
    const sim::PointCloudRadarParams rp;
    const sim::CalibrationError& cal = scenario.calibration_error;
    const sim::PointCloudRadarModel model(rp, cal.TrueImuRadar(vehicle.T_imu_radar), drive->terrain(), *scene,
                                          ds->seed());
    std::vector<RadarPointCloud> out;
    const uint64_t n = model.ScanCount(drive->duration_s());
    out.reserve(n);
    for (uint64_t i = 0; i < n; ++i) {
      const double t = model.ScanTime(i);
      const double t_taken = cal.RadarTakenAt(t, drive->duration_s());
      out.push_back(model.Render(drive->truth().At(t_taken), i, drive->t0_ns() + SecondsToNs(t)).cloud);
    }
    return R::Ok(std::move(out));
  } catch (const std::exception& e) {
    return R::Error(dir + ": " + e.what());
  }
}

Result<std::unique_ptr<PointCloudSource>> PointCloudSource::Open(const radar::RadarSourceParams& p) {
  using R = Result<std::unique_ptr<PointCloudSource>>;
  std::unique_ptr<PointCloudSource> s(new PointCloudSource(p));
  auto scans = LoadDatasetPointClouds(p.dataset_dir);
  if (!scans) return R::Error(scans.reason);
  s->scans_ = std::move(*scans);
  size_t first = std::min<size_t>(p.start_beam, s->scans_.size());
  if (!s->scans_.empty() && p.start_offset_s > 0.0) {
    const int64_t from = s->scans_.front().stamp_ns + SecondsToNs(p.start_offset_s);
    while (first < s->scans_.size() && s->scans_[first].stamp_ns < from) ++first;
  }
  s->next_ = first;
  s->end_ = p.max_beams ? std::min(s->scans_.size(), first + p.max_beams) : s->scans_.size();
  const int64_t anchor = s->scans_.empty() ? 0 : s->scans_.front().stamp_ns + SecondsToNs(p.start_offset_s);
  s->pacer_ = Pacer(p.rate_factor, p.start_at_unix_s, anchor);
  return R::Ok(std::move(s));
}

PollResult PointCloudSource::Poll(RadarPointCloud* out, int timeout_ms) {
  if (next_ >= end_) return PollResult::kEnd;
  if (!WaitUntilDue(&pacer_, scans_[next_].stamp_ns, timeout_ms)) return PollResult::kWait;
  *out = scans_[next_++];
  if (p_.restamp_to_now) out->stamp_ns = HostNowNs();
  return PollResult::kBeam;
}

std::string PointCloudSource::Describe() const {
  return "pointcloud " + p_.dataset_dir + " (" + std::to_string(scans_.size()) + " scans, replaying " +
         std::to_string(next_) + ".." + std::to_string(end_) + ", rate_factor " + std::to_string(p_.rate_factor) + ")";
}

// ---------------------------------------------------------------------------------------------
// TCP

struct TcpBeamSource::Impl {
  radar::RadarSourceParams p;
  size_t expected_record_bytes = 0;  // one record of the configured waveform
  int listen_fd = -1;
  int client_fd = -1;
  int port = 0;
  int64_t last_rx_ns = 0;    // steady time of the client's last bytes (or its connection)
  TcpCounters counters;
  std::vector<uint8_t> buf;  // bytes received and not yet consumed
  size_t head = 0;           // consumed prefix of buf
  bool resyncing = false;    // inside a garbage run: report it once, not per byte
  ~Impl() {
    if (client_fd >= 0) ::close(client_fd);
    if (listen_fd >= 0) ::close(listen_fd);
  }
  size_t available() const { return buf.size() - head; }
  void Compact() {
    if (head > 0 && (head > (1u << 20) || head == buf.size())) {
      buf.erase(buf.begin(), buf.begin() + static_cast<long>(head));
      head = 0;
    }
  }
  // Drops bytes until the next "BEAM" magic (or keeps the last 3 bytes that could start one).
  void Resync() {
    static const uint8_t kMagic[4] = {'B', 'E', 'A', 'M'};
    size_t i = head + 1;
    for (; i + 4 <= buf.size(); ++i)
      if (std::memcmp(buf.data() + i, kMagic, 4) == 0) break;
    head = std::min(i, buf.size());
    Compact();
  }
  // Closes the client; returns the bytes of an unfinished record left behind (0 inside garbage,
  // which was already reported).
  size_t CloseClient() {
    ::close(client_fd);
    client_fd = -1;
    const size_t partial = resyncing ? 0 : available();
    buf.clear();
    head = 0;
    resyncing = false;
    return partial;
  }
};

TcpBeamSource::TcpBeamSource() : impl_(new Impl) {}
TcpBeamSource::~TcpBeamSource() = default;
int TcpBeamSource::port() const { return impl_->port; }
const TcpCounters& TcpBeamSource::counters() const { return impl_->counters; }

Result<std::unique_ptr<TcpBeamSource>> TcpBeamSource::Open(const radar::RadarSourceParams& p,
                                                           const RadarWaveform& waveform) {
  using R = Result<std::unique_ptr<TcpBeamSource>>;
  std::unique_ptr<TcpBeamSource> s(new TcpBeamSource());
  Impl& m = *s->impl_;
  m.p = p;
  m.expected_record_bytes = formats::BeamRecordBytes(waveform.n_range, waveform.n_doppler, waveform.pixels());
  m.listen_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (m.listen_fd < 0) return R::Error(std::string("tcp: socket: ") + std::strerror(errno));
  // SO_REUSEADDR only lets a restarted driver bind past TIME_WAIT; it does not let two live
  // listeners share the port (that is SO_REUSEPORT, never set), so a second driver fails here.
  const int one = 1;
  ::setsockopt(m.listen_fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(p.tcp_port));
  if (::inet_pton(AF_INET, p.tcp_bind_address.c_str(), &addr.sin_addr) != 1)
    return R::Error("tcp: bad bind address '" + p.tcp_bind_address + "'");
  if (::bind(m.listen_fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0)
    return R::Error("tcp: bind " + p.tcp_bind_address + ":" + std::to_string(p.tcp_port) + ": " +
                    std::strerror(errno) + (errno == EADDRINUSE ? " (another radar driver running?)" : ""));
  if (::listen(m.listen_fd, 4) != 0) return R::Error(std::string("tcp: listen: ") + std::strerror(errno));
  socklen_t len = sizeof(addr);
  ::getsockname(m.listen_fd, reinterpret_cast<sockaddr*>(&addr), &len);
  m.port = ntohs(addr.sin_port);
  return R::Ok(std::move(s));
}

PollResult TcpBeamSource::Poll(RadarBeam* out, int timeout_ms, std::string* why) {
  Impl& m = *impl_;
  const int64_t deadline = SteadyNowNs() + static_cast<int64_t>(timeout_ms) * 1000000;
  for (;;) {
    // 1. A whole record buffered? Decode it. The length prefix is trusted only if it is the
    //    size of one record of the configured waveform: any other value is a corrupt prefix,
    //    which costs that record only (resynchronise on the next magic), never the stream.
    if (m.available() >= formats::kBeamRecordPrefixBytes) {
      size_t n = 0;
      Status st = formats::PeekBeamRecordBytes(m.buf.data() + m.head, &n);
      if (st && n != m.expected_record_bytes)
        st = Status::Error("beam record: record_bytes " + std::to_string(n) + ", expected " +
                           std::to_string(m.expected_record_bytes) + " for the configured waveform");
      if (!st) {
        const bool first = !m.resyncing;
        m.resyncing = true;
        m.Resync();
        if (first) {
          *why = "tcp: " + st.reason + "; resynchronising on the next 'BEAM'";
          return PollResult::kDropped;
        }
        continue;
      }
      if (m.available() >= n) {
        const Status dst = formats::DecodeBeamRecord(m.buf.data() + m.head, n, out);
        m.head += n;
        m.resyncing = false;
        m.Compact();
        if (!dst) {
          *why = "tcp: " + dst.reason;
          return PollResult::kDropped;
        }
        if (m.p.restamp_to_now) out->stamp_ns = HostNowNs();
        return PollResult::kBeam;
      }
    }
    // 2. A client silent for longer than the idle timeout loses the connection.
    const int64_t now_ns = SteadyNowNs();
    if (m.client_fd >= 0 && now_ns - m.last_rx_ns > SecondsToNs(m.p.tcp_idle_timeout_s)) {
      ++m.counters.idle_disconnects;
      const size_t partial = m.CloseClient();
      *why = "tcp: client idle for more than " + std::to_string(m.p.tcp_idle_timeout_s) +
             " s, disconnected" +
             (partial ? " (" + std::to_string(partial) + " bytes of a truncated beam dropped)" : "");
      return partial ? PollResult::kDropped : PollResult::kNotice;
    }
    // 3. Wait for a client, for bytes, or for a second client (refused at once).
    int64_t left_ms = (deadline - now_ns) / 1000000;
    if (left_ms <= 0) return PollResult::kWait;
    if (m.client_fd >= 0)
      left_ms = std::min<int64_t>(left_ms, (m.last_rx_ns + SecondsToNs(m.p.tcp_idle_timeout_s) - now_ns) / 1000000 + 1);
    pollfd pfd[2]{};
    pfd[0].fd = m.listen_fd;
    pfd[0].events = POLLIN;
    pfd[1].fd = m.client_fd;  // -1: ignored by poll
    pfd[1].events = POLLIN;
    const int r = ::poll(pfd, 2, static_cast<int>(std::max<int64_t>(left_ms, 0)));
    if (r < 0) return PollResult::kWait;  // EINTR: the node calls again
    if (r == 0) continue;                 // timeout: re-check idle and deadline
    if (pfd[0].revents & POLLIN) {
      const int fd = ::accept4(m.listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd >= 0 && m.client_fd < 0) {
        m.client_fd = fd;
        m.last_rx_ns = SteadyNowNs();
        m.buf.clear();
        m.head = 0;
        m.resyncing = false;
        ++m.counters.clients_accepted;
        continue;
      }
      if (fd >= 0) {
        // One client at a time: tell the second one why, close, and carry on with the first.
        static const char kBusy[] =
            "roamer_radar_driver: busy, one client at a time (another adapter is connected)\n";
        (void)::send(fd, kBusy, sizeof(kBusy) - 1, MSG_NOSIGNAL | MSG_DONTWAIT);
        ::close(fd);
        ++m.counters.clients_refused;
        *why = "tcp: refused a second client while one is connected";
        return PollResult::kNotice;
      }
    }
    if (m.client_fd < 0 || !(pfd[1].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    uint8_t tmp[1 << 16];
    const ssize_t got = ::recv(m.client_fd, tmp, sizeof(tmp), 0);
    if (got > 0) {
      m.last_rx_ns = SteadyNowNs();
      m.buf.insert(m.buf.end(), tmp, tmp + got);
      continue;
    }
    if (got < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    // Disconnect (or error): a partial record left behind is a truncated beam.
    const size_t partial = m.CloseClient();
    if (partial > 0) {
      *why = "tcp: client disconnected inside a record (" + std::to_string(partial) +
             " bytes of a truncated beam dropped)";
      return PollResult::kDropped;
    }
  }
}

std::string TcpBeamSource::Describe() const {
  return "tcp " + impl_->p.tcp_bind_address + ":" + std::to_string(impl_->port) +
         " (beam records of " + std::to_string(impl_->expected_record_bytes) +
         " bytes, one client at a time, idle timeout " + std::to_string(impl_->p.tcp_idle_timeout_s) + " s)";
}

Result<std::unique_ptr<BeamSource>> OpenBeamSource(const radar::RadarSourceParams& p,
                                                   const RadarWaveform& waveform) {
  using R = Result<std::unique_ptr<BeamSource>>;
  switch (p.kind) {
    case radar::BeamSourceKind::kBeamFile: {
      auto s = FileBeamSource::Open(p);
      if (!s) return R::Error(s.reason);
      return R::Ok(std::move(*s));
    }
    case radar::BeamSourceKind::kSimulation: {
      auto s = SimBeamSource::Open(p);
      if (!s) return R::Error(s.reason);
      return R::Ok(std::move(*s));
    }
    case radar::BeamSourceKind::kTcp: {
      auto s = TcpBeamSource::Open(p, waveform);
      if (!s) return R::Error(s.reason);
      return R::Ok(std::move(*s));
    }
    case radar::BeamSourceKind::kPointCloud:
      return R::Error("kind pointcloud delivers point clouds, not beams (PointCloudSource)");
  }
  return R::Error("unknown source kind");
}

}  // namespace roamer::radar_driver
