// Unit tests of the smoother's seams to its users and to the factor library: the IMU-rate output
// predictor, the one event dispatch (FixedLagSmoother::AddEvent), the one tangent order, and the
// shared linearisation.
#include <ceres/covariance.h>
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <atomic>
#include <limits>
#include <thread>

#include "roamer/core/time.h"
#include "roamer/estimation/linearization.h"
#include "roamer/estimation/output_predictor.h"
#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/smoother.h"
#include "roamer/estimation/smoother_factor_glue.h"
#include "roamer/estimation/smoother_imu_buffer.h"
#include "roamer/estimation/state_propagator.h"
#include "synthetic_drive.h"

namespace roamer::estimation {
namespace {

smoother_test::SyntheticData NoiselessDrive(double seconds) {
  smoother_test::DriveSpec spec;
  spec.rest_s = 0.0;
  smoother_test::NoiseSpec noise;
  noise.accel_sigma_mps2 = noise.gyro_sigma_radps = 0.0;
  noise.accel_bias_mps2.setZero();
  noise.gyro_bias_radps.setZero();
  return smoother_test::Generate(smoother_test::AnalyticDrive(spec), smoother_test::TestVehicle(), noise, seconds, 1);
}

EstimatorState TruthState(const smoother_test::SyntheticData& d, size_t k) {
  EstimatorState s;
  s.stamp_ns = d.imu[k].stamp_ns;
  s.T_world_imu = d.truth[k].T_world_imu;
  s.v_world_mps = d.truth[k].v_world;
  s.pose_covariance_rot_pos = Mat6::Identity() * 1e-6;
  s.velocity_covariance_world = Mat3::Identity() * 1e-4;
  s.mode = OutputMode::kLRI;
  return s;
}

// GIVEN a noiseless drive and a base at the truth at 1 s
// WHEN the predictor gets the IMU samples to 2 s
// THEN nothing comes out before the base, and after it the output follows the truth and equals
//      the StatePropagator's own zero-order-hold integration bit for bit.
TEST(OutputPredictor, FollowsTheDriveFromItsBase) {
  const auto d = NoiselessDrive(3.0);
  const VehicleParams v = smoother_test::TestVehicle();
  OutputPredictor pred(v.imu);
  for (size_t k = 0; k < 400; ++k) EXPECT_FALSE(pred.Predict(d.imu[k]).has_value()) << k;
  pred.SetStatus(OutputMode::kLI, kFlagSmoothed | kFlagStandstill);
  pred.SetBase(TruthState(d, 399));
  StatePropagator ref(v.imu);
  ref.Reset(TruthState(d, 399));
  std::optional<EstimatorState> out;
  for (size_t k = 400; k <= 800; ++k) {
    out = pred.Predict(d.imu[k]);
    ASSERT_TRUE(out.has_value()) << k;
    ref.Integrate(d.imu[k - 1].accel_mps2, d.imu[k - 1].gyro_radps, NsToSeconds(d.imu[k].stamp_ns - d.imu[k - 1].stamp_ns));
  }
  EXPECT_EQ(out->stamp_ns, d.imu[800].stamp_ns);
  EXPECT_EQ(out->T_world_imu.p, ref.state().T_world_imu.p);
  EXPECT_EQ(out->v_world_mps, ref.state().v_world_mps);
  EXPECT_LT((out->T_world_imu.p - d.truth[800].T_world_imu.p).norm(), 5e-3);
  EXPECT_LT((out->v_world_mps - d.truth[800].v_world).norm(), 5e-3);
  EXPECT_EQ(out->mode, OutputMode::kLI);
  EXPECT_EQ(out->flags, static_cast<uint32_t>(kFlagStandstill));  // kFlagSmoothed cleared
  // Bad samples give nothing and change nothing.
  ImuSample bad = d.imu[801];
  bad.accel_mps2.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(pred.Predict(bad).has_value());
  EXPECT_FALSE(pred.Predict(d.imu[800]).has_value());  // not newer
  EXPECT_TRUE(pred.Predict(d.imu[801]).has_value());
}

// GIVEN a predictor running at 1.5 s WHEN a base older than its kept samples arrives THEN it is
// ignored (the output continues from the previous base), and a base inside them is taken up.
TEST(OutputPredictor, RebasesOnlyOnCoveredNodes) {
  const auto d = NoiselessDrive(3.0);
  OutputPredictor pred(smoother_test::TestVehicle().imu, /*max_samples=*/100);
  for (size_t k = 0; k < 600; ++k) (void)pred.Predict(d.imu[k]);
  pred.SetBase(TruthState(d, 580));
  ASSERT_TRUE(pred.Predict(d.imu[600]).has_value());
  EstimatorState wrong = TruthState(d, 300);  // 300 samples ago: outside the kept 100
  wrong.T_world_imu.p += Vec3(100, 0, 0);
  pred.SetBase(wrong);
  const auto a = pred.Predict(d.imu[601]);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->stamp_ns, d.imu[601].stamp_ns);  // advanced by this sample, not left behind
  EXPECT_LT((a->T_world_imu.p - d.truth[601].T_world_imu.p).norm(), 1e-3);
  EstimatorState moved = TruthState(d, 590);
  moved.T_world_imu.p += Vec3(5, 0, 0);
  pred.SetBase(moved);
  const auto b = pred.Predict(d.imu[602]);
  ASSERT_TRUE(b.has_value());
  EXPECT_NEAR((b->T_world_imu.p - d.truth[602].T_world_imu.p).x(), 5.0, 1e-2);
}

// GIVEN one thread feeding IMU samples and another handing new bases meanwhile
// THEN every output is finite and their stamps increase (no torn state).
TEST(OutputPredictor, BasesFromAnotherThread) {
  const auto d = NoiselessDrive(3.0);
  OutputPredictor pred(smoother_test::TestVehicle().imu);
  pred.SetBase(TruthState(d, 0));
  std::atomic<size_t> fed{0};
  std::thread solver([&] {
    for (size_t k = 40; k < d.imu.size(); k += 40) {
      while (fed.load() < k) std::this_thread::yield();
      pred.SetBase(TruthState(d, k - 20));
    }
  });
  int64_t last = 0;
  size_t outputs = 0;
  for (size_t k = 0; k < d.imu.size(); ++k) {
    if (const auto o = pred.Predict(d.imu[k])) {
      EXPECT_GT(o->stamp_ns, last);
      EXPECT_TRUE(o->T_world_imu.p.allFinite() && o->v_world_mps.allFinite());
      last = o->stamp_ns;
      ++outputs;
    }
    fed.store(k + 1);
  }
  solver.join();
  EXPECT_EQ(outputs, d.imu.size());
}

// GIVEN the same stream WHEN fed through AddEvent (with a sensor status event) or through the
// typed calls THEN the outputs and counters are identical.
TEST(FixedLagSmoother, AddEventDispatchesLikeTheTypedCalls) {
  smoother_test::DriveSpec spec;
  const VehicleParams v = smoother_test::TestVehicle();
  const auto d = smoother_test::Generate(smoother_test::AnalyticDrive(spec), v, smoother_test::NoiseSpec{}, 5.0, 3);
  const auto stream = smoother_test::MakeStream(d, 0.08, 0.02);
  SmootherParams p;
  p.mode = FusionMode::kLRI;
  auto run = [&](bool events) {
    FixedLagSmoother s(p, v);
    std::vector<EstimatorState> out;
    s.SetStateCallback([&](const EstimatorState& st) { out.push_back(st); });
    bool status_sent = false;
    for (const auto& it : stream) {
      if (!status_sent && smoother_test::TimeOf(it.arrival_ns) > 3.0) {
        status_sent = true;
        if (events) s.AddEvent(formats::SensorStatusEvent{formats::SensorStatusEvent::Kind::kLidarAvailable, false, it.arrival_ns});
        else s.SetLidarAvailable(false);
      }
      switch (it.kind) {
        case smoother_test::StreamItem::kImu: events ? s.AddEvent(it.imu) : s.AddImu(it.imu); break;
        case smoother_test::StreamItem::kLidar: events ? s.AddEvent(it.lidar) : s.AddLidar(it.lidar); break;
        case smoother_test::StreamItem::kRadar: events ? s.AddEvent(it.radar) : s.AddRadar(it.radar); break;
      }
    }
    EXPECT_EQ(s.mode(), OutputMode::kRI);
    return std::make_pair(out, s.counters());
  };
  const auto [a, ca] = run(false);
  const auto [b, cb] = run(true);
  ASSERT_GT(a.size(), 1000u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].T_world_imu.p, b[i].T_world_imu.p) << i;
    ASSERT_EQ(a[i].v_world_mps, b[i].v_world_mps) << i;
    ASSERT_EQ(a[i].flags, b[i].flags) << i;
  }
  EXPECT_EQ(ca.lidar_used, cb.lidar_used);
  EXPECT_EQ(ca.radar_used, cb.radar_used);
  EXPECT_EQ(ca.solves, cb.solves);
}

