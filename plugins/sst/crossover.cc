#include "crossover.h"

#include <algorithm>
#include <cmath>

namespace cgda::sst {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
}

int uniform_index(std::mt19937_64& rng, int lo, int hi) {  // inclusive
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

bool coin(std::mt19937_64& rng, double p = 0.5) { return std::bernoulli_distribution(p)(rng); }

// Uniform in [lo, hi] intersected with the gene's bounds. The parents lie in
// the bounds, so the intersection is never empty.
double uniform_within(std::mt19937_64& rng, double lo, double hi, double lb, double ub) {
  return uniform(rng, std::max(lo, lb), std::min(hi, ub));
}

}  // namespace

const std::vector<std::string>& crossover_names() {
  static const std::vector<std::string> names = {
      "one_point", "arithmetic", "discrete", "simple_arithmetic", "single_arithmetic", "average",
      "flat",      "sbx",        "bga",      "local",             "blx_alpha",         "blx_alpha_beta"};
  return names;
}

const std::string& to_string(Crossover op) { return crossover_names().at(static_cast<std::size_t>(op)); }

bool parse_crossover(const std::string& name, Crossover* op) {
  const auto& names = crossover_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return false;
  *op = static_cast<Crossover>(it - names.begin());
  return true;
}

std::vector<Crossover> all_crossovers() {
  std::vector<Crossover> ops;
  for (std::size_t i = 0; i < crossover_names().size(); ++i) ops.push_back(static_cast<Crossover>(i));
  return ops;
}

Eigen::VectorXd crossover(Crossover op, const Eigen::VectorXd& better, const Eigen::VectorXd& worse,
                          const Bounds& bounds, const CrossoverParameters& parameters, std::mt19937_64& rng) {
  const int d = static_cast<int>(better.size());
  const auto& lb = bounds.lower;
  const auto& ub = bounds.upper;
  // Positional operators: which parent leads is a coin toss, so that gene 0
  // (always in the leading block) comes from either parent alike.
  const bool swap = coin(rng);
  const Eigen::VectorXd& lead = swap ? worse : better;
  const Eigen::VectorXd& other = swap ? better : worse;
  Eigen::VectorXd child = lead;
  switch (op) {
    case Crossover::one_point: {
      if (d >= 2) {
        const int cut = uniform_index(rng, 1, d - 1);
        child.tail(d - cut) = other.tail(d - cut);
      }
      break;
    }
    case Crossover::arithmetic: {
      const double a = uniform(rng, 0, 1);
      child = a * lead + (1 - a) * other;
      break;
    }
    case Crossover::discrete:
      for (int i = 0; i < d; ++i) child[i] = coin(rng) ? lead[i] : other[i];
      break;
    case Crossover::simple_arithmetic: {
      const int k = uniform_index(rng, 0, d - 1);
      const double a = uniform(rng, 0, 1);
      for (int i = k; i < d; ++i) child[i] = a * lead[i] + (1 - a) * other[i];
      break;
    }
    case Crossover::single_arithmetic: {
      const int k = uniform_index(rng, 0, d - 1);
      const double a = uniform(rng, 0, 1);
      child[k] = a * lead[k] + (1 - a) * other[k];
      break;
    }
    case Crossover::average:
      child = 0.5 * (lead + other);
      break;
    case Crossover::flat:
      for (int i = 0; i < d; ++i)
        child[i] = uniform(rng, std::min(lead[i], other[i]), std::max(lead[i], other[i]));
      break;
    case Crossover::sbx: {
      // Deb & Agrawal: spread factor beta with density shaped by eta; one of
      // the two symmetric children per gene.
      const double e = 1.0 / (parameters.sbx_eta + 1.0);
      for (int i = 0; i < d; ++i) {
        const double u = uniform(rng, 0, 1);
        const double beta = u <= 0.5 ? std::pow(2 * u, e) : std::pow(1 / (2 * (1 - u)), e);
        const double s = coin(rng) ? 1 : -1;
        child[i] = 0.5 * ((1 + s * beta) * lead[i] + (1 - s * beta) * other[i]);
      }
      break;
    }
    case Crossover::bga: {
      // Line recombination from the better parent along (better - worse):
      // step = range/2 * gamma, gamma = sum_k a_k 2^-k (a_k ~ Bernoulli 1/16),
      // onwards past the better parent with probability 0.9, back otherwise.
      child = better;
      const Eigen::VectorXd dir = better - worse;
      const double norm = dir.norm();
      if (norm > 0) {
        double gamma = 0;
        for (int k = 0; k < 16; ++k)
          if (coin(rng, 1.0 / 16)) gamma += std::ldexp(1.0, -k);
        const double s = coin(rng, 0.9) ? 1 : -1;
        for (int i = 0; i < d; ++i) child[i] = better[i] + s * 0.5 * (ub[i] - lb[i]) * gamma * dir[i] / norm;
      }
      break;
    }
    case Crossover::local:
      for (int i = 0; i < d; ++i) {
        const double a = uniform(rng, 0, 1);
        child[i] = a * lead[i] + (1 - a) * other[i];
      }
      break;
    case Crossover::blx_alpha:
      for (int i = 0; i < d; ++i) {
        const double lo = std::min(lead[i], other[i]), hi = std::max(lead[i], other[i]);
        const double ext = parameters.blx_alpha * (hi - lo);
        child[i] = uniform_within(rng, lo - ext, hi + ext, lb[i], ub[i]);
      }
      break;
    case Crossover::blx_alpha_beta:
      // Wider (alpha) beyond the better parent, narrower (beta) beyond the worse.
      for (int i = 0; i < d; ++i) {
        const double x = better[i], y = worse[i], dist = std::abs(x - y);
        const double a = parameters.blx_ab_alpha * dist, b = parameters.blx_ab_beta * dist;
        child[i] = x <= y ? uniform_within(rng, x - a, y + b, lb[i], ub[i])
                          : uniform_within(rng, y - b, x + a, lb[i], ub[i]);
      }
      break;
  }
  // Convex combinations can round one ulp past a bound; SBX and BGA can
  // leave the box by design. Clamping keeps every gene inside.
  return child.cwiseMax(lb).cwiseMin(ub);
}

}  // namespace cgda::sst
