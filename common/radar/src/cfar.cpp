#include "roamer/radar/cfar.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace roamer::radar {

const char* ToString(CfarEdgePolicy p) { return EnumName(p); }

bool ParseCfarEdgePolicy(const std::string& s, CfarEdgePolicy* out) { return EnumFromName(s, out); }

const ParamTable<CfarParams>& CfarParamTable() {
  using P = CfarParams;
  static const ParamTable<P> t = {
      ROAMER_PARAM_REQUIRED(P, guard_range, "guard_range", "bins", Range::Closed(0, 1024), "guard half-width along range (cell under test excluded)"),
      ROAMER_PARAM_REQUIRED(P, guard_doppler, "guard_doppler", "bins", Range::Closed(0, 1024), "guard half-width along Doppler"),
      ROAMER_PARAM_REQUIRED(P, ref_range, "ref_range", "bins", Range::Closed(0, 1024), "reference cells beyond the guard, each side, along range"),
      ROAMER_PARAM_REQUIRED(P, ref_doppler, "ref_doppler", "bins", Range::Closed(0, 1024), "reference cells beyond the guard, each side, along Doppler"),
      ROAMER_PARAM_REQUIRED(P, pfa, "pfa", "", Range::Open(0, 1), "design probability of false alarm per cell"),
      ROAMER_PARAM_REQUIRED(P, edge, "edge", "", Range::Any(), "where the window leaves the map: clip it, or skip the cell"),
      ROAMER_PARAM_REQUIRED(P, min_reference_cells, "min_reference_cells", "", Range::AtLeast(1), "clip: fewer reference cells than this, no detection (<= a full window's)"),
  };
  return t;
}

Status CfarParams::Validate() const {
  if (Status s = CheckRanges(CfarParamTable(), *this); !s) return s;
  if (ref_range == 0 && ref_doppler == 0) return Status::Error("ref_range: ref_range and ref_doppler must not both be 0");
  if (OuterHalfRange() > 1024 || OuterHalfDoppler() > 1024)
    return Status::Error("guard_range: window half-width (guard + ref) must be <= 1024 bins");
  if (min_reference_cells > FullReferenceCells())
    return Status::Error("min_reference_cells: must be in [1, " + std::to_string(FullReferenceCells()) + "]");
  return Status::Ok();
}

double CaCfarAlpha(int n, double pfa) {
  if (n <= 0) return 0.0;
  return n * std::expm1(-std::log(pfa) / n);
}

