// cgda-recognize: DTW discrepancy of an observed feature trajectory against an
// action model (docs/algorithms.md §3, paper eq. 3).
#include <algorithm>
#include <charconv>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli.h"
#include "cgda/action_model.h"
#include "cgda/error.h"
#include "cgda/recognition.h"

namespace {

// "1,1,1,300" -> {1, 1, 1, 300}; "" -> {} (all 1). Positivity is checked by the library.
std::vector<double> parse_scales(const std::string& list) {
  std::vector<double> scales;
  if (list.empty()) return scales;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string token = list.substr(start, comma - start);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    cgda::require(!token.empty() && ec == std::errc{} && ptr == token.data() + token.size(),
                  "--scales '" + cgda::cli::excerpt(list) + "': scale " + std::to_string(scales.size() + 1) +
                      ": expected a number, found '" + cgda::cli::excerpt(token) + "'");
    scales.push_back(v);
    if (comma == list.size()) return scales;
    start = comma + 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Prints the discrepancy between an observed feature trajectory and an action model: DTW with\n"
      "steps (i-1,j), (i,j-1), (i-1,j-1) and no window (docs/algorithms.md §3, paper eq. 3). In independent mode\n"
      "(the paper's) one scalar DTW a feature with cost |o - x| / s_i, summed over features; in\n"
      "multivariate mode one DTW with cost sqrt(sum_i ((o_i - x_i) / s_i)^2).",
      "cgda-recognize"};
  cgda::cli::setup(app, "cgda-recognize");
  std::string model_file;
  std::string observed_file;
  std::string mode_name = "independent";
  std::string scales_list;
  app.add_option("--model", model_file, "Action model file (as written by cgda-generalize)")->required();
  app.add_option("--observed", observed_file,
                 "Observed trajectory, in the model file format: one row per observation, one column "
                 "per feature")
      ->required();
  app.add_option("--mode", mode_name, "independent (default) or multivariate")
      ->check(CLI::IsMember({"independent", "multivariate"}));
  app.add_option("--scales", scales_list,
                 "One positive scale a feature, comma-separated (default: all 1); differences are "
                 "divided by it (the reference iron action: 1,1,1,300)");
  app.footer("Output: the discrepancy on stdout, printed so that it reads back as the same double.\n"
             "Exit status 0 on success; on bad input, 1 and a message naming the file and line.\n");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;

  try {
    const std::vector<double> scales = parse_scales(scales_list);
    const cgda::ActionModel model = cgda::read_action_model(model_file);
    const cgda::ActionModel observed = cgda::read_action_model(observed_file);
    cgda::require(observed.m() == model.m(), observed_file + ": " + std::to_string(observed.m()) +
                                                 " feature columns; expected " + std::to_string(model.m()) +
                                                 " as in the model " + model_file);
    cgda::require(scales.empty() || static_cast<int>(scales.size()) == model.m(),
                  "--scales: " + std::to_string(scales.size()) + " scales given for " +
                      std::to_string(model.m()) + " features in " + model_file +
                      "; expected one a feature");
    const Eigen::VectorXd s = Eigen::Map<const Eigen::VectorXd>(scales.data(), static_cast<Eigen::Index>(scales.size()));
    const cgda::DtwMode mode = mode_name == "multivariate" ? cgda::DtwMode::multivariate : cgda::DtwMode::independent;
    const double d = cgda::discrepancy(observed.goals, model.goals, s, mode);
    char buf[64];
    const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), d);
    cgda::require(ec == std::errc{}, "cannot format the discrepancy");
    std::cout << std::string(buf, ptr) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "cgda-recognize: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
