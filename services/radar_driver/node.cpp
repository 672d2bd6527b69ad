#include "node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "converter.h"
#include "roamer/service/log.h"
#include "roamer/transport/topics.h"

namespace roamer {

namespace {
constexpr int kPollTimeoutMs = 20;  // Spin() must return within ~50 ms (watchdog)

const RadarRejectReason kReasons[] = {
    RadarRejectReason::kMalformed, RadarRejectReason::kOutOfOrder,
    RadarRejectReason::kTooFewPixels, RadarRejectReason::kNoConsensus,
    RadarRejectReason::kNoDetections};
}  // namespace

RadarDriverNode::RadarDriverNode(service::Context& ctx) : ctx_(ctx) {
  params_ = config::LoadRadarDriver(ctx.config(), config::DirOf(ctx.config_path()));
  gate_ = service::ReplayGate({0.0, params_.source.stop_at_end}, transport::HostNowNs());
  const RadarWaveform& wf = ctx.vehicle().radar_waveform;
  if (params_.source.kind == radar::BeamSourceKind::kPointCloud) {
    auto pc = radar_driver::PointCloudSource::Open(params_.source);
    if (!pc) throw std::runtime_error("radar point-cloud source: " + pc.reason);
    pc_source_ = std::move(*pc);
    front_end_ = std::make_unique<radar::PointCloudEgoVelocity>(params_.pointcloud);
  } else {
    auto src = radar_driver::OpenBeamSource(params_.source, wf);
    if (!src) throw std::runtime_error("radar beam source: " + src.reason);
    source_ = std::move(*src);
    if (auto* file = dynamic_cast<radar_driver::FileBeamSource*>(source_.get())) {
      // The header's bin sizes are what the radar measured with; processing its beams with the
      // vehicle's would scale every speed (Doppler) or shift every gate (range) silently.
      const RadarWaveform fwf = file->waveform();
      auto same = [](double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b)); };
      if (fwf.n_range != wf.n_range || fwf.n_doppler != wf.n_doppler || fwf.pixels() != wf.pixels() ||
          !same(fwf.range_res_m, wf.range_res_m) || !same(fwf.doppler_res_mps, wf.doppler_res_mps))
        throw std::runtime_error(params_.source.beam_file + ": header waveform " + std::to_string(fwf.pixels()) +
                                 " pixels x " + std::to_string(fwf.n_range) + " x " + std::to_string(fwf.n_doppler) +
                                 ", range_res_m " + std::to_string(fwf.range_res_m) + ", doppler_res_mps " +
                                 std::to_string(fwf.doppler_res_mps) + " differs from " + ctx.vehicle_path() +
                                 "'s radar.waveform (" + std::to_string(wf.pixels()) + " x " +
                                 std::to_string(wf.n_range) + " x " + std::to_string(wf.n_doppler) + ", " +
                                 std::to_string(wf.range_res_m) + ", " + std::to_string(wf.doppler_res_mps) + ")");
    }
  }
  if (auto* sim = dynamic_cast<radar_driver::SimBeamSource*>(source_.get())) {
    const RadarWaveform& swf = sim->vehicle().radar_waveform;
    if (swf.n_range != wf.n_range || swf.n_doppler != wf.n_doppler ||
        swf.pixels() != wf.pixels() || swf.doppler_res_mps != wf.doppler_res_mps)
      throw std::runtime_error("dataset waveform differs from " + ctx.vehicle_path() +
                               "'s radar.waveform");
  }
  validator_ = std::make_unique<radar::BeamValidator>(wf);
  processor_ = std::make_unique<radar::BeamProcessor>(params_.processing, wf);
  writer_ = ctx.participant().CreateWriter<msg::RadarVelocityPubSubType>(
      transport::kTopicRadarVelocity, transport::kRadarWriter);
  const radar::CellRect e = processor_->envelope();
  if (pc_source_) {
    ctx_.health().Set("scans_degenerate", 0);
    ctx_.health().Set("points_dropped", 0);
  }
  service::LogInfo("source: " + (pc_source_ ? pc_source_->Describe() : source_->Describe()) + "; envelope range bins [" +
                   std::to_string(e.r0) + ", " + std::to_string(e.r1) + "), Doppler bins [" +
                   std::to_string(e.k0) + ", " + std::to_string(e.k1) + "); CA-CFAR N = " +
                   std::to_string(params_.processing.cfar.FullReferenceCells()) + ", alpha = " +
                   std::to_string(radar::CaCfarAlpha(params_.processing.cfar.FullReferenceCells(),
                                                     params_.processing.cfar.pfa)));
  for (RadarRejectReason r : kReasons) ctx_.health().Set(std::string("rejected_") + ToString(r), 0);
  ctx_.health().Set("beams", 0);
  ctx_.health().Set("accepted", 0);
}

void RadarDriverNode::Publish(const RadarVelocityMeasurement& m, float processing_ms) {
  msg::RadarVelocity out = radar_driver::ToMsg(m, out_seq_++, processing_ms);
  if (!writer_->Write(out)) ctx_.health().Increment("publish_failures");
}

