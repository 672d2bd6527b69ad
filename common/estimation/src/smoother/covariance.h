#pragma once
// Marginal covariance of the window's newest node from the window's terms (Linearize, the same
// linearisation the marginalisation uses). Internal to roamer_estimation.
#include <utility>
#include <vector>

#include "window.h"

namespace roamer::estimation {

/// The newest node's pose covariance over [δθ; δp] (relative to the anchor: the gauge is held by
/// one of `terms`) and its velocity covariance. False (outputs untouched) when a term cannot be
/// linearised or the information is not positive definite. `extra` lists Euclidean blocks that
/// are not node blocks (the calibration states, with their sizes, ≤ 15 in total); their joint
/// marginal covariance goes to *extra_cov (in the listed order).
bool NewestNodeCovariance(const Window& w, const std::vector<Term>& terms, Mat6* pose_cov,
                          Mat3* vel_cov, const std::vector<std::pair<double*, int>>& extra = {},
                          Eigen::MatrixXd* extra_cov = nullptr);

}  // namespace roamer::estimation
