#include "node.h"

#include <chrono>
#include <variant>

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
  return LoadFusionNodeParams(cfg);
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
  status_writer_ = ctx.participant().CreateWriter<msg::EstimatorStatusPubSubType>(transport::kTopicEstimatorStatus,
                                                                                  transport::kEstimatorStatusWriter);
  predictor_ = std::make_unique<estimation::OutputPredictor>(ctx.vehicle().imu);
  smoother_->SetStateCallback([this](const estimation::EstimatorState& s) {
    if (!p_.output_thread) {
      Publish(s);
      return;
    }
    predictor_->SetStatus(s.mode, s.flags);
  });
  smoother_->SetSmoothedCallback([this](const estimation::SmoothedOutput& o) {
    msg::State m;
    fusion::ToMsg(o.state, smoothed_seq_++, &m);
    if (!smoothed_writer_->Write(m)) ++write_failures_;
    if (p_.output_thread) predictor_->SetBase(o.state);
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

// The solver thread never blocks this path (estimation::OutputPredictor).
void FusionSmootherNode::PublishPropagated(const ImuSample& s) {
  auto out = predictor_->Predict(s);
  if (!out) return;
  // A solver stalled inside a solve cannot say it is behind: the queue it leaves says so here.
  if (queue_len_.load(std::memory_order_relaxed) > smoother_->params().degradation.max_backlog)
    out->flags |= estimation::kFlagBehind;
  Publish(*out);
}

// Bounded: a sensor sample finding the queue full is dropped and counted (the smoother sees a
// gap, which it handles as any missing sample); status and prior events, rare and stateful, have
// 256 more places before they are dropped too.
void FusionSmootherNode::Push(InputEvent e) {
  const int64_t now_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  {
    std::lock_guard<std::mutex> l(mu_);
    const bool sensor = std::holds_alternative<ImuSample>(e) || std::holds_alternative<LidarOdometryMeasurement>(e) ||
                        std::holds_alternative<RadarVelocityMeasurement>(e);
    const size_t limit = p_.max_input_queue + (sensor ? 0u : 256u);
    if (queue_.size() >= limit) {
      if (std::holds_alternative<ImuSample>(e)) ++queue_dropped_imu_;
      else if (std::holds_alternative<LidarOdometryMeasurement>(e)) ++queue_dropped_lidar_;
      else if (std::holds_alternative<RadarVelocityMeasurement>(e)) ++queue_dropped_radar_;
      else ++queue_dropped_other_;
      return;
    }
    queue_.push_back({std::move(e), now_ns});
    queue_len_.store(static_cast<uint32_t>(queue_.size()), std::memory_order_relaxed);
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
  smoother_->AddEvent(e);
  if (const auto* imu = std::get_if<ImuSample>(&e)) {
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
  }
}

void FusionSmootherNode::TellLoad(uint32_t waiting, double behind_s) {
  const auto& d = smoother_->params().degradation;
  const bool over = waiting > d.max_backlog || behind_s > d.max_behind_s;
  if (over != load_over_) {
    load_over_ = over;
    input_log_.Write(formats::LoadEvent{waiting, behind_s});
  }
  load_backlog_ = waiting;
  load_behind_s_ = behind_s;
  smoother_->SetLoad(waiting, behind_s);
}

void FusionSmootherNode::Spin() {
  std::deque<Queued> batch;
  {
    std::unique_lock<std::mutex> l(mu_);
    cv_.wait_for(l, std::chrono::milliseconds(20), [this] { return !queue_.empty(); });
    batch.swap(queue_);
    queue_len_.store(0, std::memory_order_relaxed);
  }
  auto steady_ns = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
  for (size_t k = 0; k < batch.size(); ++k) {
    if (std::holds_alternative<ImuSample>(batch[k].e)) {
      // Load before each IMU sample (the smoother's clock): events still waiting (this batch's
      // rest and the queue's), and how long this sample waited since it arrived.
      const uint32_t waiting = static_cast<uint32_t>(batch.size() - k - 1) + queue_len_.load(std::memory_order_relaxed);
      TellLoad(waiting, (steady_ns() - batch[k].arrival_ns) * 1e-9);
    }
    Feed(batch[k].e);
    if (steady_ns() - last_status_ns_ >= static_cast<int64_t>(p_.status_period_s * 1e9)) {
      last_status_ns_ = steady_ns();
      PublishStatus();
    }
  }
  if (batch.empty() && steady_ns() - last_status_ns_ >= static_cast<int64_t>(p_.status_period_s * 1e9)) {
    last_status_ns_ = steady_ns();
    PublishStatus();
  }
}

// On the solver thread, between inputs: a solve that stalls delays this topic, never the State.
void FusionSmootherNode::PublishStatus() {
  const estimation::SmootherStatus st = smoother_->status();
  msg::EstimatorStatus m;
  m.header().stamp_ns(st.stamp_ns);
  m.header().publish_stamp_ns(transport::HostNowNs());
  m.header().seq(status_seq_++);
  m.header().frame_id("");
  m.mode(static_cast<uint8_t>(smoother_->mode()));
  const auto latest = smoother_->LatestState();
  m.flags(latest ? latest->flags : 0u);
  m.degradation(static_cast<uint8_t>(st.degradation));
  auto sensor = [&m](const char* name, const estimation::SensorFusionStatus& f) {
    msg::SensorFusion s;
    s.sensor(name);
    s.test_ratio(static_cast<float>(f.test_ratio));
    s.test_ratio_max(static_cast<float>(f.test_ratio_max));
    s.fused(f.fused);
    s.rejected(f.rejected);
    s.too_late(f.too_late);
    s.decimated(f.decimated);
    s.since_fused_s(static_cast<float>(f.since_fused_s));
    m.sensors().push_back(s);
  };
  sensor("imu", st.imu);
  sensor("lidar", st.lidar);
  sensor("radar", st.radar);
  m.solves(st.solves);
  m.skipped_solves(st.skipped_solves);
  m.solve_time_p50_ms(static_cast<float>(st.solve_time_p50_s * 1e3));
  m.solve_time_max_ms(static_cast<float>(st.solve_time_max_s * 1e3));
  m.iterations_mean(static_cast<float>(st.iterations_mean));
  m.iterations_max(st.iterations_max);
  m.window_nodes(static_cast<uint32_t>(st.window_nodes));
  m.pending_measurements(st.pending);
  m.input_backlog(load_backlog_);
  m.behind_s(static_cast<float>(load_behind_s_));
  m.queue_dropped(queue_dropped_imu_ + queue_dropped_lidar_ + queue_dropped_radar_ + queue_dropped_other_);
  const estimation::CalibrationEstimate cal = smoother_->calibration();
  uint32_t cf = 0;
  if (cal.radar_time_offset_enabled) cf |= msg::CALIBRATION_RADAR_TIME_OFFSET;
  if (cal.radar_rotation_enabled) cf |= msg::CALIBRATION_RADAR_ROTATION;
  if (cal.lidar_time_offset_enabled) cf |= msg::CALIBRATION_LIDAR_TIME_OFFSET;
  if (cal.radar_time_offset_enabled && cal.radar_time_offset_held) cf |= msg::CALIBRATION_RADAR_TIME_OFFSET_HELD;
  if (cal.radar_rotation_enabled && cal.radar_yaw_held) cf |= msg::CALIBRATION_RADAR_YAW_HELD;
  if (cal.lidar_time_offset_enabled && cal.lidar_time_offset_held) cf |= msg::CALIBRATION_LIDAR_TIME_OFFSET_HELD;
  m.calibration_flags(cf);
  m.radar_time_offset_s(static_cast<float>(cal.radar_time_offset_s));
  m.radar_time_offset_sigma_s(static_cast<float>(cal.radar_time_offset_sigma_s));
  m.radar_rotation_x_rad(static_cast<float>(cal.radar_rotation_rad.x()));
  m.radar_rotation_y_rad(static_cast<float>(cal.radar_rotation_rad.y()));
  m.radar_rotation_z_rad(static_cast<float>(cal.radar_rotation_rad.z()));
  m.radar_rotation_sigma_x_rad(static_cast<float>(cal.radar_rotation_sigma_rad.x()));
  m.radar_rotation_sigma_y_rad(static_cast<float>(cal.radar_rotation_sigma_rad.y()));
  m.radar_rotation_sigma_z_rad(static_cast<float>(cal.radar_rotation_sigma_rad.z()));
  m.lidar_time_offset_s(static_cast<float>(cal.lidar_time_offset_s));
  m.lidar_time_offset_sigma_s(static_cast<float>(cal.lidar_time_offset_sigma_s));
  if (!status_writer_->Write(m)) ++write_failures_;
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
  h.Set("queue_dropped_imu", queue_dropped_imu_.load());
  h.Set("queue_dropped_lidar", queue_dropped_lidar_.load());
  h.Set("queue_dropped_radar", queue_dropped_radar_.load());
  h.Set("queue_dropped_other", queue_dropped_other_.load());
  h.Set("input_queue", static_cast<uint64_t>(queue_len_.load()));
  h.SetRate("imu_in_hz", imu_in_.Sample(now_ns));
  h.SetRate("state_out_hz", state_out_.Sample(now_ns));
  h.SetRate("lidar_in_hz", lidar_in_.Sample(now_ns));
  h.SetRate("radar_in_hz", radar_in_.Sample(now_ns));
  if (!smoother_->initialised()) h.SetDegraded("initialising: " + smoother_->InitialisationStatus());
  else h.SetRunning(std::string("mode ") + estimation::ToString(smoother_->mode()));
}

}  // namespace roamer
