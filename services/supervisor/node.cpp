#include "node.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "roamer/service/log.h"
#include "roamer/transport/topics.h"

namespace roamer {

SupervisorParams SupervisorNode::LoadParams(const config::ParamReader& cfg) { return LoadSupervisorParams(cfg); }

SupervisorNode::SupervisorNode(service::Context& ctx)
    : ctx_(ctx),
      lidar_("lidar", {}),
      radar_("radar", {}),
      imu_("imu", {}),
      state_("state", {}),
      consistency_({}),
      lidar_skew_("lidar", {}),
      radar_skew_("radar", {}) {
  p_ = LoadParams(ctx.config());
  lidar_ = supervision::SensorMonitor("lidar", p_.lidar);
  radar_ = supervision::SensorMonitor("radar", p_.radar);
  imu_ = supervision::SensorMonitor("imu", p_.imu);
  state_ = supervision::SensorMonitor("state", p_.state);
  consistency_ = supervision::LidarConsistency(p_.lidar_consistency);
  lidar_skew_ = supervision::StampSkew("lidar", p_.stamp_skew);
  radar_skew_ = supervision::StampSkew("radar", p_.stamp_skew);

  auto& part = ctx.participant();
  status_writer_ = part.CreateWriter<msg::SensorStatusPubSubType>(transport::kTopicSensorStatus, transport::kStatusWriter);
  backup_writer_ = part.CreateWriter<msg::StatePubSubType>(transport::kTopicStateBackup, transport::kStateBackupWriter);

  auto liveliness = [this](supervision::SensorMonitor* m) {
    return [this, m](int32_t alive, int32_t) {
      std::lock_guard<std::mutex> l(mu_);
      if (alive == 0) {
        ++liveliness_losses_;
        m->OnLiveliness(false, SampleNow(transport::HostNowNs()));
      }
    };
  };
  transport::ReaderEvents imu_ev, radar_ev, lidar_ev, state_ev;
  imu_ev.on_liveliness_changed = liveliness(&imu_);
  imu_ev.on_deadline_missed = [this](uint32_t n) { deadline_misses_imu_ = n; };
  radar_ev.on_liveliness_changed = liveliness(&radar_);
  radar_ev.on_deadline_missed = [this](uint32_t n) { deadline_misses_radar_ = n; };
  lidar_ev.on_liveliness_changed = liveliness(&lidar_);
  lidar_ev.on_deadline_missed = [this](uint32_t n) { deadline_misses_lidar_ = n; };
  state_ev.on_liveliness_changed = liveliness(&state_);
  state_ev.on_deadline_missed = [this](uint32_t n) { deadline_misses_state_ = n; };

  imu_reader_ = part.CreateReader<msg::ImuPubSubType>(transport::kTopicImu, transport::kSupervisorImuReader,
      [this](const msg::Imu& m, const transport::SampleMeta& meta) {
        std::lock_guard<std::mutex> l(mu_);
        writers_.Seen(transport::kTopicImu, meta.writer_id, meta.reception_ns);
        if (m.header().stamp_ns() > last_imu_stamp_ns_) {
          last_imu_stamp_ns_ = m.header().stamp_ns();
          last_imu_host_ns_ = meta.reception_ns;
        }
        imu_.OnMessage(SampleNow(meta.reception_ns));
      }, imu_ev);
  radar_reader_ = part.CreateReader<msg::RadarVelocityPubSubType>(transport::kTopicRadarVelocity, transport::kSupervisorRadarReader,
      [this](const msg::RadarVelocity& m, const transport::SampleMeta& meta) {
        std::lock_guard<std::mutex> l(mu_);
        const int64_t now = SampleNow(meta.reception_ns);
        writers_.Seen(transport::kTopicRadarVelocity, meta.writer_id, meta.reception_ns);
        radar_.OnMessage(now, m.header().stamp_ns());
        radar_skew_.Add(m.header().stamp_ns(), now);
        radar_tally_.push_back({now, m.valid()});
        if (m.valid()) consistency_.AddRadarForwardSpeed(m.header().stamp_ns(), m.forward_speed_mps());
      }, radar_ev);
  lidar_reader_ = part.CreateReader<msg::LidarOdometryPubSubType>(transport::kTopicLidarOdometry, transport::kSupervisorLidarReader,
      [this](const msg::LidarOdometry& m, const transport::SampleMeta& meta) {
        std::lock_guard<std::mutex> l(mu_);
        writers_.Seen(transport::kTopicLidarOdometry, meta.writer_id, meta.reception_ns);
        const int64_t now = SampleNow(meta.reception_ns);
        lidar_.OnMessage(now, m.header().stamp_ns());
        lidar_skew_.Add(m.header().stamp_ns(), now);
        const auto& p = m.p_prev_curr_m();
        consistency_.AddLidarStep(m.stamp_prev_ns(), m.header().stamp_ns(), std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]));
      }, lidar_ev);
  state_reader_ = part.CreateReader<msg::StatePubSubType>(transport::kTopicState, transport::kSupervisorStateReader,
      [this](const msg::State& m, const transport::SampleMeta& meta) {
        std::lock_guard<std::mutex> l(mu_);
        writers_.Seen(transport::kTopicState, meta.writer_id, meta.reception_ns);
        state_.OnMessage(SampleNow(meta.reception_ns), m.header().stamp_ns());
        if (m.mode() != msg::MODE_INITIALISING) {
          latest_state_ = m;
          est_forward_speed_ = m.v_body_mps()[0];
          consistency_.AddEstimatorForwardSpeed(m.header().stamp_ns(), m.v_body_mps()[0]);
        }
      }, state_ev);
  health_reader_ = part.CreateReader<msg::ServiceHealthPubSubType>(transport::kTopicHealth, transport::kHealthReader,
      [this](const msg::ServiceHealth& m, const transport::SampleMeta& meta) {
        std::lock_guard<std::mutex> l(mu_);
        services_[m.service().to_string()] = {meta.reception_ns, m.state()};
        if (m.state() == msg::SERVICE_STOPPING) instances_.Gone(m.service().to_string(), meta.writer_id);
        else instances_.Seen(m.service().to_string(), meta.writer_id, meta.reception_ns,
                             "pid " + std::to_string(m.pid()));
      });
}

