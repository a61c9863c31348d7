#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/strategy.h"

namespace cgda {

MentalExecution::MentalExecution(std::shared_ptr<Simulator> simulator,
                                 const std::vector<std::string>& model_features)
    : simulator_(std::move(simulator)) {
  require(simulator_ != nullptr, "mental execution: no simulator");
  const auto names = simulator_->feature_names();
  for (const auto& feature : model_features) {
    const auto it = std::find(names.begin(), names.end(), feature);
    if (it == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw Error(fmt::format("the mental simulator cannot report feature '{}' from its state; it reports: {}",
                              feature, known));
    }
    index_.push_back(static_cast<int>(it - names.begin()));
  }
  raw_.resize(names.size());
  joints_.resize(simulator_->joint_names().size());
  features_.resize(static_cast<Eigen::Index>(index_.size()));
}

const Eigen::VectorXd& MentalExecution::move(const GeneMap& map, std::span<const double> genes_deg) {
  map.to_joints(genes_deg, joints_);
  simulator_->move(joints_);
  return features();
}

MentalExecution& MentalExecution::restart(std::unique_ptr<MentalExecution>& slot, MentalExecution& origin) {
  if (!slot) {
    slot = std::make_unique<MentalExecution>(origin);  // the feature map and buffers
    slot->simulator_ = std::shared_ptr<Simulator>(origin.simulator_->clone());
  } else if (!slot->simulator_->copy_state_from(*origin.simulator_)) {
    slot->simulator_ = std::shared_ptr<Simulator>(origin.simulator_->clone());
  }
  return *slot;
}

const Eigen::VectorXd& MentalExecution::features() {
  simulator_->features(raw_);
  for (std::size_t i = 0; i < index_.size(); ++i) {
    const double v = raw_[static_cast<std::size_t>(index_[i])];
    if (!std::isfinite(v)) throw Error(fmt::format("the mental simulator reported a non-finite feature {}", i));
    features_[static_cast<Eigen::Index>(i)] = v;
  }
  return features_;
}

}  // namespace cgda
