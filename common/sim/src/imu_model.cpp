#include "roamer/sim/imu_model.h"

#include <algorithm>
#include <cmath>

#include "roamer/core/time.h"

namespace roamer::sim {
namespace {

constexpr double kTickS = 1e-4;  // SampleTimeFine tick

// One structural ringing excited by a terrain shock.
struct Shock {
  double t0_s;
  double freq_hz;
  Vec3 accel_mps2;  // peak per axis
  Vec3 gyro_radps;
};

}  // namespace

ImuModel::ImuModel(const Drive& drive, const ImuNoiseSpec& spec, const ImuSimParams& params, uint64_t seed,
                   ImuErrorSwitches switches)
    : drive_(drive), spec_(spec), params_(params), seed_(seed), switches_(switches) {}

double ImuModel::true_period_s() const { return 1.0 / spec_.rate_hz / (1.0 + params_.clock_drift_ppm * 1e-6); }

std::vector<ImuModelSample> ImuModel::Generate() const {
  RandomStream noise(seed_, "imu.white_noise");
  RandomStream bias_rng(seed_, "imu.bias");
  RandomStream vib(seed_, "imu.vibration");
  RandomStream counter_rng(seed_, "imu.group_counter");

  const double period_sensor_s = 1.0 / spec_.rate_hz;
  const int64_t period_ticks = std::llround(period_sensor_s / kTickS);
  const double rate = 1.0 + params_.clock_drift_ppm * 1e-6;
  // First sample: the first multiple of the period on the sensor clock at or after drive start.
  const int64_t offset_ticks_floor = static_cast<int64_t>(std::floor(params_.clock_offset_s / kTickS));
  int64_t first_ticks = ((offset_ticks_floor + period_ticks - 1) / period_ticks) * period_ticks;
  if (first_ticks * kTickS < params_.clock_offset_s) first_ticks += period_ticks;
  const double duration = drive_.duration_s();
  const double g_sigma = spec_.gyro_noise_density * std::sqrt(spec_.rate_hz);
  const double a_sigma = spec_.accel_noise_density * std::sqrt(spec_.rate_hz);
  const double dt = period_sensor_s / rate;

  Vec3 b_a = Vec3::Zero(), b_g = Vec3::Zero();
  if (switches_.bias) {
    b_a = NormalVec(&bias_rng, params_.turn_on_bias_scale * spec_.accel_bias_stability);
    b_g = NormalVec(&bias_rng, params_.turn_on_bias_scale * spec_.gyro_bias_stability);
  }
  // Engine: three orders (0.5, 1, 2 × firing frequency) with per-axis phases; vertical dominant.
  const double kOrders[3] = {0.5, 1.0, 2.0};
  const double kOrderGain[3] = {0.35, 1.0, 0.45};
  const Vec3 kAxisGain(0.55, 0.45, 1.0);
  double phase[3] = {0.0, 0.0, 0.0};
  Vec3 phase_a[3], phase_g[3];
  for (int o = 0; o < 3; ++o) {
    for (int ax = 0; ax < 3; ++ax) {
      phase_a[o][ax] = vib.Uniform(0.0, 2.0 * M_PI);
      phase_g[o][ax] = vib.Uniform(0.0, 2.0 * M_PI);
    }
  }
  std::vector<Shock> shocks;
  const uint16_t counter0 = static_cast<uint16_t>(counter_rng.engine()() & 0xFFFF);

  std::vector<ImuModelSample> out;
  out.reserve(static_cast<size_t>(duration / dt) + 2);
  for (int64_t k = 0;; ++k) {
    const int64_t ticks = first_ticks + k * period_ticks;
    const double t = (ticks * kTickS - params_.clock_offset_s) / rate;
    if (t > duration) break;
    const TruthState ts = drive_.truth().At(t);
    ImuModelSample s;
    s.t_s = t;
    s.stamp_true_ns = drive_.t0_ns() + SecondsToNs(t);
    s.sample_time_ticks = static_cast<uint32_t>(static_cast<uint64_t>(ticks) & 0xFFFFFFFFULL);
    s.group_counter = static_cast<uint16_t>(counter0 + static_cast<uint16_t>(k & 0xFFFF));
    s.status = params_.status_word;
    s.accel_true_mps2 = ts.specific_force_imu_mps2;
    s.gyro_true_radps = ts.omega_imu_radps;
    Vec3 a = s.accel_true_mps2, g = s.gyro_true_radps;
    if (switches_.bias) {
      if (k > 0) {
        b_a += NormalVec(&bias_rng, spec_.accel_random_walk * std::sqrt(dt));
        b_g += NormalVec(&bias_rng, spec_.gyro_random_walk * std::sqrt(dt));
      }
      a += b_a;
      g += b_g;
    }
    s.accel_bias_mps2 = b_a;
    s.gyro_bias_radps = b_g;
    if (switches_.white_noise) {
      a += NormalVec(&noise, a_sigma);
      g += NormalVec(&noise, g_sigma);
    }
    if (switches_.vibration) {
      const double speed = drive_.SpeedAt(t);
      const double f_fire = params_.engine_idle_hz + params_.engine_hz_per_mps * speed;
      const double amp = params_.engine_accel_idle_mps2 + params_.engine_accel_per_mps * speed;
      for (int o = 0; o < 3; ++o) {
        phase[o] += 2.0 * M_PI * kOrders[o] * f_fire * dt;
        if (phase[o] > 2.0 * M_PI) phase[o] -= 2.0 * M_PI;
        for (int ax = 0; ax < 3; ++ax) {
          a[ax] += amp * kOrderGain[o] * kAxisGain[ax] * std::sin(phase[o] + phase_a[o][ax]);
          g[ax] += amp * params_.engine_gyro_per_accel * kOrderGain[o] * std::sin(phase[o] + phase_g[o][ax]);
        }
      }
      // Terrain shocks: Poisson in distance travelled over rough ground.
      const double rough = drive_.RoughnessAt(t);
      const double lambda = params_.shock_rate_per_m * speed * rough;
      if (vib.Uniform() < lambda * dt) {
        Shock sh;
        sh.t0_s = t;
        sh.freq_hz = vib.Uniform(params_.shock_freq_min_hz, params_.shock_freq_max_hz);
        const double peak = params_.shock_accel_mps2 * (speed / 10.0) * rough * vib.Exponential(1.0);
        Vec3 dir_a(vib.Normal(0.45), vib.Normal(0.45), vib.Normal(1.0));
        Vec3 dir_g(vib.Normal(1.0), vib.Normal(1.0), vib.Normal(0.4));
        sh.accel_mps2 = peak * dir_a;
        sh.gyro_radps = peak * params_.shock_gyro_per_accel * dir_g;
        shocks.push_back(sh);
      }
      for (const Shock& sh : shocks) {
        const double tau = t - sh.t0_s;
        const double env = std::exp(-tau / params_.shock_decay_s) * std::sin(2.0 * M_PI * sh.freq_hz * tau);
        a += env * sh.accel_mps2;
        g += env * sh.gyro_radps;
      }
      shocks.erase(std::remove_if(shocks.begin(), shocks.end(),
                                  [&](const Shock& sh) { return t - sh.t0_s > 8.0 * params_.shock_decay_s; }),
                   shocks.end());
    }
    s.accel_mps2 = a;
    s.gyro_radps = g;
    out.push_back(s);
  }
  return out;
}

CanReceiveModel::CanReceiveModel(const ImuSimParams& params, uint64_t seed)
    : params_(params), rng_(seed, "imu.can_receive") {}

double CanReceiveModel::FrameBits(int len, bool extended) {
  // ISO 11898 classic data frame: 44 (standard) or 64 (extended) overhead bits + 8 per byte,
  // 3 bits interframe space, and bit stuffing on the stuffable part (~1 bit per 10, average).
  const double overhead = extended ? 67.0 : 47.0;
  const double stuffable = (extended ? 54.0 : 34.0) + 8.0 * len;
  return overhead + 8.0 * len + stuffable / 10.0;
}

std::vector<int64_t> CanReceiveModel::Stamp(int64_t sample_true_ns, const std::vector<int>& frame_lens,
                                            bool extended) {
  std::vector<int64_t> out;
  out.reserve(frame_lens.size());
  // Adapter/driver delay common to the group (USB and NAPI deliver frames in batches), rarely a
  // long stall when the host is busy.
  double group_delay_s = rng_.Exponential(params_.rx_jitter_mean_s);
  if (rng_.Uniform() < params_.rx_spike_probability) group_delay_s += rng_.Exponential(params_.rx_spike_mean_s);
  double bus_s = params_.sensor_latency_s;
  for (int len : frame_lens) {
    bus_s += FrameBits(len, extended) / params_.bus_bitrate_bps;
    const double rx_s = bus_s + group_delay_s + rng_.Exponential(0.2 * params_.rx_jitter_mean_s);
    int64_t stamp = sample_true_ns + SecondsToNs(rx_s);
    stamp = (stamp / 1000) * 1000;  // candump resolution: whole microseconds
    if (last_ns_ != 0 && stamp < last_ns_ + 1000) stamp = last_ns_ + 1000;
    last_ns_ = stamp;
    out.push_back(stamp);
  }
  return out;
}

}  // namespace roamer::sim