SupervisorNode::~SupervisorNode() {
  if (health_reader_) health_reader_->Close();
  if (state_reader_) state_reader_->Close();
  if (lidar_reader_) lidar_reader_->Close();
  if (radar_reader_) radar_reader_->Close();
  if (imu_reader_) imu_reader_->Close();
}

int64_t SupervisorNode::SampleNow(int64_t host_now_ns) const {
  if (last_imu_stamp_ns_ == 0) return host_now_ns;  // no IMU yet: host time
  const double dt = (host_now_ns - last_imu_host_ns_) * p_.replay_rate_factor;
  return last_imu_stamp_ns_ + static_cast<int64_t>(std::max(0.0, dt));
}

void SupervisorNode::Spin() {
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const int64_t host_now = transport::HostNowNs();
  bool changed = false;
  int64_t now = 0;
  // This loop runs every ~5 ms; a much longer gap means this host starved the supervisor, whose
  // sample callbacks are then as late: silence is not judged as a dropout for a while (LATE until
  // silent_timeout_s, sensor_monitor.h).
  if (last_spin_host_ns_ > 0 && host_now - last_spin_host_ns_ > static_cast<int64_t>(p_.starved_after_s * 1e9)) {
    starved_until_host_ns_ = host_now + 1'000'000'000;
    ++starved_ticks_;
  }
  last_spin_host_ns_ = host_now;
  const bool starved = host_now < starved_until_host_ns_;
  {
    std::lock_guard<std::mutex> l(mu_);
    now = SampleNow(host_now);
    for (auto* m : {&lidar_, &radar_, &imu_, &state_}) {
      m->SetHostStarved(starved);
      changed |= m->Tick(now);
    }
    // LiDAR alive but wrong: compare with radar (independent) or the estimator (fallback).
    if (p_.lidar_consistency_enabled && lidar_.state() != supervision::SensorHealth::kDropout) {
      const bool was = consistency_.degraded();
      const bool bad = consistency_.Evaluate(now);
      if (bad != was) {
        lidar_.SetDegraded(bad, consistency_.reason(), now);
        changed = true;
      }
    }
    // Radar alive but useless: too few valid beams while moving.
    const int64_t w = static_cast<int64_t>(p_.radar_valid_window_s * 1e9);
    while (!radar_tally_.empty() && radar_tally_.front().t < now - w) radar_tally_.pop_front();
    if (radar_tally_.size() >= 20 && std::abs(est_forward_speed_) > p_.radar_min_speed_mps) {
      size_t valid = 0;
      for (const auto& t : radar_tally_) valid += t.valid;
      const double frac = static_cast<double>(valid) / radar_tally_.size();
      const bool bad = frac < p_.radar_min_valid_fraction;
      if (bad != radar_degraded_) {
        radar_degraded_ = bad;
        char buf[96];
        std::snprintf(buf, sizeof buf, "%.0f%% of beams valid over %.1f s while moving", 100 * frac, p_.radar_valid_window_s);
        radar_.SetDegraded(bad, buf, now);
        changed = true;
      }
    }
    if (changed) ++changes_;
  }
  if (changed || host_now >= next_publish_host_ns_) {
    Publish(now);
    next_publish_host_ns_ = host_now + static_cast<int64_t>(p_.publish_period_s * 1e9);
  }
  if (host_now >= next_backup_host_ns_) {
    std::optional<msg::State> s;
    {
      std::lock_guard<std::mutex> l(mu_);
      s = latest_state_;
    }
    if (s) {
      s->header().seq(backup_seq_++);
      backup_writer_->Write(*s);
    }
    next_backup_host_ns_ = host_now + static_cast<int64_t>(p_.state_backup_period_s * 1e9);
  }
}

