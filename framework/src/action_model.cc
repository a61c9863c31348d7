// Demonstrations, generalization (SPEC §2, paper eq. 1–2) and the model file.
#include "cgda/action_model.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>

#include "cgda/error.h"
#include "glob.h"
#include "text.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;

// Demonstrations of a few minutes at a few hertz need tens of goals; a count far
// beyond this is a T_min typed in the wrong unit, not a model.
constexpr double kMaxIntermediateGoals = 1e6;

std::string name_of(const fs::path& file) { return file.string(); }

std::string join_fields(const std::vector<int>& fields) {
  std::string out;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k > 0) out += ',';
    out += std::to_string(fields[k]);
  }
  return out;
}

std::string source_spec(const DemonstrationSource& source) {
  return source.glob + ":" + join_fields(source.fields);
}

// Opens a text file for reading; a missing file, a folder or an unreadable file
// is an error naming it and saying what kind of file was expected.
std::ifstream open_text(const fs::path& file, const char* what) {
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    throw Error(name_of(file) + ": cannot open " + what + ": no such file");
  }
  if (fs::is_directory(file, ec)) {
    throw Error(name_of(file) + ": cannot open " + what + ": it is a directory");
  }
  std::ifstream in(file);
  if (!in) {
    throw Error(name_of(file) + ": cannot open " + what + ": " + std::strerror(errno));
  }
  return in;
}

// The interval index j with j/n <= (t - t0)/(t_last - t0) < (j+1)/n, decided
// by comparing dt·n with j·D instead of rounding t_norm·n: in plain double
// arithmetic (15/22)·22 < 15, which would move a sample lying exactly on a
// boundary into the interval below (and could leave that interval empty). With
// the 64-bit significand of long double, dt·n and j·D of recorded doubles are
// exact for n < 2^11 (and off by one rounding at 2^-64 beyond). Returns n for
// the final sample (t_norm = 1), which belongs to no interval (SPEC §2).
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

double mean_ceiled_duration(const std::vector<Demonstration>& demos) {
  require(!demos.empty(), "intermediate goal count: no demonstrations given");
  double sum = 0.0;
  for (const Demonstration& demo : demos) {
    require(!demo.time_s.empty(), name_of(demo.file) + ": demonstration has no samples");
    sum += std::ceil(demo.duration_s());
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

void check_name(const std::string& name) {
  require(!name.empty(), "action model: a feature name is empty");
  const bool bad = std::any_of(name.begin(), name.end(), [](char c) {
    return c == '#' || std::isspace(static_cast<unsigned char>(c)) != 0;
  });
  require(!bad, "action model: feature name '" + name +
                    "' contains white space or '#'; expected one word a feature");
}

std::string model_text(const ActionModel& model, const std::string& comment) {
  const Eigen::Index n = model.goals.rows();
  const Eigen::Index m = model.goals.cols();
  require(n >= 1 && m >= 1, "action model: expected at least one goal and one feature, found " +
                                std::to_string(n) + " x " + std::to_string(m));
  require(model.feature_names.empty() || static_cast<Eigen::Index>(model.feature_names.size()) == m,
          "action model: " + std::to_string(model.feature_names.size()) + " feature names for " +
              std::to_string(m) + " features; expected one name a column or none");
  for (const std::string& name : model.feature_names) check_name(name);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < m; ++i) {
      require(std::isfinite(model.goals(j, i)),
              "action model: goal " + std::to_string(j) + ", feature " + std::to_string(i) + " is " +
                  internal::format_double(model.goals(j, i)) + "; expected a finite number");
    }
  }
  std::string text;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    std::string line;
    while (std::getline(lines, line)) {
      const std::string_view trimmed = internal::trim(line);
      require(trimmed.rfind("features:", 0) != 0,
              "action model: comment line '" + line + "' would read back as the feature names");
      text += line.empty() ? "#\n" : "# " + line + "\n";
    }
  }
  if (!model.feature_names.empty()) {
    text += "# features:";
    for (const std::string& name : model.feature_names) text += " " + name;
    text += "\n";
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < m; ++i) {
      if (i > 0) text += ' ';
      text += internal::format_double(model.goals(j, i));
    }
    text += '\n';
  }
  return text;
}

// Writes all of `text` to fd, retrying short writes.
bool write_all(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

DemonstrationSource DemonstrationSource::parse(const std::string& spec) {
  const std::string what = "demonstration source '" + spec + "': ";
  const std::size_t colon = spec.rfind(':');
  require(colon != std::string::npos,
          what + "expected GLOB:FIELDS (e.g. 'iron/teo/rightArm/*.csv:2,3,4'), found no ':'");
  DemonstrationSource source;
  source.glob = spec.substr(0, colon);
  require(!source.glob.empty(), what + "expected a file glob before the ':', found nothing");
  const std::string fields = spec.substr(colon + 1);
  require(!internal::trim(fields).empty(),
          what + "expected comma-separated field numbers after the last ':', found none");
  std::set<int> seen;
  for (const std::string_view token : internal::split(fields, ',')) {
    const std::string_view t = internal::trim(token);
    int field = -1;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), field);
    require(!t.empty() && ec == std::errc{} && ptr == t.data() + t.size(),
            what + "expected a field number (0-based), found '" + std::string(token) + "'");
    require(field >= 2, what + "field " + std::to_string(field) +
                            ": expected a value field >= 2 (field 0 is the source id, 1 the time)");
    require(seen.insert(field).second, what + "field " + std::to_string(field) + " is listed twice");
    source.fields.push_back(field);
  }
  return source;
}

