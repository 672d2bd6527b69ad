#include "node.h"

#include <chrono>

#include "converter.h"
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
        const ImuSample s = fusion::FromMsg(m);
        Push(s);
        if (p_.output_thread) PublishPropagated(s);
      });
  lidar_reader_ = p.CreateReader<msg::LidarOdometryPubSubType>(transport::kTopicLidarOdometry, transport::kLidarReader,
      [this](const msg::LidarOdometry& m, const transport::SampleMeta&) {
        lidar_in_.Tick();
        LidarOdometryMeasurement l;
        if (fusion::FromMsg(m, &l)) Push(l);
        else ++dropped_bad_lidar_msg_;
      });
  radar_reader_ = p.CreateReader<msg::RadarVelocityPubSubType>(transport::kTopicRadarVelocity, transport::kRadarReader,
      [this](const msg::RadarVelocity& m, const transport::SampleMeta&) { radar_in_.Tick(); Push(fusion::FromMsg(m)); });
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
  if (const auto out = predictor_->Predict(s)) Publish(*out);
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
  h.Set("imu_received", c.imu_received);
  h.Set("imu_dropped_invalid", c.imu_dropped_invalid);
  h.Set("imu_dropped_out_of_order", c.imu_dropped_out_of_order);
  h.Set("imu_dropped_clipped", c.imu_dropped_clipped);
  h.Set("imu_gaps", c.imu_gaps);
  h.Set("lidar_received", c.lidar_received);
  h.Set("lidar_used", c.lidar_used);
  h.Set("lidar_late_inserted", c.lidar_late_inserted);
  h.Set("lidar_too_old_dropped", c.lidar_too_old_dropped);
  h.Set("lidar_withheld", c.lidar_withheld);
  h.Set("lidar_invalid", c.lidar_invalid + dropped_bad_lidar_msg_);
  h.Set("lidar_dropped_overlap", c.lidar_dropped_overlap);
  h.Set("radar_received", c.radar_received);
  h.Set("radar_used", c.radar_used);
  h.Set("radar_not_valid", c.radar_not_valid);
  h.Set("radar_too_old_dropped", c.radar_too_old_dropped);
  h.Set("radar_invalid", c.radar_invalid);
  h.Set("solves", c.solves);
  h.Set("solve_failures", c.solve_failures);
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
