// Files of the action model: demonstration sources and files (read), and
// the model file format (read and write). The maths is in action_model.cc.
#include "cgda/action_model.h"

#include <algorithm>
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

#include "cgda/atomic_file.h"
#include "cgda/error.h"
#include "cgda/input_file.h"
#include "glob.h"
#include "text.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;

std::string name_of(const fs::path& file) { return file.string(); }

std::string join_fields(const std::vector<int>& fields) {
  std::string out;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k > 0) out += ',';
    out += std::to_string(fields[k]);
  }
  return out;
}

// A text file's whole contents, through the one input opener
// (cgda/input_file.h): a missing file, a folder, a FIFO, a device or an
// oversized file is an error naming it and what kind of file was expected.
std::istringstream open_text(const fs::path& file, const char* what, std::uintmax_t max_bytes) {
  return std::istringstream(read_input(file, what, max_bytes));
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

}  // namespace

DemonstrationSource DemonstrationSource::parse(const std::string& spec) {
  const std::string what = "demonstration source '" + internal::excerpt(spec) + "': ";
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
            what + "expected a field number (0-based), found '" + internal::excerpt(token) + "'");
    require(field >= 2, what + "field " + std::to_string(field) +
                            ": expected a value field >= 2 (field 0 is the source id, 1 the time)");
    require(seen.insert(field).second, what + "field " + std::to_string(field) + " is listed twice");
    source.fields.push_back(field);
  }
  return source;
}

std::string DemonstrationSource::spec() const { return glob + ":" + join_fields(fields); }

Demonstration read_demonstration(const fs::path& file, const std::vector<int>& fields) {
  require(!fields.empty(), name_of(file) + ": no fields requested; expected at least one value field");
  for (int f : fields) {
    require(f >= 2, name_of(file) + ": field " + std::to_string(f) +
                        " requested; expected value fields >= 2 (0 = source id, 1 = time)");
  }
  const int needed = *std::max_element(fields.begin(), fields.end()) + 1;
  std::istringstream in = open_text(file, "demonstration file", kMaxDemonstrationBytes);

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
                      internal::excerpt(tokens[static_cast<std::size_t>(field)]) + "'");
        case internal::ParseResult::not_a_number:
          break;
      }
      throw Error(where + "field " + std::to_string(field) + ": expected a number, found '" +
                  internal::excerpt(tokens[static_cast<std::size_t>(field)]) + "'");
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

std::vector<fs::path> DemonstrationSource::files() const {
  const DemonstrationSource& source = *this;
  require(!source.glob.empty(), "demonstration source: empty glob");
  std::vector<fs::path> files;
  if (source.glob.find_first_of("*?[") == std::string::npos) {
    files.emplace_back(source.glob);  // a plain path: a missing file is named by the reader
  } else {
    files = internal::expand_glob(source.glob);
    std::error_code ec;
    const fs::path cwd = fs::current_path(ec);
    require(!files.empty(), "demonstration source '" + internal::excerpt(source.spec()) + "': glob '" + internal::excerpt(source.glob) +
                                "' matches no file" +
                                (fs::path(source.glob).is_relative() && !ec
                                     ? " (relative to the current directory " + cwd.string() + ")"
                                     : std::string()));
  }
  return files;
}

std::vector<Demonstration> read_demonstrations(const DemonstrationSource& source) {
  const std::vector<fs::path> files = source.files();
  std::vector<Demonstration> demos;
  demos.reserve(files.size());
  for (const fs::path& file : files) demos.push_back(read_demonstration(file, source.fields));
  return demos;
}

void write_action_model(const ActionModel& model, std::ostream& out, const std::string& comment) {
  const std::string text = model_text(model, comment);
  out << text;
  out.flush();
  require(static_cast<bool>(out), "action model: write to the output stream failed");
}

void write_action_model(const ActionModel& model, const fs::path& file, const std::string& comment) {
  const std::string text = model_text(model, comment);  // validate before touching the disk
  write_file_atomically(file, text, "action model");
}

ActionModel read_action_model(const fs::path& file) {
  std::istringstream in = open_text(file, "action model file", kMaxModelBytes);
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
        // The names write_action_model() writes, so that what is read can be written again.
        for (const std::string& name : model.feature_names) {
          try {
            check_name(name);
          } catch (const Error& e) {
            throw Error(where + e.what());
          }
        }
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
      if (r != internal::ParseResult::ok)  // the message only when it is needed
        throw Error(where + "column " + std::to_string(c + 1) +
                    (r == internal::ParseResult::not_finite ? ": expected a finite number, found '"
                                                            : ": expected a number, found '") +
                    internal::excerpt(tokens[c]) + "'");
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
