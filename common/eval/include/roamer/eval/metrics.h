#pragma once
// Trajectory metrics with evo's definitions (MichaelGrupp/evo, evo/core/metrics.py and
// evo/core/filters.py), so our numbers can be cross-checked with `evo_rpe`/`evo_ape`.
//
// Association (evo/core/sync.py matching_time_indices): each estimate sample is paired with the
// truth sample nearest in time if |Δt| ≤ max_dt_s; otherwise it is dropped (counted). Optionally
// the truth is interpolated instead (linear position, slerp rotation) between the two samples
// bracketing the estimate stamp if they are at most max_gap_s apart.
//
// APE (translation part): e_i = ‖p_est,i − p_truth,i‖ after an optional alignment of the
// estimate (none by default: our estimator's world frame and the simulator's coincide at the
// start by construction).
//
// RPE (delta in metres, consecutive pairs, evo `--delta_unit m`, all_pairs false): pair indices
// come from filters.filter_pairs_by_path on the *estimate's* positions (as evo's RPE does unless
// --pairs_from_reference). For pair (i, j):
//   E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j)     Q truth, P estimate, 4×4 homogeneous (TUM RGB-D notation)
//   full:        ‖E − I₄‖_F   (evo PoseRelation.full_transformation; the paper's unitless
//                              "Transform RPE")
//   translation: ‖t(E)‖ [m]
//   rotation:    |Log R(E)| [deg]
// Statistics as evo: RMSE = sqrt(mean e²), std = population std (numpy's default ddof = 0).
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/eval/velocity_csv.h"
#include "roamer/formats/tum.h"

namespace roamer::eval {

using formats::TumPose;

struct ErrorStats {
  size_t n = 0;
  double rmse = 0.0, mean = 0.0, median = 0.0, std = 0.0, min = 0.0, max = 0.0;
};
/// evo's statistics of an error vector (std with ddof = 0). All zero if `e` is empty.
ErrorStats ComputeStats(const std::vector<double>& e);

enum class AssociationMethod : uint8_t {
  kNearest = 0,      ///< nearest truth sample within max_dt_s (evo's method)
  kInterpolate = 1,  ///< truth interpolated at the estimate stamp (linear / slerp)
};

struct AssociationParams {
  AssociationMethod method = AssociationMethod::kNearest;
  double max_dt_s = 0.005;  ///< kNearest: largest accepted |t_est − t_truth| [s]
  double max_gap_s = 0.05;  ///< kInterpolate: largest gap between bracketing truth samples [s]
};

/// Pairs with equal length: truth[k] belongs to est[k] (stamps of the estimate).
struct AssociatedPoses {
  std::vector<TumPose> truth;
  std::vector<TumPose> est;
  size_t est_unmatched = 0;  ///< estimate samples without truth
};
AssociatedPoses AssociatePoses(const std::vector<TumPose>& truth, const std::vector<TumPose>& est,
                               const AssociationParams& params);

struct AssociatedVelocities {
  std::vector<VelocitySample> truth;
  std::vector<VelocitySample> est;
  size_t est_unmatched = 0;
};
AssociatedVelocities AssociateVelocities(const std::vector<VelocitySample>& truth,
                                         const std::vector<VelocitySample>& est,
                                         const AssociationParams& params);

/// evo filters.filter_pairs_by_path, consecutive-pairs mode (all_pairs = False): walking from the
/// first pose, accumulate ‖p_i − p_{i−1}‖; each time the sum reaches `delta_m` record index i and
/// restart the sum at 0. Pairs are consecutive recorded indices. Note (as in evo) that index 0 is
/// not recorded: the first pair starts where the path first reached delta_m.
std::vector<std::pair<size_t, size_t>> FilterPairsByPath(const std::vector<Vec3>& positions,
                                                         double delta_m);

struct RpeResult {
  std::vector<std::pair<size_t, size_t>> pairs;  ///< indices into the associated poses
  std::vector<double> full;                      ///< ‖E − I‖_F per pair [-]
  std::vector<double> trans_m;                   ///< ‖t(E)‖ per pair [m]
  std::vector<double> rot_deg;                   ///< rotation angle of E per pair [deg]
  ErrorStats full_stats, trans_stats, rot_stats;
};
enum class PairsFrom : uint8_t { kEstimate = 0, kTruth = 1 };
/// RPE on associated poses (same length, index k ↔ k).
RpeResult ComputeRpe(const AssociatedPoses& a, double delta_m,
                     PairsFrom pairs_from = PairsFrom::kEstimate);

enum class Alignment : uint8_t {
  kNone = 0,  ///< frames coincide by construction
  kSe3 = 1,   ///< rigid (Umeyama 1991 without scale), as evo's --align
  kYaw = 2,   ///< rotation about z + translation (4 DoF: gravity fixes roll and pitch)
};
/// T_truth_est minimising Σ‖p_truth − T p_est‖² (identity for kNone or fewer than 3 pairs).
Pose3 ComputeAlignment(const AssociatedPoses& a, Alignment alignment);

struct ApeResult {
  Pose3 T_truth_est;            ///< the alignment applied to the estimate
  std::vector<double> trans_m;  ///< ‖p_est − p_truth‖ per pose [m]
  ErrorStats trans_stats;
};
ApeResult ComputeApe(const AssociatedPoses& a, Alignment alignment = Alignment::kNone);

struct VelocityErrors {
  std::vector<double> fwd_mps, lat_mps, vert_mps;  ///< est − truth per sample, body frame [m/s]
  ErrorStats fwd, lat, vert;
};
VelocityErrors ComputeVelocityErrors(const AssociatedVelocities& a);

}  // namespace roamer::eval
