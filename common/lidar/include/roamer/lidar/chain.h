#pragma once
// LidarOdometryChain: absolute poses of an external LiDAR(-inertial) odometry → relative-motion
// measurements in the IMU frame, the input of the smoother's LiDAR between-factor.
//
// The ROAMER paper (Sec. III-C "LiDAR Measurements", following Nubert et al. 2022, Graph-MSF)
// adds the LiDAR odometry as a relative transform between consecutive IMU poses,
//   e_L = Log( (T_{I_{j-1} I_j})⁻¹ (T_{W I_{j-1}})⁻¹ T_{W I_j} ),
// where T_{I_{j-1} I_j} is the odometry increment "after transforming from L to I through the
// extrinsics". With X = T_{I L} (config/vehicle.yaml) and the increment T_{L_prev L_curr} =
// T_{O L_prev}⁻¹ T_{O L_curr}, the IMU-frame increment is the conjugation
//   T_{I_prev I_curr} = X · T_{L_prev L_curr} · X⁻¹,
// because T_{O I} = T_{O L} X⁻¹ for both scans. A right perturbation δ of the LiDAR increment,
// T_L Exp(δ), becomes X T_L Exp(δ) X⁻¹ = T_I · Exp(Ad_X δ), so the covariance maps as
//   Σ_I = Ad_X Σ_L Ad_Xᵀ   (Ad for the [rot; trans] order, roamer/core/lie.h).
// A pure LiDAR rotation about its own origin is therefore a rotation *plus* a translation of the
// IMU (the lever arm), and rotation noise of the LiDAR leaks into IMU translation noise.
//
// Chains: a relative factor only ever relates two poses of the same upstream "chain". A new
// chain starts (no factor) at the first pose, on an upstream reset (origin jump beyond the speed
// and rate bounds for the elapsed time, stamp going back, sequence restart, upstream flag), after
// a gap, and after the withhold window. Bad poses (NaN, non-unit quaternion, duplicate,
// late/out-of-order, low quality) are rejected and counted and leave the chain untouched.
//
// Withholding (the paper's dropout emulation, Sec. IV-C: "a measurement dropout was applied to
// the LiDAR odometry factors … between 50 s and 80 s from the experiment start"): a factor whose
// interval [stamp_prev, stamp] overlaps the window [first + start_s, first + end_s] (first = the
// first pose this chain object saw) is withheld. Withheld means *no information*: the first pose
// at or after the window end starts a new chain, so no factor ever relates a pose before or inside
// the window to one after it (which would smuggle the dropout interval's motion back in).
#include <array>
#include <cstdint>
#include <optional>

#include "roamer/core/param_table.h"
#include "roamer/core/measurements.h"
#include "roamer/core/status.h"
#include "roamer/lidar/lidar_types.h"

