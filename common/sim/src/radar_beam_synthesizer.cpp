#include "roamer/sim/radar_beam_synthesizer.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <thread>

#include "radar_rng.h"
#include "roamer/core/time.h"
#include "roamer/core/units.h"

namespace roamer::sim {

namespace radar_rng {
// Same bytes on every path: the clones differ only in vector width; neither target enables FMA,
// so no multiply-add is contracted and every lane rounds exactly as the scalar code does.
__attribute__((target_clones("avx2", "default"))) void ExponentialRow(uint32_t key, float scale,
                                                                     float* __restrict out, int n, bool add) {
  if (add) {
    for (int k = 0; k < n; ++k) out[k] += scale * ExpFromHash(Hash32(key ^ (static_cast<uint32_t>(k) * 0x9E3779B9u)));
  } else {
    for (int k = 0; k < n; ++k) out[k] = scale * ExpFromHash(Hash32(key ^ (static_cast<uint32_t>(k) * 0x9E3779B9u)));
  }
}
}  // namespace radar_rng

using radar_rng::Key;
using radar_rng::Rng;

namespace {


double DbToLin(double db) { return std::pow(10.0, db / 10.0); }

// atan on [-1, 1], minimax polynomial, |error| < 1e-5 rad (far below the 0.01° pattern table).
inline float AtanUnit(float z) {
  const float z2 = z * z;
  return z * (0.99997726f +
              z2 * (-0.33262347f + z2 * (0.19354346f + z2 * (-0.11643287f + z2 * (0.05265332f + z2 * -0.01172120f)))));
}
inline float FastAtan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  if (ax == 0.0f && ay == 0.0f) return 0.0f;
  float a = ax >= ay ? AtanUnit(ay / ax) : static_cast<float>(M_PI_2) - AtanUnit(ax / ay);
  if (x < 0.0f) a = static_cast<float>(M_PI) - a;
  return y < 0.0f ? -a : a;
}

// Power response |W(x)|² / |W(0)|² of an N-point window at x bins from the peak (DTFT).
std::vector<double> WindowSamples(RadarWindow type, int n, double sll_db) {
  std::vector<double> w(n);
  if (type == RadarWindow::kHann) {
    for (int i = 0; i < n; ++i) w[i] = 0.5 - 0.5 * std::cos(2.0 * M_PI * (i + 0.5) / n);
    return w;
  }
  // Taylor window (n̄ = 4), Carrara/Doerry formulation.
  const int nbar = 4;
  const double A = std::acosh(std::pow(10.0, -sll_db / 20.0)) / M_PI;
  const double s2 = nbar * nbar / (A * A + (nbar - 0.5) * (nbar - 0.5));
  std::vector<double> F(nbar, 0.0);
  for (int m = 1; m < nbar; ++m) {
    double num = 1.0, den = 1.0;
    for (int i = 1; i < nbar; ++i) {
      num *= 1.0 - (m * m) / (s2 * (A * A + (i - 0.5) * (i - 0.5)));
      if (i != m) den *= 1.0 - static_cast<double>(m * m) / (i * i);
    }
    F[m] = ((m % 2 == 1) ? 1.0 : -1.0) * num / (2.0 * den);
  }
  for (int i = 0; i < n; ++i) {
    const double x = (i + 0.5 - 0.5 * n) / n;
    double v = 1.0;
    for (int m = 1; m < nbar; ++m) v += 2.0 * F[m] * std::cos(2.0 * M_PI * m * x);
    w[i] = v;
  }
  return w;
}

double WindowPower(const std::vector<double>& w, double x_bins) {
  std::complex<double> s = 0.0, s0 = 0.0;
  const int n = static_cast<int>(w.size());
  for (int i = 0; i < n; ++i) {
    s += w[i] * std::polar(1.0, -2.0 * M_PI * i * x_bins / n);
    s0 += w[i];
  }
  return std::norm(s) / std::norm(s0);
}

// Response of the window to a return spread uniformly over one cell, at integer offsets 0..K:
// clutter and the bilinear split of point returns both fill cells, so the cell average is the
// right kernel. Returned relative to the cell's own (offset 0) response.
std::vector<float> CellKernel(RadarWindow type, int n, double sll_db, int K) {
  const std::vector<double> w = WindowSamples(type, n, sll_db);
  constexpr int kSub = 16;
  std::vector<double> k(K + 1, 0.0);
  for (int i = 0; i <= K; ++i) {
    for (int s = 0; s < kSub; ++s) k[i] += WindowPower(w, i - 0.5 + (s + 0.5) / kSub) / kSub;
  }
  std::vector<float> out(K + 1);
  for (int i = 0; i <= K; ++i) out[i] = static_cast<float>(k[i] / k[0]);
  return out;
}

// Thread-private accumulation map: cells with returns are added here (and listed), then added
// onto the noise in one sparse pass and cleared again, so no per-beam 6 MB memset is needed.
struct Scratch {
  std::vector<float> acc;
  std::vector<uint32_t> touched;
  void Reset(size_t cells) {
    if (acc.size() != cells) {
      acc.assign(cells, 0.0f);
      touched.clear();
    }
  }
  inline void Add(uint32_t cell, float v) {
    float& a = acc[cell];
    if (a == 0.0f) touched.push_back(cell);
    a += v;
  }
};
thread_local Scratch t_scratch;

}  // namespace

