#include "node.h"

#include <chrono>

#include "converter.h"
#include "roamer/convert/convert.h"
#include "roamer/config/estimation_yaml.h"
#include "roamer/estimation/prior_event.h"
#include "roamer/service/log.h"
#include "roamer/transport/topics.h"

namespace roamer {

using formats::InputEvent;
using formats::SensorStatusEvent;

FusionNodeParams FusionSmootherNode::LoadParams(const config::ParamReader& cfg,
                                                estimation::SmootherParams* smoother) {
  *smoother = config::LoadSmoother(cfg.Child("smoother"));
  FusionNodeParams p;
  const config::ParamReader node = cfg.Child("node");
  node.GetOr("record_inputs", &p.record_inputs);
  node.Get("use_prior_state", &p.use_prior_state);
  node.Get("max_prior_age_s", &p.max_prior_age_s);
  node.Get("follow_sensor_status", &p.follow_sensor_status);
  node.GetOr("output_thread", &p.output_thread);
  if (!(p.max_prior_age_s > 0.0 && p.max_prior_age_s <= 3600.0)) node.Fail("max_prior_age_s", "must be in (0, 3600]");
  return p;
}

FusionSmootherNode::FusionSmootherNode(service::Context& ctx) : ctx_(ctx) {
  const auto& cfg = ctx.config();
  estimation::SmootherParams sp;
  p_ = LoadParams(cfg, &sp);
  if (!p_.record_inputs.empty()) {
    if (auto s = input_log_.Open(p_.record_inputs); !s) cfg.Child("node").Fail("record_inputs", s.reason);
  }

  smoother_ = std::make_unique<estimation::FixedLagSmoother>(sp, ctx.vehicle());
  state_writer_ = ctx.participant().CreateWriter<msg::StatePubSubType>(transport::kTopicState, transport::kStateWriter);
  smoothed_writer_ = ctx.participant().CreateWriter<msg::StatePubSubType>(transport::kTopicStateSmoothed,
                                                                          transport::kStateWriter);
  propagator_ = std::make_unique<estimation::StatePropagator>(ctx.vehicle().imu);
  smoother_->SetStateCallback([this](const estimation::EstimatorState& s) {
    if (!p_.output_thread) {
      Publish(s);
      return;
    }
    std::lock_guard<std::mutex> l(out_mu_);
    out_mode_ = static_cast<uint8_t>(s.mode);
    out_flags_ = s.flags & ~static_cast<uint32_t>(estimation::kFlagSmoothed);
  });
  smoother_->SetSmoothedCallback([this](const estimation::SmoothedOutput& o) {
    msg::State m;
    fusion::ToMsg(o.state, smoothed_seq_++, &m);
    if (!smoothed_writer_->Write(m)) ++write_failures_;
    if (p_.output_thread) {
      std::lock_guard<std::mutex> l(out_mu_);
      base_ = o.state;
    }
  });

  auto& p = ctx.participant();
  imu_reader_ = p.CreateReader<msg::ImuPubSubType>(transport::kTopicImu, transport::kImuReader,
      [this](const msg::Imu& m, const transport::SampleMeta&) {
        imu_in_.Tick();
        const ImuSample s = convert::FromMsg(m);
        Push(s);
        if (p_.output_thread) PublishPropagated(s);
      });
  lidar_reader_ = p.CreateReader<msg::LidarOdometryPubSubType>(transport::kTopicLidarOdometry, transport::kLidarReader,
      [this](const msg::LidarOdometry& m, const transport::SampleMeta&) {
        lidar_in_.Tick();
        LidarOdometryMeasurement l;
        if (convert::FromMsg(m, &l)) Push(l);
        else ++dropped_bad_lidar_msg_;
      });
  radar_reader_ = p.CreateReader<msg::RadarVelocityPubSubType>(transport::kTopicRadarVelocity, transport::kRadarReader,
      [this](const msg::RadarVelocity& m, const transport::SampleMeta&) { radar_in_.Tick(); Push(convert::FromMsg(m)); });
  if (p_.follow_sensor_status) {
    status_reader_ = p.CreateReader<msg::SensorStatusPubSubType>(transport::kTopicSensorStatus, transport::kStatusReader,
        [this](const msg::SensorStatus& m, const transport::SampleMeta&) { OnSensorStatus(m); });
  }
  if (p_.use_prior_state) {
    backup_reader_ = p.CreateReader<msg::StatePubSubType>(transport::kTopicStateBackup, transport::kStateBackupReader,
        [this](const msg::State& m, const transport::SampleMeta&) {
          formats::PriorStateEvent prior;
          if (!fusion::FromMsg(m, &prior)) {
            std::lock_guard<std::mutex> l(mu_);
            ++dropped_bad_prior_;
            return;
          }
          Push(prior);
        });
  }
  service::LogInfo(std::string("smoother: mode ") + estimation::ToString(sp.mode) +
                   (p_.use_prior_state ? ", restart from the supervisor's state backup if one is fresh" : ""));
}

FusionSmootherNode::~FusionSmootherNode() {
  // Readers first: no callback may run into a half-destroyed node.
  if (backup_reader_) backup_reader_->Close();
  if (status_reader_) status_reader_->Close();
  if (radar_reader_) radar_reader_->Close();
  if (lidar_reader_) lidar_reader_->Close();
  if (imu_reader_) imu_reader_->Close();
  input_log_.Close();
}

void FusionSmootherNode::Publish(const estimation::EstimatorState& s) {
  std::lock_guard<std::mutex> l(pub_mu_);
  msg::State m;
  fusion::ToMsg(s, state_seq_++, &m);
  if (!state_writer_->Write(m)) ++write_failures_;
  state_out_.Tick();
}

// Strapdown from the newest optimised node with each IMU sample (zero-order hold: sample k's
// values over [t_k, t_k+1]), restarted whenever a newer node arrives, re-integrating the samples
// since that node. The solver thread never blocks this path.
void FusionSmootherNode::PublishPropagated(const ImuSample& s) {
  std::optional<estimation::EstimatorState> out;
  {
    std::lock_guard<std::mutex> l(out_mu_);
    if (!s.accel_mps2.allFinite() || !s.gyro_radps.allFinite()) return;
    if (!out_imu_.empty() && s.stamp_ns <= out_imu_.back().stamp_ns) return;  // smoother counts it
    out_imu_.push_back(s);
    while (out_imu_.size() > 1600) out_imu_.pop_front();  // 4 s at 400 Hz
    if (base_) {
      const estimation::EstimatorState b = *base_;
      base_.reset();
      if (b.stamp_ns >= out_imu_.front().stamp_ns && b.stamp_ns <= s.stamp_ns) {
        propagator_->Reset(b);
        out_last_stamp_ns_ = b.stamp_ns;
        // The sample in force at the node's time, then every later one up to s.
        size_t k = 0;
        while (k + 1 < out_imu_.size() && out_imu_[k + 1].stamp_ns <= b.stamp_ns) ++k;
        for (size_t j = k; j + 1 < out_imu_.size(); ++j) {
          const int64_t t0 = std::max(out_imu_[j].stamp_ns, out_last_stamp_ns_);
          const int64_t t1 = out_imu_[j + 1].stamp_ns;
          if (t1 > t0) propagator_->Integrate(out_imu_[j].accel_mps2, out_imu_[j].gyro_radps, (t1 - t0) * 1e-9);
          out_last_stamp_ns_ = t1;
        }
        propagator_->set_stamp(s.stamp_ns);
        out_ready_ = true;
      }
    } else if (out_ready_ && out_imu_.size() >= 2) {
      const ImuSample& prev = out_imu_[out_imu_.size() - 2];
      const int64_t t0 = std::max(prev.stamp_ns, out_last_stamp_ns_);
      if (s.stamp_ns > t0) propagator_->Integrate(prev.accel_mps2, prev.gyro_radps, (s.stamp_ns - t0) * 1e-9);
      out_last_stamp_ns_ = s.stamp_ns;
      propagator_->set_stamp(s.stamp_ns);
    }
    if (!out_ready_) return;
    out = propagator_->state();
    out->mode = static_cast<estimation::OutputMode>(out_mode_);
    out->flags = out_flags_;
    out->omega_imu_radps = s.gyro_radps - out->gyro_bias_radps;
  }
  Publish(*out);
}

void FusionSmootherNode::Push(InputEvent e) {
  {
    std::lock_guard<std::mutex> l(mu_);
    queue_.push_back(std::move(e));
  }
  cv_.notify_one();
}

void FusionSmootherNode::OnSensorStatus(const msg::SensorStatus& m) {
  for (const auto& s : m.sensors()) {
    const std::string name = s.sensor().to_string();
    if (name == "lidar" && s.state() != lidar_state_) {
      const uint8_t before = lidar_state_;
      lidar_state_ = s.state();
      if (before == msg::SENSOR_DEGRADED)
        Push(SensorStatusEvent{SensorStatusEvent::Kind::kLidarDegraded, false, m.header().stamp_ns()});
      if (s.state() == msg::SENSOR_DEGRADED)
        Push(SensorStatusEvent{SensorStatusEvent::Kind::kLidarDegraded, true, s.since_ns()});
      const bool available = s.state() != msg::SENSOR_DROPOUT;
      if (before == 255 || (before == msg::SENSOR_DROPOUT) != !available)
        Push(SensorStatusEvent{SensorStatusEvent::Kind::kLidarAvailable, available, s.since_ns()});
    } else if (name == "radar" && s.state() != radar_state_) {
      const uint8_t before = radar_state_;
      radar_state_ = s.state();
      const bool available = s.state() != msg::SENSOR_DROPOUT;
      if (before == 255 || (before == msg::SENSOR_DROPOUT) != !available)
        Push(SensorStatusEvent{SensorStatusEvent::Kind::kRadarAvailable, available, s.since_ns()});
    }
  }
}

void FusionSmootherNode::Feed(const InputEvent& e) {
  if (const auto* prior = std::get_if<formats::PriorStateEvent>(&e)) {
    // Held until the IMU stream runs, then used once (logged at that point for exact replay).
    if (!prior_decided_ && !smoother_->initialised()) pending_prior_ = *prior;
    return;
  }
  input_log_.Write(e);
  if (const auto* imu = std::get_if<ImuSample>(&e)) {
    smoother_->AddImu(*imu);
    newest_imu_ns_ = std::max(newest_imu_ns_, imu->stamp_ns);
    if (!init_logged_ && smoother_->initialised()) {
      init_logged_ = true;
      const auto st = smoother_->LatestState();
      const uint32_t flags = st ? st->flags : 0u;
      if (flags & estimation::kFlagInMotionInit)
        service::LogInfo("initialised in motion from radar speeds (no state backup): a new world frame");
      else if (!(flags & estimation::kFlagRestartedFromPrior))
        service::LogInfo("initialised from a standstill");
    }
    if (!prior_decided_ && pending_prior_) {
      prior_decided_ = true;
      const double age_s = (newest_imu_ns_ - pending_prior_->stamp_ns) * 1e-9;
      if (smoother_->initialised()) {
        service::LogInfo("state backup ignored: already initialised");
      } else if (age_s > p_.max_prior_age_s || age_s < -p_.max_prior_age_s) {
        service::LogWarn("state backup is " + std::to_string(age_s) + " s old (limit " +
                         std::to_string(p_.max_prior_age_s) + " s): waiting for a standstill to initialise");
      } else {
        input_log_.Write(*pending_prior_);
        if (smoother_->InitialiseFromState(estimation::FromPriorEvent(*pending_prior_)))
          service::LogInfo("restarted in motion from the supervisor's state backup (age " + std::to_string(age_s) + " s)");
        else
          service::LogWarn("state backup rejected by the smoother: waiting for a standstill");
      }
      pending_prior_.reset();
    }
  } else if (const auto* l = std::get_if<LidarOdometryMeasurement>(&e)) {
    smoother_->AddLidar(*l);
  } else if (const auto* r = std::get_if<RadarVelocityMeasurement>(&e)) {
    smoother_->AddRadar(*r);
  } else if (const auto* a = std::get_if<SensorStatusEvent>(&e)) {
    switch (a->kind) {
      case SensorStatusEvent::Kind::kLidarAvailable: smoother_->SetLidarAvailable(a->value); break;
      case SensorStatusEvent::Kind::kLidarDegraded: smoother_->SetLidarDegraded(a->value, a->stamp_ns); break;
      case SensorStatusEvent::Kind::kRadarAvailable: smoother_->SetRadarAvailable(a->value); break;
    }
  }
}

void FusionSmootherNode::Spin() {
  std::deque<InputEvent> batch;
  {
    std::unique_lock<std::mutex> l(mu_);
    cv_.wait_for(l, std::chrono::milliseconds(20), [this] { return !queue_.empty(); });
    batch.swap(queue_);
  }
  for (const auto& e : batch) Feed(e);
}

void FusionSmootherNode::UpdateHealth(int64_t now_ns) {
  auto& h = ctx_.health();
  const auto& c = smoother_->counters();
  // Every count of the core (its visitor forgets none); malformed LiDAR messages dropped here,
  // before the core, count as the core's invalid ones.
  c.ForEachCounter([&](const char* name, uint64_t value) {
    h.Set(name, std::string(name) == "lidar_invalid" ? value + dropped_bad_lidar_msg_ : value);
  });
  h.Set("max_solve_us", static_cast<uint64_t>(c.max_solve_time_s * 1e6));
  h.Set("last_solve_us", static_cast<uint64_t>(c.last_solve_time_s * 1e6));
  h.Set("window_nodes", static_cast<uint64_t>(smoother_->window_nodes()));
  h.Set("state_write_failures", write_failures_);
  h.Set("prior_rejected", dropped_bad_prior_);
  h.SetRate("imu_in_hz", imu_in_.Sample(now_ns));
  h.SetRate("state_out_hz", state_out_.Sample(now_ns));
  h.SetRate("lidar_in_hz", lidar_in_.Sample(now_ns));
  h.SetRate("radar_in_hz", radar_in_.Sample(now_ns));
  if (!smoother_->initialised()) h.SetDegraded("initialising: " + smoother_->InitialisationStatus());
  else h.SetRunning(std::string("mode ") + estimation::ToString(smoother_->mode()));
}

}  // namespace roamer