namespace {

struct Clipped {
  int r0, r1, k0, k1;  // inclusive bounds
  int Area() const { return (r1 - r0 + 1) * (k1 - k0 + 1); }
};

Clipped ClipRect(int r, int k, int hr, int hk, int n_range, int n_doppler) {
  return {std::max(0, r - hr), std::min(n_range - 1, r + hr), std::max(0, k - hk),
          std::min(n_doppler - 1, k + hk)};
}

bool FullWindowFits(const CfarParams& p, int n_range, int n_doppler, int r, int k) {
  return r - p.OuterHalfRange() >= 0 && r + p.OuterHalfRange() < n_range &&
         k - p.OuterHalfDoppler() >= 0 && k + p.OuterHalfDoppler() < n_doppler;
}

CellRect ClipRoi(const CellRect& roi, int n_range, int n_doppler) {
  CellRect c;
  c.r0 = std::max(0, roi.r0);
  c.r1 = std::min(n_range, roi.r1);
  c.k0 = std::max(0, roi.k0);
  c.k1 = std::min(n_doppler, roi.k1);
  return c;
}


// The two hot loops, compiled for AVX2 and for the baseline ISA with run-time dispatch (GCC
// target_clones), so the binary stays portable. __restrict: the uint8 detection stores could
// otherwise alias the doubles and block vectorisation.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define ROAMER_RADAR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ROAMER_RADAR_CLONES
#endif

// sat(i, j) = Σ map over extended rows < i and columns < j. Rows are built four at a time so the
// four running sums form independent dependency chains (a single prefix sum is latency-bound).
ROAMER_RADAR_CLONES
void BuildSat(const float* __restrict map, int n_doppler, int e_r0, int e_k0, int w, int h,
              double* __restrict sat) {
  std::fill(sat, sat + w, 0.0);
  int i = 1;
  for (; i + 3 < h; i += 4) {
    const float* s0 = map + static_cast<size_t>(e_r0 + i - 1) * n_doppler + e_k0;
    const float* s1 = s0 + n_doppler;
    const float* s2 = s1 + n_doppler;
    const float* s3 = s2 + n_doppler;
    const double* above = sat + static_cast<size_t>(i - 1) * w;
    double* r0 = sat + static_cast<size_t>(i) * w;
    double* r1 = r0 + w;
    double* r2 = r1 + w;
    double* r3 = r2 + w;
    r0[0] = r1[0] = r2[0] = r3[0] = 0.0;
    double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
    for (int j = 1; j < w; ++j) {
      a0 += s0[j - 1];
      a1 += s1[j - 1];
      a2 += s2[j - 1];
      a3 += s3[j - 1];
      const double v0 = above[j] + a0;
      const double v1 = v0 + a1;
      const double v2 = v1 + a2;
      r0[j] = v0;
      r1[j] = v1;
      r2[j] = v2;
      r3[j] = v2 + a3;
    }
  }
  for (; i < h; ++i) {
    const float* src = map + static_cast<size_t>(e_r0 + i - 1) * n_doppler + e_k0;
    const double* above = sat + static_cast<size_t>(i - 1) * w;
    double* row = sat + static_cast<size_t>(i) * w;
    row[0] = 0.0;
    double run = 0.0;
    for (int j = 1; j < w; ++j) {
      run += src[j - 1];
      row[j] = above[j] + run;
    }
  }
}

// One row of interior cells (full window inside the map): window sum minus guard sum, each from
// 4 table corners; ot/ob/gt/gb are the table rows above/below the window and guard, offset so
// that index k + offset addresses map column k.
ROAMER_RADAR_CLONES
int InteriorRow(const float* __restrict x, uint8_t* __restrict d, const double* __restrict ot,
                const double* __restrict ob, const double* __restrict gt,
                const double* __restrict gb, int k0, int k1, int hk, int gk, double scale) {
  int hits = 0;
  for (int k = k0; k < k1; ++k) {
    const double so = ob[k + hk + 1] - ob[k - hk] - ot[k + hk + 1] + ot[k - hk];
    const double sg = gb[k + gk + 1] - gb[k - gk] - gt[k + gk + 1] + gt[k - gk];
    const uint8_t hit = static_cast<double>(x[k]) > scale * (so - sg);
    d[k] = hit;
    hits += hit;
  }
  return hits;
}

}  // namespace

int CfarReferenceCount(const CfarParams& p, int n_range, int n_doppler, int r, int k) {
  if (p.edge == CfarEdgePolicy::kSkip)
    return FullWindowFits(p, n_range, n_doppler, r, k) ? p.FullReferenceCells() : 0;
  const Clipped outer =
      ClipRect(r, k, p.OuterHalfRange(), p.OuterHalfDoppler(), n_range, n_doppler);
  const Clipped guard = ClipRect(r, k, p.guard_range, p.guard_doppler, n_range, n_doppler);
  return outer.Area() - guard.Area();
}

CaCfar::CaCfar(const CfarParams& params) : params_(params) {
  const int n_full = std::max(0, params_.FullReferenceCells());
  scale_.assign(n_full + 1, 0.0);
  for (int n = std::max(1, params_.min_reference_cells); n <= n_full; ++n)
    scale_[n] = CaCfarAlpha(n, params_.pfa) / n;
  if (params_.edge == CfarEdgePolicy::kSkip) {
    // Only full windows are tested; every other count means "not tested".
    for (int n = 0; n < n_full; ++n) scale_[n] = 0.0;
  }
}

