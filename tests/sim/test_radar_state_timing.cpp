// Timing conventions between the simulator and the radar factor's state at a beam stamp.
//
// The radar factor evaluates the radar velocity at a beam stamped t from the node before it:
// v_I(t) = ΔR_itᵀ (R_iᵀ (v_i + g Δt) + Δv_it) with the partial preintegration over [t_i, t]
// (ImuPartialPreintegrator over SmootherImuBuffer::Segments, linear interpolation at each clipped
// interval's midpoint), and the lever arm with the gyro interpolated at t. The simulator's IMU
// sample k is the truth's specific force and rate AT t_k, and a beam stamped t sees the truth at t.
// If the two disagreed by a sample or half a sample, the factor's radar velocity would be the
// truth's at t + s, s ≠ 0: its error against the truth at t would be s · v̇_R. The fitted s is the
// check; the same fit on the factor's state taken half a sample late is the negative control.
//
// GIVEN the default drive (seed 1) and its noise-free IMU on the drive's clock,
// WHEN the radar velocity is evaluated at beam-like stamps 15.8 ms apart from nodes 0.1 s apart,
// each node at the truth,
// THEN the fitted shift against the truth's radar velocity is zero to 0.05 ms, and 1.25 ms when the
// stamps are moved by half a sample.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "roamer/core/time.h"
#include "roamer/estimation/imu_partial_preintegrator.h"
#include "roamer/estimation/smoother_imu_buffer.h"
#include "roamer/sim/imu_model.h"
#include "roamer/sim/radar_beam_synthesizer.h"
#include "sim_test_util.h"

namespace roamer::sim {
namespace {

struct ShiftFit {
  double shift_s = 0.0;      ///< least-squares s in error ≈ s · v̇_R
  double rms_after_mps = 0;  ///< error left after removing s · v̇_R
  int beams = 0;
};

class RadarStateTiming : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    drive_ = new Drive(test::BuildDrive("default"));
    vehicle_ = new VehicleParams(test::LoadVehicle());
    const ScenarioParams sc = test::LoadScenario("default");
    ImuErrorSwitches off;
    off.white_noise = off.bias = off.vibration = false;
    samples_ = new std::vector<ImuModelSample>(ImuModel(*drive_, vehicle_->imu, sc.imu, 1, off).Generate());
  }
  static void TearDownTestSuite() {
    delete drive_;
    delete vehicle_;
    delete samples_;
  }

  // The factor's radar velocity at stamp t_ns (drive clock) from a node at t_node_ns at the truth.
  static Vec3 FactorRadarVelocity(const estimation::SmootherImuBuffer& imu, int64_t t_node_ns, int64_t t_ns) {
    const TruthState node = drive_->truth().At(NsToSeconds(t_node_ns - drive_->t0_ns()));
    estimation::ImuPartialPreintegrator partial(imu, t_node_ns, Vec3::Zero(), Vec3::Zero(),
                                                estimation::ImuNoiseParams{});
    const estimation::ImuPartialDelta d = partial.To(t_ns);
    const Vec3 g_world(0.0, 0.0, -drive_->gravity_mps2());
    const Mat3& R_i = node.T_world_imu.R;
    const Vec3 v_imu = d.dR.transpose() * (R_i.transpose() * (node.v_world_mps + g_world * d.dt_s) + d.dv);
    Vec3 accel, gyro;
    imu.Interpolate(t_ns, &accel, &gyro);
    const Pose3& T = vehicle_->T_imu_radar;
    return T.R.transpose() * (v_imu + gyro.cross(T.p));
  }

  static Vec3 TruthRadarVelocity(double t_s) {
    return RadarMotion(drive_->truth().At(t_s), vehicle_->T_imu_radar).v_radar_mps;
  }

  // Stamps of the factor moved by `late_s` against the instant the truth is taken at.
  static ShiftFit Fit(double late_s) {
    estimation::SmootherImuBuffer imu;
    for (const ImuModelSample& s : *samples_) {
      ImuSample m;
      m.stamp_ns = s.stamp_true_ns;
      m.accel_mps2 = s.accel_mps2;
      m.gyro_radps = s.gyro_radps;
      EXPECT_TRUE(imu.Add(m));
    }
    constexpr double kBeamPeriodS = 0.0158, kNodePeriodS = 0.1, kStep = 1e-4;
    double num = 0.0, den = 0.0;
    std::vector<std::pair<Vec3, Vec3>> err_rate;
    // Nodes off the sample grid (0.7 ms after a multiple of 0.1 s), from 5 s to 5 s before the end.
    for (double t_node = 5.0007; t_node < drive_->duration_s() - 5.0; t_node += kNodePeriodS) {
      const int64_t node_ns = drive_->t0_ns() + SecondsToNs(t_node);
      for (int k = 1; k <= 6; ++k) {
        const double t = t_node + k * kBeamPeriodS;
        const Vec3 est = FactorRadarVelocity(imu, node_ns, drive_->t0_ns() + SecondsToNs(t + late_s));
        const Vec3 truth = TruthRadarVelocity(t);
        const Vec3 rate = (TruthRadarVelocity(t + kStep) - TruthRadarVelocity(t - kStep)) / (2.0 * kStep);
        const Vec3 err = est - truth;
        num += err.dot(rate);
        den += rate.squaredNorm();
        err_rate.emplace_back(err, rate);
      }
    }
    ShiftFit f;
    f.shift_s = num / den;
    double ss = 0.0;
    for (const auto& [err, rate] : err_rate) ss += (err - f.shift_s * rate).squaredNorm();
    f.beams = static_cast<int>(err_rate.size());
    f.rms_after_mps = std::sqrt(ss / (3.0 * f.beams));
    return f;
  }

  static Drive* drive_;
  static VehicleParams* vehicle_;
  static std::vector<ImuModelSample>* samples_;
};

Drive* RadarStateTiming::drive_ = nullptr;
VehicleParams* RadarStateTiming::vehicle_ = nullptr;
std::vector<ImuModelSample>* RadarStateTiming::samples_ = nullptr;

TEST_F(RadarStateTiming, FactorStateAtTheBeamStampIsTheTruthAtTheStamp) {
  const ShiftFit f = Fit(0.0);
  ASSERT_GT(f.beams, 6000);
  EXPECT_LT(std::abs(f.shift_s), 5e-5) << "the factor's radar velocity is the truth's " << f.shift_s * 1e3
                                       << " ms later";
  // What is left is integration error (rough terrain, 400 Hz; 0.18 mm/s measured), not timing.
  EXPECT_LT(f.rms_after_mps, 1e-3);
  std::printf("shift %+.4f ms, rms after %.5f m/s over %d stamps\n", f.shift_s * 1e3, f.rms_after_mps, f.beams);
}

TEST_F(RadarStateTiming, HalfASampleLateIsDetected) {
  const ShiftFit f = Fit(1.25e-3);
  EXPECT_NEAR(f.shift_s, 1.25e-3, 5e-5);
  std::printf("shift %+.4f ms (1.25 ms put in)\n", f.shift_s * 1e3);
}

}  // namespace
}  // namespace roamer::sim
