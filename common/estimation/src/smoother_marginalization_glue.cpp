#include <algorithm>

#include "roamer/estimation/marginalization.h"
#include "roamer/estimation/smoother_factor_glue.h"

namespace roamer::estimation {

namespace {

/// Forwards to a cost function it does not own (MarginalizationInfo owns what it is given).
class BorrowedCost final : public ceres::CostFunction {
 public:
  explicit BorrowedCost(const ceres::CostFunction* inner) : inner_(inner) {
    set_num_residuals(inner->num_residuals());
    *mutable_parameter_block_sizes() = inner->parameter_block_sizes();
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    return inner_->Evaluate(parameters, residuals, jacobians);
  }

 private:
  const ceres::CostFunction* inner_;
};

std::vector<int> DropIndices(const std::vector<double*>& blocks, const std::set<const double*>& drop) {
  std::vector<int> idx;
  for (size_t i = 0; i < blocks.size(); ++i) {
    if (drop.count(blocks[i])) idx.push_back(static_cast<int>(i));
  }
  return idx;
}

}  // namespace

MarginalizationPrior::MarginalizationPrior() : info_(std::make_unique<MarginalizationInfo>()) {}
MarginalizationPrior::~MarginalizationPrior() = default;

void MarginalizationPrior::AddPrevious(const MarginalizationPrior& previous,
                                       const std::set<const double*>& drop) {
  if (!previous.factor_) return;
  AddTerm(previous.factor_.get(), 0.0, previous.blocks_, drop);
}

void MarginalizationPrior::AddTerm(const ceres::CostFunction* cost, double huber_scale,
                                   const std::vector<double*>& blocks,
                                   const std::set<const double*>& drop) {
  info_->AddResidualBlock(new BorrowedCost(cost),
                          huber_scale > 0.0 ? new ceres::HuberLoss(huber_scale) : nullptr, blocks,
                          DropIndices(blocks, drop));
}

void MarginalizationPrior::AddRandomWalk(const double* block, Eigen::VectorXd variance) {
  random_walks_.emplace_back(block, std::move(variance));
}

bool MarginalizationPrior::Marginalise() {
  Status s = info_->Marginalize();
  const std::vector<double*> kept = s ? info_->KeptBlocks() : std::vector<double*>{};
  for (const auto& [block, variance] : random_walks_) {
    if (!s) break;
    if (std::find(kept.begin(), kept.end(), block) == kept.end()) continue;
    s = info_->AddRandomWalk(block, variance);
  }
  if (!s) {
    error_ = s.reason;
    info_.reset();
    return false;
  }
  factor_ = std::make_unique<MarginalizationFactor>(*info_);
  blocks_ = info_->KeptBlocks();
  info_.reset();  // the factor copied J*, r*, x̄; the borrowed terms are released here
  return true;
}

bool MarginalizationPrior::Involves(const double* block) const {
  return std::find(blocks_.begin(), blocks_.end(), block) != blocks_.end();
}

}  // namespace roamer::estimation
