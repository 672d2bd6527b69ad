#pragma once
#include <string>

#include "roamer/core/status.h"

// Topic names and QoS profile names, written down once. The QoS itself lives in
// deploy/profiles/roamer_profiles.xml; code only names a profile.
namespace roamer::transport {

// Topics (type in parentheses; see README "Topics").
inline constexpr const char* kTopicImu = "roamer/imu";                        // Imu, 400 Hz
inline constexpr const char* kTopicRadarVelocity = "roamer/radar_velocity";   // RadarVelocity, ~63 Hz
inline constexpr const char* kTopicLidarOdometry = "roamer/lidar_odometry";   // LidarOdometry, 10 Hz
inline constexpr const char* kTopicState = "roamer/state";                    // State, 400 Hz
inline constexpr const char* kTopicStateSmoothed = "roamer/state_smoothed";   // State, optimisation rate
inline constexpr const char* kTopicSensorStatus = "roamer/sensor_status";     // SensorStatus, >= 10 Hz
inline constexpr const char* kTopicHealth = "roamer/health";                  // ServiceHealth, 1 Hz per service
/// What the smoother fused and whether it keeps up (idl/EstimatorStatus.idl).
inline constexpr const char* kTopicEstimatorStatus = "roamer/estimator_status";  // EstimatorStatus, ~10 Hz
/// The supervisor's copy of the newest State (transient local): a restarted smoother starts from it.
inline constexpr const char* kTopicStateBackup = "roamer/state_backup";       // State, 10 Hz

// QoS profiles (deploy/profiles/roamer_profiles.xml).
inline constexpr const char* kParticipantProfile = "roamer_participant";
inline constexpr const char* kImuWriter = "imu_writer";
inline constexpr const char* kImuReader = "imu_reader";
inline constexpr const char* kRadarWriter = "radar_writer";
inline constexpr const char* kRadarReader = "radar_reader";
inline constexpr const char* kLidarWriter = "lidar_writer";
inline constexpr const char* kLidarReader = "lidar_reader";
inline constexpr const char* kStateWriter = "state_writer";
inline constexpr const char* kStateReader = "state_reader";                  // reliable (supervisor, recorder)
inline constexpr const char* kStateReaderControl = "state_reader_control";  // best effort, latest only (planner/controller)
inline constexpr const char* kStatusWriter = "status_writer";
inline constexpr const char* kStatusReader = "status_reader";
inline constexpr const char* kHealthWriter = "health_writer";
inline constexpr const char* kHealthReader = "health_reader";
inline constexpr const char* kEstimatorStatusWriter = "estimator_status_writer";  // reliable, keep last 1
inline constexpr const char* kEstimatorStatusReader = "estimator_status_reader";
inline constexpr const char* kStateBackupWriter = "state_backup_writer";
inline constexpr const char* kStateBackupReader = "state_backup_reader";
// Supervisor readers: same topics with deadline and liveliness requested (QoS listeners fire).
inline constexpr const char* kSupervisorImuReader = "supervisor_imu_reader";
inline constexpr const char* kSupervisorRadarReader = "supervisor_radar_reader";
inline constexpr const char* kSupervisorLidarReader = "supervisor_lidar_reader";
inline constexpr const char* kSupervisorStateReader = "supervisor_state_reader";

// ROS 2 interoperability (README "With a ROS 2 stack"): ROS topic "/a/b" is the DDS topic
// "rt/a/b"; QoS is ROS 2's default (reliable, volatile, keep last 10).
inline constexpr const char* kRos2Writer = "ros2_writer";
inline constexpr const char* kRos2Reader = "ros2_reader";

/// DDS topic of an absolute ROS 2 topic name: "/a/b" -> "rt/a/b". ROS name rules: starts with
/// '/', tokens of [A-Za-z0-9_] not starting with a digit, no empty token, no trailing '/'.
/// Relative or private names ("a/b", "~/a") are refused: no namespace is known here.
Result<std::string> Ros2DdsTopic(const std::string& ros_name);

/// Type name registered for a known topic ("roamer::msg::Imu"), or nullptr if unknown.
const char* TypeOfTopic(const char* topic);

}  // namespace roamer::transport
