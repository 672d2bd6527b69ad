#pragma once
// Radar driver node: beams from the configured source → BeamValidator → BeamProcessor →
// one RadarVelocity per beam (valid or not) on roamer/radar_velocity; health with the beam rate,
// processing time (p50/max over the health period) and rejection counts per reason.
// With source kind `pointcloud` a scan takes a beam's place: the point-cloud front-end
// (radar.pointcloud) yields its inliers' radial speeds, each one valid RadarVelocity on the same
// topic; a scan without a usable fit goes out as one invalid RadarVelocity. The same counters
// count scans ("beams", "accepted", rejected_no_detections for too few points,
// rejected_no_consensus for no consensus or degenerate geometry), plus "scans_degenerate" and
// "points_dropped" (non-finite or gated detections).
#include <memory>
#include <string>
#include <vector>

#include "beam_source.h"
#include "roamer/config/radar_yaml.h"
#include "roamer/radar/beam_processor.h"
#include "roamer/radar/beam_validator.h"
#include "roamer/service/replay_gate.h"
#include "roamer/service/service.h"
#include "roamer_msgs/RadarVelocityPubSubTypes.h"

namespace roamer {

class RadarDriverNode : public service::Node {
 public:
  /// Throws (std::runtime_error / ConfigError) on a bad config or an unusable source.
  explicit RadarDriverNode(service::Context& ctx);
  void Spin() override;
  void UpdateHealth(int64_t now_ns) override;

 private:
  void Handle(RadarBeam& beam);
  void HandleScan(const RadarPointCloud& scan);
  void SpinPointCloud();
  void Publish(const RadarVelocityMeasurement& m, float processing_ms);

  service::Context& ctx_;
  config::RadarDriverParams params_;
  std::unique_ptr<radar_driver::BeamSource> source_;
  std::unique_ptr<radar_driver::PointCloudSource> pc_source_;
  std::unique_ptr<radar::PointCloudEgoVelocity> front_end_;
  RadarPointCloud scan_;
  std::unique_ptr<radar::BeamValidator> validator_;
  std::unique_ptr<radar::BeamProcessor> processor_;
  std::unique_ptr<transport::Writer<msg::RadarVelocityPubSubType>> writer_;
  RadarBeam beam_;
  uint32_t out_seq_ = 0;
  service::RateMeter beam_rate_, accepted_rate_;
  std::vector<float> period_ms_;  ///< processing times since the last heartbeat
  service::ReplayGate gate_;  // finite sources: the stop after the end
};

}  // namespace roamer
