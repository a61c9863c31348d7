#include "cgda/genes.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/error.h"

namespace cgda {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
constexpr double kDeg = std::numbers::pi / 180.0;

const std::vector<std::string> kJoints = {"a", "b", "c", "d"};

GeneMap three_genes() {
  return GeneMap({{"c", 1, 0, -15, 100}, {"a", -1, 10, -15, 100}, {"b", 1, -5, 0, 50}}, kJoints,
                 {0.1, 0.2, 0.3, 45 * kDeg});
}

TEST(GeneMap, MapsGenesToJointsWithSignOffsetAndHeldValues) {
  const auto map = three_genes();
  ASSERT_EQ(map.size(), 3);
  const std::vector<double> genes = {30, 20, 40};
  const auto joints = map.to_joints(genes);
  ASSERT_EQ(joints.size(), 4u);
  EXPECT_DOUBLE_EQ(joints[2], 30 * kDeg);          // c = +gene
  EXPECT_DOUBLE_EQ(joints[0], (-20 + 10) * kDeg);  // a = -gene + 10
  EXPECT_DOUBLE_EQ(joints[1], (40 - 5) * kDeg);    // b = gene - 5
  EXPECT_DOUBLE_EQ(joints[3], 45 * kDeg);          // d held
}

// hold_deg is for the joints no gene drives, within their limits.
TEST(GeneMap, RefusesAHoldOnAGeneJointOrBeyondTheLimits) {
  const std::string genes = "[genes]\njoints = [{ joint = \"a\", lower_deg = -10.0, upper_deg = 10.0 }]\n";
  Config on_gene = Config::parse(genes + "hold_deg = { a = 5.0 }\n", "g.toml");
  try {
    GeneMap(on_gene.section("genes"), kJoints);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("g.toml:3:"), HasSubstr("key 'genes.hold_deg.a': joint 'a' is driven by gene 0")));
  }
  const std::vector<std::pair<double, double>> limits(4, {-20 * kDeg, 20 * kDeg});
  Config beyond = Config::parse(genes + "hold_deg = { c = 30.0 }\n", "g.toml");
  GeneMap map(beyond.section("genes"), kJoints);
  try {
    map.clamp_to(limits);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("key 'genes.hold_deg.c': held value 30 deg is outside joint 'c''s limits "
                                    "[-20.000, 20.000] deg"));
  }
  // An unlisted joint is held at 0: outside limits that exclude 0, an error too.
  GeneMap zero(Config::parse(genes, "g.toml").section("genes"), kJoints);
  std::vector<std::pair<double, double>> shifted = limits;
  shifted[3] = {10 * kDeg, 20 * kDeg};
  try {
    zero.clamp_to(shifted);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("joint 'd' is held at 0 deg"));
  }
  Config inside = Config::parse(genes + "hold_deg = { c = 19.0 }\n", "g.toml");
  GeneMap ok(inside.section("genes"), kJoints);
  EXPECT_TRUE(ok.clamp_to(limits).empty());
}

TEST(GeneMap, FromJointsInvertsToJointsInAnyJointOrder) {
  const auto map = three_genes();
  const std::vector<double> genes = {30, 20, 40};
  const auto joints = map.to_joints(genes);
  const Eigen::VectorXd back = map.from_joints(kJoints, joints);
  ASSERT_EQ(back.size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], genes[static_cast<std::size_t>(i)], 1e-12);
  // Perceived joints in another order, with one the map does not know.
  const std::vector<std::string> names = {"x", "d", "c", "b", "a"};
  const std::vector<double> shuffled = {9.0, joints[3], joints[2], joints[1], joints[0]};
  EXPECT_EQ(map.from_joints(names, shuffled), back);
}

TEST(GeneMap, FromJointsClampsToTheBoundsAndRejectsMissingOrNaN) {
  const auto map = three_genes();
  // b = gene - 5 with the gene in [0, 50]: b at -20 deg is gene -15, clamped to 0.
  auto joints = map.to_joints(std::vector<double>{30, 20, 40});
  joints[1] = -20 * kDeg;
  EXPECT_EQ(map.from_joints(kJoints, joints)[2], 0.0);
  try {
    map.from_joints({"a", "b", "d", "e"}, joints);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'c'"));
  }
  joints[0] = std::nan("");
  EXPECT_THROW(map.from_joints(kJoints, joints), Error);
  EXPECT_THROW(map.from_joints({"a", "b"}, joints), Error);  // names and positions differ in size
}

TEST(GeneMap, BoundsAreThePerGeneDegrees) {
  const auto b = three_genes().bounds();
  EXPECT_EQ(b.lower[0], -15);
  EXPECT_EQ(b.upper[0], 100);
  EXPECT_EQ(b.lower[2], 0);
  EXPECT_EQ(b.upper[2], 50);
}

