// Gaussian Mixture Model over (time, position) and Gaussian Mixture
// Regression of the mean position at given times (after Calinon, Guenter and
// Billard 2007): the paper's purely geometric baseline. The mixture is fitted
// with OpenCV's EM (cv::ml::EM, full covariances), started from K equal
// slices of the time axis, so that a fit is deterministic: no random
// initialisation, the same data give the same path.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace cgda::gmr {

struct Gaussian {
  double weight = 0;
  Eigen::VectorXd mean;        // 1 + D: time first
  Eigen::MatrixXd covariance;  // (1 + D) x (1 + D)
};

class Mixture {
 public:
  // Fits K Gaussians to `samples` (rows: time, then D values). Throws
  // cgda::Error when there are fewer samples than K + 1, K < 1, or EM fails.
  static Mixture fit(const Eigen::MatrixXd& samples, int k, int max_iterations = 200, double epsilon = 1e-6);
  explicit Mixture(std::vector<Gaussian> components) : components_(std::move(components)) {}

  // E[x | t]: the regressed mean (D values) at time t.
  Eigen::VectorXd regress(double t) const;
  // One row per time of `times`.
  Eigen::MatrixXd regress(const std::vector<double>& times) const;

  const std::vector<Gaussian>& components() const { return components_; }
  int dimensions() const;  // D (without time)

 private:
  std::vector<Gaussian> components_;
};

// Resamples a recorded trajectory (time_s, values: samples x D) at `count`
// points evenly spaced over its normalised time [0, 1], linearly
// interpolated: the demonstrations, of different durations and sample
// counts, weigh alike in the fit. Rows: normalised time, then D values.
Eigen::MatrixXd resample(const std::vector<double>& time_s, const Eigen::MatrixXd& values, int count);

}  // namespace cgda::gmr