ScheduledBeam ScheduleBeam(const RadarSweep& sweep, uint64_t n, int64_t t0_ns) {
  ScheduledBeam b;
  b.index = n;
  b.t_s = static_cast<double>(n) * sweep.beam_period_s;
  b.stamp_ns = t0_ns + SecondsToNs(b.t_s);
  b.azimuth_rad = sweep.AzimuthOfBeam(n);
  b.elevation_rad = sweep.elevation_rad;
  return b;
}

uint64_t BeamCount(const RadarSweep& sweep, double duration_s) {
  if (!(duration_s >= 0.0) || !(sweep.beam_period_s > 0.0)) return 0;
  return static_cast<uint64_t>(std::floor(duration_s / sweep.beam_period_s + 1e-9)) + 1;
}

RadarKinematics RadarMotion(const TruthState& s, const Pose3& T_imu_radar) {
  RadarKinematics k;
  k.T_world_radar = s.T_world_imu * T_imu_radar;
  const Vec3 v_world_radar = s.v_world_mps + s.T_world_imu.R * s.omega_imu_radps.cross(T_imu_radar.p);
  k.v_radar_mps = k.T_world_radar.R.transpose() * v_world_radar;
  return k;
}

struct BeamSynthesizer::Impl {
  VehicleParams vehicle;
  RadarWaveform wf;
  RadarSimParams p;
  const TerrainModel& terrain;
  RadarScene scene;
  uint64_t seed;
  Status status;

  // Per-pixel fixed floor offset [dB] and slow-variation phases.
  std::vector<double> pixel_offset_db, phase_a, phase_b;
  double phase_common = 0.0;
  std::vector<float> row_tilt;  // per range bin, linear factor

  // Two-way pixel pattern tables over [-π, π].
  static constexpr double kLutStep = 0.0002;  // rad (0.011°)
  int lut_half = 0;
  std::vector<float> gain_az, gain_el;
  // Window kernels (cell-averaged), index |offset|.
  std::vector<float> kr, kd;
  float kr_first = 0.0f, kd_first = 0.0f;  // largest sidelobe beyond the main lobe
  float kernel_max_side = 0.0f;
  std::vector<float> k_env;  // max over both kernels of offsets ≥ i (monotone, for early stops)

  // Cached terrain grid.
  double gx0 = 0, gy0 = 0, gstep = 1;
  int gnx = 0, gny = 0;
  struct Node {
    float h, refl;
  };
  std::vector<Node> grid;
  float gx0f = 0, gy0f = 0, ginv = 1;
  double refl_max = 4.0;  // bound of the terrain reflectivity (from the grid when cached)
  // Leakage per range bin (linear, re the nominal floor) and its Doppler skirt.
  std::vector<float> leak_r, band_r, ridge_r, skirt;

  double K = 0.0;  // radar constant: P = K σ / R^n  [noise units · m^n / m²]
  double max_range_m = 0.0;
  double thr = 0.0;  // smallest contribution written [linear]

  Impl(const VehicleParams& v, const RadarSimParams& prm, const TerrainModel& t, const RadarScene& sc,
       uint64_t sd)
      : vehicle(v), wf(v.radar_waveform), p(prm), terrain(t), scene(sc), seed(sd) {
    status = p.Validate();
    if (status) status = wf.Validate();
    if (!status) return;
    if (static_cast<uint64_t>(wf.cells_per_beam()) > 0xFFFFFFFFull) {
      status = Status::Error("beam too large for 32-bit cell indices");
      return;
    }
    BuildNoise();
    BuildPatterns();
    kr = CellKernel(p.range_window, 2 * wf.n_range, p.range_window_sll_db, p.sidelobe_extent_bins);
    kd = CellKernel(p.doppler_window, wf.n_doppler, p.doppler_window_sll_db, p.sidelobe_extent_bins);
    for (int i = 2; i <= p.sidelobe_extent_bins; ++i) {
      kr_first = std::max(kr_first, kr[i]);
      kd_first = std::max(kd_first, kd[i]);
    }
    kernel_max_side = std::max(kr_first, kd_first);
    k_env.assign(p.sidelobe_extent_bins + 2, 0.0f);
    for (int i = p.sidelobe_extent_bins; i >= 1; --i) k_env[i] = std::max({k_env[i + 1], kr[i], kd[i]});
    max_range_m = wf.n_range * wf.range_res_m;
    K = p.noise_floor_power * DbToLin(p.snr_1m2_at_10m_db) * std::pow(10.0, p.range_exponent);
    thr = p.min_contribution_rel_noise * p.noise_floor_power;
    BuildTerrainGrid();
    BuildLeakage();
  }

  void BuildLeakage() {
    leak_r.resize(wf.n_range);
    band_r.resize(wf.n_range);
    ridge_r.resize(wf.n_range);
    for (int r = 0; r < wf.n_range; ++r) {
      leak_r[r] = static_cast<float>(DbToLin(p.leakage_zero_range_db - p.leakage_range_decay_db_per_bin * r));
      band_r[r] = static_cast<float>(DbToLin(p.leakage_band_db - p.leakage_range_decay_db_per_bin * r));
      ridge_r[r] = static_cast<float>(DbToLin(p.zero_doppler_ridge_db - p.zero_doppler_ridge_decay_db_per_bin * r));
    }
    skirt.resize(wf.n_doppler);
    for (int k = 0; k < wf.n_doppler; ++k) {
      const int dk = k - wf.n_doppler / 2;
      skirt[k] = static_cast<float>(1.0 / (1.0 + std::pow(dk / std::max(p.leakage_doppler_skirt_bins, 1e-3), 2)));
    }
  }