TEST(GeneMap, ClampsBoundsToJointLimitsWithAWarning) {
  auto map = three_genes();
  // c limited to [-10, 70] deg; a (sign -1, offset 10) limited to [-90, 90] -> genes in [-80, 100]
  std::vector<std::pair<double, double>> limits = {
      {-90 * kDeg, 90 * kDeg}, {-3, 3}, {-10 * kDeg, 70 * kDeg}, {-3, 3}};
  const auto warnings = map.clamp_to(limits);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("joint 'c'"));
  EXPECT_NEAR(map.bounds().lower[0], -10, 1e-9);
  EXPECT_NEAR(map.bounds().upper[0], 70, 1e-9);
  EXPECT_EQ(map.bounds().lower[1], -15);
  EXPECT_EQ(map.bounds().upper[1], 100);
}

// Bounds within 1e-6 deg of a joint's limit (TEO's limits in radians are
// 70.00000000002 deg and the like) are that limit, exactly and silently;
// bounds that move further are narrowed with a warning.
TEST(GeneMap, BoundsAtTheLimitsWithinATolerancePassSilently) {
  const double limit_rad = 1.2217304764;  // TEO's r_shoulder_roll: 70.00000000002 deg
  const double limit_deg = limit_rad / kDeg;
  ASSERT_GT(limit_deg, 70.0);
  auto map = GeneMap({{"a", 1, 0, -15, 70}, {"b", -1, 0, -70, 15}}, {"a", "b"}, {0.0, 0.0});
  EXPECT_TRUE(map.clamp_to({{-15.000000000004 * kDeg, limit_rad}, {-limit_rad, 70 * kDeg}}).empty());
  EXPECT_EQ(map.bounds().upper[0], limit_deg);  // the limit itself, as when narrowed from above
  EXPECT_NEAR(map.bounds().lower[1], -70.0, 1e-12);
  auto wide = GeneMap({{"a", 1, 0, -15, 100}}, {"a"}, {0.0});
  const auto warnings = wide.clamp_to({{-15 * kDeg, limit_rad}});
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("clamped"));
  EXPECT_EQ(wide.bounds().upper[0], limit_deg);
}

TEST(GeneMap, BoundsOutsideTheLimitsAreAnError) {
  auto map = GeneMap({{"a", 1, 0, 50, 100}}, {"a"}, {0.0});
  try {
    map.clamp_to({{-10 * kDeg, 10 * kDeg}});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("outside the joint's limits"));
    EXPECT_THAT(e.what(), HasSubstr("'a'"));
  }
}

TEST(GeneMap, RejectsUnknownJointsWrongSizesAndNaN) {
  EXPECT_THROW(GeneMap({{"zz", 1, 0, -15, 100}}, kJoints, {0, 0, 0, 0}), Error);
  EXPECT_THROW(GeneMap({{"a", 1, 0, 10, 5}}, kJoints, {0, 0, 0, 0}), Error);
  const auto map = three_genes();
  const std::vector<double> two = {1, 2};
  EXPECT_THROW(map.to_joints(two), Error);
  const std::vector<double> nan = {1, std::nan(""), 3};
  EXPECT_THROW(map.to_joints(nan), Error);
}

TEST(GeneMap, ReadsItsConfigTable) {
  auto config = Config::parse(R"(
[genes]
joints = [ { joint = "b", sign = -1.0, lower_deg = -15.0, upper_deg = 100.0 }, { joint = "d" } ]
hold_deg = { a = 45.0 }
)", "genes.toml");
  const GeneMap map(config.section("genes"), kJoints);
  ASSERT_EQ(map.size(), 2);
  const std::vector<double> genes = {10, 20};
  const auto joints = map.to_joints(genes);
  EXPECT_DOUBLE_EQ(joints[0], 45 * kDeg);
  EXPECT_DOUBLE_EQ(joints[1], -10 * kDeg);
  EXPECT_DOUBLE_EQ(joints[3], 20 * kDeg);
  EXPECT_NO_THROW(config.check_all_used());
}

TEST(GeneMap, ConfigErrorsNameTheKeyAndTheJoints) {
  auto config = Config::parse("[genes]\njoints = [ { joint = \"elbow\" } ]\n", "genes.toml");
  try {
    GeneMap map(config.section("genes"), kJoints);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("genes.toml:2"));
    EXPECT_THAT(e.what(), HasSubstr("'elbow'"));
    EXPECT_THAT(e.what(), HasSubstr("a, b, c, d"));
  }
  auto sign = Config::parse("[genes]\njoints = [ { joint = \"a\", sign = 2.0 } ]\n", "genes.toml");
  EXPECT_THROW(GeneMap(sign.section("genes"), kJoints), Error);
}

}  // namespace
}  // namespace cgda
