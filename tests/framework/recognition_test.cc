// Recognition by DTW (docs/algorithms.md §3, paper eq. 3), point distance and localization (eq. 5).
#include "cgda/recognition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "test_files.h"

namespace cgda {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using test::error_of;

Eigen::MatrixXd column(std::initializer_list<double> values) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index r = 0;
  for (double v : values) m(r++, 0) = v;
  return m;
}

Eigen::MatrixXd rows2(std::initializer_list<std::pair<double, double>> values) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), 2);
  Eigen::Index r = 0;
  for (const auto& [a, b] : values) {
    m(r, 0) = a;
    m(r, 1) = b;
    ++r;
  }
  return m;
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// A textbook DTW with the full (n'+1) x (n+1) matrix and an infinite border,
// written independently of the library's rolling-row version.
double full_matrix_dtw(const Eigen::MatrixXd& o, const Eigen::MatrixXd& x, const Eigen::VectorXd& s, bool multi) {
  auto scale = [&](Eigen::Index i) { return s.size() == 0 ? 1.0 : s[i]; };
  auto run = [&](auto cost) {
    const Eigen::Index a = o.rows(), b = x.rows();
    std::vector<std::vector<double>> d(static_cast<std::size_t>(a + 1),
                                       std::vector<double>(static_cast<std::size_t>(b + 1), kInf));
    d[0][0] = 0;
    for (Eigen::Index r = 1; r <= a; ++r) {
      for (Eigen::Index c = 1; c <= b; ++c) {
        d[r][c] = cost(r - 1, c - 1) + std::min({d[r - 1][c], d[r][c - 1], d[r - 1][c - 1]});
      }
    }
    return d[a][b];
  };
  if (multi) {
    return run([&](Eigen::Index r, Eigen::Index c) {
      double sum = 0;
      for (Eigen::Index i = 0; i < o.cols(); ++i) sum += std::pow((o(r, i) - x(c, i)) / scale(i), 2);
      return std::sqrt(sum);
    });
  }
  double total = 0;
  for (Eigen::Index i = 0; i < o.cols(); ++i) {
    total += run([&](Eigen::Index r, Eigen::Index c) { return std::abs(o(r, i) - x(c, i)) / scale(i); });
  }
  return total;
}

// ---------------------------------------------------------------- DTW

TEST(Discrepancy, IdenticalSeriesIsZero) {
  const Eigen::MatrixXd x = rows2({{0, 1}, {1, 3}, {2, 5}, {4, 4}});
  EXPECT_EQ(discrepancy(x, x), 0.0);
  EXPECT_EQ(discrepancy(x, x, {}, DtwMode::multivariate), 0.0);
}

TEST(Discrepancy, TimeWarpedCopyIsZero) {
  // Repeating samples (a slower execution) costs nothing: that is what DTW is for.
  EXPECT_EQ(discrepancy(column({0, 0, 1, 2, 2, 2, 3}), column({0, 1, 2, 3})), 0.0);
  // 0 against goals 0 and 1, then 3 against goals 2 and 3: 0 + 1 + 1 + 0.
  EXPECT_EQ(discrepancy(column({0, 3}), column({0, 1, 2, 3})), 2.0);
}

TEST(Discrepancy, ShiftedSeries) {
  // O = X + 1, X = (0, 1, 2). Local costs |o - x|:
  //        x=0 x=1 x=2
  //   o=1   1   0   1
  //   o=2   2   1   0
  //   o=3   3   2   1
  // Accumulated: row 0: 1 1 2; row 1: 3 2 1; row 2: 6 4 2 -> 2.
  EXPECT_EQ(discrepancy(column({1, 2, 3}), column({0, 1, 2})), 2.0);
  EXPECT_EQ(discrepancy(column({0, 1, 2}), column({1, 2, 3})), 2.0);  // symmetric here
}

TEST(Discrepancy, TwoByThreeByHand) {
  // O = (1, 4), X = (2, 3, 5). Costs: o=1: 1 2 4; o=4: 2 1 1.
  // Row 0: 1 3 7. Row 1: D(1,0) = 2+1 = 3; D(1,1) = 1+min(3,3,1) = 2; D(1,2) = 1+min(7,2,3) = 3.
  EXPECT_EQ(discrepancy(column({1, 4}), column({2, 3, 5})), 3.0);
  // Transposed problem (3 observations, 2 goals) has the same optimal path cost.
  EXPECT_EQ(discrepancy(column({2, 3, 5}), column({1, 4})), 3.0);
}