namespace roamer::lidar {

/// Where the 6×6 covariance of each factor comes from (before rotation into the IMU frame).
enum class CovarianceMode : uint8_t {
  kConstant = 0,    ///< diag(σ_rot², σ_trans²) from the config, whatever the time step
  kScaledByDt = 1,  ///< the configured covariance × dt / nominal_period_s (random-walk model)
  kFromSource = 2,  ///< the source's covariance; constant when a sample carries none (counted)
};
const char* ToString(CovarianceMode m);

struct LidarChainParams {
  Pose3 T_imu_lidar;  ///< T_{I L}: LiDAR frame in the IMU frame (vehicle.yaml)
  CovarianceMode covariance_mode = CovarianceMode::kConstant;
  double rot_sigma_rad = 0.002;     ///< per-axis std of the increment's rotation, LiDAR frame,
                                    ///< for one nominal period [rad]
  double trans_sigma_m = 0.02;      ///< per-axis std of the increment's translation, LiDAR
                                    ///< frame, for one nominal period [m]
  double nominal_period_s = 0.1;    ///< scan period the sigmas refer to [s]
  double quat_unit_tol = 1e-3;      ///< accepted |‖q‖ − 1|; the pose is re-normalised [-]
  double out_of_order_tol_s = 1.0;  ///< a stamp back by ≤ this is a late pose (rejected); by
                                    ///< more, an upstream reset (new chain) [s]
  double max_gap_s = 1.0;           ///< a longer gap between poses starts a new chain [s]
  double max_speed_mps = 50.0;      ///< origin jump: translation > max_speed·dt + margin [m/s]
  double max_rate_radps = 5.0;      ///< origin jump: rotation > max_rate·dt + margin [rad/s]
  double jump_margin_m = 0.5;       ///< slack added to the translation bound [m]
  double jump_margin_rad = 0.2;     ///< slack added to the rotation bound [rad]
  float min_quality = 0.0f;         ///< poses with quality below are rejected [-]
  bool withhold_enabled = false;    ///< dropout emulation on/off
  double withhold_start_s = 50.0;   ///< window start after the first pose's stamp [s]
  double withhold_end_s = 80.0;     ///< window end after the first pose's stamp [s]
  uint32_t first_chain_id = 0;      ///< chain id of the first chain (the service derives it from
                                    ///< the start time so ids differ across bridge restarts)
  Status Validate() const;
};

/// Every file-set parameter of LidarChainParams (key, member, unit, range, doc), keys relative to
/// the bridge file (config/lidar_bridge.yaml: covariance.*, chain.*, withhold.*). T_imu_lidar comes
/// from the vehicle file, first_chain_id from the service.
const ParamTable<LidarChainParams>& LidarChainParamTable();

/// Running totals for the health topic.
struct ChainCounters {
  uint64_t poses_in = 0;             ///< every Push()
  uint64_t factors = 0;              ///< relative measurements emitted
  uint64_t withheld = 0;             ///< factors withheld by the dropout window
  uint64_t sequence_gaps = 0;        ///< upstream sequence numbers never seen (lost datagrams)
  uint64_t covariance_fallback = 0;  ///< kFromSource but the sample had no covariance
  std::array<uint64_t, static_cast<size_t>(PoseRejectReason::kCount)> rejected{};
  std::array<uint64_t, static_cast<size_t>(ChainStartReason::kCount)> chain_starts{};
  uint64_t rejected_total() const;
  /// Chain starts caused by an upstream reset (jump, stamp back, sequence, flag, gap).
  uint64_t resets() const;
};

/// The result of one Push(): at most one factor.
struct ChainStep {
  std::optional<LidarOdometryMeasurement> factor;       ///< relative motion, IMU frame
  PoseRejectReason rejected = PoseRejectReason::kNone;  ///< kNone if the pose was used
  std::optional<ChainStartReason> chain_started;        ///< this pose began a new chain
  bool withheld = false;                                ///< a factor existed but was withheld
};

class LidarOdometryChain {
 public:
  /// `params` must be valid (Validate()); asserted.
  explicit LidarOdometryChain(const LidarChainParams& params);

  /// Feeds the next pose in arrival order.
  ChainStep Push(const LidarPoseSample& sample);

  /// Forgets the predecessor: the next pose starts a new chain with `reason`.
  void BreakChain(ChainStartReason reason);

  /// IMU-frame increment from a LiDAR-frame one: X · T_L · X⁻¹ (X = T_imu_lidar).
  static Pose3 ToImuFrame(const Pose3& T_imu_lidar, const Pose3& T_lidar_prev_curr);
  /// IMU-frame covariance from a LiDAR-frame one: Ad_X Σ Ad_Xᵀ.
  static Mat6 CovarianceToImuFrame(const Pose3& T_imu_lidar, const Mat6& cov_lidar);

  const ChainCounters& counters() const { return counters_; }
  uint32_t chain_id() const { return chain_id_; }
  bool has_predecessor() const { return has_prev_; }
  const LidarChainParams& params() const { return params_; }

 private:
  void StartChain(const LidarPoseSample& s, ChainStartReason reason, ChainStep* step);
  Mat6 CovarianceFor(const LidarPoseSample& s, double dt_s);

  LidarChainParams params_;
  ChainCounters counters_;
  bool has_prev_ = false;
  bool ever_started_ = false;
  std::optional<ChainStartReason> pending_reason_;
  LidarPoseSample prev_;
  uint32_t chain_id_ = 0;
  uint32_t out_seq_ = 0;
  int64_t window_start_ns_ = 0;
  int64_t window_end_ns_ = 0;
};

}  // namespace roamer::lidar

namespace roamer {
template <>
struct EnumNames<lidar::CovarianceMode> {
  static constexpr std::pair<lidar::CovarianceMode, const char*> kValues[] = {
      {lidar::CovarianceMode::kConstant, "constant"},
      {lidar::CovarianceMode::kScaledByDt, "scaled_by_dt"},
      {lidar::CovarianceMode::kFromSource, "from_source"}};
};
}  // namespace roamer