  void BuildNoise() {
    Rng pr(Key(seed, radar_rng::kPixelFloor));
    const int np = wf.pixels();
    pixel_offset_db.resize(np);
    phase_a.resize(np);
    phase_b.resize(np);
    for (int i = 0; i < np; ++i) {
      pixel_offset_db[i] = p.noise_pixel_sigma_db * pr.Normal();
      phase_a[i] = pr.Uniform(0.0, 2.0 * M_PI);
      phase_b[i] = pr.Uniform(0.0, 2.0 * M_PI);
    }
    phase_common = pr.Uniform(0.0, 2.0 * M_PI);
    // The floor rises towards zero range (1/f and phase noise of the chirp), decaying over
    // ~20 bins.
    row_tilt.resize(wf.n_range);
    for (int r = 0; r < wf.n_range; ++r)
      row_tilt[r] = static_cast<float>(DbToLin(p.noise_range_tilt_db * std::exp(-r / 20.0)));
  }

  void BuildPatterns() {
    lut_half = static_cast<int>(std::ceil(M_PI / kLutStep));
    gain_az.assign(2 * lut_half + 1, 0.0f);
    gain_el.assign(2 * lut_half + 1, 0.0f);
    const double bw_az = p.antenna_beamwidth_scale * wf.pixel_width_rad;
    const double bw_el = p.antenna_beamwidth_scale * wf.pixel_height_rad;
    const double sl_az = DbToLin(p.antenna_az_sidelobe_db), sl_el = DbToLin(p.antenna_el_sidelobe_db);
    for (int i = -lut_half; i <= lut_half; ++i) {
      const double d = std::abs(i * kLutStep);
      // Two-way main lobe: Gaussian with −3 dB full width = bw; sidelobe plateau falling as
      // 1/(1 + (Δ/4bw)²) (an ESA's far sidelobes); nothing behind the array (|Δ| > 90°).
      auto g = [&](double bw, double sl) {
        if (d > M_PI / 2) return 0.0;
        const double main = std::exp(-4.0 * std::log(2.0) * (d / bw) * (d / bw));
        if (!p.antenna_sidelobes_enabled) return main < 1e-9 ? 0.0 : main;
        return std::max(main, sl / (1.0 + std::pow(d / (4.0 * bw), 2)));
      };
      gain_az[i + lut_half] = static_cast<float>(g(bw_az, sl_az));
      gain_el[i + lut_half] = static_cast<float>(g(bw_el, sl_el));
    }
  }

  inline float Lut(const std::vector<float>& t, float d) const {
    const float x = d * (1.0f / static_cast<float>(kLutStep));
    const int i = static_cast<int>(x + (x >= 0.0f ? 0.5f : -0.5f));
    if (i < -lut_half || i > lut_half) return 0.0f;
    return t[i + lut_half];
  }

