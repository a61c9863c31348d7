// Recognition (docs/algorithms.md §3, paper eq. 3) and localization (paper eq. 5). The DTW
// runs inside every fitness evaluation of FTE and OET: it keeps one row of the
// accumulated-cost matrix (O(n) memory) and validates its inputs cheaply.
#include "cgda/recognition.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "cgda/error.h"
#include "text.h"

namespace cgda {
namespace {

std::string num(double v) { return internal::format_double(v); }

// Scales: empty = all 1, else m positive finite numbers. Every mental
// evaluation passes here: the messages are made only on failure.
void check_scales(const Eigen::VectorXd& scales, Eigen::Index m, const char* who) {
  if (scales.size() == 0) return;
  if (scales.size() != m)
    throw Error(std::string(who) + ": " + std::to_string(scales.size()) + " scales for " + std::to_string(m) +
                " features; expected one scale a feature or none");
  for (Eigen::Index i = 0; i < m; ++i)
    if (!(std::isfinite(scales[i]) && scales[i] > 0.0))
      throw Error(std::string(who) + ": scale " + std::to_string(i) + " is " + num(scales[i]) +
                  "; expected a positive finite number");
}

double scale_of(const Eigen::VectorXd& scales, Eigen::Index i) {
  return scales.size() == 0 ? 1.0 : scales[i];
}

// Called only when a result is not finite (so the hot path pays nothing):
// names the first non-finite input value, or reports an overflow.
struct Named {
  const Eigen::MatrixXd* values;
  std::string name;  // "observed", "goal", ...
  bool is_vector;    // name elements by feature only
  Eigen::Index row_offset = 0;
};

[[noreturn]] void fail_non_finite(std::initializer_list<Named> inputs, const char* who) {
  for (const Named& in : inputs) {
    for (Eigen::Index r = 0; r < in.values->rows(); ++r) {
      for (Eigen::Index c = 0; c < in.values->cols(); ++c) {
        const double v = (*in.values)(r, c);
        if (std::isfinite(v)) continue;
        const std::string at = in.is_vector ? " feature " + std::to_string(c)
                                            : " row " + std::to_string(r + in.row_offset) + ", feature " +
                                                  std::to_string(c);
        throw Error(std::string(who) + ": " + in.name + at + " is " + num(v) + "; expected a finite number");
      }
    }
  }
  throw Error(std::string(who) + ": the result overflowed (values or costs too large for a double)");
}

// Squared scaled distance between row ra of a and row rb of b.
double squared_distance(const Eigen::MatrixXd& a, Eigen::Index ra, const Eigen::MatrixXd& b, Eigen::Index rb,
                        const Eigen::VectorXd& scales) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < a.cols(); ++i) {
    const double d = (a(ra, i) - b(rb, i)) / scale_of(scales, i);
    sum += d * d;
  }
  return sum;
}

// DTW over an n' x n grid with steps (i-1,j), (i,j-1), (i-1,j-1) and no
// window; cost(r, j) is the local cost. One row of accumulated costs is kept:
// before row r is updated, row[j] still holds D(r-1, j).
template <typename Cost>
double dtw(Eigen::Index rows, Eigen::Index cols, std::vector<double>& row, const Cost& cost) {
  row.resize(static_cast<std::size_t>(cols));
  row[0] = cost(0, 0);
  for (Eigen::Index j = 1; j < cols; ++j) row[j] = row[j - 1] + cost(0, j);
  for (Eigen::Index r = 1; r < rows; ++r) {
    double diagonal = row[0];  // D(r-1, j-1) for the next column
    row[0] += cost(r, 0);
    for (Eigen::Index j = 1; j < cols; ++j) {
      const double up = row[j];  // D(r-1, j)
      row[j] = cost(r, j) + std::min({up, row[j - 1], diagonal});
      diagonal = up;
    }
  }
  return row[static_cast<std::size_t>(cols - 1)];
}

}  // namespace

