// The host's stop token (Host::request_stop), shared by host.cc, which puts
// the optimizer behind it, and host_run.cc, which checks it during a run.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "cgda/host.h"
#include "cgda/optimizer.h"

namespace cgda {

struct Host::StopState {
  std::atomic<bool> requested{false};
  std::mutex mutex;  // guards reason
  std::string reason;
};

// An optimizer that calls `check` before every ask(): a strategy's
// evolution (FTE, IET: minutes of mental execution before the first move)
// stops at the next generation once a stop was asked for, since check
// throws then. Everything else is forwarded.
class StoppableOptimizer final : public Optimizer {
 public:
  StoppableOptimizer(std::shared_ptr<Optimizer> inner, std::function<void()> check)
      : inner_(std::move(inner)), check_(std::move(check)) {}
  void start(const Bounds& bounds, std::uint64_t seed) override { inner_->start(bounds, seed); }
  void retarget(bool reinitialise = false) override { inner_->retarget(reinitialise); }
  const std::vector<Eigen::VectorXd>& ask() override {
    check_();
    return inner_->ask();
  }
  void tell(std::span<const double> fitness) override { inner_->tell(fitness); }
  int generation() const override { return inner_->generation(); }
  int stagnation() const override { return inner_->stagnation(); }
  double best_fitness() const override { return inner_->best_fitness(); }
  const Eigen::VectorXd& best() const override { return inner_->best(); }

 private:
  std::shared_ptr<Optimizer> inner_;
  std::function<void()> check_;
};

}  // namespace cgda