  void BuildTerrainGrid() {
    // A generated scene's box is the route's box grown by object_corridor_m; the radar, on the
    // route, reaches max_range_m from it: grow the box by the difference (+10 m).
    const double margin = std::max(10.0, max_range_m + 10.0 - p.object_corridor_m);
    gstep = p.terrain_grid_step_m;
    gx0 = scene.x_min_m() - margin;
    gy0 = scene.y_min_m() - margin;
    const double nx = (scene.x_max_m() + margin - gx0) / gstep + 2;
    const double ny = (scene.y_max_m() + margin - gy0) / gstep + 2;
    // Beyond 32 M nodes (256 MB) the terrain is queried directly instead.
    if (!(nx * ny <= 32e6)) return;
    gnx = static_cast<int>(nx);
    gny = static_cast<int>(ny);
    grid.resize(static_cast<size_t>(gnx) * gny);
    gx0f = static_cast<float>(gx0);
    gy0f = static_cast<float>(gy0);
    ginv = static_cast<float>(1.0 / gstep);
    // Rows are independent, so they are filled by all cores (the terrain model's queries are
    // const; a procedural terrain costs a few µs per node and a drive's box has millions).
    const int n_threads = std::max(1, std::min<int>(8, static_cast<int>(std::thread::hardware_concurrency())));
    std::vector<double> rmax_of(n_threads, 1.0);
    auto fill = [&](int t) {
      for (int j = t; j < gny; j += n_threads) {
        for (int i = 0; i < gnx; ++i) {
          const double x = gx0 + i * gstep, y = gy0 + j * gstep;
          const double rf = std::max(0.0, terrain.Reflectivity(x, y));
          grid[static_cast<size_t>(j) * gnx + i] = {static_cast<float>(terrain.Height(x, y)), static_cast<float>(rf)};
          rmax_of[t] = std::max(rmax_of[t], rf);
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < n_threads; ++t) pool.emplace_back(fill, t);
    fill(0);
    for (std::thread& th : pool) th.join();
    const double rmax = *std::max_element(rmax_of.begin(), rmax_of.end());
    refl_max = rmax;
  }

  // Height, upward normal (from the local slope) and reflectivity at (x, y).
  inline void Ground(double x, double y, double* h, Vec3* n, double* refl) const {
    const double fx = (x - gx0) / gstep, fy = (y - gy0) / gstep;
    const int i = static_cast<int>(std::floor(fx)), j = static_cast<int>(std::floor(fy));
    if (gnx > 0 && i >= 0 && j >= 0 && i + 1 < gnx && j + 1 < gny) {
      const double tx = fx - i, ty = fy - j;
      const size_t k = static_cast<size_t>(j) * gnx + i;
      const double h00 = grid[k].h, h10 = grid[k + 1].h, h01 = grid[k + gnx].h, h11 = grid[k + gnx + 1].h;
      *h = (1 - ty) * ((1 - tx) * h00 + tx * h10) + ty * ((1 - tx) * h01 + tx * h11);
      const double dhdx = ((1 - ty) * (h10 - h00) + ty * (h11 - h01)) / gstep;
      const double dhdy = ((1 - tx) * (h01 - h00) + tx * (h11 - h10)) / gstep;
      *n = Vec3(-dhdx, -dhdy, 1.0).normalized();
      *refl = grid[tx < 0.5 ? (ty < 0.5 ? k : k + gnx) : (ty < 0.5 ? k + 1 : k + gnx + 1)].refl;
      return;
    }
    *h = terrain.Height(x, y);
    const double e = 0.25;
    const double dhdx = (terrain.Height(x + e, y) - terrain.Height(x - e, y)) / (2 * e);
    const double dhdy = (terrain.Height(x, y + e) - terrain.Height(x, y - e)) / (2 * e);
    *n = Vec3(-dhdx, -dhdy, 1.0).normalized();
    *refl = terrain.Reflectivity(x, y);
  }
  double HeightAt(double x, double y) const {
    const double fx = (x - gx0) / gstep, fy = (y - gy0) / gstep;
    const int i = static_cast<int>(std::floor(fx)), j = static_cast<int>(std::floor(fy));
    if (gnx > 0 && i >= 0 && j >= 0 && i + 1 < gnx && j + 1 < gny) {
      const double tx = fx - i, ty = fy - j;
      const size_t k = static_cast<size_t>(j) * gnx + i;
      return (1 - ty) * ((1 - tx) * grid[k].h + tx * grid[k + 1].h) +
             ty * ((1 - tx) * grid[k + gnx].h + tx * grid[k + gnx + 1].h);
    }
    return terrain.Height(x, y);
  }

  double FloorDb(int pixel, double t_s) const {
    const double w = 2.0 * M_PI / p.noise_temporal_period_s;
    return pixel_offset_db[pixel] +
           p.noise_temporal_amp_db * (0.5 * std::sin(w * t_s + phase_a[pixel]) +
                                      0.25 * std::sin(2.7 * w * t_s + phase_b[pixel]) +
                                      0.4 * std::sin(0.31 * w * t_s + phase_common));
  }

  struct Ctx {
    RadarKinematics kin;
    Mat3 R_radar_world;
    float az_c[16], el_c[16];
    int cols, rows, nr, nd;
    float inv_rres, inv_dres;
  };

  // Adds power at fractional range bin fr and Doppler bin fk (bilinear split), for one pixel.
  inline void AddPoint(Scratch& s, const Ctx& c, int pixel, double fr, double fk, float pw) const {
    const int r0 = static_cast<int>(std::floor(fr));
    const int k0 = static_cast<int>(std::floor(fk));
    const float wr = static_cast<float>(fr - r0), wk = static_cast<float>(fk - k0);
    const uint32_t base = static_cast<uint32_t>(pixel) * c.nr;
    for (int a = 0; a < 2; ++a) {
      const int r = r0 + a;
      if (r < 0 || r >= c.nr) continue;
      const float fa = a ? wr : 1.0f - wr;
      for (int b = 0; b < 2; ++b) {
        int k = (k0 + b) % c.nd;
        if (k < 0) k += c.nd;
        const float v = pw * fa * (b ? wk : 1.0f - wk);
        if (v > 0.0f) s.Add((base + r) * c.nd + k, v);
      }
    }
  }

  // Height and slope (∂h/∂x, ∂h/∂y) and reflectivity at (x, y): bilinear on the cached grid,
  // or the terrain model itself outside it.
  __attribute__((always_inline)) inline void GroundF(float x, float y, float* h, float* hx, float* hy,
                                                     float* refl) const {
    const float fx = (x - gx0f) * ginv, fy = (y - gy0f) * ginv;
    const int i = static_cast<int>(std::floor(fx)), j = static_cast<int>(std::floor(fy));
    if (i >= 0 && j >= 0 && i + 1 < gnx && j + 1 < gny) {
      const float tx = fx - i, ty = fy - j;
      const size_t k = static_cast<size_t>(j) * gnx + i;
      const Node& n00 = grid[k];
      const Node& n10 = grid[k + 1];
      const Node& n01 = grid[k + gnx];
      const Node& n11 = grid[k + gnx + 1];
      const float a = n00.h + tx * (n10.h - n00.h), b = n01.h + tx * (n11.h - n01.h);
      *h = a + ty * (b - a);
      *hx = ((n10.h - n00.h) + ty * ((n11.h - n01.h) - (n10.h - n00.h))) * ginv;
      *hy = (b - a) * ginv;
      *refl = (tx < 0.5f ? (ty < 0.5f ? n00 : n01) : (ty < 0.5f ? n10 : n11)).refl;
      return;
    }
    double hd, rd;
    Vec3 n;
    Ground(x, y, &hd, &n, &rd);
    *h = static_cast<float>(hd);
    *hx = static_cast<float>(-n.x() / n.z());
    *hy = static_cast<float>(-n.y() / n.z());
    *refl = static_cast<float>(rd);
  }

  // Ground clutter. The ground around the radar is sampled along azimuth lines (fine inside the
  // beam's fan, coarse in the sidelobe fans), every ground_range_step_m outwards; each patch gets
  // its own bearing u, range and Doppler −uᵀv_R, and its power goes to every pixel through that
  // pixel's two-way pattern (so a pixel's 1° × 2.5° footprint, its main-lobe skirt and its
  // sidelobes are all integrated, and the Doppler smear across a footprint appears by itself).
  // This is the pixel sub-ray integration done once for all 12 pixels: no elevation sampling
  // gaps at grazing incidence, where one sub-ray would jump tens of range bins.
  void AddClutter(Scratch& s, const Ctx& c, double beam_az, double beam_el) const {
    const Vec3 pR = c.kin.T_world_radar.p;
    const Vec3 uc = c.kin.T_world_radar.R * RadarBearing(beam_az, beam_el);
    const double psi_c = std::atan2(uc.y(), uc.x());
    const float gamma = static_cast<float>(DbToLin(p.clutter_gamma_db));
    const float sin_crit = static_cast<float>(std::sin(p.clutter_critical_grazing_deg * kRadPerDeg));
    const float sin_crit2 = sin_crit * sin_crit;
    const float dd = static_cast<float>(p.ground_range_step_m);
    const double n_exp = p.range_exponent;
    const bool r4 = n_exp == 4.0;
    const float vx = static_cast<float>(c.kin.v_radar_mps.x()), vy = static_cast<float>(c.kin.v_radar_mps.y()),
                vz = static_cast<float>(c.kin.v_radar_mps.z());
    Eigen::Matrix3f Rt = c.R_radar_world.cast<float>();
    const int np = c.rows * c.cols;
    const float thr_f = static_cast<float>(thr);
    const float Kf = static_cast<float>(K);
    const float pRx = static_cast<float>(pR.x()), pRy = static_cast<float>(pR.y()), pRz = static_cast<float>(pR.z());
    const float rmax = static_cast<float>(max_range_m);
    // Azimuth lines: fine inside the main fan, coarse in the sidelobe fans on both sides.
    struct Line { double dpsi, width; };
    std::vector<Line> lines;
    const double fs = p.ground_azimuth_step_deg * kRadPerDeg, half = p.ground_main_fan_half_deg * kRadPerDeg;
    const int n_fine = std::max(1, static_cast<int>(std::lround(2.0 * half / fs)));
    for (int i = 0; i < n_fine; ++i) lines.push_back({-half + (i + 0.5) * 2.0 * half / n_fine, 2.0 * half / n_fine});
    if (p.antenna_sidelobes_enabled) {
      const double cs = p.ground_far_azimuth_step_deg * kRadPerDeg, far = p.ground_far_fan_half_deg * kRadPerDeg;
      const int n_far = static_cast<int>(std::ceil((far - half) / cs));
      for (int i = 0; i < n_far; ++i) {
        const double d = half + (i + 0.5) * (far - half) / n_far;
        lines.push_back({d, (far - half) / n_far});
        lines.push_back({-d, (far - half) / n_far});
      }
    }
    for (const Line& L : lines) {
      const double psi = psi_c + L.dpsi;
      const float cx = static_cast<float>(std::cos(psi)), cy = static_cast<float>(std::sin(psi));
      // Upper bound of the pattern along this line (the outer pixel centres sit 1.5° off the
      // beam, plus 1° for roll), and the range beyond which even normal incidence on the most
      // reflective ground stays below the write threshold: the line stops there.
      const float gmax_line = Lut(gain_az, static_cast<float>(std::max(0.0, std::abs(L.dpsi) - 2.5 * kRadPerDeg)));
      if (gmax_line <= 0.0f) continue;
      const float wdd = static_cast<float>(L.width) * dd;
      const double a_coef = K * gamma * refl_max * L.width * dd * gmax_line;
      const float d_end = static_cast<float>(std::min(max_range_m, std::pow(a_coef * 1.5 / thr, 1.0 / (n_exp - 1.0))));
      // Radar-frame direction of a ground point = Rt · (dh·c, dh·s, dz) / R: precompute the
      // horizontal part per line.
      const float ux_h = Rt(0, 0) * cx + Rt(0, 1) * cy, uy_h = Rt(1, 0) * cx + Rt(1, 1) * cy,
                  uz_h = Rt(2, 0) * cx + Rt(2, 1) * cy;
      float max_tan = -1e9f;
      const int n_steps = static_cast<int>((d_end - static_cast<float>(p.ground_min_range_m)) / dd);
      for (int step = 0; step < n_steps; ++step) {
        const float dh = static_cast<float>(p.ground_min_range_m) + step * dd;
        float h, hx, hy, refl;
        GroundF(pRx + dh * cx, pRy + dh * cy, &h, &hx, &hy, &refl);
        const float dz = h - pRz;
        const float tan_el = dz / dh;
        if (tan_el < max_tan) continue;  // behind a crest: shadowed
        max_tan = tan_el;
        const float R2 = dh * dh + dz * dz;
        if (R2 >= rmax * rmax) break;
        // Unnormalised normal n = (−hx, −hy, 1): −d·n = dh (c·hx + s·hy) − dz. The surface area of
        // the patch is dh·w·dd·|n| and sin ψ = −d·n / (R |n|), so σ0·A = γ·refl·(−d·n)/R·dh·w·dd.
        const float dn = dh * (cx * hx + cy * hy) - dz;
        if (dn <= 0.0f) continue;  // facing away
        const float inv_R = 1.0f / std::sqrt(R2);
        float sigma_area = gamma * refl * dn * inv_R * dh * wdd;
        const float n2 = 1.0f + hx * hx + hy * hy;
        const float sin2 = dn * dn / (R2 * n2);
        if (sin2 < sin_crit2) sigma_area *= sin2 / sin_crit2;  // (sin ψ / sin ψc)²
        const float inv_Rn = r4 ? (inv_R * inv_R) * (inv_R * inv_R)
                                : static_cast<float>(std::pow(static_cast<double>(inv_R), n_exp));
        const float P = Kf * sigma_area * inv_Rn;
        if (P * gmax_line < thr_f) continue;
        const float ux = (ux_h * dh + Rt(0, 2) * dz) * inv_R, uy = (uy_h * dh + Rt(1, 2) * dz) * inv_R,
                    uz = (uz_h * dh + Rt(2, 2) * dz) * inv_R;
        const float az = FastAtan2(uy, ux);
        const float el = FastAtan2(uz, std::sqrt(ux * ux + uy * uy));
        float ga[16], ge[16], gamax = 0.0f, gemax = 0.0f;
        for (int k = 0; k < c.cols; ++k) gamax = std::max(gamax, ga[k] = Lut(gain_az, az - c.az_c[k]));
        for (int k = 0; k < c.rows; ++k) gemax = std::max(gemax, ge[k] = Lut(gain_el, el - c.el_c[k]));
        if (P * gamax * gemax < thr_f) continue;
        const float vd = -(ux * vx + uy * vy + uz * vz);
        const float fk = vd * c.inv_dres;
        int kk = static_cast<int>(fk + (fk >= 0.0f ? 0.5f : -0.5f)) + c.nd / 2;
        if (kk < 0 || kk >= c.nd) kk = ((kk % c.nd) + c.nd) % c.nd;
        const float fr = std::sqrt(R2) * c.inv_rres;
        const int r0 = static_cast<int>(fr);
        if (r0 < 0 || r0 >= c.nr) continue;
        const float w1 = fr - r0;
        for (int pix = 0; pix < np; ++pix) {
          const float pw = P * ga[pix % c.cols] * ge[pix / c.cols];
          if (pw < thr_f) continue;
          const uint32_t cell = (static_cast<uint32_t>(pix) * c.nr + r0) * c.nd + kk;
          s.Add(cell, pw * (1.0f - w1));
          if (r0 + 1 < c.nr) s.Add(cell + c.nd, pw * w1);
        }
      }
    }
  }

  // Fraction of the direct path from the radar to q that is clear of the terrain: 1 if visible,
  // a diffraction floor of −15 dB if a crest is in the way (tree tops, partial views).
  double Visibility(const Vec3& pR, const Vec3& q) const {
    constexpr int kSteps = 12;
    for (int i = 1; i < kSteps; ++i) {
      const double t = static_cast<double>(i) / kSteps;
      const Vec3 m = pR + t * (q - pR);
      if (HeightAt(m.x(), m.y()) > m.z() + 0.05) return 0.03;
    }
    return 1.0;
  }

  // A point reflector at world position q with relative radial speed vd and power P (before the
  // pattern), spread over its physical extent in range.
  void AddReflector(Scratch& s, const Ctx& c, const Vec3& q, double radius, double vd, double P) const {
    const Vec3 d = q - c.kin.T_world_radar.p;
    const double R = d.norm();
    if (R < 0.3 || R >= max_range_m) return;
    const Vec3 u = c.R_radar_world * (d / R);
    if (u.x() <= 0.0) return;
    const float az = static_cast<float>(std::atan2(u.y(), u.x()));
    const float el = static_cast<float>(std::asin(std::clamp(u.z(), -1.0, 1.0)));
    const double fk = vd / wf.doppler_res_mps + c.nd / 2;
    const int n_ext = std::max(1, static_cast<int>(std::ceil(2.0 * radius / wf.range_res_m)));
    for (int pix = 0; pix < c.rows * c.cols; ++pix) {
      const double pw = P * Lut(gain_az, az - c.az_c[pix % c.cols]) * Lut(gain_el, el - c.el_c[pix / c.cols]);
      if (pw < thr) continue;
      for (int e = 0; e < n_ext; ++e) {
        const double rr = n_ext == 1 ? R : R - radius + 2.0 * radius * (e + 0.5) / n_ext;
        AddPoint(s, c, pix, rr / wf.range_res_m, fk, static_cast<float>(pw / n_ext));
      }
    }
  }

  void AddObjects(Scratch& s, const Ctx& c, uint64_t beam_index, double t_s) const {
    const Vec3 pR = c.kin.T_world_radar.p;
    const Vec3& vR = c.kin.v_radar_mps;
    if (p.objects_enabled) {
      const auto& refl = scene.reflectors();
      for (size_t i = 0; i < refl.size(); ++i) {
        const StaticReflector& o = refl[i];
        const Vec3 d = o.p_world_m - pR;
        const double R2 = d.squaredNorm();
        if (R2 >= max_range_m * max_range_m || R2 < 0.09) continue;
        const double R = std::sqrt(R2);
        const Vec3 u = c.R_radar_world * (d / R);
        if (u.x() <= 0.0) continue;
        // Swerling fluctuation, drawn per (beam, object): 1 → exponential, 3 → chi-square 4 dof.
        Rng rng(Key(seed, radar_rng::kObjects, Key(beam_index, i)));
        const ObjectKindParams& kp = o.kind == 0 ? p.rock : o.kind == 1 ? p.bush : o.kind == 2 ? p.tree : p.post;
        double F = 1.0;
        if (kp.swerling == 1) F = rng.Exponential();
        if (kp.swerling == 3) F = 0.5 * (rng.Exponential() + rng.Exponential());
        const double P = K * o.rcs_m2 * F / std::pow(R, p.range_exponent);
        if (P < thr) continue;
        const double vis = Visibility(pR, o.p_world_m);
        AddReflector(s, c, o.p_world_m, o.radius_m, -u.dot(vR), P * vis);
      }
    }
    if (p.movers_enabled) {
      const auto& mv = scene.movers();
      for (size_t i = 0; i < mv.size(); ++i) {
        const MovingReflector& m = mv[i];
        if (t_s < m.t_start_s || t_s > m.t_end_s) continue;
        const Vec3 q = m.p0_world_m + (t_s - m.t_start_s) * m.v_world_mps;
        const Vec3 d = q - pR;
        const double R = d.norm();
        if (R >= max_range_m || R < 0.3) continue;
        const Vec3 u = c.R_radar_world * (d / R);
        if (u.x() <= 0.0) continue;
        Rng rng(Key(seed, radar_rng::kObjects, Key(beam_index, (uint64_t{1} << 40) + i)));
        const double P = K * m.rcs_m2 * rng.Exponential() / std::pow(R, p.range_exponent);
        if (P < thr) continue;
        const Vec3 v_obj_R = c.R_radar_world * m.v_world_mps;
        AddReflector(s, c, q, 0.5, u.dot(v_obj_R - vR), P * Visibility(pR, q));
      }
    }
  }

  void Synthesize(const TruthState& st, uint64_t beam_index, double beam_az, double beam_el, int64_t stamp_ns,
                  RadarBeam* out) const {
    out->stamp_ns = stamp_ns;
    out->seq = static_cast<uint32_t>(beam_index);
    out->azimuth_rad = beam_az;
    out->elevation_rad = beam_el;
    // A state or angle that is not finite (a bad truth sample) gives an empty beam, which every
    // consumer rejects as malformed, instead of writing garbage or out of bounds.
    const bool finite = st.T_world_imu.R.allFinite() && st.T_world_imu.p.allFinite() &&
                        st.v_world_mps.allFinite() && st.omega_imu_radps.allFinite() && std::isfinite(st.t_s) &&
                        std::isfinite(beam_az) && std::isfinite(beam_el);
    if (!status || !finite) {
      out->n_range = out->n_doppler = out->n_pixels = 0;
      out->power.clear();
      return;
    }
    Ctx c;
    c.kin = RadarMotion(st, vehicle.T_imu_radar);
    c.R_radar_world = c.kin.T_world_radar.R.transpose();
    c.rows = wf.pixel_rows;
    c.cols = wf.pixel_cols;
    c.nr = wf.n_range;
    c.nd = wf.n_doppler;
    c.inv_rres = static_cast<float>(1.0 / wf.range_res_m);
    c.inv_dres = static_cast<float>(1.0 / wf.doppler_res_mps);
    const int np = wf.pixels();
    for (int k = 0; k < c.cols && k < 16; ++k) c.az_c[k] = static_cast<float>(wf.PixelAzimuth(beam_az, k));
    for (int k = 0; k < c.rows && k < 16; ++k)
      c.el_c[k] = static_cast<float>(wf.PixelElevation(beam_el, k * c.cols));
    out->n_range = c.nr;
    out->n_doppler = c.nd;
    out->n_pixels = np;
    out->power.resize(wf.cells_per_beam());
    const double t_s = st.t_s;

    // 1. Thermal noise: exponential power (chi-square 2 dof), counter-based per (beam, pixel,
    //    row, cell), scaled by the floor of its pixel, range and time.
    std::vector<float> floor_px(np);
    for (int i = 0; i < np; ++i)
      floor_px[i] = static_cast<float>(p.noise_floor_power * DbToLin(FloorDb(i, t_s)));
    if (p.noise_enabled) {
      Rng rng(Key(seed, radar_rng::kNoiseRows, beam_index));
      for (int i = 0; i < np; ++i) {
        for (int r = 0; r < c.nr; ++r) {
          float* row = out->pixel(i) + static_cast<size_t>(r) * c.nd;
          radar_rng::ExponentialRow(static_cast<uint32_t>(rng.Next()), floor_px[i] * row_tilt[r], row, c.nd, false);
        }
      }
    } else {
      std::fill(out->power.begin(), out->power.end(), 0.0f);
    }

    Scratch& s = t_scratch;
    s.Reset(wf.cells_per_beam());
    // 2. Ground clutter (mean power), then exponential speckle per cell: each cell is the sum of
    //    many random-phase scatterers (Rayleigh amplitude).
    if (p.clutter_enabled) {
      AddClutter(s, c, beam_az, beam_el);
      if (p.speckle_enabled) {
        Rng rng(Key(seed, radar_rng::kSpeckle, beam_index));
        const uint32_t key = static_cast<uint32_t>(rng.Next());
        for (uint32_t cell : s.touched) s.acc[cell] *= radar_rng::ExpFromHash(radar_rng::Hash32(cell ^ key));
      }
    }
    // 3. Static objects and movers (their own fluctuation).
    AddObjects(s, c, beam_index, t_s);

    // 4. Everything onto the noise, with the window response of strong cells.
    float* P = out->power.data();
    const int Kx = p.sidelobe_extent_bins;
    const float side_thr = static_cast<float>(p.sidelobe_apply_rel_noise * p.noise_floor_power) /
                           std::max(kernel_max_side, 1e-12f);
    const float main_thr = static_cast<float>(thr) / std::max(std::max(kr[1], kd[1]), 1e-12f);
    const float thr_f = static_cast<float>(thr);
    for (uint32_t cell : s.touched) {
      const float v = s.acc[cell];
      s.acc[cell] = 0.0f;
      P[cell] += v;
      if (!p.window_sidelobes_enabled || v < main_thr) continue;
      const int k = static_cast<int>(cell % c.nd);
      const int r = static_cast<int>((cell / c.nd) % c.nr);
      float* pix = P + (cell - (static_cast<uint32_t>(r) * c.nd + k));
      const int ext = v >= side_thr ? Kx : 1;
      for (int i = 1; i <= ext; ++i) {
        if (v * k_env[i] < thr_f) break;  // every further arm cell is below the write threshold
        const float dr = v * kr[i];
        if (r - i >= 0) pix[(r - i) * c.nd + k] += dr;
        if (r + i < c.nr) pix[(r + i) * c.nd + k] += dr;
        const float dk = v * kd[i];
        pix[r * c.nd + (k - i + c.nd) % c.nd] += dk;
        pix[r * c.nd + (k + i) % c.nd] += dk;
      }
    }
    s.touched.clear();

    // 5. Leakage: TX→RX coupling at zero range with its phase-noise skirt in Doppler and a band
    //    across all Doppler; a ridge at the zero-Doppler column over all ranges (static
    //    reflections of the vehicle and radome, DC offset of the slow-time FFT).
    if (p.leakage_enabled) AddLeakage(P, c, beam_index);
    // 6. Interference from another emitter: a range row or Doppler column raised in some pixels.
    if (p.interference_enabled) AddInterference(P, c, beam_index, floor_px);
  }

  void AddLeakage(float* P, const Ctx& c, uint64_t beam_index) const {
    Rng rng(Key(seed, radar_rng::kLeakage, beam_index));
    const int k0 = c.nd / 2;
    const float nf = static_cast<float>(p.noise_floor_power);
    const float t = static_cast<float>(thr);
    const float ridge_side = kd[1];
    for (int i = 0; i < c.rows * c.cols; ++i) {
      float* pix = P + static_cast<size_t>(i) * c.nr * c.nd;
      // The coupling is coherent (no speckle) but drifts a little from beam to beam; the band and
      // the ridge are noise-like and get counter-based exponential variates.
      const float jitter = static_cast<float>(DbToLin(0.7 * rng.Normal()));
      for (int r = 0; r < c.nr; ++r) {
        float* row = pix + static_cast<size_t>(r) * c.nd;
        const uint32_t key = static_cast<uint32_t>(rng.Next());
        const float band = nf * band_r[r];
        if (band >= t) radar_rng::ExponentialRow(key, band, row, c.nd, true);
        const float leak = nf * leak_r[r] * jitter;
        if (leak * skirt[k0] >= t) {
          for (int k = 0; k < c.nd; ++k) {
            const float v = leak * skirt[k];
            if (v >= t) row[k] += v;
          }
        }
        const float ridge = nf * ridge_r[r];
        if (ridge >= t) {
          row[k0] += ridge * radar_rng::ExpFromHash(radar_rng::Hash32(key + 1));
          row[k0 - 1] += ridge * ridge_side * radar_rng::ExpFromHash(radar_rng::Hash32(key + 2));
          row[k0 + 1] += ridge * ridge_side * radar_rng::ExpFromHash(radar_rng::Hash32(key + 3));
        }
      }
    }
  }

  void AddInterference(float* P, const Ctx& c, uint64_t beam_index, const std::vector<float>& floor_px) const {
    Rng rng(Key(seed, radar_rng::kInterference, beam_index));
    if (rng.Uniform() >= p.interference_probability) return;
    const bool is_row = rng.Uniform() < 0.5;
    const int idx = static_cast<int>(rng.Next() % static_cast<uint64_t>(is_row ? c.nr : c.nd));
    const int width = 1 + static_cast<int>(rng.Next() % 2);
    const double inr = DbToLin(rng.Uniform(p.interference_inr_min_db, p.interference_inr_max_db));
    const int np = c.rows * c.cols;
    const int forced = static_cast<int>(rng.Next() % static_cast<uint64_t>(np));  // at least one
    for (int i = 0; i < np; ++i) {
      const bool hit = rng.Uniform() < p.interference_pixel_probability || i == forced;
      if (!hit) continue;
      float* pix = P + static_cast<size_t>(i) * c.nr * c.nd;
      const double lvl = inr * floor_px[i];
      for (int w = 0; w < width; ++w) {
        if (is_row) {
          const int r = idx + w;
          if (r >= c.nr) break;
          for (int k = 0; k < c.nd; ++k) pix[r * c.nd + k] += static_cast<float>(lvl * rng.Exponential());
        } else {
          const int k = (idx + w) % c.nd;
          for (int r = 0; r < c.nr; ++r) pix[r * c.nd + k] += static_cast<float>(lvl * rng.Exponential());
        }
      }
    }
  }
};

BeamSynthesizer::BeamSynthesizer(const VehicleParams& vehicle, const RadarSimParams& params,
                                 const TerrainModel& terrain, const RadarScene& scene, uint64_t seed)
    : impl_(std::make_unique<Impl>(vehicle, params, terrain, scene, seed)) {}

BeamSynthesizer::~BeamSynthesizer() = default;

const Status& BeamSynthesizer::status() const { return impl_->status; }

void BeamSynthesizer::Synthesize(const TruthState& s, uint64_t beam_index, double beam_az_rad, double beam_el_rad,
                                 int64_t stamp_ns, RadarBeam* out) const {
  impl_->Synthesize(s, beam_index, beam_az_rad, beam_el_rad, stamp_ns, out);
}

double BeamSynthesizer::NoiseFloor(int pixel, double t_s) const {
  if (!impl_->status || pixel < 0 || pixel >= impl_->wf.pixels()) return 0.0;
  return impl_->p.noise_floor_power * DbToLin(impl_->FloorDb(pixel, t_s));
}

}  // namespace roamer::sim
