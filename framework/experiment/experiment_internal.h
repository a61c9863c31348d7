// What the experiment's runs, table and plots share: how they name
// features, strategies and seeds, and the mean ± sd of a column.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cgda/experiment.h"

namespace cgda::experiment::internal {

// The values of one column over the runs, and the runs without one (no
// motor execution: no discrepancy), never averaged in as NaN.
struct Stat {
  std::vector<double> values;
  int missing = 0;
  void add(std::optional<double> v);
  double mean() const;
  double sd() const;  // the sample standard deviation, as the paper's "± sd"
};

int feature_index(const std::vector<std::string>& names, const std::string& name);
std::string join(const std::vector<std::string>& items, const char* sep = ", ");

// The features the tables and the intervention plot show: those asked
// (each must be the action's; `what` names the config), else all of the
// action's, in order.
std::vector<std::string> shown_features(const std::vector<std::string>& asked, const std::vector<std::string>& names,
                                        const std::filesystem::path& what);

// A column or axis label: the feature's name and, when the action gives
// one ([action] units), its unit.
std::string labelled(const std::string& name, const std::string& unit);

// How tables and legends name a strategy plugin: "oet" -> "OET".
std::string display_name(const std::string& plugin);

// "seed 1" or "seeds 1–20".
std::string seed_range(std::uint64_t first, int repetitions);

// The plan's strategies that finished a run: the table's rows, the plots'
// series, in the plan's order.
std::vector<std::string> tabulated(const Plan& plan, const Outcome& outcome);

}  // namespace cgda::experiment::internal
