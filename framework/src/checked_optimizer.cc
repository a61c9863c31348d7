#include "cgda/checked_optimizer.h"

#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda {

CheckedOptimizer::CheckedOptimizer(std::shared_ptr<Optimizer> inner, std::string name)
    : inner_(std::move(inner)), name_(std::move(name)) {
  require(inner_ != nullptr, "checked optimizer: no optimizer");
}

void CheckedOptimizer::start(const Bounds& bounds, std::uint64_t seed) {
  require(bounds.lower.size() == bounds.upper.size() && bounds.size() >= 1,
          fmt::format("{}: start() with {} lower and {} upper bounds, expected the same number, at least 1", name_,
                      bounds.lower.size(), bounds.upper.size()));
  for (int i = 0; i < bounds.size(); ++i)
    require(std::isfinite(bounds.lower[i]) && std::isfinite(bounds.upper[i]) && bounds.lower[i] <= bounds.upper[i],
            fmt::format("{}: start() with bounds [{}, {}] for gene {}, expected finite lower <= upper", name_,
                        bounds.lower[i], bounds.upper[i], i));
  inner_->start(bounds, seed);
  bounds_ = bounds;
  started_ = true;
  told_ = 0;
  asked_ = 0;
}

void CheckedOptimizer::retarget(bool reinitialise) {
  require(started_, fmt::format("{}: retarget() before start()", name_));
  inner_->retarget(reinitialise);
  asked_ = 0;
}

const std::vector<Eigen::VectorXd>& CheckedOptimizer::ask() {
  require(started_, fmt::format("{}: ask() before start()", name_));
  const auto& candidates = inner_->ask();
  require(!candidates.empty(), fmt::format("{}: ask() returned no candidate", name_));
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Eigen::VectorXd& c = candidates[k];
    require(c.size() == bounds_.size(), fmt::format("{}: ask() returned candidate {} with {} genes, expected {}",
                                                    name_, k, c.size(), bounds_.size()));
    for (int i = 0; i < c.size(); ++i)
      require(c[i] >= bounds_.lower[i] && c[i] <= bounds_.upper[i],
              fmt::format("{}: ask() returned candidate {} with gene {} = {}, outside its bounds [{}, {}]", name_, k,
                          i, c[i], bounds_.lower[i], bounds_.upper[i]));
  }
  asked_ = candidates.size();
  return candidates;
}

void CheckedOptimizer::tell(std::span<const double> fitness) {
  require(asked_ > 0, fmt::format("{}: tell() without an ask() before it", name_));
  require(fitness.size() == asked_, fmt::format("{}: tell() with {} fitness values for the {} candidates asked",
                                                name_, fitness.size(), asked_));
  for (std::size_t k = 0; k < fitness.size(); ++k)
    require(std::isfinite(fitness[k]), fmt::format("{}: tell() with fitness {} for candidate {}, expected finite",
                                                   name_, fitness[k], k));
  inner_->tell(fitness);
  evaluations_ += static_cast<long>(fitness.size());
  ++told_;
  asked_ = 0;
}

const Eigen::VectorXd& CheckedOptimizer::best() const {
  const Eigen::VectorXd& b = inner_->best();
  if (b.size() == 0 && told_ == 0) return b;  // nothing evaluated since start(): no best yet
  require(b.size() == bounds_.size(),
          fmt::format("{}: best() has {} genes, expected {}", name_, b.size(), bounds_.size()));
  for (int i = 0; i < b.size(); ++i)
    require(b[i] >= bounds_.lower[i] && b[i] <= bounds_.upper[i],
            fmt::format("{}: best() has gene {} = {}, outside its bounds [{}, {}]", name_, i, b[i], bounds_.lower[i],
                        bounds_.upper[i]));
  return b;
}

}  // namespace cgda