// GIVEN a pose block with only a PosePriorFactor of covariance Σ over [δθ; δp] (rotation and
// position variances apart by 10⁴, a rotation-position cross term)
// WHEN Ceres computes the block's covariance in its tangent space
// THEN it is Σ itself: the prior, the manifold and the output (pose_covariance_rot_pos) share one
//      order, and no conversion sits between them.
TEST(TangentOrder, CeresReportsThePriorCovarianceUnpermuted) {
  Mat6 cov = Mat6::Zero();
  cov.diagonal() << 1e-6, 2e-6, 3e-6, 1e-2, 2e-2, 3e-2;
  cov(0, 4) = cov(4, 0) = 5e-5;  // cov(δθx, δpy)
  const Pose3 T0{FromRollPitchYaw(0.1, -0.2, 0.8), Vec3(4, -2, 1)};
  auto prior = MakePosePriorFactor(T0, cov);
  ASSERT_TRUE(prior);
  double pose[7];
  PoseToBlock(T0, pose);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(prior.get(), nullptr, pose);
  problem.SetManifold(pose, new PoseManifold);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance c(co);
  ASSERT_TRUE(c.Compute(std::vector<const double*>{pose}, &problem));
  Mat6 got;
  ASSERT_TRUE(c.GetCovarianceBlockInTangentSpace(pose, pose, got.data()));
  EXPECT_LT((got - cov).norm(), 1e-9 * cov.norm()) << got;
  EXPECT_LT(got(kPoseRot, kPoseRot), 1e-5);    // rotation first
  EXPECT_GT(got(kPosePos, kPosePos), 1e-3);    // then position
}

