// Wire interoperability with an independent DDS implementation (Cyclone DDS 0.10, C types from
// its own idlc, built from the same idl/ files), as a ROS 2 stack would talk to us.
//
// GIVEN the real roamer_imu_can_reader (source ros2_imu), roamer_lidar_bridge (source
// ros2_odometry), roamer_fusion_smoother (LI) and roamer_ros2_state_mirror as processes on a
// private domain, and here a Cyclone participant restricted to loopback
// WHEN the Cyclone side publishes the simulated default drive's IMU as sensor_msgs/Imu on
// rt/imu/data and its LiDAR odometry as nav_msgs/Odometry on rt/Odometry (ROS 2 default QoS,
// XCDR1), in real time with host-clock stamps, as a ROS 2 driver and FAST-LIO2 would
// THEN, read back by Cyclone: every roamer/imu sample is a published IMU message unchanged; every
// roamer/lidar_odometry factor is the published poses' increment in the IMU frame; every
// rt/roamer/odometry message equals the roamer/state of the same stamp in ROS 2's conventions
// (covariances reordered and rotated), decimated to 100 Hz; rt/tf carries world → imu at 10 Hz;
// and the estimate follows the truth (the ROS 2 inputs really drove the smoother).
#include <gtest/gtest.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cyclone_types/Imu.h"
#include "cyclone_types/LidarOdometry.h"
#include "cyclone_types/State.h"
#include "cyclone_types/nav_msgs.h"
#include "cyclone_types/sensor_msgs.h"
#include "cyclone_types/tf2_msgs.h"
#include "dds/dds.h"
#include "roamer/can/candump.h"
#include "roamer/can/xsens_imu_pipeline.h"
#include "roamer/config/vehicle_yaml.h"
#include "roamer/core/ros_conventions.h"
#include "roamer/formats/tum.h"
#include "roamer/testing/child_process.h"

