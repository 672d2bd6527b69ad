#pragma once
// 2D cell-averaging CFAR (CA-CFAR) on one range-Doppler map (ROAMER paper, "Filtering";
// Richards, Fundamentals of Radar Signal Processing, 2nd ed., ch. 6.5).
//
// For every cell under test (CUT) at (r, k) the window is the rectangle of half-widths
// (guard_range + ref_range, guard_doppler + ref_doppler) around it; the guard rectangle of
// half-widths (guard_range, guard_doppler) (which contains the CUT) is excluded. The N remaining
// cells are the reference cells. With square-law (power) samples of exponential noise,
//   σ̂² = (1/N) Σ_ref x,   T = α σ̂²,   α = N (P_FA^(−1/N) − 1)          (paper eq. alpha)
// gives P_FA exactly, because Σ_ref x is Gamma(N) distributed (Richards eq. 6.64–6.65).
// The CUT is a detection (H1) iff x_CUT > T.
//
// Cost is independent of the window size: the window and guard sums are read from a summed-area
// table (8 lookups per cell). The table is accumulated in double: prefix sums of a 256 × 512 float
// map grow to ~1e5 × the mean power, where float's 2^-24 relative step would leave an absolute
// error of ~1e-2 × mean in each corner — after the 4-corner difference that is a relative error of
// ~1e-4 in a window sum and flips detections near threshold (and can make sums negative). Double
// keeps the error ~1e-12 relative, so the result agrees with direct summation except for a CUT
// within ~1e-12 of its threshold (which continuous-valued data essentially never produce).
//
// Edges (CfarEdgePolicy):
//   kClip: window and guard rectangles are clipped to the map; N is the number of reference cells
//          that remain and α is recomputed for that N (α/N is precomputed for every possible N),
//          so P_FA stays exact at the edges. Cells with N < min_reference_cells are never
//          detections.
//   kSkip: cells whose full window does not fit inside the map are never detections.
// Doppler is not wrapped (the map edges are the ends of the unambiguous speed interval).
#include <cstdint>
#include <string>
#include <vector>

#include "roamer/core/param_table.h"
#include "roamer/core/status.h"

namespace roamer::radar {

enum class CfarEdgePolicy : uint8_t { kClip = 0, kSkip = 1 };
const char* ToString(CfarEdgePolicy p);
/// Parses "clip" / "skip"; false if unknown.
bool ParseCfarEdgePolicy(const std::string& s, CfarEdgePolicy* out);

struct CfarParams {
  int guard_range = 2;      ///< guard half-width along range [bins] (CUT excluded from both)
  int guard_doppler = 2;    ///< guard half-width along Doppler [bins]
  int ref_range = 4;        ///< reference cells beyond the guard, each side, along range [bins]
  int ref_doppler = 8;      ///< reference cells beyond the guard, each side, along Doppler [bins]
  double pfa = 1e-4;        ///< design probability of false alarm per cell, (0, 1)
  CfarEdgePolicy edge = CfarEdgePolicy::kClip;  ///< what happens where the window leaves the map
  int min_reference_cells = 16;  ///< kClip: fewer reference cells than this → no detection

  int OuterHalfRange() const { return guard_range + ref_range; }
  int OuterHalfDoppler() const { return guard_doppler + ref_doppler; }
  /// Reference cells of a window that lies fully inside the map.
  int FullReferenceCells() const {
    return (2 * OuterHalfRange() + 1) * (2 * OuterHalfDoppler() + 1) -
           (2 * guard_range + 1) * (2 * guard_doppler + 1);
  }
  Status Validate() const;  ///< CfarParamTable's ranges, then the window as a whole
};

/// α = N (P_FA^(−1/N) − 1), evaluated as N·expm1(−ln P_FA / N) to keep precision for large N.
double CaCfarAlpha(int n_reference_cells, double pfa);

/// Half-open cell rectangle [r0, r1) × [k0, k1) of a range-Doppler map.
struct CellRect {
  int r0 = 0;  ///< first range bin
  int r1 = 0;  ///< one past the last range bin
  int k0 = 0;  ///< first Doppler bin
  int k1 = 0;  ///< one past the last Doppler bin
  int rows() const { return r1 > r0 ? r1 - r0 : 0; }
  int cols() const { return k1 > k0 ? k1 - k0 : 0; }
  bool empty() const { return rows() == 0 || cols() == 0; }
};

/// Reference cells used for the CUT at (r, k) under `p` on an n_range × n_doppler map
/// (0 if the cell is never tested: kSkip outside the full-window area).
int CfarReferenceCount(const CfarParams& p, int n_range, int n_doppler, int r, int k);

/// Summed-area-table CA-CFAR. Holds its scratch buffers: reuse one instance per thread.
class CaCfar {
 public:
  explicit CaCfar(const CfarParams& params);
  const CfarParams& params() const { return params_; }

  /// Tests every cell of `roi` (clipped to the map) of the row-major n_range × n_doppler power
  /// map and writes det[r * n_doppler + k] = 1 (H1) or 0 (H0) for those cells only; cells
  /// outside `roi` are left untouched. Reference cells may lie outside `roi` (up to the window
  /// margin), so detections inside `roi` are identical to running on the whole map.
  /// Returns the number of detections.
  int Detect(const float* map, int n_range, int n_doppler, const CellRect& roi, uint8_t* det);

  /// α(N)/N for N reference cells (0 when N is below min_reference_cells: never detect).
  double ScaleForCount(int n) const {
    return n >= 0 && n < static_cast<int>(scale_.size()) ? scale_[n] : 0.0;
  }

 private:
  CfarParams params_;
  std::vector<double> scale_;  ///< α(N)/N for N = 0 … FullReferenceCells()
  std::vector<double> sat_;    ///< summed-area table of the ROI plus window margin
};

/// Direct CA-CFAR: the same decision, but every window is summed cell by cell (O(window) per
/// cell). The reference against which CaCfar is checked and benchmarked; not for production use.
int CaCfarDirect(const CfarParams& params, const float* map, int n_range, int n_doppler,
                 const CellRect& roi, uint8_t* det);

/// Every parameter of CfarParams (key, member, unit, range, doc), keys relative to `cfar:`.
const ParamTable<CfarParams>& CfarParamTable();

}  // namespace roamer::radar

namespace roamer {
template <>
struct EnumNames<radar::CfarEdgePolicy> {
  static constexpr std::pair<radar::CfarEdgePolicy, const char*> kValues[] = {
      {radar::CfarEdgePolicy::kClip, "clip"}, {radar::CfarEdgePolicy::kSkip, "skip"}};
};
}  // namespace roamer