void RadarDriverNode::Handle(RadarBeam& beam) {
  const auto t0 = std::chrono::steady_clock::now();
  beam_rate_.Tick();
  ctx_.health().Increment("beams");
  const radar::ValidationResult v = validator_->Check(beam);
  RadarVelocityMeasurement m;
  if (!v.ok()) {
    m.stamp_ns = beam.stamp_ns;
    m.seq = beam.seq;
    m.azimuth_rad = beam.azimuth_rad;
    m.elevation_rad = beam.elevation_rad;
    m.reason = v.reason;
    service::Log(service::LogLevel::kDebug, "beam rejected: " + v.detail);
  } else {
    m = processor_->Process(beam);
  }
  const float ms =
      std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - t0).count();
  period_ms_.push_back(ms);
  if (m.valid) {
    accepted_rate_.Tick();
    ctx_.health().Increment("accepted");
  } else {
    ctx_.health().Increment(std::string("rejected_") + ToString(m.reason));
  }
  Publish(m, ms);
}

void RadarDriverNode::HandleScan(const RadarPointCloud& scan) {
  const auto t0 = std::chrono::steady_clock::now();
  beam_rate_.Tick();
  ctx_.health().Increment("beams");
  const radar::EgoVelocityEstimate e = front_end_->Process(scan);
  const float ms = std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - t0).count();
  period_ms_.push_back(ms);
  if (e.dropped_non_finite + e.dropped_gate > 0) ctx_.health().Increment("points_dropped", e.dropped_non_finite + e.dropped_gate);
  if (e.status == radar::EgoVelocityStatus::kOk && !e.radial.empty()) {
    accepted_rate_.Tick();
    ctx_.health().Increment("accepted");
    for (const RadarVelocityMeasurement& m : e.radial) Publish(m, ms);
    return;
  }
  RadarVelocityMeasurement m;
  m.stamp_ns = scan.stamp_ns;
  m.seq = scan.seq;
  m.reason = e.status == radar::EgoVelocityStatus::kTooFewPoints ? RadarRejectReason::kNoDetections
                                                                  : RadarRejectReason::kNoConsensus;
  if (e.status == radar::EgoVelocityStatus::kDegenerate) ctx_.health().Increment("scans_degenerate");
  ctx_.health().Increment(std::string("rejected_") + ToString(m.reason));
  Publish(m, ms);
}

void RadarDriverNode::SpinPointCloud() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(40);
  while (std::chrono::steady_clock::now() < deadline) {
    const radar_driver::PollResult r = pc_source_->Poll(&scan_, kPollTimeoutMs);
    if (r == radar_driver::PollResult::kBeam) {
      HandleScan(scan_);
      continue;
    }
    if (r == radar_driver::PollResult::kEnd) {
      if (gate_.stop_at_end()) {
        service::LogInfo("source finished after " + std::to_string(ctx_.health().Get("beams")) + " scans");
        gate_.End(transport::HostNowNs());
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(kPollTimeoutMs));
      }
    }
    return;
  }
}

void RadarDriverNode::Spin() {
  if (gate_.ended()) {
    if (const auto code = gate_.StopNow(transport::HostNowNs())) ctx_.RequestStop(*code);
    std::this_thread::sleep_for(std::chrono::milliseconds(kPollTimeoutMs));
    return;
  }
  if (pc_source_) {
    SpinPointCloud();
    return;
  }
  std::string why;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(40);
  // Drain what is due (as-fast-as-possible replays deliver many beams per Spin), but return
  // in time for the watchdog.
  while (std::chrono::steady_clock::now() < deadline) {
    const radar_driver::PollResult r = source_->Poll(&beam_, kPollTimeoutMs, &why);
    switch (r) {
      case radar_driver::PollResult::kBeam:
        Handle(beam_);
        continue;
      case radar_driver::PollResult::kDropped: {
        // Undecodable record: no beam, so no stamp to publish under; counted as malformed.
        validator_->CountExternal(RadarRejectReason::kMalformed);
        ctx_.health().Increment("rejected_malformed");
        ctx_.health().Increment("dropped_records");
        service::LogWarn("beam record dropped: " + why);
        continue;
      }
      case radar_driver::PollResult::kNotice:
        service::LogWarn(why);
        continue;
      case radar_driver::PollResult::kEnd:
        if (gate_.stop_at_end()) {
          service::LogInfo("source finished after " + std::to_string(ctx_.health().Get("beams")) +
                           " beams");
          gate_.End(transport::HostNowNs());
        } else {
          std::this_thread::sleep_for(std::chrono::milliseconds(kPollTimeoutMs));
        }
        return;
      case radar_driver::PollResult::kWait:
        return;
    }
  }
}

void RadarDriverNode::UpdateHealth(int64_t now_ns) {
  service::HealthReport& h = ctx_.health();
  if (const auto* tcp = dynamic_cast<const radar_driver::TcpBeamSource*>(source_.get())) {
    h.Set("tcp_clients_accepted", tcp->counters().clients_accepted);
    h.Set("tcp_clients_refused", tcp->counters().clients_refused);
    h.Set("tcp_idle_disconnects", tcp->counters().idle_disconnects);
  }
  h.SetRate("beam_rate_hz", beam_rate_.Sample(now_ns));
  h.SetRate("accepted_rate_hz", accepted_rate_.Sample(now_ns));
  if (!period_ms_.empty()) {
    std::vector<float> t = period_ms_;
    std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
    h.SetRate("processing_time_p50_ms", t[t.size() / 2]);
    h.SetRate("processing_time_max_ms", *std::max_element(period_ms_.begin(), period_ms_.end()));
    period_ms_.clear();
  }
}

}  // namespace roamer
