// LidarOdometryChain: extrinsic conversion against hand-computed cases, covariance rotation,
// chains across resets and across a restart of the bridge, rejection of bad poses, withholding.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "roamer/config/vehicle_yaml.h"
#include "roamer/core/time.h"
#include "roamer/lidar/chain.h"

namespace roamer::lidar {
namespace {

constexpr double kPi = 3.14159265358979323846;

Mat3 Rz(double a) { return FromRollPitchYaw(0.0, 0.0, a); }
Mat3 Rx(double a) { return FromRollPitchYaw(a, 0.0, 0.0); }

LidarPoseSample Sample(double t_s, const Pose3& T_odom_lidar, uint32_t seq = 0,
                       bool has_seq = false) {
  LidarPoseSample s;
  s.stamp_ns = SecondsToNs(t_s);
  s.p_odom_lidar_m = T_odom_lidar.p;
  s.q_odom_lidar = Quat(T_odom_lidar.R);
  s.seq = seq;
  s.has_seq = has_seq;
  return s;
}

void ExpectPoseNear(const Pose3& a, const Pose3& b, double tol) {
  EXPECT_LT((a.R - b.R).norm(), tol) << "R\n" << a.R << "\nvs\n" << b.R;
  EXPECT_LT((a.p - b.p).norm(), tol) << "p " << a.p.transpose() << " vs " << b.p.transpose();
}

// A LiDAR moving straight along its own x axis at 10 m/s, 10 Hz.
Pose3 Straight(int k) { return {Mat3::Identity(), Vec3(1.0 * k, 0.0, 0.0)}; }

// ---------------------------------------------------------------------------------------------
// Extrinsic conversion, hand-computed.

TEST(LidarExtrinsics, PureRotationExtrinsicRotatesTheIncrement) {
  // GIVEN a LiDAR rolled 90° about the IMU x axis, no lever arm: L's y is I's z, L's z is I's −y.
  const Pose3 X{Rx(kPi / 2), Vec3::Zero()};
  // WHEN the LiDAR moves 1 m along its y and yaws 0.3 rad about its own z
  const Pose3 T_l{Rz(0.3), Vec3(0.0, 1.0, 0.0)};
  const Pose3 T_i = LidarOdometryChain::ToImuFrame(X, T_l);
  // THEN the IMU moves 1 m up (+z) and turns 0.3 rad about −y (by hand: X·T·X⁻¹, p = R_x p_l).
  ExpectPoseNear(T_i, Pose3{ExpSO3(Vec3(0.0, -0.3, 0.0)), Vec3(0.0, 0.0, 1.0)}, 1e-12);
}

TEST(LidarExtrinsics, LeverArmTurnsAPureLidarRotationIntoRotationPlusTranslation) {
  // GIVEN the LiDAR 0.4 m ahead of and 0.9 m above the IMU, axes aligned
  const Pose3 X{Mat3::Identity(), Vec3(0.4, 0.0, 0.9)};
  // WHEN the LiDAR turns 90° about its own vertical axis without moving its origin
  const Pose3 T_l{Rz(kPi / 2), Vec3::Zero()};
  const Pose3 T_i = LidarOdometryChain::ToImuFrame(X, T_l);
  // THEN the IMU, 0.4 m behind the pivot, swings around it: p = p_x − Rz(90°) p_x = (0.4, −0.4, 0)
  ExpectPoseNear(T_i, Pose3{Rz(kPi / 2), Vec3(0.4, -0.4, 0.0)}, 1e-12);
}

TEST(LidarExtrinsics, VehicleFileExtrinsicsMapLidarForwardToImuLeft) {
  // GIVEN the real vehicle file: LiDAR yawed +90° (its x is the IMU's y), lever arm (0.4, 0, 0.9)
  const VehicleParams v = config::LoadVehicleFile(std::string(ROAMER_CONFIG_DIR) + "/vehicle.yaml");
  // WHEN the LiDAR translates 2 m along its x without turning
  const Pose3 T_i =
      LidarOdometryChain::ToImuFrame(v.T_imu_lidar, {Mat3::Identity(), Vec3(2, 0, 0)});
  // THEN the IMU translates 2 m along its y; a pure translation is unaffected by the lever arm
  ExpectPoseNear(T_i, Pose3{Mat3::Identity(), Vec3(0.0, 2.0, 0.0)}, 1e-9);
}

TEST(LidarExtrinsics, ChainReproducesImuIncrementsOfARandomRigidBody) {
  // GIVEN a random IMU trajectory T_W_I(k), a LiDAR rigidly mounted by X, and an odometry origin
  // O anywhere (T_O_W): the odometry reports T_O_L = T_O_W · T_W_I · X
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const Pose3 X{ExpSO3(Vec3(0.1, -0.2, 1.5)), Vec3(0.4, -0.1, 0.9)};
  const Pose3 T_O_W{ExpSO3(Vec3(0.3, 0.2, -2.0)), Vec3(-50.0, 12.0, 3.0)};
  LidarChainParams p;
  p.T_imu_lidar = X;
  LidarOdometryChain chain(p);
  Pose3 T_W_I;
  Pose3 T_W_I_prev;
  for (int k = 0; k < 50; ++k) {
    Vec6 xi;
    xi << 0.05 * n(rng), 0.05 * n(rng), 0.2 * n(rng), 1.0 + 0.1 * n(rng), 0.1 * n(rng),
        0.05 * n(rng);
    if (k > 0) T_W_I = T_W_I * ExpSE3(xi);
    const ChainStep st = chain.Push(Sample(0.1 * k, T_O_W * T_W_I * X));
    // THEN every factor equals T_W_I(k−1)⁻¹ T_W_I(k), whatever O is
    if (k == 0) {
      EXPECT_FALSE(st.factor.has_value());
    } else {
      ASSERT_TRUE(st.factor.has_value()) << k;
      ExpectPoseNear(st.factor->T_prev_curr, T_W_I_prev.Inverse() * T_W_I, 1e-9);
    }
    T_W_I_prev = T_W_I;
  }
}

// ---------------------------------------------------------------------------------------------
// Covariance.

TEST(LidarCovariance, AdjointMovesLidarRotationNoiseIntoImuTranslation) {
  // GIVEN rotation noise only, about the LiDAR z, with a 1 m lever arm along x
  const Pose3 X{Mat3::Identity(), Vec3(1.0, 0.0, 0.0)};
  Mat6 cov_l = Mat6::Zero();
  cov_l(2, 2) = 0.01;
  const Mat6 cov_i = LidarOdometryChain::CovarianceToImuFrame(X, cov_l);
  // THEN by hand: Ad δ = [δθ; p × δθ] = [0 0 ε; 0 −ε 0] → var(rot z) = var(trans y) = 0.01,
  // cov(rot z, trans y) = −0.01, everything else zero
  Mat6 expect = Mat6::Zero();
  expect(2, 2) = 0.01;
  expect(4, 4) = 0.01;
  expect(2, 4) = expect(4, 2) = -0.01;
  EXPECT_LT((cov_i - expect).norm(), 1e-15) << cov_i;
}

TEST(LidarCovariance, PureRotationExtrinsicRotatesBothBlocks) {
  const Pose3 X{Rz(kPi / 2), Vec3::Zero()};
  Mat6 cov_l = Mat6::Zero();
  cov_l.diagonal() << 1, 2, 3, 4, 5, 6;
  const Mat6 cov_i = LidarOdometryChain::CovarianceToImuFrame(X, cov_l);
  // Yaw 90°: L's x is I's y, so the variances of x and y swap in both blocks.
  Mat6 expect = Mat6::Zero();
  expect.diagonal() << 2, 1, 3, 5, 4, 6;
  EXPECT_LT((cov_i - expect).norm(), 1e-12) << cov_i;
}

TEST(LidarCovariance, ModesConstantScaledAndFromSource) {
  LidarChainParams p;
  p.rot_sigma_rad = 0.01;
  p.trans_sigma_m = 0.1;
  p.nominal_period_s = 0.1;
  Mat6 nominal = Mat6::Zero();
  nominal.diagonal() << 1e-4, 1e-4, 1e-4, 1e-2, 1e-2, 1e-2;

  {  // constant: the same for a 0.2 s step
    LidarOdometryChain c(p);
    c.Push(Sample(0.0, Straight(0)));
    const ChainStep st = c.Push(Sample(0.2, Straight(2)));
    ASSERT_TRUE(st.factor);
    EXPECT_LT((st.factor->covariance - nominal).norm(), 1e-15);
  }
  {  // scaled: twice the nominal for twice the period
    p.covariance_mode = CovarianceMode::kScaledByDt;
    LidarOdometryChain c(p);
    c.Push(Sample(0.0, Straight(0)));
    const ChainStep st = c.Push(Sample(0.2, Straight(2)));
    ASSERT_TRUE(st.factor);
    EXPECT_LT((st.factor->covariance - 2.0 * nominal).norm(), 1e-15);
  }
  {  // from source: passed through (identity extrinsic), fallback to constant counted
    p.covariance_mode = CovarianceMode::kFromSource;
    LidarOdometryChain c(p);
    c.Push(Sample(0.0, Straight(0)));
    LidarPoseSample s = Sample(0.1, Straight(1));
    s.has_covariance = true;
    s.covariance_lidar = Mat6::Identity() * 3e-3;
    s.covariance_lidar(0, 3) = s.covariance_lidar(3, 0) = 1e-3;
    const ChainStep st = c.Push(s);
    ASSERT_TRUE(st.factor);
    EXPECT_LT((st.factor->covariance - s.covariance_lidar).norm(), 1e-15);
    const ChainStep st2 = c.Push(Sample(0.2, Straight(2)));
    ASSERT_TRUE(st2.factor);
    EXPECT_LT((st2.factor->covariance - nominal).norm(), 1e-15);
    EXPECT_EQ(c.counters().covariance_fallback, 1u);
  }
}

// ---------------------------------------------------------------------------------------------
// Chains and resets.

TEST(LidarChain, FirstPoseHasNoPredecessor) {
  LidarOdometryChain c(LidarChainParams{});
  const ChainStep st = c.Push(Sample(1.0, Straight(0)));
  EXPECT_FALSE(st.factor);
  ASSERT_TRUE(st.chain_started);
  EXPECT_EQ(*st.chain_started, ChainStartReason::kFirstPose);
  EXPECT_EQ(c.counters().resets(), 0u);
}

TEST(LidarChain, OriginJumpStartsANewChainAndNoFactorSpansIt) {
  // GIVEN 10 m/s straight driving for 2 s
  LidarOdometryChain c(LidarChainParams{});
  for (int k = 0; k <= 20; ++k) c.Push(Sample(0.1 * k, Straight(k)));
  EXPECT_EQ(c.counters().factors, 20u);
  const uint32_t chain0 = c.chain_id();
  // WHEN the upstream restarts: its origin is now where the vehicle is (pose back to identity,
  // a 20 m jump in 0.1 s)
  const ChainStep jump = c.Push(Sample(2.1, Pose3::Identity()));
  // THEN no factor, a new chain, counted as a reset
  EXPECT_FALSE(jump.factor);
  ASSERT_TRUE(jump.chain_started);
  EXPECT_EQ(*jump.chain_started, ChainStartReason::kOriginJump);
  EXPECT_EQ(c.chain_id(), chain0 + 1);
  EXPECT_EQ(c.counters().resets(), 1u);
  // AND the next factor relates two poses of the new chain only
  const ChainStep next = c.Push(Sample(2.2, Straight(1)));
  ASSERT_TRUE(next.factor);
  EXPECT_EQ(next.factor->chain_id, chain0 + 1);
  EXPECT_EQ(next.factor->stamp_prev_ns, SecondsToNs(2.1));
  ExpectPoseNear(next.factor->T_prev_curr, Straight(1), 1e-12);
}

TEST(LidarChain, FastButPlausibleMotionIsNoJump) {
  LidarChainParams p;
  p.max_speed_mps = 40.0;
  p.jump_margin_m = 0.5;
  LidarOdometryChain c(p);
  c.Push(Sample(0.0, Straight(0)));
  // 4.4 m in 0.1 s is inside 40·0.1 + 0.5; 4.6 m is not.
  EXPECT_TRUE(c.Push(Sample(0.1, {Mat3::Identity(), Vec3(4.4, 0, 0)})).factor);
  const ChainStep st = c.Push(Sample(0.2, {Mat3::Identity(), Vec3(9.0, 0, 0)}));
  EXPECT_FALSE(st.factor);
  EXPECT_EQ(*st.chain_started, ChainStartReason::kOriginJump);
  // Rotation bound: 5 rad/s · 0.1 + 0.2 = 0.7 rad
  LidarOdometryChain r(p);
  r.Push(Sample(0.0, Pose3::Identity()));
  EXPECT_TRUE(r.Push(Sample(0.1, {Rz(0.6), Vec3::Zero()})).factor);
  EXPECT_FALSE(r.Push(Sample(0.2, {Rz(0.6 + 0.8), Vec3::Zero()})).factor);
  EXPECT_EQ(r.counters().chain_starts[size_t(ChainStartReason::kOriginJump)], 1u);
}

TEST(LidarChain, StampGoingBackFarIsAResetSlightlyIsALatePose) {
  LidarChainParams p;
  p.out_of_order_tol_s = 1.0;
  LidarOdometryChain c(p);
  for (int k = 0; k <= 10; ++k) c.Push(Sample(10.0 + 0.1 * k, Straight(k)));
  // A late pose (0.25 s back) is rejected and leaves the chain untouched.
  const ChainStep late = c.Push(Sample(10.75, Straight(7)));
  EXPECT_EQ(late.rejected, PoseRejectReason::kOutOfOrder);
  EXPECT_FALSE(late.chain_started);
  const ChainStep next = c.Push(Sample(11.1, Straight(11)));
  ASSERT_TRUE(next.factor);
  EXPECT_EQ(next.factor->stamp_prev_ns, SecondsToNs(11.0));
  // A replay from the start (stamps 10 s back) is an upstream reset.
  const ChainStep back = c.Push(Sample(1.0, Straight(0)));
  EXPECT_FALSE(back.factor);
  EXPECT_EQ(*back.chain_started, ChainStartReason::kStampBack);
  EXPECT_TRUE(c.Push(Sample(1.1, Straight(1))).factor);
  EXPECT_EQ(c.counters().rejected[size_t(PoseRejectReason::kOutOfOrder)], 1u);
  EXPECT_EQ(c.counters().resets(), 1u);
}

TEST(LidarChain, SequenceRestartGapsAndUpstreamFlag) {
  LidarOdometryChain c(LidarChainParams{});
  c.Push(Sample(0.0, Straight(0), 100, true));
  EXPECT_TRUE(c.Push(Sample(0.1, Straight(1), 101, true)).factor);
  // Two lost datagrams: still a factor (the odometry is continuous), gaps counted.
  EXPECT_TRUE(c.Push(Sample(0.4, Straight(4), 104, true)).factor);
  EXPECT_EQ(c.counters().sequence_gaps, 2u);
  // Same sequence number again with a new stamp: a duplicate.
  EXPECT_EQ(c.Push(Sample(0.5, Straight(5), 104, true)).rejected, PoseRejectReason::kDuplicate);
  // Sequence back to 0 while time moves on: the upstream restarted (same origin or not).
  const ChainStep restart = c.Push(Sample(0.5, Straight(5), 0, true));
  EXPECT_EQ(*restart.chain_started, ChainStartReason::kSequenceRestart);
  EXPECT_FALSE(restart.factor);
  // Wrap-around of the 32-bit counter is forward motion, not a restart.
  LidarOdometryChain w(LidarChainParams{});
  w.Push(Sample(0.0, Straight(0), 0xFFFFFFFFu, true));
  EXPECT_TRUE(w.Push(Sample(0.1, Straight(1), 0u, true)).factor);
  // An explicit upstream reset flag.
  LidarPoseSample flagged = Sample(0.6, Straight(6), 1, true);
  flagged.reset_flag = true;
  EXPECT_EQ(*c.Push(flagged).chain_started, ChainStartReason::kUpstreamFlag);
  // A gap beyond max_gap_s.
  EXPECT_EQ(*c.Push(Sample(5.0, Straight(6), 2, true)).chain_started, ChainStartReason::kGap);
  EXPECT_EQ(c.counters().resets(), 3u);
}

TEST(LidarChain, BadPosesAreRejectedAndCounted) {
  LidarChainParams p;
  p.min_quality = 0.5f;
  LidarOdometryChain c(p);
  c.Push(Sample(0.0, Straight(0)));
  LidarPoseSample nan = Sample(0.1, Straight(1));
  nan.p_odom_lidar_m.y() = std::nan("");
  EXPECT_EQ(c.Push(nan).rejected, PoseRejectReason::kNonFinite);
  LidarPoseSample nanq = Sample(0.1, Straight(1));
  nanq.q_odom_lidar.w() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(c.Push(nanq).rejected, PoseRejectReason::kNonFinite);
  LidarPoseSample big = Sample(0.1, Straight(1));
  big.q_odom_lidar.coeffs() *= 1.01;
  EXPECT_EQ(c.Push(big).rejected, PoseRejectReason::kNonUnitQuaternion);
  LidarPoseSample zero = Sample(0.1, Straight(1));
  zero.q_odom_lidar.coeffs().setZero();
  EXPECT_EQ(c.Push(zero).rejected, PoseRejectReason::kNonUnitQuaternion);
  LidarPoseSample poor = Sample(0.1, Straight(1));
  poor.quality = 0.2f;
  EXPECT_EQ(c.Push(poor).rejected, PoseRejectReason::kLowQuality);
  EXPECT_EQ(c.Push(Sample(0.0, Straight(0))).rejected, PoseRejectReason::kDuplicate);
  // A slightly non-unit quaternion inside the tolerance is normalised and used.
  LidarPoseSample ok = Sample(0.1, Straight(1));
  ok.q_odom_lidar.coeffs() *= 1.0 + 5e-4;
  const ChainStep st = c.Push(ok);
  ASSERT_TRUE(st.factor);
  EXPECT_LT((st.factor->T_prev_curr.R - Mat3::Identity()).norm(), 1e-12);
  EXPECT_EQ(c.counters().rejected_total(), 6u);
  EXPECT_EQ(c.counters().factors, 1u);
  EXPECT_EQ(c.counters().poses_in, 8u);
}

TEST(LidarChain, RestartOfTheBridgeItself) {
  // GIVEN a bridge that ran for 3 s and was killed
  LidarChainParams p;
  p.first_chain_id = 1000;
  std::vector<LidarOdometryMeasurement> out;
  {
    LidarOdometryChain first(p);
    for (int k = 0; k <= 30; ++k)
      if (auto st = first.Push(Sample(0.1 * k, Straight(k))); st.factor) out.push_back(*st.factor);
  }
  ASSERT_EQ(out.size(), 30u);
  // WHEN it restarts 2 s later (the service derives a new first chain id from the clock)
  p.first_chain_id = 5000;
  LidarOdometryChain second(p);
  const ChainStep first_after = second.Push(Sample(5.0, Straight(50)));
  // THEN its first pose has no predecessor: nothing spans the downtime
  EXPECT_FALSE(first_after.factor);
  EXPECT_EQ(*first_after.chain_started, ChainStartReason::kFirstPose);
  for (int k = 51; k <= 60; ++k)
    if (auto st = second.Push(Sample(0.1 * k, Straight(k))); st.factor) out.push_back(*st.factor);
  ASSERT_EQ(out.size(), 40u);
  EXPECT_EQ(out[29].chain_id, 1000u);
  EXPECT_EQ(out[30].chain_id, 5000u);
  EXPECT_EQ(out[30].stamp_prev_ns, SecondsToNs(5.0));
  ExpectPoseNear(out[30].T_prev_curr, Straight(1), 1e-12);
  // The sequence numbers of the new process start again; the chain id tells the chains apart.
  EXPECT_EQ(out[30].seq, 0u);
}

TEST(LidarChain, BreakChainForgetsThePredecessor) {
  LidarOdometryChain c(LidarChainParams{});
  c.Push(Sample(0.0, Straight(0)));
  c.BreakChain(ChainStartReason::kGap);
  const ChainStep st = c.Push(Sample(0.1, Straight(1)));
  EXPECT_FALSE(st.factor);
  EXPECT_EQ(*st.chain_started, ChainStartReason::kGap);
}

// ---------------------------------------------------------------------------------------------
// Withholding (dropout emulation).

TEST(LidarWithhold, NoFactorOverlapsTheWindowAndTheChainRestartsAfterIt) {
  // GIVEN poses at 10 Hz from t = 1000 s for 100 s and a window 50–80 s after the first pose
  LidarChainParams p;
  p.withhold_enabled = true;
  p.withhold_start_s = 50.0;
  p.withhold_end_s = 80.0;
  LidarOdometryChain c(p);
  std::vector<LidarOdometryMeasurement> out;
  std::vector<ChainStartReason> starts;
  const int64_t t0 = SecondsToNs(1000.0);
  for (int k = 0; k <= 1000; ++k) {
    LidarPoseSample s = Sample(0.0, Straight(k));
    s.stamp_ns = t0 + int64_t{100'000'000} * k;
    const ChainStep st = c.Push(s);
    if (st.factor) out.push_back(*st.factor);
    if (st.chain_started) starts.push_back(*st.chain_started);
  }
  // THEN intervals (k, k+1)/10 s with k in [500, 799] overlap (50, 80): 300 withheld, 700 kept
  EXPECT_EQ(c.counters().withheld, 300u);
  EXPECT_EQ(out.size(), 700u);
  const int64_t ws = t0 + SecondsToNs(50.0), we = t0 + SecondsToNs(80.0);
  for (const auto& m : out) EXPECT_TRUE(m.stamp_ns <= ws || m.stamp_prev_ns >= we);
  // AND the last factor before ends at 50 s, the first after starts at 80 s on a new chain
  EXPECT_EQ(out[499].stamp_ns, ws);
  EXPECT_EQ(out[500].stamp_prev_ns, we);
  EXPECT_EQ(out[500].chain_id, out[499].chain_id + 1);
  ASSERT_EQ(starts.size(), 2u);
  EXPECT_EQ(starts[1], ChainStartReason::kAfterWithhold);
  EXPECT_EQ(c.counters().resets(), 0u);  // not an upstream reset
}

TEST(LidarWithhold, AnIntervalSpanningTheWholeWindowIsWithheld) {
  LidarChainParams p;
  p.withhold_enabled = true;
  p.withhold_start_s = 1.0;
  p.withhold_end_s = 1.05;
  p.max_gap_s = 5.0;
  LidarOdometryChain c(p);
  c.Push(Sample(0.0, Straight(0)));
  const ChainStep across = c.Push(Sample(2.0, Straight(20)));
  EXPECT_TRUE(across.withheld);
  EXPECT_FALSE(across.factor);
  EXPECT_EQ(*across.chain_started, ChainStartReason::kAfterWithhold);
  EXPECT_TRUE(c.Push(Sample(2.1, Straight(21))).factor);
}

TEST(LidarParams, ValidateNamesTheBadField) {
  LidarChainParams p;
  EXPECT_TRUE(p.Validate().ok);
  p.trans_sigma_m = -1;
  EXPECT_NE(p.Validate().reason.find("trans_sigma_m"), std::string::npos);
  p = LidarChainParams{};
  p.withhold_enabled = true;
  p.withhold_end_s = p.withhold_start_s;
  EXPECT_NE(p.Validate().reason.find("withhold.end_s"), std::string::npos);
  p = LidarChainParams{};
  p.T_imu_lidar.R *= 2.0;
  EXPECT_FALSE(p.Validate().ok);
}

}  // namespace
}  // namespace roamer::lidar
