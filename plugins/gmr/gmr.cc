#include "gmr.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "cgda/error.h"

namespace cgda::gmr {
namespace {

cv::Mat to_mat(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

Eigen::MatrixXd from_mat(const cv::Mat& in) {
  cv::Mat m;
  in.convertTo(m, CV_64F);
  Eigen::MatrixXd out(m.rows, m.cols);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) out(r, c) = m.at<double>(r, c);
  return out;
}

}  // namespace

Mixture Mixture::fit(const Eigen::MatrixXd& samples, int k, int max_iterations, double epsilon) {
  require(k >= 1, fmt::format("gmr: expected at least 1 Gaussian, found K = {}", k));
  require(samples.cols() >= 2, fmt::format("gmr: expected samples of time and at least one value, found {} columns",
                                           samples.cols()));
  require(samples.rows() > k, fmt::format("gmr: {} samples are too few for K = {} Gaussians", samples.rows(), k));
  const int dim = static_cast<int>(samples.cols());

  // Start: K equal slices of the time axis, each slice's mean, covariance
  // and share of the samples (Calinon et al. start from k-means; slicing
  // time is deterministic and fits trajectories that move on with time).
  const double t0 = samples.col(0).minCoeff(), t1 = samples.col(0).maxCoeff();
  std::vector<std::vector<int>> slice(static_cast<std::size_t>(k));
  for (int r = 0; r < samples.rows(); ++r) {
    const double u = t1 > t0 ? (samples(r, 0) - t0) / (t1 - t0) : 0.0;
    const int s = std::clamp(static_cast<int>(u * k), 0, k - 1);
    slice[static_cast<std::size_t>(s)].push_back(r);
  }
  cv::Mat means0(k, dim, CV_64F), weights0(1, k, CV_64F);
  std::vector<cv::Mat> covs0;
  const Eigen::RowVectorXd all_mean = samples.colwise().mean();
  const Eigen::MatrixXd all_centered = samples.rowwise() - all_mean;
  const Eigen::MatrixXd all_cov = all_centered.transpose() * all_centered / static_cast<double>(samples.rows());
  for (int s = 0; s < k; ++s) {
    const auto& rows = slice[static_cast<std::size_t>(s)];
    Eigen::RowVectorXd mean = all_mean;
    Eigen::MatrixXd cov = all_cov;
    if (rows.size() >= 2) {
      Eigen::MatrixXd part(static_cast<Eigen::Index>(rows.size()), dim);
      for (std::size_t i = 0; i < rows.size(); ++i) part.row(static_cast<Eigen::Index>(i)) = samples.row(rows[i]);
      mean = part.colwise().mean();
      const Eigen::MatrixXd centered = part.rowwise() - mean;
      cov = centered.transpose() * centered / static_cast<double>(rows.size());
    }
    // A slice where a value stays put would start singular.
    cov += Eigen::MatrixXd::Identity(dim, dim) * (1e-6 * std::max(all_cov.trace() / dim, 1e-12));
    for (int c = 0; c < dim; ++c) means0.at<double>(s, c) = mean(c);
    covs0.push_back(to_mat(cov));
    weights0.at<double>(0, s) = std::max(static_cast<double>(rows.size()), 1.0) / static_cast<double>(samples.rows());
  }
  weights0 /= cv::sum(weights0)[0];

  cv::Ptr<cv::ml::EM> em = cv::ml::EM::create();
  em->setClustersNumber(k);
  em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_GENERIC);
  em->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, max_iterations, epsilon));
  const bool ok = em->trainE(to_mat(samples), means0, covs0, weights0);
  require(ok, fmt::format("gmr: EM did not converge on {} samples with K = {}", samples.rows(), k));

  const Eigen::MatrixXd means = from_mat(em->getMeans());
  const Eigen::MatrixXd weights = from_mat(em->getWeights());
  std::vector<cv::Mat> covs;
  em->getCovs(covs);
  std::vector<Gaussian> components;
  for (int s = 0; s < k; ++s) {
    Gaussian g;
    g.weight = weights(0, s);
    g.mean = means.row(s).transpose();
    g.covariance = from_mat(covs[static_cast<std::size_t>(s)]);
    components.push_back(std::move(g));
  }
  return Mixture(std::move(components));
}

int Mixture::dimensions() const {
  return components_.empty() ? 0 : static_cast<int>(components_.front().mean.size()) - 1;
}

Eigen::VectorXd Mixture::regress(double t) const {
  const int d = dimensions();
  require(d >= 1, "gmr: regression on an empty mixture");
  // h_k(t) ∝ w_k N(t; mu_t,k, s_tt,k), in logs so that far tails do not
  // underflow to 0 / 0.
  std::vector<double> log_h;
  log_h.reserve(components_.size());
  for (const auto& g : components_) {
    const double var = std::max(g.covariance(0, 0), 1e-300);
    const double dt = t - g.mean(0);
    log_h.push_back(std::log(std::max(g.weight, 1e-300)) - 0.5 * std::log(2 * M_PI * var) - 0.5 * dt * dt / var);
  }
  const double top = *std::max_element(log_h.begin(), log_h.end());
  double total = 0;
  for (double& v : log_h) total += (v = std::exp(v - top));
  Eigen::VectorXd out = Eigen::VectorXd::Zero(d);
  for (std::size_t i = 0; i < components_.size(); ++i) {
    const auto& g = components_[i];
    const double var = std::max(g.covariance(0, 0), 1e-300);
    // E[x | t] of component k: mu_x + S_xt / S_tt (t - mu_t).
    const Eigen::VectorXd conditional = g.mean.tail(d) + g.covariance.block(1, 0, d, 1) * ((t - g.mean(0)) / var);
    out += (log_h[i] / total) * conditional;
  }
  return out;
}

Eigen::MatrixXd Mixture::regress(const std::vector<double>& times) const {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(times.size()), dimensions());
  for (std::size_t i = 0; i < times.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = regress(times[i]).transpose();
  return out;
}

Eigen::MatrixXd resample(const std::vector<double>& time_s, const Eigen::MatrixXd& values, int count) {
  require(count >= 2, fmt::format("gmr: expected at least 2 points to resample at, found {}", count));
  require(!time_s.empty() && static_cast<Eigen::Index>(time_s.size()) == values.rows(),
          fmt::format("gmr: {} times for {} samples", time_s.size(), values.rows()));
  const double t0 = time_s.front(), span = time_s.back() - time_s.front();
  Eigen::MatrixXd out(count, values.cols() + 1);
  std::size_t j = 0;
  for (int i = 0; i < count; ++i) {
    const double u = static_cast<double>(i) / (count - 1);
    out(i, 0) = u;
    if (span <= 0) {
      out.row(i).tail(values.cols()) = values.row(0);
      continue;
    }
    const double t = t0 + u * span;
    while (j + 1 < time_s.size() && time_s[j + 1] < t) ++j;
    if (j + 1 >= time_s.size()) {
      out.row(i).tail(values.cols()) = values.row(values.rows() - 1);
      continue;
    }
    const double a = time_s[j], b = time_s[j + 1];
    const double f = b > a ? std::clamp((t - a) / (b - a), 0.0, 1.0) : 0.0;
    const auto r = static_cast<Eigen::Index>(j);
    out.row(i).tail(values.cols()) = (1 - f) * values.row(r) + f * values.row(r + 1);
  }
  return out;
}

}  // namespace cgda::gmr
