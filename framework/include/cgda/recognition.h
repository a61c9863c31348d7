// Recognition (docs/algorithms.md §3, paper eq. 3) and localization (paper eq. 5).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "cgda/action_model.h"

namespace cgda {

enum class DtwMode {
  independent,   // one scalar DTW per feature, costs summed (the paper's)
  multivariate,  // one DTW over whole feature vectors, scaled Euclidean cost
};

// DTW discrepancy between an observed trajectory (n' x m, row per sample)
// and the goals (n x m). `scales` has m entries (empty = all 1): differences
// are divided by them. Steps (i-1,j), (i,j-1), (i-1,j-1), no window.
double discrepancy(const Eigen::MatrixXd& observed, const Eigen::MatrixXd& goals,
                   const Eigen::VectorXd& scales = {}, DtwMode mode = DtwMode::independent);

// The distance of one observation to one goal. l2: the scaled Euclidean
// norm sqrt(sum_i ((o_i - x_i) / s_i)^2), localization's (eq. 5) and the
// reference code's candidate fitness; l1: sum_i |o_i - x_i| / s_i, the
// recognition (eq. 3) of that one point under independent DTW, the
// paper's candidate fitness of IE, IET and OET (docs/algorithms.md §3).
enum class PointMetric { l2, l1 };

double point_distance(const Eigen::VectorXd& observation, const Eigen::VectorXd& goal,
                      const Eigen::VectorXd& scales = {}, PointMetric metric = PointMetric::l2);

// Eq. 5: j = argmin over j in [from, min(n-1, from+window)] of
// point_distance(perception, X_j). window = nullopt: up to n-1. Ties go to
// the lower index.
int localize(const Eigen::VectorXd& perception, const Eigen::MatrixXd& goals,
             const Eigen::VectorXd& scales = {}, int from = 0, std::optional<int> window = {});

}  // namespace cgda
