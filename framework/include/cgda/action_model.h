// The action model: demonstrations, their generalization into a trajectory
// of intermediate goals in feature space (docs/algorithms.md §1–2, paper eq. 1–2), and the
// model file format.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace cgda {

// A demonstration source: files matched by a glob, and which columns of each
// file to take as features: by 0-based field number (field 0 = source id,
// field 1 = time [s]) or by name from the files' header row
// (docs/algorithms.md §1). One of `fields` and `names` is empty.
struct DemonstrationSource {
  std::string glob;
  std::vector<int> fields;
  std::vector<std::string> names;

  // Parses "GLOB:FIELDS", e.g. "iron/teo/rightArm/*.csv:2,3,4" or "demos/*.csv:x,z":
  // FIELDS all numbers or all names.
  static DemonstrationSource parse(const std::string& spec);
  // "GLOB:FIELDS", as parse() reads it (for messages).
  std::string spec() const;
  // The files it names, sorted (a plain path as it is, existing or not); a
  // glob matching nothing is an error naming the glob.
  std::vector<std::filesystem::path> files() const;
  // How many feature columns it gives.
  std::size_t width() const { return fields.empty() ? names.size() : fields.size(); }
};

// One recorded demonstration of one source: timestamps and a row per sample.
struct Demonstration {
  std::filesystem::path file;
  std::vector<double> time_s;          // as recorded, strictly non-decreasing
  Eigen::MatrixXd values;              // samples x the fields asked for, in their order
  double duration_s() const { return time_s.back() - time_s.front(); }
};

// Reads one demonstration file (the format: docs/algorithms.md §1). Errors
// (cgda::Error) name the file and line: missing or empty file, too few
// fields, an empty field, a non-number, time going backwards; with names, a
// file without a header row or a name it lacks (and the columns it has).
Demonstration read_demonstration(const std::filesystem::path& file, const std::vector<int>& fields);
// The same with the fields of `source` (numbers or names); its glob is not used.
Demonstration read_demonstration(const std::filesystem::path& file, const DemonstrationSource& source);

// Expands the glob (sorted, so results are repeatable) and reads every file.
// A glob matching nothing is an error naming the glob.
std::vector<Demonstration> read_demonstrations(const DemonstrationSource& source);

// How demonstration durations enter the mean that gives n: each rounded up
// to whole seconds first (the reference code's np.ceil, which gives the
// paper's n = 13 for paint and 9 for iron), or as they are (the paper's
// equations: a plain mean).
enum class DurationRounding { ceil, none };

// n = floor(mean_k(ceil(duration_k)) / T_min), or with `none`
// floor(mean_k(duration_k) / T_min)  (docs/algorithms.md §2).
int intermediate_goal_count(const std::vector<Demonstration>& demos, double t_min_s,
                            DurationRounding rounding = DurationRounding::ceil);

// x_ij = mean of all samples, pooled over demonstrations, whose normalised
// time lies in [j/n, (j+1)/n). Returns an n x fields matrix (goal per row).
// Errors: n < 1 (demonstrations shorter than T_min), an empty interval.
Eigen::MatrixXd generalize(const std::vector<Demonstration>& demos, int n);

// A generalized action: n intermediate goals (rows) x m features (columns).
struct ActionModel {
  Eigen::MatrixXd goals;  // n x m
  std::vector<std::string> feature_names;  // m names, may be empty in files

  int n() const { return static_cast<int>(goals.rows()); }
  int m() const { return static_cast<int>(goals.cols()); }
  Eigen::VectorXd goal(int j) const { return goals.row(j).transpose(); }
};

// Several sources are one action: all sliced into the same n (computed from
// the first source), columns concatenated in the order given.
// mean_duration_s: the mean the count came from (rounded as `rounding` says).
ActionModel generalize_action(const std::vector<DemonstrationSource>& sources, double t_min_s,
                              int* n_out = nullptr, double* mean_duration_s = nullptr,
                              int* demos_read = nullptr, DurationRounding rounding = DurationRounding::ceil);

// Model file: optional '#' comment lines (a "# features: a b c" line names the
// features), then one row per goal, one column per feature, space-separated,
// printed with max_digits10 so that write -> read is exact.
void write_action_model(const ActionModel& model, std::ostream& out, const std::string& comment = {});
void write_action_model(const ActionModel& model, const std::filesystem::path& file,
                        const std::string& comment = {});  // write_file_atomically() (cgda/atomic_file.h)
ActionModel read_action_model(const std::filesystem::path& file);

}  // namespace cgda
