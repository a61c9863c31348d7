#include "cgda/genes.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/error.h"

namespace cgda {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Bounds this close to a joint's limit [deg] are the limit (no warning).
constexpr double kLimitToleranceDeg = 1e-6;

int index_of(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::string joined(const std::vector<std::string>& names) {
  return fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

GeneMap::GeneMap(const Config& config, const std::vector<std::string>& joint_names) {
  std::vector<GeneJoint> genes;
  const auto tables = config.get_tables("joints");
  if (tables.empty()) config.fail("joints", "expected at least one gene joint, found an empty list");
  for (const auto& t : tables) {
    GeneJoint g;
    g.joint = t.get_string("joint");
    if (index_of(joint_names, g.joint) < 0)
      t.fail("joint", fmt::format("no joint named '{}' in the model; joints: {}", g.joint, joined(joint_names)));
    g.sign = t.get_number("sign", 1.0);
    if (g.sign != 1.0 && g.sign != -1.0) t.fail("sign", fmt::format("expected 1 or -1, found {}", g.sign));
    g.offset_deg = t.get_number("offset_deg", 0.0, -360.0, 360.0);
    g.lower_deg = t.get_number("lower_deg", -15.0, -360.0, 360.0);
    g.upper_deg = t.get_number("upper_deg", 100.0, -360.0, 360.0);
    if (!(g.lower_deg < g.upper_deg))
      t.fail("upper_deg", fmt::format("expected upper_deg > lower_deg = {}, found {}", g.lower_deg, g.upper_deg));
    for (const auto& other : genes)
      if (other.joint == g.joint) t.fail("joint", fmt::format("joint '{}' is driven by two genes", g.joint));
    genes.push_back(g);
  }
  std::vector<double> hold(joint_names.size(), 0.0);
  std::vector<std::string> where(joint_names.size());
  if (const auto held = config.optional_section("hold_deg")) {
    for (const auto& name : held->keys()) {
      const int j = index_of(joint_names, name);
      if (j < 0) held->fail(name, fmt::format("no joint named '{}' in the model; joints: {}", name, joined(joint_names)));
      // A gene sets this joint every move: a hold would be silently ignored.
      for (std::size_t i = 0; i < genes.size(); ++i)
        if (genes[i].joint == name)
          held->fail(name, fmt::format("joint '{}' is driven by gene {} (genes.joints[{}]); hold_deg is for the "
                                       "joints no gene drives",
                                       name, i, i));
      hold[static_cast<std::size_t>(j)] = held->get_number(name, 0.0, -360.0, 360.0) * kDegToRad;
      where[static_cast<std::size_t>(j)] = held->where(name);
    }
  }
  *this = GeneMap(std::move(genes), joint_names, std::move(hold));
  hold_where_ = std::move(where);
}

GeneMap::GeneMap(std::vector<GeneJoint> genes, std::vector<std::string> joint_names,
                 std::vector<double> hold_rad)
    : genes_(std::move(genes)), joint_names_(std::move(joint_names)), hold_rad_(std::move(hold_rad)) {
  require(hold_rad_.size() == joint_names_.size(),
          fmt::format("gene map: {} held values for {} joints", hold_rad_.size(), joint_names_.size()));
  for (const auto& g : genes_) {
    const int j = index_of(joint_names_, g.joint);
    require(j >= 0, fmt::format("gene map: no joint named '{}'; joints: {}", g.joint, joined(joint_names_)));
    require(g.lower_deg < g.upper_deg && std::isfinite(g.lower_deg) && std::isfinite(g.upper_deg),
            fmt::format("gene map: joint '{}': bounds [{}, {}] are not an interval", g.joint, g.lower_deg,
                        g.upper_deg));
    index_.push_back(j);
  }
}

std::vector<std::string> GeneMap::clamp_to(const std::vector<std::pair<double, double>>& limits_rad) {
  require(limits_rad.size() == joint_names_.size(),
          fmt::format("gene map: {} joint limits for {} joints", limits_rad.size(), joint_names_.size()));
  // Held joints first: a held value is commanded as it is, never clamped.
  const double tol_rad = kLimitToleranceDeg * kDegToRad;
  for (std::size_t j = 0; j < joint_names_.size(); ++j) {
    if (std::find(index_.begin(), index_.end(), static_cast<int>(j)) != index_.end()) continue;  // a gene's
    const auto [lo_rad, hi_rad] = limits_rad[j];
    if (hold_rad_[j] >= lo_rad - tol_rad && hold_rad_[j] <= hi_rad + tol_rad) continue;
    const std::string limits =
        fmt::format("outside joint '{}''s limits [{:.3f}, {:.3f}] deg", joint_names_[j], lo_rad / kDegToRad,
                    hi_rad / kDegToRad);
    if (j < hold_where_.size() && !hold_where_[j].empty())
      throw Error(fmt::format("{}: held value {:g} deg is {}", hold_where_[j], hold_rad_[j] / kDegToRad, limits));
    throw Error(fmt::format("joint '{}' is held at {:g} deg (no gene drives it, no hold_deg names it), {}; give it a "
                            "genes.hold_deg within its limits",
                            joint_names_[j], hold_rad_[j] / kDegToRad, limits));
  }
  std::vector<std::string> warnings;
  for (std::size_t i = 0; i < genes_.size(); ++i) {
    auto& g = genes_[i];
    const auto [lo_rad, hi_rad] = limits_rad[static_cast<std::size_t>(index_[i])];
    // joint = sign * gene + offset  =>  gene = sign * (joint - offset)
    double a = g.sign * (lo_rad / kDegToRad - g.offset_deg);
    double b = g.sign * (hi_rad / kDegToRad - g.offset_deg);
    if (a > b) std::swap(a, b);
    // A bound within kLimitToleranceDeg of the joint's limit is that limit
    // (a config writes 70 for a limit of 1.2217304764 rad = 70.00000000002
    // deg): it is narrowed (or widened) to it without a word.
    double lower = std::max(g.lower_deg, a), upper = std::min(g.upper_deg, b);
    if (std::abs(g.lower_deg - a) <= kLimitToleranceDeg) lower = a;
    if (std::abs(g.upper_deg - b) <= kLimitToleranceDeg) upper = b;
    if (!(lower < upper))
      throw Error(fmt::format("gene {} (joint '{}'): bounds [{}, {}] deg lie outside the joint's limits, which allow "
                              "genes in [{:.3f}, {:.3f}] deg",
                              i, g.joint, g.lower_deg, g.upper_deg, a, b));
    if (std::abs(lower - g.lower_deg) > kLimitToleranceDeg || std::abs(upper - g.upper_deg) > kLimitToleranceDeg)
      warnings.push_back(fmt::format("gene {} (joint '{}'): bounds [{}, {}] deg clamped to [{:.3f}, {:.3f}] deg, the "
                                     "joint's limits",
                                     i, g.joint, g.lower_deg, g.upper_deg, lower, upper));
    g.lower_deg = lower;
    g.upper_deg = upper;
  }
  return warnings;
}

Bounds GeneMap::bounds() const {
  Bounds b{Eigen::VectorXd(size()), Eigen::VectorXd(size())};
  for (int i = 0; i < size(); ++i) {
    b.lower[i] = genes_[static_cast<std::size_t>(i)].lower_deg;
    b.upper[i] = genes_[static_cast<std::size_t>(i)].upper_deg;
  }
  return b;
}

void GeneMap::to_joints(std::span<const double> genes_deg, std::span<double> joints_rad) const {
  // Every mental evaluation passes here: messages are made only on failure.
  if (genes_deg.size() != genes_.size())
    throw Error(fmt::format("gene map: expected {} genes, found {}", genes_.size(), genes_deg.size()));
  if (joints_rad.size() != joint_names_.size())
    throw Error(fmt::format("gene map: expected {} joints, found {}", joint_names_.size(), joints_rad.size()));
  std::copy(hold_rad_.begin(), hold_rad_.end(), joints_rad.begin());
  for (std::size_t i = 0; i < genes_.size(); ++i) {
    const double gene = genes_deg[i];
    if (!std::isfinite(gene)) throw Error(fmt::format("gene {} (joint '{}') is not finite", i, genes_[i].joint));
    joints_rad[static_cast<std::size_t>(index_[i])] = (genes_[i].sign * gene + genes_[i].offset_deg) * kDegToRad;
  }
}

std::vector<double> GeneMap::to_joints(std::span<const double> genes_deg) const {
  std::vector<double> joints(joint_names_.size());
  to_joints(genes_deg, joints);
  return joints;
}

Eigen::VectorXd GeneMap::from_joints(const std::vector<std::string>& names,
                                     std::span<const double> joints_rad) const {
  require(joints_rad.size() == names.size(),
          fmt::format("gene map: {} joint names for {} joint positions", names.size(), joints_rad.size()));
  Eigen::VectorXd genes(static_cast<Eigen::Index>(genes_.size()));
  for (std::size_t i = 0; i < genes_.size(); ++i) {
    const auto it = std::find(names.begin(), names.end(), genes_[i].joint);
    require(it != names.end(), fmt::format("gene map: no position for joint '{}' (gene {})", genes_[i].joint, i));
    const double joint = joints_rad[static_cast<std::size_t>(it - names.begin())];
    require(std::isfinite(joint), fmt::format("gene map: the position of joint '{}' is not finite", genes_[i].joint));
    const double gene = (joint / kDegToRad - genes_[i].offset_deg) / genes_[i].sign;
    genes[static_cast<Eigen::Index>(i)] = std::clamp(gene, genes_[i].lower_deg, genes_[i].upper_deg);
  }
  return genes;
}

}  // namespace cgda