Demonstration read_demonstration(const fs::path& file, const std::vector<int>& fields) {
  require(!fields.empty(), name_of(file) + ": no fields requested; expected at least one value field");
  for (int f : fields) {
    require(f >= 2, name_of(file) + ": field " + std::to_string(f) +
                        " requested; expected value fields >= 2 (0 = source id, 1 = time)");
  }
  const int needed = *std::max_element(fields.begin(), fields.end()) + 1;
  std::ifstream in = open_text(file, "demonstration file");

  Demonstration demo;
  demo.file = file;
  std::vector<double> values;  // row-major, samples x fields
  std::vector<std::string_view> tokens;
  std::string line;
  int line_no = 0;
  int previous_line = 0;
  while (std::getline(in, line)) {
    ++line_no;
    internal::split_whitespace(line, &tokens);
    if (tokens.empty()) continue;  // blank line
    const std::string where = name_of(file) + ":" + std::to_string(line_no) + ": ";
    require(static_cast<int>(tokens.size()) >= needed,
            where + "expected at least " + std::to_string(needed) + " fields, found " +
                std::to_string(tokens.size()));
    auto number = [&](int field) {
      double v = 0.0;
      switch (internal::parse_double(tokens[static_cast<std::size_t>(field)], &v)) {
        case internal::ParseResult::ok:
          return v;
        case internal::ParseResult::not_finite:
          throw Error(where + "field " + std::to_string(field) + ": expected a finite number, found '" +
                      std::string(tokens[static_cast<std::size_t>(field)]) + "'");
        case internal::ParseResult::not_a_number:
          break;
      }
      throw Error(where + "field " + std::to_string(field) + ": expected a number, found '" +
                  std::string(tokens[static_cast<std::size_t>(field)]) + "'");
    };
    const double t = number(1);
    if (!demo.time_s.empty() && t < demo.time_s.back()) {
      throw Error(where + "timestamp " + internal::format_double(t) + " is earlier than " +
                  internal::format_double(demo.time_s.back()) + " on line " +
                  std::to_string(previous_line) + "; expected time not to go backwards");
    }
    demo.time_s.push_back(t);
    previous_line = line_no;
    for (int f : fields) values.push_back(number(f));
  }
  if (in.bad()) throw Error(name_of(file) + ": read error: " + std::strerror(errno));
  require(!demo.time_s.empty(), name_of(file) + ": empty file; expected one sample a line (id, time, values)");

  const auto rows = static_cast<Eigen::Index>(demo.time_s.size());
  const auto cols = static_cast<Eigen::Index>(fields.size());
  demo.values = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), rows, cols);
  return demo;
}

std::vector<Demonstration> read_demonstrations(const DemonstrationSource& source) {
  require(!source.glob.empty(), "demonstration source: empty glob");
  std::vector<fs::path> files;
  if (source.glob.find_first_of("*?[") == std::string::npos) {
    files.emplace_back(source.glob);  // a plain path: a missing file is named by the reader
  } else {
    files = internal::expand_glob(source.glob);
    std::error_code ec;
    const fs::path cwd = fs::current_path(ec);
    require(!files.empty(), "demonstration source '" + source_spec(source) + "': glob '" + source.glob +
                                "' matches no file" +
                                (fs::path(source.glob).is_relative() && !ec
                                     ? " (relative to the current directory " + cwd.string() + ")"
                                     : std::string()));
  }
  std::vector<Demonstration> demos;
  demos.reserve(files.size());
  for (const fs::path& file : files) demos.push_back(read_demonstration(file, source.fields));
  return demos;
}