TEST(Discrepancy, ScalesDivideTheDifferences) {
  // Feature b is 10 x feature a in both series: unscaled it costs 10 x as much.
  const Eigen::MatrixXd o = rows2({{1, 10}, {4, 40}});
  const Eigen::MatrixXd x = rows2({{2, 20}, {3, 30}, {5, 50}});
  EXPECT_EQ(discrepancy(o, x), 3.0 + 30.0);
  EXPECT_EQ(discrepancy(o, x, Eigen::Vector2d(1, 10)), 3.0 + 3.0);
  EXPECT_EQ(discrepancy(o, x, Eigen::Vector2d(2, 10)), 1.5 + 3.0);
  // Multivariate: every local cost is |da| * sqrt(1 + 10^2) (or sqrt(2) scaled).
  EXPECT_DOUBLE_EQ(discrepancy(o, x, {}, DtwMode::multivariate), 3.0 * std::sqrt(101.0));
  EXPECT_DOUBLE_EQ(discrepancy(o, x, Eigen::Vector2d(1, 10), DtwMode::multivariate), 3.0 * std::sqrt(2.0));
}

TEST(Discrepancy, MultivariateDiffersFromIndependent) {
  // O = ((0,0), (3,4)), X = ((3,4), (0,0)).
  // Multivariate costs [[5,0],[0,5]] -> D = 5 5 / 5 10 -> 10.
  // Independent: feature a costs [[3,0],[0,3]] -> 6; feature b [[4,0],[0,4]] -> 8; sum 14.
  const Eigen::MatrixXd o = rows2({{0, 0}, {3, 4}});
  const Eigen::MatrixXd x = rows2({{3, 4}, {0, 0}});
  EXPECT_EQ(discrepancy(o, x, {}, DtwMode::multivariate), 10.0);
  EXPECT_EQ(discrepancy(o, x, {}, DtwMode::independent), 14.0);
}

TEST(Discrepancy, SinglePoints) {
  EXPECT_EQ(discrepancy(column({2}), column({5})), 3.0);
  EXPECT_EQ(discrepancy(column({2}), column({5, 1, 2})), 3.0 + 1.0 + 0.0);  // one row: every goal is visited
}

TEST(Discrepancy, MatchesAFullMatrixDtwOnRandomSeries) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-50, 50);
  std::uniform_int_distribution<int> len(1, 25), width(1, 4);
  for (int trial = 0; trial < 200; ++trial) {
    const int m = width(rng);
    Eigen::MatrixXd o(len(rng), m), x(len(rng), m);
    for (Eigen::Index k = 0; k < o.size(); ++k) o(k) = value(rng);
    for (Eigen::Index k = 0; k < x.size(); ++k) x(k) = value(rng);
    Eigen::VectorXd s;
    if (trial % 2 == 1) {
      s.resize(m);
      for (int i = 0; i < m; ++i) s[i] = 0.1 + std::abs(value(rng));
    }
    for (bool multi : {false, true}) {
      const double expected = full_matrix_dtw(o, x, s, multi);
      const double got = discrepancy(o, x, s, multi ? DtwMode::multivariate : DtwMode::independent);
      EXPECT_NEAR(got, expected, 1e-9 * std::max(1.0, expected)) << "trial " << trial << " multi " << multi;
    }
  }
}

TEST(Discrepancy, RejectsBadInput) {
  const Eigen::MatrixXd x = rows2({{1, 2}, {3, 4}});
  EXPECT_THAT(error_of([&] { discrepancy(column({1, 2}), x); }),
              HasSubstr("observed trajectory has 1 features, the goals have 2"));
  EXPECT_THAT(error_of([&] { discrepancy(Eigen::MatrixXd(0, 2), x); }), HasSubstr("has no rows"));
  EXPECT_THAT(error_of([&] { discrepancy(x, Eigen::MatrixXd(0, 2)); }), HasSubstr("at least one goal"));
  EXPECT_THAT(error_of([&] { discrepancy(x, x, Eigen::Vector3d(1, 1, 1)); }),
              HasSubstr("3 scales for 2 features"));
  EXPECT_THAT(error_of([&] { discrepancy(x, x, Eigen::Vector2d(1, 0)); }),
              HasSubstr("scale 1 is 0; expected a positive finite number"));
  EXPECT_THAT(error_of([&] { discrepancy(x, x, Eigen::Vector2d(-2, 1)); }), HasSubstr("scale 0 is -2"));
  EXPECT_THAT(error_of([&] { discrepancy(x, x, Eigen::Vector2d(1, kNaN)); }), HasSubstr("scale 1 is nan"));
  Eigen::MatrixXd bad = x;
  bad(1, 0) = kNaN;
  EXPECT_THAT(error_of([&] { discrepancy(bad, x); }), HasSubstr("observed row 1, feature 0 is nan"));
  EXPECT_THAT(error_of([&] { discrepancy(x, bad, {}, DtwMode::multivariate); }),
              HasSubstr("goal row 1, feature 0 is nan"));
  // A NaN or inf anywhere, not only on the optimal path, is found.
  Eigen::MatrixXd long_series = column({0, 1, 2, 3, 4, 5});
  long_series(2, 0) = kNaN;
  EXPECT_THAT(error_of([&] { discrepancy(long_series, column({0, 5})); }), HasSubstr("observed row 2, feature 0 is nan"));
  EXPECT_THAT(error_of([&] { discrepancy(column({0, 5}), long_series, {}, DtwMode::multivariate); }),
              HasSubstr("goal row 2, feature 0 is nan"));
  long_series(2, 0) = kInf;
  EXPECT_THAT(error_of([&] { discrepancy(column({0, 5}), long_series); }), HasSubstr("goal row 2, feature 0 is inf"));
  bad(1, 0) = kInf;
  EXPECT_THAT(error_of([&] { discrepancy(x, bad); }), HasSubstr("goal row 1, feature 0 is inf"));
  EXPECT_THAT(error_of([] { discrepancy(column({1e308, -1e308}), column({-1e308, 1e308})); }),
              HasSubstr("overflowed"));
}