double discrepancy(const Eigen::MatrixXd& observed, const Eigen::MatrixXd& goals, const Eigen::VectorXd& scales,
                   DtwMode mode) {
  const Eigen::Index m = goals.cols();
  // FTE's every evaluation passes here: the messages are made only on failure.
  if (goals.rows() < 1 || m < 1)
    throw Error("discrepancy: expected at least one goal and one feature, found " + std::to_string(goals.rows()) +
                " x " + std::to_string(m));
  if (observed.rows() < 1) throw Error("discrepancy: the observed trajectory has no rows; expected at least one");
  if (observed.cols() != m)
    throw Error("discrepancy: the observed trajectory has " + std::to_string(observed.cols()) +
                " features, the goals have " + std::to_string(m) + "; expected the same");
  check_scales(scales, m, "discrepancy");
  std::vector<double> row;
  row.reserve(static_cast<std::size_t>(goals.rows()));
  double total = 0.0;
  if (mode == DtwMode::independent) {
    for (Eigen::Index i = 0; i < m; ++i) {
      const double s = scale_of(scales, i);
      total += dtw(observed.rows(), goals.rows(), row, [&](Eigen::Index r, Eigen::Index j) {
        return std::abs(observed(r, i) - goals(j, i)) / s;
      });
    }
  } else {
    total = dtw(observed.rows(), goals.rows(), row, [&](Eigen::Index r, Eigen::Index j) {
      return std::sqrt(squared_distance(observed, r, goals, j, scales));
    });
  }
  // Inputs are checked through the result, which costs the hot path nothing: a
  // non-finite value makes the cost of its whole row (or column) of the grid
  // non-finite, every warping path crosses every row and column, so the
  // accumulated cost at (n'-1, n-1) cannot step around it.
  if (!std::isfinite(total)) {
    fail_non_finite({{&observed, "observed", false}, {&goals, "goal", false}}, "discrepancy");
  }
  return total;
}

double point_distance(const Eigen::VectorXd& observation, const Eigen::VectorXd& goal,
                      const Eigen::VectorXd& scales, PointMetric metric) {
  if (observation.size() != goal.size())
    throw Error("point distance: the observation has " + std::to_string(observation.size()) + " features, the goal " +
                std::to_string(goal.size()) + "; expected the same");
  if (goal.size() < 1) throw Error("point distance: expected at least one feature, found none");
  check_scales(scales, goal.size(), "point distance");
  double sum = 0.0;
  for (Eigen::Index i = 0; i < goal.size(); ++i) {
    const double d = (observation[i] - goal[i]) / scale_of(scales, i);
    sum += metric == PointMetric::l1 ? std::abs(d) : d * d;
  }
  const double distance = metric == PointMetric::l1 ? sum : std::sqrt(sum);
  if (!std::isfinite(distance)) {
    const Eigen::MatrixXd o = observation.transpose(), x = goal.transpose();
    fail_non_finite({{&o, "observation", true}, {&x, "goal", true}}, "point distance");
  }
  return distance;
}

int localize(const Eigen::VectorXd& perception, const Eigen::MatrixXd& goals, const Eigen::VectorXd& scales,
             int from, std::optional<int> window) {
  const Eigen::Index n = goals.rows();
  require(n >= 1, "localize: expected at least one goal, found none");
  require(perception.size() == goals.cols(), "localize: the perception has " + std::to_string(perception.size()) +
                                                 " features, the goals " + std::to_string(goals.cols()) +
                                                 "; expected the same");
  require(from >= 0 && from < n, "localize: from = " + std::to_string(from) + "; expected a goal index in [0, " +
                                     std::to_string(n - 1) + "]");
  require(!window || *window >= 0,
          "localize: window = " + std::to_string(window.value_or(0)) + "; expected >= 0 goals");
  check_scales(scales, goals.cols(), "localize");
  const std::int64_t last =
      window ? std::min<std::int64_t>(n - 1, std::int64_t{from} + *window) : std::int64_t{n - 1};

  int best = from;
  double best_distance = 0.0;
  for (std::int64_t j = from; j <= last; ++j) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < goals.cols(); ++i) {
      const double d = (perception[i] - goals(j, i)) / scale_of(scales, i);
      sum += d * d;
    }
    if (!std::isfinite(sum)) {
      const Eigen::MatrixXd p = perception.transpose(), x = goals.row(j);
      fail_non_finite({{&p, "perception", true}, {&x, "goal", false, j}}, "localize");
    }
    if (j == from || sum < best_distance) {  // strict: ties go to the lower index (eq. 5)
      best = static_cast<int>(j);
      best_distance = sum;
    }
  }
  return best;
}

}  // namespace cgda
