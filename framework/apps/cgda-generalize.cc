// cgda-generalize: demonstrations -> action model file (docs/algorithms.md §2, paper eq. 1–2).
#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli.h"
#include "cgda/action_model.h"
#include "cgda/atomic_file.h"
#include "cgda/error.h"

namespace {

std::string shortest(double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  return ec == std::errc{} ? std::string(buf, ptr) : std::string("?");
}

// "a,b,c" -> {"a", "b", "c"}; "" -> {} (no names). Empty names are errors.
std::vector<std::string> split_names(const std::string& list) {
  std::vector<std::string> names;
  if (list.empty()) return names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    names.push_back(list.substr(start, comma - start));
    cgda::require(!names.back().empty(), "--names '" + list + "': name " + std::to_string(names.size()) +
                                             " is empty; expected comma-separated names");
    if (comma == list.size()) return names;
    start = comma + 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Generalizes demonstrations into an action model: n intermediate goals in feature space\n"
      "(docs/algorithms.md §2, paper eq. 1-2). Each demonstration's time is normalised to [0, 1];\n"
      "n = floor(D_time / T_min), where D_time is the mean over the demonstrations of the first\n"
      "SOURCE of their durations rounded up to whole seconds (--duration-rounding none: as they\n"
      "are); goal j is the mean of all samples, pooled over the demonstrations, whose normalised\n"
      "time is in [j/n, (j+1)/n). Every SOURCE is sliced into the same n and their columns are\n"
      "concatenated in the order given.",
      "cgda-generalize"};
  cgda::cli::setup(app, "cgda-generalize");
  double t_min_s = 0.0;
  std::string out_file;
  std::string names_list;
  std::vector<std::string> source_specs;
  app.add_option("--tmin", t_min_s,
                 "T_min: the shortest time between two intermediate goals, in seconds (required: it is\n"
                 "a property of the action, e.g. 10 for paint, 3 for iron; there is no sensible default)")
      ->required();
  app.add_option("--out,-o", out_file,
                 "Write the model to FILE (atomically: temp file + rename) instead of stdout");
  app.add_option("--names", names_list,
                 "Feature names, one a column, comma-separated (e.g. ee_x,ee_y,ee_z,fz); written as the\n"
                 "model's '# features:' line");
  std::string rounding = "ceil";
  app.add_option("--duration-rounding", rounding,
                 "ceil: each duration rounded up to whole seconds before the mean that gives n (the\n"
                 "reference code's, and the shipped models'); none: the plain mean (the paper's equations)")
      ->capture_default_str()
      ->check(CLI::IsMember({"ceil", "none"}));
  std::string data_dir;
  app.add_option("--data-dir", data_dir,
                 "Folder the GLOBs are relative to (default: env CGDA_DATA, else the current directory),\n"
                 "e.g. the icra2018 dataset folder (docs/algorithms.md §1)");
  app.add_option("SOURCE", source_specs,
                 "GLOB:FIELDS, e.g. 'iron/teo/rightArm/*.csv:2,3,4' or 'demos/*.csv:x,z': the files matched\n"
                 "by GLOB (sorted; relative to --data-dir) and their value FIELDS, by 0-based number (field 0\n"
                 "is an id, field 1 the time in seconds) or, in files with a header row, by column name\n"
                 "(docs/algorithms.md §1). Quote the glob so the shell does not expand it.")
      ->required();
  app.footer(
      "Output: the model (one row per goal, one column per feature) on stdout or in --out, and one\n"
      "line on stderr: n=N D_time=SECONDS demonstrations=K (K = demonstrations of the first SOURCE).\n"
      "Exit status 0 on success; on bad input, 1 and a message naming the file and line.\n"
      "The demonstrations of the shipped models are the icra2018 dataset (docs/algorithms.md §1).\n"
      "Example:\n"
      "  cgda-generalize --data-dir ../shared/datasets/icra2018 --tmin 10 --names painted_percent \\\n"
      "      'paint/paintSquaresOnScreen/*.csv:2'\n");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;

  try {
    if (data_dir.empty())
      if (const char* env = std::getenv("CGDA_DATA"); env != nullptr) data_dir = env;
    const bool from_env = !data_dir.empty() && app.count("--data-dir") == 0;
    if (!data_dir.empty()) {
      std::error_code ec;
      cgda::require(std::filesystem::is_directory(data_dir, ec),
                    fmt::format("{} '{}': no such folder; it should hold the demonstrations (e.g. the icra2018 "
                                "dataset, see docs/algorithms.md §1)",
                                from_env ? "CGDA_DATA" : "--data-dir", data_dir));
    }
    std::vector<cgda::DemonstrationSource> sources;
    for (const std::string& spec : source_specs) {
      cgda::DemonstrationSource source = cgda::DemonstrationSource::parse(spec);
      if (!data_dir.empty() && std::filesystem::path(source.glob).is_relative())
        source.glob = (std::filesystem::path(data_dir) / source.glob).string();
      sources.push_back(std::move(source));
    }
    // An output that is one of the inputs would destroy a demonstration.
    if (!out_file.empty()) {
      std::vector<std::filesystem::path> inputs;
      for (const auto& source : sources)
        for (auto& file : source.files()) inputs.push_back(std::move(file));
      cgda::check_not_an_input(out_file, inputs, "the action model");
    }
    const std::vector<std::string> names = split_names(names_list);
    int n = 0;
    double d_time_s = 0.0;
    int demonstrations = 0;
    cgda::ActionModel model =
        cgda::generalize_action(sources, t_min_s, &n, &d_time_s, &demonstrations,
                                rounding == "none" ? cgda::DurationRounding::none : cgda::DurationRounding::ceil);
    if (!names.empty()) {
      cgda::require(static_cast<int>(names.size()) == model.m(),
                    "--names: " + std::to_string(names.size()) + " names given for " +
                        std::to_string(model.m()) + " feature columns; expected one name a column");
      model.feature_names = names;
    }

    // The comment records how the model was made, so that it can be remade
    // (--out is left out: it does not change the model).
    std::string command = "cgda-generalize --tmin " + shortest(t_min_s);
    if (rounding != "ceil") command += " --duration-rounding " + rounding;
    if (!names.empty()) {
      command += " --names ";
      for (std::size_t k = 0; k < names.size(); ++k) command += (k > 0 ? "," : "") + names[k];
    }
    for (const std::string& spec : source_specs) command += " '" + spec + "'";
    const std::string summary =
        "n=" + std::to_string(n) + " D_time=" + shortest(d_time_s) + " demonstrations=" +
        std::to_string(demonstrations);
    const std::string comment = "CGDA action model (docs/algorithms.md §2): " + std::to_string(model.n()) +
                                " intermediate goals (rows) x " + std::to_string(model.m()) +
                                " features (columns)\nmade by: " + command + "\n" + summary;

    if (out_file.empty()) {
      cgda::write_action_model(model, std::cout, comment);
    } else {
      cgda::write_action_model(model, std::filesystem::path(out_file), comment);
    }
    std::cerr << summary << "\n";
  } catch (const std::exception& e) {
    std::cerr << "cgda-generalize: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