// ---------------------------------------------------------------- point distance

TEST(PointDistance, ScaledEuclidean) {
  EXPECT_EQ(point_distance(Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 4)), 5.0);
  EXPECT_EQ(point_distance(Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 400), Eigen::Vector2d(1, 100)), 5.0);
  EXPECT_EQ(point_distance(Eigen::VectorXd::Constant(1, 7), Eigen::VectorXd::Constant(1, 7)), 0.0);
  // The reference iron scales: 30 N of force error weighs like 0.1 m of position error.
  const Eigen::Vector4d scales(1, 1, 1, 300);
  EXPECT_DOUBLE_EQ(point_distance(Eigen::Vector4d(0.1, 0, 0, 0), Eigen::Vector4d::Zero(), scales),
                   point_distance(Eigen::Vector4d(0, 0, 0, 30), Eigen::Vector4d::Zero(), scales));
}

// l1, the paper's candidate fitness: the sum of the scaled |differences|,
// which is the recognition (independent DTW) of a one-point trajectory.
TEST(PointDistance, L1IsTheRecognitionOfOnePoint) {
  const Eigen::Vector3d o(1, 2, 3), x(0, 4, 3), s(1, 2, 1);
  EXPECT_EQ(point_distance(o, x, s, PointMetric::l1), 2.0);  // |1|/1 + |-2|/2 + 0
  EXPECT_DOUBLE_EQ(point_distance(o, x, s, PointMetric::l2), std::sqrt(2.0));
  EXPECT_EQ(point_distance(o, x, s), point_distance(o, x, s, PointMetric::l2));  // l2 unless asked
  const Eigen::Vector4d scales(1, 1, 1, 300), a(0.31, -0.2, 0.9, 12), b(0.35, -0.25, 0.82, -18);
  EXPECT_NEAR(point_distance(a, b, scales, PointMetric::l1),
              discrepancy(a.transpose(), b.transpose(), scales, DtwMode::independent), 1e-15);
  // One feature: the same number either way (paint).
  EXPECT_EQ(point_distance(Eigen::VectorXd::Constant(1, 3), Eigen::VectorXd::Constant(1, 7.5), {}, PointMetric::l1),
            point_distance(Eigen::VectorXd::Constant(1, 3), Eigen::VectorXd::Constant(1, 7.5)));
}

TEST(PointDistance, RejectsBadInput) {
  EXPECT_THAT(error_of([] { point_distance(Eigen::Vector2d(0, 0), Eigen::Vector3d(0, 0, 0)); }),
              HasSubstr("the observation has 2 features, the goal 3"));
  EXPECT_THAT(error_of([] { point_distance(Eigen::VectorXd(), Eigen::VectorXd()); }),
              HasSubstr("at least one feature"));
  EXPECT_THAT(error_of([] { point_distance(Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 1, 1)); }),
              HasSubstr("3 scales for 2 features"));
  EXPECT_THAT(error_of([] { point_distance(Eigen::Vector2d(0, kNaN), Eigen::Vector2d(0, 0)); }),
              HasSubstr("observation feature 1 is nan"));
  EXPECT_THAT(error_of([] { point_distance(Eigen::Vector2d(0, 0), Eigen::Vector2d(kInf, 0)); }),
              HasSubstr("goal feature 0 is inf"));
}

