#pragma once
// The IMU (Xsens MTi-630, 400 Hz) as mounted on the vehicle, and the CAN bus it talks over.
//
// Sample k is taken when the sensor's own clock (SampleTimeFine, 100 µs ticks, u32) reaches a
// multiple of the output period; that clock reads `clock_offset_s` at drive start and runs
// `clock_drift_ppm` fast, so the true (host-clock) sample instants are slightly off the nominal
// 2.5 ms grid. At each instant the measurement is
//   accel = f_true + b_a + n_a + vib_a,   gyro = ω_true + b_g + n_g + vib_g     (sensor = IMU frame)
// with f_true, ω_true the truth's exact specific force and body rate, b a constant turn-on bias
// (σ = turn_on_bias_scale × in-run stability) plus a random walk, n white noise at the datasheet
// density (σ = density·√rate), and vib the vehicle vibration: engine harmonics whose frequency
// and amplitude follow the speed, and terrain shocks (Poisson in distance × roughness, each a
// decaying structural ringing). Quantisation to the CAN LSBs happens in the encoder
// (roamer/can/xsens.h), not here.
//
// CanReceiveModel turns a sample instant into host receive stamps of its frames: sensor latency,
// serial bus transmission of each frame in order, and receive jitter (exponential per group and
// per frame, rare multi-ms spikes), kept monotonic like a real socket queue.
#include <cstdint>
#include <vector>

#include "roamer/core/vehicle.h"
#include "roamer/sim/drive.h"
#include "roamer/sim/random.h"
#include "roamer/sim/scenario.h"

namespace roamer::sim {

/// Which error sources the model applies (all on for datasets; tests switch them off).
struct ImuErrorSwitches {
  bool white_noise = true;
  bool bias = true;
  bool vibration = true;
};

/// One IMU sample before quantisation, with the true values it came from.
struct ImuModelSample {
  double t_s = 0.0;                 ///< true sample instant, seconds since drive start
  int64_t stamp_true_ns = 0;        ///< true sample instant on the host clock [ns]
  uint32_t sample_time_ticks = 0;   ///< sensor SampleTimeFine [100 µs ticks], wraps at 2³²
  uint16_t group_counter = 0;       ///< sensor GroupCounter, wraps at 2¹⁶
  uint32_t status = 0;              ///< StatusWord
  Vec3 accel_mps2 = Vec3::Zero();   ///< measured specific force, IMU frame [m/s²]
  Vec3 gyro_radps = Vec3::Zero();   ///< measured angular rate, IMU frame [rad/s]
  Vec3 accel_true_mps2 = Vec3::Zero();  ///< truth specific force, IMU frame [m/s²]
  Vec3 gyro_true_radps = Vec3::Zero();  ///< truth angular rate, IMU frame [rad/s]
  Vec3 accel_bias_mps2 = Vec3::Zero();  ///< bias at this sample [m/s²]
  Vec3 gyro_bias_radps = Vec3::Zero();  ///< bias at this sample [rad/s]
};

class ImuModel {
 public:
  ImuModel(const Drive& drive, const ImuNoiseSpec& spec, const ImuSimParams& params, uint64_t seed,
           ImuErrorSwitches switches = {});
  /// Every sample of the drive, in order (deterministic from the seed).
  std::vector<ImuModelSample> Generate() const;
  /// Sensor period in true time [s] (nominal period / (1 + drift)).
  double true_period_s() const;

 private:
  Drive drive_;
  ImuNoiseSpec spec_;
  ImuSimParams params_;
  uint64_t seed_;
  ImuErrorSwitches switches_;
};

class CanReceiveModel {
 public:
  CanReceiveModel(const ImuSimParams& params, uint64_t seed);
  /// Bits on the wire of a classic data frame with `len` payload bytes (incl. average stuffing).
  static double FrameBits(int len, bool extended);
  /// Host receive stamps [ns, whole µs] of the frames of one sample group sent in order.
  std::vector<int64_t> Stamp(int64_t sample_true_ns, const std::vector<int>& frame_lens, bool extended);

 private:
  ImuSimParams params_;
  RandomStream rng_;
  int64_t last_ns_ = 0;
};

}  // namespace roamer::sim
