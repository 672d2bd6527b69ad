#pragma once
// The fusion smoother service: subscribes Imu, LidarOdometry, RadarVelocity, SensorStatus and the
// supervisor's state backup; feeds them to estimation::FixedLagSmoother in arrival order (the core
// orders measurements by sample time and inserts late ones itself); publishes State at IMU rate
// and the smoothed state after each solve. No estimation logic lives here.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>

#include "roamer/estimation/smoother.h"
#include "roamer/estimation/output_predictor.h"
#include "roamer/formats/input_log.h"
#include "roamer/service/service.h"
#include "roamer_msgs/EstimatorStatusPubSubTypes.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"
#include "roamer_msgs/RadarVelocityPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"

#include "fusion_node_params.h"

namespace roamer {

class FusionSmootherNode : public service::Node {
 public:
  explicit FusionSmootherNode(service::Context& ctx);
  /// Reads and validates the node's keys (no bus, no files): also what --print-config checks.
  static FusionNodeParams LoadParams(const config::ParamReader& cfg, estimation::SmootherParams* smoother);
  ~FusionSmootherNode() override;
  void Spin() override;
  void UpdateHealth(int64_t now_ns) override;

 private:
  void Push(formats::InputEvent e);
  void Feed(const formats::InputEvent& e);
  void OnSensorStatus(const msg::SensorStatus& m);
  /// IMU-rate output from the newest optimised node (listener thread).
  void PublishPropagated(const ImuSample& s);
  void Publish(const estimation::EstimatorState& s);
  /// The queue's load to the smoother before an IMU sample; a load event in the input log when the
  /// overload verdict changes (replay degrades at the same samples).
  void TellLoad(uint32_t waiting, double behind_s);
  void PublishStatus();

  service::Context& ctx_;
  FusionNodeParams p_;
  std::unique_ptr<estimation::FixedLagSmoother> smoother_;
  formats::InputLogWriter input_log_;

  std::mutex mu_;
  std::condition_variable cv_;
  struct Queued {
    formats::InputEvent e;
    int64_t arrival_ns;  ///< steady clock at Push
  };
  std::deque<Queued> queue_;
  std::atomic<uint32_t> queue_len_{0};
  // Input events dropped by the full queue (under mu_; read by UpdateHealth as atomics).
  std::atomic<uint64_t> queue_dropped_imu_{0}, queue_dropped_lidar_{0}, queue_dropped_radar_{0},
      queue_dropped_other_{0};
  bool load_over_ = false;           // last overload verdict written to the input log
  uint32_t load_backlog_ = 0;        // last load told to the smoother
  double load_behind_s_ = 0.0;
  int64_t last_status_ns_ = 0;       // steady clock of the last estimator_status
  uint32_t status_seq_ = 0;

  // Status edges already forwarded (only changes become events).
  uint8_t lidar_state_ = 255, radar_state_ = 255;
  std::optional<formats::PriorStateEvent> pending_prior_;
  bool prior_decided_ = false;
  bool init_logged_ = false;
  int64_t newest_imu_ns_ = 0;
  uint32_t state_seq_ = 0, smoothed_seq_ = 0;
  uint64_t dropped_bad_lidar_msg_ = 0, dropped_bad_prior_ = 0, write_failures_ = 0;
  service::RateMeter imu_in_, state_out_, lidar_in_, radar_in_;

  // Output path (output_thread): the library's predictor, fed by the solver thread.
  std::unique_ptr<estimation::OutputPredictor> predictor_;
  std::mutex pub_mu_;

  std::unique_ptr<transport::Writer<msg::StatePubSubType>> state_writer_, smoothed_writer_;
  std::unique_ptr<transport::Writer<msg::EstimatorStatusPubSubType>> status_writer_;
  std::unique_ptr<transport::Reader<msg::ImuPubSubType>> imu_reader_;
  std::unique_ptr<transport::Reader<msg::LidarOdometryPubSubType>> lidar_reader_;
  std::unique_ptr<transport::Reader<msg::RadarVelocityPubSubType>> radar_reader_;
  std::unique_ptr<transport::Reader<msg::SensorStatusPubSubType>> status_reader_;
  std::unique_ptr<transport::Reader<msg::StatePubSubType>> backup_reader_;
};

}  // namespace roamer
