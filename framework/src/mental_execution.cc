#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/strategy.h"

namespace cgda {

MentalExecution::MentalExecution(std::shared_ptr<Simulator> simulator,
                                 const std::vector<std::string>& model_features,
                                 std::vector<MentalFeature> plugin_features)
    : simulator_(std::move(simulator)), names_(model_features), plugins_(std::move(plugin_features)) {
  require(simulator_ != nullptr, "mental execution: no simulator");
  const int m = static_cast<int>(model_features.size());
  std::vector<bool> by_plugin(model_features.size(), false);
  for (const auto& p : plugins_) {
    require(p.feature != nullptr && p.count >= 1 && p.first >= 0 && p.first + p.count <= m,
            fmt::format("mental execution: a feature plugin for columns {}..{} of {}", p.first,
                        p.first + p.count - 1, m));
    for (int j = p.first; j < p.first + p.count; ++j) {
      require(!by_plugin[static_cast<std::size_t>(j)],
              fmt::format("mental execution: feature '{}' given by two plugins", model_features[j]));
      by_plugin[static_cast<std::size_t>(j)] = true;
    }
    request_ |= p.feature->needs();
  }
  const auto names = simulator_->feature_names();
  for (std::size_t i = 0; i < model_features.size(); ++i) {
    if (by_plugin[i]) {
      index_.push_back(-1);
      continue;
    }
    const auto it = std::find(names.begin(), names.end(), model_features[i]);
    if (it == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw Error(fmt::format("the mental simulator cannot report feature '{}' from its state (it reports: {}), "
                              "and no feature plugin serves it in the mind",
                              model_features[i], known.empty() ? "none" : known));
    }
    index_.push_back(static_cast<int>(it - names.begin()));
    any_fast_ = true;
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

double feasible_fitness(const MentalExecution& mental, double fitness) {
  const std::optional<Collision> c = mental.simulator().collision();
  return c ? kInfeasibleFitness * (1 + c->depth_m) : fitness;
}

const Eigen::VectorXd& MentalExecution::features() {
  if (any_fast_) {
    simulator_->features(raw_);
    for (std::size_t i = 0; i < index_.size(); ++i) {
      if (index_[i] < 0) continue;
      const double v = raw_[static_cast<std::size_t>(index_[i])];
      if (!std::isfinite(v))
        throw Error(fmt::format("the mental simulator reported feature '{}' as {}", names_[i], v));
      features_[static_cast<Eigen::Index>(i)] = v;
    }
  }
  if (!plugins_.empty()) {
    simulator_->sense(request_, sensed_);
    for (const auto& p : plugins_) {
      std::span<double> out(features_.data() + p.first, static_cast<std::size_t>(p.count));
      std::fill(out.begin(), out.end(), std::numeric_limits<double>::quiet_NaN());
      p.feature->extract(sensed_, out, scratch_world_);
      for (int j = p.first; j < p.first + p.count; ++j)
        if (!std::isfinite(features_[j]))
          throw Error(fmt::format("mental execution: feature '{}' is not finite ({})", names_[static_cast<std::size_t>(j)],
                                  features_[j]));
    }
  }
  return features_;
}

}  // namespace cgda