namespace roamer {
namespace {

const std::string kDataset = std::string(ROAMER_BINARY_DIR) + "/datasets/default_s1";
constexpr int64_t kImuPeriodNs = 2'500'000;
constexpr double kDriveStartS = 0.5;  // dataset time (after t0) at which the replay joins the drive
constexpr double kDriveEndS = 18.0;   // dataset time at which it stops

int64_t NowNs() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}
void SleepUntil(int64_t t_ns) {
  timespec ts{static_cast<time_t>(t_ns / 1'000'000'000LL), static_cast<long>(t_ns % 1'000'000'000LL)};
  while (clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}
template <typename Pred>
bool WaitFor(Pred pred, double timeout_s) {
  const int64_t end = NowNs() + static_cast<int64_t>(timeout_s * 1e9);
  while (NowNs() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

// Cyclone on loopback only, unicast discovery to the standard RTPS ports of the domain's
// participant indices 0..20 on 127.0.0.1 (lo carries no multicast); its own index is 20, above
// the services' (they take the lowest free ones).
// ROAMER_CYCLONE_TRACE=FILE writes Cyclone's discovery trace there (for debugging).
std::string CycloneConfig() {
  std::string trace;
  if (const char* f = std::getenv("ROAMER_CYCLONE_TRACE"); f && *f)
    trace = std::string("<Tracing><Category>discovery</Category><OutputFile>") + f +
            "</OutputFile></Tracing>";
  return "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
         "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
         "<ParticipantIndex>20</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>" +
         trace + "</Domain></CycloneDDS>";
}

// The deployed Fast DDS profiles (same QoS) restricted to loopback for this test: Fast DDS does not
// announce 127.0.0.1 while another interface is up, and a Cyclone limited to lo ignores a
// participant without a loopback locator ("no unicast address"). So the transport is whitelisted
// to 127.0.0.1 and discovery among the services goes to unicast peers on 127.0.0.1.
std::string LoopbackProfiles(const std::string& out_path) {
  std::ifstream in(ROAMER_DEPLOY_DIR "/profiles/roamer_profiles.xml");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto insert_after = [&](const std::string& anchor, const std::string& what) {
    const size_t at = xml.find(anchor);
    if (at == std::string::npos) return false;
    xml.insert(at + anchor.size(), what);
    return true;
  };
  const bool ok =
      insert_after("<type>UDPv4</type>",
                   "<interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>") &&
      insert_after("<builtin>",
                   "<initialPeersList><locator><udpv4><address>127.0.0.1</address></udpv4>"
                   "</locator></initialPeersList>");
  if (!ok) return "";
  std::ofstream(out_path) << xml;
  return out_path;
}

struct ImuRecord {
  double gyro[3], accel[3];
};
struct PoseRecord {
  Pose3 T_odom_lidar;
};

// ROS 2's default QoS (rmw_qos_profile_default) with XCDR1, as rmw_cyclonedds asks for.
// ROAMER_CYCLONE_DEFAULT_REPRESENTATION=1 leaves the representation to Cyclone (for checking
// what it picks on its own; README "With a ROS 2 stack").
dds_qos_t* Ros2DefaultQos(int depth = 10) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  const char* keep = std::getenv("ROAMER_CYCLONE_DEFAULT_REPRESENTATION");
  if (!(keep && std::string(keep) == "1")) {
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(q, 1, &xcdr1);
  }
  return q;
}

int32_t PubMatched(dds_entity_t w) {
  dds_publication_matched_status_t st{};
  return dds_get_publication_matched_status(w, &st) == DDS_RETCODE_OK ? st.current_count : -1;
}
int32_t SubMatched(dds_entity_t r) {
  dds_subscription_matched_status_t st{};
  return dds_get_subscription_matched_status(r, &st) == DDS_RETCODE_OK ? st.current_count : -1;
}

// Takes everything available from `reader` and hands each valid sample to `fn`.
template <typename T, typename Fn>
size_t TakeAll(dds_entity_t reader, Fn fn) {
  constexpr int kMax = 64;
  void* ptrs[kMax] = {nullptr};
  dds_sample_info_t infos[kMax];
  size_t total = 0;
  for (;;) {
    const dds_return_t n = dds_take(reader, ptrs, infos, kMax, kMax);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i)
      if (infos[i].valid_data) fn(*static_cast<const T*>(ptrs[i]));
    dds_return_loan(reader, ptrs, n);
    total += static_cast<size_t>(n);
    if (n < kMax) break;
  }
  return total;
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(Ros2CycloneInterop, RosInputsDriveTheEstimatorAndTheStateComesBackAsRos2Odometry) {
  // ---- the drive, as a ROS 2 IMU driver and a LiDAR odometry would publish it ------------------
  std::ifstream candump(kDataset + "/imu.candump");
  ASSERT_TRUE(candump) << "fixture dataset_default_s1 missing: " << kDataset;
  can::XsensImuPipeline pipeline(can::XsensCanConfig{}, can::SensorClockParams{});
  std::vector<can::ImuOutput> imu;
  for (std::string line; std::getline(candump, line);) {
    can::TimedFrame f;
    if (!can::ParseCandumpLine(line, &f)) continue;
    pipeline.Push(f, &imu);
  }
  auto lidar = formats::ReadTumFile(kDataset + "/lidar_odometry.tum");
  auto truth = formats::ReadTumFile(kDataset + "/truth.tum");
  ASSERT_TRUE(lidar) << lidar.reason;
  ASSERT_TRUE(truth) << truth.reason;
  ASSERT_GT(imu.size(), 20000u);
  const VehicleParams vehicle = config::LoadVehicleFile(kDataset + "/vehicle.yaml");
  const int64_t t0 = truth->front().stamp_ns;
  const int64_t drive_begin = t0 + static_cast<int64_t>(kDriveStartS * 1e9);
  const int64_t drive_end = t0 + static_cast<int64_t>(kDriveEndS * 1e9);
  // Rest samples for the prelude: the first second of the drive (the vehicle stands 1.5 s).
  std::vector<can::ImuOutput> rest;
  for (const auto& o : imu)
    if (o.imu.stamp_ns < t0 + 1'000'000'000LL) rest.push_back(o);
  ASSERT_GT(rest.size(), 300u);

  // ---- the services, on a private domain --------------------------------------------------------
  const int domain = test::TestDomainId(183);  // 183..232
  const std::string out_dir = std::string(ROAMER_BINARY_DIR) + "/tests/ros2";
  const std::string profiles = LoopbackProfiles(out_dir + "/interop_profiles.xml");
  ASSERT_FALSE(profiles.empty()) << "deploy/profiles/roamer_profiles.xml: no UDPv4 transport or builtin block";
  const std::map<std::string, std::string> env = {{"ROAMER_DOMAIN_ID", std::to_string(domain)},
                                                  {"ROAMER_PROFILES", profiles}};
  const std::string vehicle_file = kDataset + "/vehicle.yaml";
  auto service = [&](const std::string& name, std::vector<std::string> sets) {
    std::vector<std::string> argv = {test::BuildPath("services/" + name + "/roamer_" + name),
                                     "--config", std::string(ROAMER_CONFIG_DIR) + "/" + name + ".yaml",
                                     "--vehicle", vehicle_file};
    for (const auto& s : sets) {
      argv.push_back("--set");
      argv.push_back(s);
    }
    return std::make_unique<test::ChildProcess>(argv, env, out_dir + "/interop_" + name + ".log");
  };
  auto imu_reader = service("imu_can_reader", {"source=ros2_imu", "ros2.topic=/imu/data",
                                               "ros2.frame_id=imu_link", "ros2.stamp=header"});
  auto bridge = service("lidar_bridge", {"source.type=ros2_odometry", "source.ros2.topic=/Odometry",
                                         "source.ros2.child_frame_to_imu=T_imu_lidar",
                                         "source.ros2.child_frame_id=lidar"});
  auto smoother = service("fusion_smoother", {"smoother.mode=LI", "node.use_prior_state=false"});
  auto mirror = service("ros2_state_mirror", {});

  // ---- the Cyclone side ----------------------------------------------------------------------
  const dds_entity_t dom = dds_create_domain(static_cast<dds_domainid_t>(domain), CycloneConfig().c_str());
  ASSERT_GT(dom, 0) << "Cyclone domain: " << dds_strretcode(dom);
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  ASSERT_GT(pp, 0) << dds_strretcode(pp);
  struct Cleanup {
    dds_entity_t d;
    ~Cleanup() { dds_delete(d); }
  } cleanup{dom};
  dds_qos_t* ros_qos = Ros2DefaultQos();
  dds_qos_t* roamer_qos = Ros2DefaultQos(1000);  // our reliable topics, deep enough to lose nothing
  auto topic = [&](const dds_topic_descriptor_t* desc, const char* name) {
    const dds_entity_t t = dds_create_topic(pp, desc, name, nullptr, nullptr);
    EXPECT_GT(t, 0) << name << ": " << dds_strretcode(t);
    return t;
  };
  const dds_entity_t w_imu =
      dds_create_writer(pp, topic(&sensor_msgs_msg_dds__Imu__desc, "rt/imu/data"), ros_qos, nullptr);
  const dds_entity_t w_odom = dds_create_writer(
      pp, topic(&nav_msgs_msg_dds__Odometry__desc, "rt/Odometry"), ros_qos, nullptr);
  const dds_entity_t r_ros_odom = dds_create_reader(
      pp, topic(&nav_msgs_msg_dds__Odometry__desc, "rt/roamer/odometry"), ros_qos, nullptr);
  const dds_entity_t r_tf =
      dds_create_reader(pp, topic(&tf2_msgs_msg_dds__TFMessage__desc, "rt/tf"), ros_qos, nullptr);
  const dds_entity_t r_state =
      dds_create_reader(pp, topic(&roamer_msg_State_desc, "roamer/state"), roamer_qos, nullptr);
  const dds_entity_t r_imu =
      dds_create_reader(pp, topic(&roamer_msg_Imu_desc, "roamer/imu"), roamer_qos, nullptr);
  const dds_entity_t r_lidar = dds_create_reader(
      pp, topic(&roamer_msg_LidarOdometry_desc, "roamer/lidar_odometry"), roamer_qos, nullptr);
  dds_delete_qos(ros_qos);
  dds_delete_qos(roamer_qos);
  for (dds_entity_t e : {w_imu, w_odom, r_ros_odom, r_tf, r_state, r_imu, r_lidar})
    ASSERT_GT(e, 0) << dds_strretcode(e);

  // Received samples, by stamp (one taker thread; the checks run after it stopped).
  std::mutex mu;
  std::map<int64_t, roamer_msg_State> states;
  std::map<int64_t, roamer_msg_Imu> imu_out;
  std::vector<roamer_msg_LidarOdometry> factors;
  struct RosOdom {
    int64_t stamp_ns;
    std::string frame, child;
    double p[3], q[4], v[3], w[3], pose_cov[36], twist_cov[36];
  };
  std::vector<RosOdom> ros_odom;
  struct RosTf {
    int64_t stamp_ns;
    std::string frame, child;
    double p[3], q[4];
    size_t count;
  };
  std::vector<RosTf> ros_tf;
  std::atomic<bool> taking{true};
  std::thread taker([&] {
    while (taking.load()) {
      size_t n = 0;
      {
      std::lock_guard<std::mutex> lock(mu);
      n += TakeAll<roamer_msg_State>(r_state, [&](const roamer_msg_State& s) { states[s.header.stamp_ns] = s; });
      n += TakeAll<roamer_msg_Imu>(r_imu, [&](const roamer_msg_Imu& s) { imu_out[s.header.stamp_ns] = s; });
      n += TakeAll<roamer_msg_LidarOdometry>(r_lidar, [&](const roamer_msg_LidarOdometry& s) { factors.push_back(s); });
      n += TakeAll<nav_msgs_msg_dds__Odometry_>(r_ros_odom, [&](const nav_msgs_msg_dds__Odometry_& m) {
        RosOdom o;
        o.stamp_ns = RosTimeToNs(m.header.stamp.sec, m.header.stamp.nanosec);
        o.frame = m.header.frame_id;
        o.child = m.child_frame_id;
        const auto& P = m.pose.pose;
        const double p[3] = {P.position.x, P.position.y, P.position.z};
        const double q[4] = {P.orientation.x, P.orientation.y, P.orientation.z, P.orientation.w};
        const double v[3] = {m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.linear.z};
        const double w[3] = {m.twist.twist.angular.x, m.twist.twist.angular.y, m.twist.twist.angular.z};
        std::memcpy(o.p, p, sizeof p);
        std::memcpy(o.q, q, sizeof q);
        std::memcpy(o.v, v, sizeof v);
        std::memcpy(o.w, w, sizeof w);
        std::memcpy(o.pose_cov, m.pose.covariance, sizeof o.pose_cov);
        std::memcpy(o.twist_cov, m.twist.covariance, sizeof o.twist_cov);
        ros_odom.push_back(o);
      });
      n += TakeAll<tf2_msgs_msg_dds__TFMessage_>(r_tf, [&](const tf2_msgs_msg_dds__TFMessage_& m) {
        if (m.transforms._length == 0) return;
        const auto& t = m.transforms._buffer[0];
        RosTf o;
        o.stamp_ns = RosTimeToNs(t.header.stamp.sec, t.header.stamp.nanosec);
        o.frame = t.header.frame_id;
        o.child = t.child_frame_id;
        const double p[3] = {t.transform.translation.x, t.transform.translation.y, t.transform.translation.z};
        const double q[4] = {t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
                             t.transform.rotation.w};
        std::memcpy(o.p, p, sizeof p);
        std::memcpy(o.q, q, sizeof q);
        o.count = m.transforms._length;
        ros_tf.push_back(o);
      });
      }
      // Nothing pending: wait a moment (the readers' histories hold what arrives meanwhile).
      if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  struct JoinTaker {
    std::atomic<bool>& flag;
    std::thread& t;
    ~JoinTaker() {
      flag.store(false);
      if (t.joinable()) t.join();
    }
  } join_taker{taking, taker};

  // Discovery in both directions between the two implementations, bounded.
  const bool matched = WaitFor(
      [&] {
        return PubMatched(w_imu) >= 1 && PubMatched(w_odom) >= 1 && SubMatched(r_state) >= 1 &&
               SubMatched(r_imu) >= 1 && SubMatched(r_lidar) >= 1 && SubMatched(r_ros_odom) >= 1 &&
               SubMatched(r_tf) >= 1;
      },
      30.0);
  ASSERT_TRUE(matched) << "Cyclone <-> Fast DDS matching: imu w " << PubMatched(w_imu) << ", odom w "
                       << PubMatched(w_odom) << ", state r " << SubMatched(r_state) << ", imu r "
                       << SubMatched(r_imu) << ", lidar r " << SubMatched(r_lidar)
                       << ", rt/roamer/odometry r " << SubMatched(r_ros_odom) << ", rt/tf r "
                       << SubMatched(r_tf) << "\nsmoother log:\n" << smoother->ReadLog();

  // What was published, by host stamp.
  std::map<int64_t, ImuRecord> imu_sent;
  std::map<int64_t, PoseRecord> poses_sent;
  auto publish_imu = [&](const can::ImuOutput& o, int64_t stamp_ns) {
    sensor_msgs_msg_dds__Imu_ m{};
    int32_t sec = 0;
    uint32_t nsec = 0;
    EXPECT_TRUE(NsToRosTime(stamp_ns, &sec, &nsec));
    m.header.stamp.sec = sec;
    m.header.stamp.nanosec = nsec;
    m.header.frame_id = const_cast<char*>("imu_link");
    m.orientation.w = 1.0;
    m.orientation_covariance[0] = -1.0;  // no orientation, as a raw IMU driver says
    m.angular_velocity = {o.imu.gyro_radps.x(), o.imu.gyro_radps.y(), o.imu.gyro_radps.z()};
    m.linear_acceleration = {o.imu.accel_mps2.x(), o.imu.accel_mps2.y(), o.imu.accel_mps2.z()};
    EXPECT_EQ(dds_write(w_imu, &m), DDS_RETCODE_OK);
    imu_sent[stamp_ns] = {{m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z},
                          {m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z}};
  };
  auto publish_pose = [&](const Pose3& T, int64_t stamp_ns) {
    nav_msgs_msg_dds__Odometry_ m{};
    int32_t sec = 0;
    uint32_t nsec = 0;
    EXPECT_TRUE(NsToRosTime(stamp_ns, &sec, &nsec));
    m.header.stamp.sec = sec;
    m.header.stamp.nanosec = nsec;
    m.header.frame_id = const_cast<char*>("camera_init");
    m.child_frame_id = const_cast<char*>("lidar");
    const Quat q = T.q();
    m.pose.pose.position = {T.p.x(), T.p.y(), T.p.z()};
    m.pose.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
    EXPECT_EQ(dds_write(w_odom, &m), DDS_RETCODE_OK);
    poses_sent[stamp_ns] = {Pose3::FromQuat(q, T.p)};
  };

  // Prelude: the vehicle at rest (the first second of rest, repeated, and the first pose) until the
  // smoother has initialised from it, bounded. Stamps are host time, as ROS 2 drivers stamp.
  const int64_t prelude_start = NowNs() + 100'000'000;
  int64_t k = 0;
  bool initialised = false;
  while (!initialised) {
    const int64_t due = prelude_start + k * kImuPeriodNs;
    SleepUntil(due);
    publish_imu(rest[static_cast<size_t>(k) % rest.size()], due);
    if (k % 40 == 0) publish_pose(lidar->front().pose, due);
    ++k;
    if (k % 40 == 0) {
      std::lock_guard<std::mutex> lock(mu);
      initialised = !states.empty() && k * kImuPeriodNs > 1'500'000'000LL;
    }
    ASSERT_LT(k * kImuPeriodNs, 40'000'000'000LL)
        << "no roamer/state after 40 s of rest input\nsmoother log:\n" << smoother->ReadLog()
        << "\nimu reader log:\n" << imu_reader->ReadLog();
  }
  // The drive: dataset time t is published at host time t + offset (one IMU period after the
  // prelude's last sample), poses at their sample time + 20 ms (an odometry's output latency).
  const int64_t offset = prelude_start + k * kImuPeriodNs - drive_begin;
  size_t i_imu = 0, i_pose = 0;
  while (i_imu < imu.size() && imu[i_imu].imu.stamp_ns < drive_begin) ++i_imu;
  while (i_pose < lidar->size() && (*lidar)[i_pose].stamp_ns < drive_begin) ++i_pose;
  const int64_t first_drive_pose_ns = (*lidar)[i_pose].stamp_ns + offset;
  constexpr int64_t kPoseLatencyNs = 20'000'000;
  while (i_imu < imu.size() && imu[i_imu].imu.stamp_ns < drive_end) {
    const int64_t t_imu = imu[i_imu].imu.stamp_ns + offset;
    const bool pose_next = i_pose < lidar->size() &&
                           (*lidar)[i_pose].stamp_ns + offset + kPoseLatencyNs <= t_imu;
    if (pose_next) {
      SleepUntil((*lidar)[i_pose].stamp_ns + offset + kPoseLatencyNs);
      publish_pose((*lidar)[i_pose].pose, (*lidar)[i_pose].stamp_ns + offset);
      ++i_pose;
    } else {
      SleepUntil(t_imu);
      publish_imu(imu[i_imu], t_imu);
      ++i_imu;
    }
  }
  const int64_t last_imu_stamp = imu_sent.rbegin()->first;
  // Wait until the state has caught up with the last input (bounded), then stop taking.
  const bool caught_up = WaitFor(
      [&] {
        std::lock_guard<std::mutex> lock(mu);
        return !states.empty() && states.rbegin()->first >= last_imu_stamp - 50'000'000;
      },
      10.0);
  EXPECT_TRUE(caught_up) << "roamer/state did not reach the last IMU stamp";
  taking.store(false);
  taker.join();
  for (auto* p : {imu_reader.get(), bridge.get(), smoother.get(), mirror.get()})
    EXPECT_EQ(p->Stop(5.0), 0) << p->log_path() << ":\n" << p->ReadLog();

  // ---- 1. roamer/imu: each sample is a published sensor_msgs/Imu, unchanged -------------------
  size_t imu_matched = 0;
  for (const auto& [stamp, s] : imu_out) {
    auto it = imu_sent.find(stamp);
    ASSERT_NE(it, imu_sent.end()) << "roamer/imu stamp " << stamp << " was never published";
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(s.gyro_radps[a], it->second.gyro[a]);
      EXPECT_EQ(s.accel_mps2[a], it->second.accel[a]);
    }
    ++imu_matched;
  }
  // Reliable end to end once matched: nothing may be lost.
  EXPECT_GE(imu_matched, imu_sent.size() * 99 / 100) << imu_matched << " of " << imu_sent.size();

  // ---- 2. roamer/lidar_odometry: the increments of the published poses, in the IMU frame ------
  const Pose3& X = vehicle.T_imu_lidar;
  size_t factors_checked = 0;
  for (const auto& f : factors) {
    auto a = poses_sent.find(f.stamp_prev_ns);
    auto b = poses_sent.find(f.header.stamp_ns);
    ASSERT_TRUE(a != poses_sent.end() && b != poses_sent.end()) << "factor stamps not published";
    const Pose3 expect = X * (a->second.T_odom_lidar.Inverse() * b->second.T_odom_lidar) * X.Inverse();
    const Quat q(f.q_prev_curr_xyzw[3], f.q_prev_curr_xyzw[0], f.q_prev_curr_xyzw[1], f.q_prev_curr_xyzw[2]);
    const Vec3 p(f.p_prev_curr_m[0], f.p_prev_curr_m[1], f.p_prev_curr_m[2]);
    EXPECT_LT((p - expect.p).norm(), 1e-9);
    EXPECT_LT(q.angularDistance(Quat(expect.R)), 1e-9);
    ++factors_checked;
  }
  size_t drive_poses = 0;
  for (const auto& [stamp, pose] : poses_sent) drive_poses += stamp >= first_drive_pose_ns ? 1 : 0;
  EXPECT_GE(factors_checked, drive_poses * 95 / 100) << "factors " << factors_checked << " for "
                                                     << drive_poses << " drive poses";

  // ---- 3. rt/roamer/odometry: roamer/state of the same stamp in ROS 2's conventions -----------
  ASSERT_GT(ros_odom.size(), 500u) << "rt/roamer/odometry messages: " << ros_odom.size();
  std::vector<double> spacing_ms;
  for (size_t i = 0; i < ros_odom.size(); ++i) {
    const RosOdom& o = ros_odom[i];
    if (i > 0) spacing_ms.push_back((o.stamp_ns - ros_odom[i - 1].stamp_ns) * 1e-6);
    EXPECT_EQ(o.frame, "roamer_world");
    EXPECT_EQ(o.child, "roamer_imu");
    auto it = states.find(o.stamp_ns);
    ASSERT_NE(it, states.end()) << "no roamer/state with the odometry's stamp " << o.stamp_ns;
    const roamer_msg_State& s = it->second;
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(o.p[a], s.p_world_imu_m[a]);
      EXPECT_EQ(o.v[a], s.v_body_mps[a]);
      EXPECT_EQ(o.w[a], s.omega_body_radps[a]);
    }
    for (int a = 0; a < 4; ++a) EXPECT_EQ(o.q[a], s.q_world_imu_xyzw[a]);
    Mat6 cov;
    for (int j = 0; j < 36; ++j) cov(j / 6, j % 6) = s.pose_covariance[j];
    Mat3 vcov;
    for (int j = 0; j < 9; ++j) vcov(j / 3, j % 3) = s.velocity_covariance[j];
    const Mat3 R =
        Quat(s.q_world_imu_xyzw[3], s.q_world_imu_xyzw[0], s.q_world_imu_xyzw[1], s.q_world_imu_xyzw[2])
            .normalized()
            .toRotationMatrix();
    const Mat6 ros_pose = PoseCovarianceToRos(cov, R);
    const double omega_var =
        vehicle.imu.gyro_noise_density * vehicle.imu.gyro_noise_density * vehicle.imu.rate_hz;
    const Mat6 ros_twist = TwistCovarianceToRos(vcov, cov.block<3, 3>(0, 0),
                                                Vec3(s.v_body_mps[0], s.v_body_mps[1], s.v_body_mps[2]),
                                                R, omega_var);
    for (int j = 0; j < 36; ++j) {
      EXPECT_NEAR(o.pose_cov[j], ros_pose(j / 6, j % 6), 1e-15 + 1e-12 * std::abs(ros_pose(j / 6, j % 6)));
      EXPECT_NEAR(o.twist_cov[j], ros_twist(j / 6, j % 6), 1e-15 + 1e-12 * std::abs(ros_twist(j / 6, j % 6)));
    }
    // ROS order: x y z first. Our position variance is the [3..5] block of ours.
    EXPECT_NEAR(o.pose_cov[0], s.pose_covariance[3 * 6 + 3], 1e-15 + 1e-12 * s.pose_covariance[21]);
  }
  EXPECT_NEAR(Median(spacing_ms), 10.0, 1.0) << "odometry decimated to 100 Hz on the sample times";

  // ---- 4. rt/tf: world → imu at 10 Hz -------------------------------------------------------
  ASSERT_GE(ros_tf.size(), 50u);
  std::vector<double> tf_ms;
  for (size_t i = 0; i < ros_tf.size(); ++i) {
    const RosTf& t = ros_tf[i];
    if (i > 0) tf_ms.push_back((t.stamp_ns - ros_tf[i - 1].stamp_ns) * 1e-6);
    EXPECT_EQ(t.count, 1u);
    EXPECT_EQ(t.frame, "roamer_world");
    EXPECT_EQ(t.child, "roamer_imu");
    auto it = states.find(t.stamp_ns);
    ASSERT_NE(it, states.end());
    for (int a = 0; a < 3; ++a) EXPECT_EQ(t.p[a], it->second.p_world_imu_m[a]);
    for (int a = 0; a < 4; ++a) EXPECT_EQ(t.q[a], it->second.q_world_imu_xyzw[a]);
  }
  EXPECT_NEAR(Median(tf_ms), 100.0, 5.0);

  // ---- 5. the estimate follows the truth over the drive ----------------------------------------
  // The world frame is the IMU's at initialisation, yaw 0: compare the distance travelled from the
  // drive start and the final speed instead of raw positions.
  std::map<int64_t, Pose3> truth_by_host;
  for (const auto& tp : *truth)
    if (tp.stamp_ns >= drive_begin && tp.stamp_ns < drive_end) truth_by_host[tp.stamp_ns + offset] = tp.pose;
  auto state_at = [&](int64_t host_ns) {
    auto it = states.lower_bound(host_ns);
    return it == states.end() ? states.rbegin()->second : it->second;
  };
  const int64_t h_begin = truth_by_host.begin()->first, h_end = truth_by_host.rbegin()->first;
  const roamer_msg_State s0 = state_at(h_begin), s1 = state_at(h_end);
  const Vec3 d_est(s1.p_world_imu_m[0] - s0.p_world_imu_m[0], s1.p_world_imu_m[1] - s0.p_world_imu_m[1],
                   s1.p_world_imu_m[2] - s0.p_world_imu_m[2]);
  const Vec3 d_true = truth_by_host.rbegin()->second.p - truth_by_host.begin()->second.p;
  std::printf("[ interop ] states %zu, rt/roamer/odometry %zu (median spacing %.2f ms), rt/tf %zu, "
              "roamer/imu %zu of %zu sent, factors %zu; displacement over the drive: est %.3f m, "
              "truth %.3f m\n",
              states.size(), ros_odom.size(), Median(spacing_ms), ros_tf.size(), imu_matched,
              imu_sent.size(), factors_checked, d_est.norm(), d_true.norm());
  EXPECT_GT(d_true.norm(), 50.0);
  EXPECT_NEAR(d_est.norm(), d_true.norm(), 0.05 * d_true.norm());
}

}  // namespace
}  // namespace roamer