// GIVEN a LiDAR factor off its measurement WHEN linearised THEN J is the factor's tangent
// Jacobian (the 7th ambient column dropped), r its residual, and with a loss both are
// corrected as ApplyLossCorrection does; a non-finite block is refused with its reason.
TEST(Linearize, TangentJacobianLossAndRefusal) {
  Mat6 cov = Mat6::Identity() * 1e-4;
  auto f = MakeLidarFactor(Pose3::Identity(), cov);
  ASSERT_TRUE(f);
  double a[7] = {0, 0, 0, 0, 0, 0, 1};
  double b[7] = {0.3, -0.1, 0.05, 0.02, 0.01, -0.03, 1};
  Eigen::Map<Eigen::Vector4d>(b + 3).normalize();
  std::vector<double*> blocks = {a, b};
  LinearizedTerm plain;
  ASSERT_TRUE(Linearize(*f, nullptr, blocks, &plain));
  ASSERT_EQ(plain.J.rows(), 6);
  ASSERT_EQ(plain.J.cols(), 12);
  EXPECT_EQ(plain.col, (std::vector<int>{0, 6}));
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> Ja, Jb;
  Eigen::Matrix<double, 6, 1> r;
  double* jac[2] = {Ja.data(), Jb.data()};
  const double* x[2] = {a, b};
  ASSERT_TRUE(f->Evaluate(x, r.data(), jac));
  EXPECT_EQ(plain.r, Eigen::VectorXd(r));
  EXPECT_TRUE(plain.J.leftCols(6).isApprox(Ja.leftCols(6)));
  EXPECT_TRUE(plain.J.rightCols(6).isApprox(Jb.leftCols(6)));
  ceres::HuberLoss huber(0.5);
  LinearizedTerm robust;
  ASSERT_TRUE(Linearize(*f, &huber, blocks, &robust));
  Eigen::VectorXd r2 = plain.r;
  Eigen::MatrixXd J2 = plain.J;
  ApplyLossCorrection(huber, r2, J2);
  EXPECT_EQ(robust.r, r2);
  EXPECT_EQ(robust.J, J2);
  EXPECT_LT(robust.r.norm(), plain.r.norm());  // |r| ≫ 0.5: the Huber tail down-weights it
  b[0] = std::numeric_limits<double>::infinity();
  const Status s = Linearize(*f, nullptr, blocks, &plain);
  EXPECT_FALSE(s);
  EXPECT_EQ(s.reason, "non-finite residual or Jacobian");
}

}  // namespace
}  // namespace roamer::estimation
