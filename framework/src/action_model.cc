// Generalization of demonstrations into an action model (docs/algorithms.md §2, paper
// eq. 1–2): the number of intermediate goals and the pooled means. Reading
// and writing files is in action_model_io.cc.
#include "cgda/action_model.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cgda/error.h"
#include "text.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;

// Demonstrations of a few minutes at a few hertz need tens of goals; a count far
// beyond this is a T_min typed in the wrong unit, not a model.
constexpr double kMaxIntermediateGoals = 1e6;

std::string name_of(const fs::path& file) { return file.string(); }

// The interval index j with j/n <= (t - t0)/(t_last - t0) < (j+1)/n, decided
// by comparing dt·n with j·D instead of rounding t_norm·n: in plain double
// arithmetic (15/22)·22 < 15, which would move a sample lying exactly on a
// boundary into the interval below (and could leave that interval empty). With
// the 64-bit significand of long double, dt·n and j·D of recorded doubles are
// exact for n < 2^11 (and off by one rounding at 2^-64 beyond). Returns n for
// the final sample (t_norm = 1), which belongs to no interval (docs/algorithms.md §2).
int interval_index(long double dt, long double duration, int n) {
  const long double scaled = dt * n;
  long double guess = std::floor(scaled / duration);
  guess = std::clamp(guess, 0.0L, static_cast<long double>(n));
  int j = static_cast<int>(guess);
  while (j > 0 && static_cast<long double>(j) * duration > scaled) --j;
  while (j < n && static_cast<long double>(j + 1) * duration <= scaled) ++j;
  return j;
}

// Neumaier's compensated sum: the pooled means do not depend on how long the
// demonstrations are (thousands of samples add into one goal for paint).
struct CompensatedSum {
  double sum = 0.0;
  double compensation = 0.0;
  void add(double v) {
    const double t = sum + v;
    if (std::abs(sum) >= std::abs(v)) {
      compensation += (sum - t) + v;
    } else {
      compensation += (v - t) + sum;
    }
    sum = t;
  }
  double value() const { return sum + compensation; }
};

double mean_duration(const std::vector<Demonstration>& demos, DurationRounding rounding) {
  require(!demos.empty(), "intermediate goal count: no demonstrations given");
  double sum = 0.0;
  for (const Demonstration& demo : demos) {
    require(!demo.time_s.empty(), name_of(demo.file) + ": demonstration has no samples");
    sum += rounding == DurationRounding::ceil ? std::ceil(demo.duration_s()) : demo.duration_s();
  }
  return sum / static_cast<double>(demos.size());
}

std::string list_files(const std::vector<Demonstration>& demos) {
  std::string out;
  for (std::size_t k = 0; k < demos.size(); ++k) {
    if (k > 0) out += ", ";
    out += name_of(demos[k].file);
  }
  return out;
}

}  // namespace

int intermediate_goal_count(const std::vector<Demonstration>& demos, double t_min_s, DurationRounding rounding) {
  require(std::isfinite(t_min_s) && t_min_s > 0.0,
          "T_min: expected a positive number of seconds, found " + internal::format_double(t_min_s));
  const double mean = mean_duration(demos, rounding);
  const double ratio = std::floor(mean / t_min_s);
  require(ratio >= 1.0, std::string("demonstrations shorter than T_min: the mean of their durations") +
                            (rounding == DurationRounding::ceil ? " rounded up to whole seconds" : "") + " is " +
                            internal::format_double(mean) + " s, T_min is " +
                            internal::format_double(t_min_s) + " s, so n = floor(" +
                            internal::format_double(mean) + " / " + internal::format_double(t_min_s) +
                            ") = 0; expected n >= 1 (files: " + list_files(demos) + ")");
  require(ratio <= kMaxIntermediateGoals,
          "T_min = " + internal::format_double(t_min_s) + " s gives n = " + internal::format_double(ratio) +
              " intermediate goals; expected at most " + internal::format_double(kMaxIntermediateGoals) +
              " (is T_min in seconds?)");
  return static_cast<int>(ratio);
}