// ---------------------------------------------------------------- localization

TEST(Localize, ArgminFromTheStart) {
  const Eigen::MatrixXd goals = column({0, 10, 20, 30, 40});
  EXPECT_EQ(localize(Eigen::VectorXd::Constant(1, 21), goals), 2);
  EXPECT_EQ(localize(Eigen::VectorXd::Constant(1, -5), goals), 0);
  EXPECT_EQ(localize(Eigen::VectorXd::Constant(1, 99), goals), 4);
}

TEST(Localize, TiesGoToTheLowerIndex) {
  const Eigen::MatrixXd goals = column({0, 1, 2, 1, 0});
  EXPECT_EQ(localize(Eigen::VectorXd::Constant(1, 1), goals), 1);  // goals 1 and 3 tie
  EXPECT_EQ(localize(Eigen::VectorXd::Constant(1, 0), goals), 0);  // goals 0 and 4 tie
  EXPECT_EQ(localize(Eigen::VectorXd::Constant(1, 1.5), goals), 1);  // 1, 2 and 3 tie at 0.5
}

TEST(Localize, SearchesOnlyFromThePreviousGoal) {
  const Eigen::MatrixXd goals = column({0, 1, 2, 1, 0});
  EXPECT_EQ(localize(Eigen::VectorXd::Constant(1, 1), goals, {}, 2), 3);
  EXPECT_EQ(localize(Eigen::VectorXd::Constant(1, 0), goals, {}, 1), 4);
  EXPECT_EQ(localize(Eigen::VectorXd::Constant(1, 9), goals, {}, 4), 4);
}

TEST(Localize, Window) {
  const Eigen::MatrixXd goals = column({0, 1, 2, 3, 4, 5});
  const Eigen::VectorXd p = Eigen::VectorXd::Constant(1, 4);
  EXPECT_EQ(localize(p, goals, {}, 0, 0), 0);  // only goal 0 is a candidate
  EXPECT_EQ(localize(p, goals, {}, 0, 2), 2);  // [0, 2]
  EXPECT_EQ(localize(p, goals, {}, 1, 2), 3);  // [1, 3]
  EXPECT_EQ(localize(p, goals, {}, 3, 5), 4);  // clipped at n-1
  EXPECT_EQ(localize(p, goals, {}, 5, 0), 5);
  EXPECT_EQ(localize(p, goals, {}, 2, std::numeric_limits<int>::max()), 4);  // no overflow
}

TEST(Localize, UsesTheScaledDistance) {
  // In raw units the second feature dominates and goal 1 is nearer; scaled
  // down by 1000 it hardly counts and the first feature picks goal 0.
  const Eigen::MatrixXd goals = rows2({{0, 0}, {3, 100}});
  const Eigen::Vector2d q(1, 90);
  EXPECT_EQ(localize(q, goals), 1);
  EXPECT_EQ(localize(q, goals, Eigen::Vector2d(1, 1000)), 0);
}

TEST(Localize, RejectsBadInput) {
  const Eigen::MatrixXd goals = column({0, 1, 2});
  const Eigen::VectorXd p = Eigen::VectorXd::Constant(1, 1);
  EXPECT_THAT(error_of([&] { localize(p, goals, {}, 3); }), HasSubstr("from = 3; expected a goal index in [0, 2]"));
  EXPECT_THAT(error_of([&] { localize(p, goals, {}, -1); }), HasSubstr("from = -1"));
  EXPECT_THAT(error_of([&] { localize(p, goals, {}, 0, -1); }), HasSubstr("window = -1; expected >= 0"));
  EXPECT_THAT(error_of([&] { localize(Eigen::Vector2d(1, 1), goals); }),
              HasSubstr("the perception has 2 features, the goals 1"));
  EXPECT_THAT(error_of([&] { localize(p, Eigen::MatrixXd(0, 1)); }), HasSubstr("at least one goal"));
  EXPECT_THAT(error_of([&] { localize(p, goals, Eigen::VectorXd::Constant(1, 0)); }), HasSubstr("scale 0 is 0"));
  EXPECT_THAT(error_of([&] { localize(Eigen::VectorXd::Constant(1, kNaN), goals); }),
              HasSubstr("perception feature 0 is nan"));
  Eigen::MatrixXd bad = goals;
  bad(2, 0) = kNaN;
  EXPECT_THAT(error_of([&] { localize(p, bad); }), HasSubstr("goal row 2, feature 0 is nan"));
  // A NaN outside the searched window is not looked at.
  EXPECT_EQ(localize(p, bad, {}, 0, 1), 1);
}

}  // namespace
}  // namespace cgda