void SupervisorNode::Publish(int64_t now_ns) {
  msg::SensorStatus m;
  {
    std::lock_guard<std::mutex> l(mu_);
    service::FillHeader(m.header(), now_ns, status_seq_++, "");
    for (auto* mon : {&lidar_, &radar_, &imu_, &state_}) {
      msg::SensorState s;
      s.sensor(mon->name());
      s.state(static_cast<uint8_t>(mon->state()));
      s.since_ns(mon->since_ns());
      s.reason(mon->reason().substr(0, 127));
      s.rate_hz(static_cast<float>(mon->rate_hz()));
      s.staleness_s(static_cast<float>(mon->staleness_s()));
      m.sensors().push_back(s);
    }
  }
  status_writer_->Write(m);
  ++status_published_;
}

void SupervisorNode::UpdateHealth(int64_t now_ns) {
  std::lock_guard<std::mutex> l(mu_);
  auto& h = ctx_.health();
  h.Set("status_published", status_published_);
  h.Set("status_changes", changes_);
  h.Set("deadline_missed_lidar", deadline_misses_lidar_);
  h.Set("deadline_missed_radar", deadline_misses_radar_);
  h.Set("deadline_missed_imu", deadline_misses_imu_);
  h.Set("deadline_missed_state", deadline_misses_state_);
  h.Set("liveliness_lost", liveliness_losses_);
  h.Set("lidar_transitions", lidar_.transitions());
  h.Set("starved_ticks", starved_ticks_);
  std::string late;
  for (auto* m : {&lidar_, &radar_, &imu_, &state_}) {
    h.Set("late_" + m->name(), m->late_count());
    h.Set("silent_" + m->name(), m->silent_count());
    if (m->state() == supervision::SensorHealth::kLate) {
      char b[64];
      std::snprintf(b, sizeof b, "%s late (%.3f s)", m->name().c_str(), m->lag_s());
      late += (late.empty() ? "" : ", ") + std::string(b);
    }
  }
  h.SetRate("lidar_hz", lidar_.rate_hz());
  h.SetRate("radar_hz", radar_.rate_hz());
  h.SetRate("imu_hz", imu_.rate_hz());
  h.SetRate("state_hz", state_.rate_hz());
  std::string skew;
  const int64_t sample_now = SampleNow(now_ns);
  for (auto* sk : {&lidar_skew_, &radar_skew_}) {
    const auto v = sk->Evaluate(sample_now);
    if (!v) continue;
    const auto ms = static_cast<uint64_t>(std::llround(std::abs(v->median_lag_s) * 1e3));
    h.Set("stamp_lag_ms_" + sk->sensor(), v->median_lag_s >= 0 ? ms : 0);
    h.Set("stamp_ahead_ms_" + sk->sensor(), v->median_lag_s < 0 ? ms : 0);
    if (v->skewed) skew += (skew.empty() ? "" : "; ") + v->reason;
  }
  std::string stale;
  for (const auto& [name, v] : services_)
    if (now_ns - v.first > 3'000'000'000LL) stale += (stale.empty() ? "" : ", ") + name;
  h.Set("services_seen", services_.size());
  // Two live writers of one service's health, or of one sensor topic, mean two instances or two
  // sources side by side: the smoother would see duplicated or conflicting measurements.
  instances_.Prune(now_ns);
  writers_.Prune(now_ns);
  std::string dup;
  for (const std::string& name : instances_.Duplicated(now_ns)) {
    std::string who;
    for (const auto& d : instances_.LiveDetails(name, now_ns)) who += (who.empty() ? "" : ", ") + d;
    dup += (dup.empty() ? "" : "; ") + name + " x" + std::to_string(instances_.Concurrent(name, now_ns)) + " (" + who + ")";
  }
  h.Set("duplicate_services", instances_.Duplicated(now_ns).size());
  for (const char* topic : {transport::kTopicImu, transport::kTopicRadarVelocity, transport::kTopicLidarOdometry,
                            transport::kTopicState}) {
    const int n = std::max(writers_.Live(topic, now_ns) > 0 ? 1 : 0, writers_.Concurrent(topic, now_ns));
    const std::string name = std::string(topic).substr(std::string(topic).find('/') + 1);
    h.Set("writers_" + name, static_cast<uint64_t>(n));
    if (n > 1) dup += (dup.empty() ? "" : "; ") + std::to_string(n) + " writers on " + topic;
  }
  if (dup != logged_duplicates_) {
    if (!dup.empty()) service::LogWarn("duplicates on the domain: " + dup);
    else service::LogInfo("no duplicate services or sensor writers any more");
    logged_duplicates_ = dup;
  }
  if (!dup.empty()) h.SetDegraded("duplicates: " + dup + (skew.empty() ? "" : "; " + skew));
  else if (!stale.empty()) h.SetDegraded("no health from: " + stale + (skew.empty() ? "" : "; " + skew));
  else if (!skew.empty()) h.SetDegraded(skew);
  else if (!late.empty()) h.SetDegraded(late);
  else h.SetRunning(std::string("lidar ") + supervision::ToString(lidar_.state()) + ", radar " +
                    supervision::ToString(radar_.state()) + ", imu " + supervision::ToString(imu_.state()));
}

}  // namespace roamer
