#pragma once
// The supervisor service: watches every sensor topic (with DDS deadline and liveliness QoS on
// its readers, plus its own staleness and rate checks) and every service's health, runs one
// SensorMonitor per sensor (roamer/supervision), checks that LiDAR odometry agrees with the radar
// and the estimator, and publishes SensorStatus (>= 10 Hz and at every change). It also keeps the
// newest State and republishes it on roamer/state_backup (transient local), so that a restarted
// smoother starts from it.
//
// Clocks of other hosts: every radar and LiDAR sample's stamp is compared with its arrival on the
// sample clock (supervision/stamp_skew.h); the median lags go out on roamer/health
// (stamp_lag_ms_<sensor>, stamp_ahead_ms_<sensor>) and a skewed stream makes the supervisor's
// health degraded with the reason.
//
// Clock: the sample clock. now = newest IMU stamp + (host time since it arrived) × replay rate
// factor; while the IMU streams this is the IMU's own time (independent of host load and of the
// replay rate), and when the IMU itself stops it keeps advancing with host time.
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "roamer/service/service.h"
#include "roamer/service/writer_tracker.h"
#include "supervisor_params.h"
#include "roamer/supervision/lidar_consistency.h"
#include "roamer/supervision/sensor_monitor.h"
#include "roamer/supervision/stamp_skew.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"
#include "roamer_msgs/RadarVelocityPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"

namespace roamer {

class SupervisorNode : public service::Node {
 public:
  explicit SupervisorNode(service::Context& ctx);
  /// Reads and validates the node's keys (no bus, no files): also what --print-config checks.
  static SupervisorParams LoadParams(const config::ParamReader& cfg);
  ~SupervisorNode() override;
  void Spin() override;
  void UpdateHealth(int64_t now_ns) override;

 private:
  int64_t SampleNow(int64_t host_now_ns) const;  // requires mu_
  void Publish(int64_t now_ns);

  service::Context& ctx_;
  SupervisorParams p_;
  std::mutex mu_;
  supervision::SensorMonitor lidar_, radar_, imu_, state_;
  supervision::LidarConsistency consistency_;
  supervision::StampSkew lidar_skew_, radar_skew_;
  int64_t last_imu_stamp_ns_ = 0, last_imu_host_ns_ = 0;
  std::optional<msg::State> latest_state_;
  double est_forward_speed_ = 0.0;
  struct RadarTally { int64_t t; bool valid; };
  std::deque<RadarTally> radar_tally_;
  bool radar_degraded_ = false;
  std::map<std::string, std::pair<int64_t, uint8_t>> services_;  // name → (host ns, state)
  // Live writers (host time of the last sample): per service name on roamer/health, and per
  // sensor topic. A writer silent for 3 s is no longer counted.
  service::WriterTracker instances_{3'000'000'000LL};
  service::WriterTracker writers_{3'000'000'000LL};
  std::string logged_duplicates_;
  uint64_t deadline_misses_lidar_ = 0, deadline_misses_radar_ = 0, deadline_misses_imu_ = 0,
           deadline_misses_state_ = 0, liveliness_losses_ = 0, status_published_ = 0, changes_ = 0;
  int64_t next_publish_host_ns_ = 0, next_backup_host_ns_ = 0;
  int64_t last_spin_host_ns_ = 0, starved_until_host_ns_ = 0;
  uint64_t starved_ticks_ = 0;
  uint32_t status_seq_ = 0, backup_seq_ = 0;

  std::unique_ptr<transport::Writer<msg::SensorStatusPubSubType>> status_writer_;
  std::unique_ptr<transport::Writer<msg::StatePubSubType>> backup_writer_;
  std::unique_ptr<transport::Reader<msg::ImuPubSubType>> imu_reader_;
  std::unique_ptr<transport::Reader<msg::RadarVelocityPubSubType>> radar_reader_;
  std::unique_ptr<transport::Reader<msg::LidarOdometryPubSubType>> lidar_reader_;
  std::unique_ptr<transport::Reader<msg::StatePubSubType>> state_reader_;
  std::unique_ptr<transport::Reader<msg::ServiceHealthPubSubType>> health_reader_;
};

}  // namespace roamer