int CaCfar::Detect(const float* map, int n_range, int n_doppler, const CellRect& roi_in,
                   uint8_t* det) {
  const CellRect roi = ClipRoi(roi_in, n_range, n_doppler);
  if (roi.empty()) return 0;
  const int hr = params_.OuterHalfRange(), hk = params_.OuterHalfDoppler();
  const int gr = params_.guard_range, gk = params_.guard_doppler;

  // Extended region: the ROI plus the window margin, clipped to the map.
  const int e_r0 = std::max(0, roi.r0 - hr), e_r1 = std::min(n_range, roi.r1 + hr);
  const int e_k0 = std::max(0, roi.k0 - hk), e_k1 = std::min(n_doppler, roi.k1 + hk);
  const int w = e_k1 - e_k0 + 1;  // SAT row stride
  const int h = e_r1 - e_r0 + 1;
  sat_.resize(static_cast<size_t>(w) * h);
  BuildSat(map, n_doppler, e_r0, e_k0, w, h, sat_.data());
  // Sum over map cells [ra, rb] × [ka, kb] (inclusive, inside the extended region).
  auto rect_sum = [&](int ra, int rb, int ka, int kb) {
    const double* top = sat_.data() + static_cast<size_t>(ra - e_r0) * w;
    const double* bot = sat_.data() + static_cast<size_t>(rb + 1 - e_r0) * w;
    const int a = ka - e_k0, b = kb + 1 - e_k0;
    return bot[b] - bot[a] - top[b] + top[a];
  };

  // Interior block: cells whose full window lies inside the map share one N and one α/N, and
  // their inner loop is branch-free (vectorisable).
  const int in_r0 = std::max(roi.r0, hr), in_r1 = std::min(roi.r1, n_range - hr);
  const int in_k0 = std::max(roi.k0, hk), in_k1 = std::min(roi.k1, n_doppler - hk);
  const double full_scale = ScaleForCount(params_.FullReferenceCells());
  int count = 0;
  for (int r = roi.r0; r < roi.r1; ++r) {
    const float* x = map + static_cast<size_t>(r) * n_doppler;
    uint8_t* d = det + static_cast<size_t>(r) * n_doppler;
    const bool interior_row = r >= in_r0 && r < in_r1;
    int k = roi.k0;
    auto edge_cell = [&](int kk) {
      uint8_t hit = 0;
      const int n = CfarReferenceCount(params_, n_range, n_doppler, r, kk);
      const double scale = ScaleForCount(n);
      if (scale > 0.0) {
        const Clipped o = ClipRect(r, kk, hr, hk, n_range, n_doppler);
        const Clipped g = ClipRect(r, kk, gr, gk, n_range, n_doppler);
        const double s = rect_sum(o.r0, o.r1, o.k0, o.k1) - rect_sum(g.r0, g.r1, g.k0, g.k1);
        hit = static_cast<double>(x[kk]) > scale * s ? 1 : 0;
      }
      d[kk] = hit;
      count += hit;
    };
    if (interior_row && in_k1 > in_k0) {
      for (; k < in_k0; ++k) edge_cell(k);
      const double* ot = sat_.data() + static_cast<size_t>(r - hr - e_r0) * w - e_k0;
      const double* ob = sat_.data() + static_cast<size_t>(r + hr + 1 - e_r0) * w - e_k0;
      const double* gt = sat_.data() + static_cast<size_t>(r - gr - e_r0) * w - e_k0;
      const double* gb = sat_.data() + static_cast<size_t>(r + gr + 1 - e_r0) * w - e_k0;
      const int row_count =
          InteriorRow(x, d, ot, ob, gt, gb, in_k0, in_k1, hk, gk, full_scale);
      count += row_count;
      k = in_k1;
    }
    for (; k < roi.k1; ++k) edge_cell(k);
  }
  return count;
}

int CaCfarDirect(const CfarParams& p, const float* map, int n_range, int n_doppler,
                 const CellRect& roi_in, uint8_t* det) {
  const CellRect roi = ClipRoi(roi_in, n_range, n_doppler);
  CaCfar scales(p);  // only for the α/N table
  int count = 0;
  for (int r = roi.r0; r < roi.r1; ++r) {
    for (int k = roi.k0; k < roi.k1; ++k) {
      const int n = CfarReferenceCount(p, n_range, n_doppler, r, k);
      const double scale = scales.ScaleForCount(n);
      uint8_t hit = 0;
      if (scale > 0.0) {
        double s = 0.0;
        for (int rr = r - p.OuterHalfRange(); rr <= r + p.OuterHalfRange(); ++rr) {
          if (rr < 0 || rr >= n_range) continue;
          for (int kk = k - p.OuterHalfDoppler(); kk <= k + p.OuterHalfDoppler(); ++kk) {
            if (kk < 0 || kk >= n_doppler) continue;
            if (std::abs(rr - r) <= p.guard_range && std::abs(kk - k) <= p.guard_doppler) continue;
            s += map[static_cast<size_t>(rr) * n_doppler + kk];
          }
        }
        hit = static_cast<double>(map[static_cast<size_t>(r) * n_doppler + k]) > scale * s;
      }
      det[static_cast<size_t>(r) * n_doppler + k] = hit;
      count += hit;
    }
  }
  return count;
}

}  // namespace roamer::radar