int intermediate_goal_count(const std::vector<Demonstration>& demos, double t_min_s) {
  require(std::isfinite(t_min_s) && t_min_s > 0.0,
          "T_min: expected a positive number of seconds, found " + internal::format_double(t_min_s));
  const double mean = mean_ceiled_duration(demos);
  const double ratio = std::floor(mean / t_min_s);
  require(ratio >= 1.0, "demonstrations shorter than T_min: the mean of their durations rounded up "
                        "to whole seconds is " + internal::format_double(mean) + " s, T_min is " +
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
      if (j >= n) continue;  // t_norm = 1: the final sample is in no interval (SPEC §2)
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
                              double* mean_duration_s, int* demos_read) {
  require(!sources.empty(), "generalize: no demonstration sources given; expected at least one GLOB:FIELDS");
  // Validate T_min before reading anything so a typo is reported first.
  require(std::isfinite(t_min_s) && t_min_s > 0.0,
          "T_min: expected a positive number of seconds, found " + internal::format_double(t_min_s));
  std::vector<std::vector<Demonstration>> per_source;
  per_source.reserve(sources.size());
  for (const DemonstrationSource& source : sources) per_source.push_back(read_demonstrations(source));

  // n and D_time come from the first source; the others are sliced into the same n.
  const int n = intermediate_goal_count(per_source.front(), t_min_s);
  Eigen::Index m = 0;
  std::vector<Eigen::MatrixXd> parts;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    try {
      parts.push_back(generalize(per_source[k], n));
    } catch (const Error& e) {
      throw Error("demonstration source '" + source_spec(sources[k]) + "': " + e.what());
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
  if (mean_duration_s != nullptr) *mean_duration_s = mean_ceiled_duration(per_source.front());
  if (demos_read != nullptr) *demos_read = static_cast<int>(per_source.front().size());
  return model;
}

void write_action_model(const ActionModel& model, std::ostream& out, const std::string& comment) {
  const std::string text = model_text(model, comment);
  out << text;
  out.flush();
  require(static_cast<bool>(out), "action model: write to the output stream failed");
}

void write_action_model(const ActionModel& model, const fs::path& file, const std::string& comment) {
  const std::string text = model_text(model, comment);  // validate before touching the disk
  require(!file.empty() && file.has_filename(), "action model: expected a file name, found '" +
                                                    file.string() + "'");
  const fs::path folder = file.parent_path();
  // A temporary file in the destination folder, so that rename(2) is atomic:
  // readers see the old file or the complete new one, never a partial one.
  static std::atomic<unsigned> counter{0};
  fs::path temp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    std::string name = ".";  // hidden, and never matched by a "*.txt" glob
    name.append(file.filename().string()).append(".tmp.").append(std::to_string(::getpid()));
    name.append(".").append(std::to_string(counter.fetch_add(1)));
    temp = folder / name;
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    throw Error(name_of(file) + ": cannot write action model: cannot create a temporary file in '" +
                (folder.empty() ? std::string(".") : folder.string()) + "': " + std::strerror(errno));
  }
  const bool written = write_all(fd, text) && ::fsync(fd) == 0;
  const int write_errno = errno;
  const bool closed = ::close(fd) == 0;
  if (!written || !closed) {
    ::unlink(temp.c_str());
    throw Error(name_of(file) + ": cannot write action model: " +
                std::strerror(written ? errno : write_errno));
  }
  if (::rename(temp.c_str(), file.c_str()) != 0) {
    const int rename_errno = errno;
    ::unlink(temp.c_str());
    throw Error(name_of(file) + ": cannot write action model: " + std::strerror(rename_errno));
  }
}

ActionModel read_action_model(const fs::path& file) {
  std::ifstream in = open_text(file, "action model file");
  ActionModel model;
  std::vector<double> values;  // row-major
  Eigen::Index m = -1;
  int first_row_line = 0;
  int names_line = 0;
  std::vector<std::string_view> tokens;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = name_of(file) + ":" + std::to_string(line_no) + ": ";
    const std::string_view trimmed = internal::trim(line);
    if (trimmed.empty()) continue;
    if (trimmed.front() == '#') {
      const std::string_view body = internal::trim(trimmed.substr(1));
      if (body.rfind("features:", 0) == 0) {
        require(names_line == 0, where + "a second '# features:' line (the first is on line " +
                                     std::to_string(names_line) + "); expected one");
        names_line = line_no;
        internal::split_whitespace(body.substr(std::strlen("features:")), &tokens);
        model.feature_names.assign(tokens.begin(), tokens.end());
        require(!model.feature_names.empty(), where + "'# features:' names no feature; expected names");
      }
      continue;
    }
    internal::split_whitespace(line, &tokens);
    if (m < 0) {
      m = static_cast<Eigen::Index>(tokens.size());
      first_row_line = line_no;
    }
    require(static_cast<Eigen::Index>(tokens.size()) == m,
            where + "expected " + std::to_string(m) + " columns (as on line " + std::to_string(first_row_line) +
                "), found " + std::to_string(tokens.size()));
    for (std::size_t c = 0; c < tokens.size(); ++c) {
      double v = 0.0;
      const internal::ParseResult r = internal::parse_double(tokens[c], &v);
      require(r != internal::ParseResult::not_a_number, where + "column " + std::to_string(c + 1) +
                                                            ": expected a number, found '" +
                                                            std::string(tokens[c]) + "'");
      require(r == internal::ParseResult::ok, where + "column " + std::to_string(c + 1) +
                                                  ": expected a finite number, found '" +
                                                  std::string(tokens[c]) + "'");
      values.push_back(v);
    }
  }
  if (in.bad()) throw Error(name_of(file) + ": read error: " + std::strerror(errno));
  require(m > 0, name_of(file) + ": no goal rows; expected one row per intermediate goal, one column per feature");
  require(model.feature_names.empty() || static_cast<Eigen::Index>(model.feature_names.size()) == m,
          name_of(file) + ":" + std::to_string(names_line) + ": '# features:' names " +
              std::to_string(model.feature_names.size()) + " features but the rows have " + std::to_string(m) +
              " columns");
  const auto n = static_cast<Eigen::Index>(values.size()) / m;
  model.goals = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), n, m);
  return model;
}

}  // namespace cgda
