#pragma once
// Marginal covariance of the window's newest node from the window's terms (Linearize, the same
// linearisation the marginalisation uses). Internal to roamer_estimation.
#include <vector>

#include "window.h"

namespace roamer::estimation {

/// The newest node's pose covariance over [δθ; δp] (relative to the anchor: the gauge is held by
/// one of `terms`) and its velocity covariance. False (outputs untouched) when a term cannot be
/// linearised or the information is not positive definite.
bool NewestNodeCovariance(const Window& w, const std::vector<Term>& terms, Mat6* pose_cov,
                          Mat3* vel_cov);

}  // namespace roamer::estimation