Eigen::MatrixXd generalize(const std::vector<Demonstration>& demos, int n) {
  require(!demos.empty(), "generalize: no demonstrations given");
  require(n >= 1, "generalize: expected n >= 1 intermediate goals, found n = " + std::to_string(n) +
                      " (demonstrations shorter than T_min?) (files: " + list_files(demos) + ")");
  const Eigen::Index m = demos.front().values.cols();
  require(m >= 1, name_of(demos.front().file) + ": demonstration has no value columns");

  std::vector<CompensatedSum> sums(static_cast<std::size_t>(n) * static_cast<std::size_t>(m));
  std::vector<long> counts(static_cast<std::size_t>(n), 0);
  for (const Demonstration& demo : demos) {
    require(demo.values.cols() == m, name_of(demo.file) + ": " + std::to_string(demo.values.cols()) +
                                         " value columns; expected " + std::to_string(m) + " as in " +
                                         name_of(demos.front().file));
    require(static_cast<std::size_t>(demo.values.rows()) == demo.time_s.size() && !demo.time_s.empty(),
            name_of(demo.file) + ": " + std::to_string(demo.time_s.size()) + " timestamps for " +
                std::to_string(demo.values.rows()) + " rows of values");
    const long double t0 = demo.time_s.front();
    const long double duration = static_cast<long double>(demo.time_s.back()) - t0;
    require(duration > 0.0L, name_of(demo.file) + ": duration " + internal::format_double(demo.duration_s()) +
                                 " s over " + std::to_string(demo.time_s.size()) +
                                 " samples; expected a duration > 0 s to normalise time");
    for (std::size_t s = 0; s < demo.time_s.size(); ++s) {
      const int j = interval_index(static_cast<long double>(demo.time_s[s]) - t0, duration, n);
      if (j >= n) continue;  // t_norm = 1: the final sample is in no interval (docs/algorithms.md §2)
      ++counts[static_cast<std::size_t>(j)];
      for (Eigen::Index i = 0; i < m; ++i) {
        sums[static_cast<std::size_t>(j) * static_cast<std::size_t>(m) + static_cast<std::size_t>(i)].add(
            demo.values(static_cast<Eigen::Index>(s), i));
      }
    }
  }

  Eigen::MatrixXd goals(n, m);
  for (int j = 0; j < n; ++j) {
    const long count = counts[static_cast<std::size_t>(j)];
    require(count > 0, "generalize: intermediate goal j = " + std::to_string(j) + " of n = " +
                           std::to_string(n) + " has no samples: no sample has its normalised time in [" +
                           std::to_string(j) + "/" + std::to_string(n) + ", " + std::to_string(j + 1) + "/" +
                           std::to_string(n) + ") = [" + internal::format_double(double(j) / n) + ", " +
                           internal::format_double(double(j + 1) / n) + ") (files: " + list_files(demos) +
                           "); expected demonstrations sampled more densely or a larger T_min");
    for (Eigen::Index i = 0; i < m; ++i) {
      const double mean =
          sums[static_cast<std::size_t>(j) * static_cast<std::size_t>(m) + static_cast<std::size_t>(i)].value() /
          static_cast<double>(count);
      require(std::isfinite(mean), "generalize: intermediate goal j = " + std::to_string(j) + ", feature " +
                                       std::to_string(i) + " is not finite (values too large?)");
      goals(j, i) = mean;
    }
  }
  return goals;
}

ActionModel generalize_action(const std::vector<DemonstrationSource>& sources, double t_min_s, int* n_out,
                              double* mean_duration_s, int* demos_read, DurationRounding rounding) {
  require(!sources.empty(), "generalize: no demonstration sources given; expected at least one GLOB:FIELDS");
  // Validate T_min before reading anything so a typo is reported first.
  require(std::isfinite(t_min_s) && t_min_s > 0.0,
          "T_min: expected a positive number of seconds, found " + internal::format_double(t_min_s));
  std::vector<std::vector<Demonstration>> per_source;
  per_source.reserve(sources.size());
  for (const DemonstrationSource& source : sources) per_source.push_back(read_demonstrations(source));

  // n and D_time come from the first source; the others are sliced into the same n.
  const int n = intermediate_goal_count(per_source.front(), t_min_s, rounding);
  Eigen::Index m = 0;
  std::vector<Eigen::MatrixXd> parts;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    try {
      parts.push_back(generalize(per_source[k], n));
    } catch (const Error& e) {
      throw Error("demonstration source '" + sources[k].spec() + "': " + e.what());
    }
    m += parts.back().cols();
  }
  ActionModel model;
  model.goals.resize(n, m);
  Eigen::Index col = 0;
  for (const Eigen::MatrixXd& part : parts) {
    model.goals.middleCols(col, part.cols()) = part;
    col += part.cols();
  }
  if (n_out != nullptr) *n_out = n;
  if (mean_duration_s != nullptr) *mean_duration_s = mean_duration(per_source.front(), rounding);
  if (demos_read != nullptr) *demos_read = static_cast<int>(per_source.front().size());
  return model;
}

}  // namespace cgda
