// Files of the action model: demonstration sources and files (read), and
// the model file format (read and write). The maths is in action_model.cc.
#include "cgda/action_model.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ranges.h>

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

// The names that make a header's column the time (docs/algorithms.md §1).
constexpr std::array<std::string_view, 3> kTimeNames = {"time", "t", "time_s"};

bool is_time_name(std::string_view name) {
  return std::find(kTimeNames.begin(), kTimeNames.end(), name) != kTimeNames.end();
}

// "'time', 't' or 'time_s'", for messages.
std::string time_names() {
  std::string out;
  for (std::size_t k = 0; k < kTimeNames.size(); ++k)
    out += (k == 0 ? "'" : k + 1 == kTimeNames.size() ? " or '" : ", '") + std::string(kTimeNames[k]) + "'";
  return out;
}

// Splits a demonstration line at `separator`: ' ' splits at runs of white
// space, ',' at each comma with the white space around a field trimmed (an
// empty field is kept, for the reader to refuse).
void split_fields(std::string_view line, char separator, std::vector<std::string_view>* out) {
  if (separator == ' ') {
    internal::split_whitespace(line, out);
    return;
  }
  out->clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out->push_back(internal::trim(line.substr(start)));
      return;
    }
    out->push_back(internal::trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

// A header row's columns, for messages (cut when there are many).
std::string column_list(const std::vector<std::string>& header) {
  return internal::excerpt(fmt::format("{}", fmt::join(header, ", ")), 4 * internal::kExcerptBytes);
}

// What a header row says: which field is the time, and which fields the
// names asked for are.
struct Columns {
  int time = -1;
  std::vector<int> values;  // one a name, in the order asked
};

// Errors name the header's line (`where`), the name and the columns there are.
Columns resolve_columns(const std::vector<std::string>& header, const std::vector<std::string>& names,
                        const std::string& where) {
  Columns found;
  std::map<std::string_view, std::size_t, std::less<>> index;
  for (std::size_t k = 0; k < header.size(); ++k) {
    const auto [at, fresh] = index.emplace(header[k], k);
    if (!fresh)
      throw Error(where + "the header names '" + internal::excerpt(header[k]) + "' twice (fields " +
                  std::to_string(at->second) + " and " + std::to_string(k) + "); expected one name a column");
    if (!is_time_name(header[k])) continue;
    if (found.time >= 0)
      throw Error(where + "the header names two time columns, '" + header[static_cast<std::size_t>(found.time)] +
                  "' (field " + std::to_string(found.time) + ") and '" + header[k] + "' (field " + std::to_string(k) +
                  "); expected one");
    found.time = static_cast<int>(k);
  }
  if (found.time < 0) {
    std::string msg = where + "the header names no time column (expected one named " + time_names() +
                      "); its columns: " + column_list(header);
    if (auto near = internal::closest("time", header)) msg += " (is '" + *near + "' the time? name it 'time')";
    throw Error(msg);
  }
  for (const std::string& name : names) {
    const auto at = index.find(name);
    if (at == index.end()) {
      std::string msg = where + "no column named '" + internal::excerpt(name) + "'; the header's columns: " +
                        column_list(header);
      if (auto near = internal::closest(name, header)) msg += " (did you mean '" + *near + "'?)";
      throw Error(msg);
    }
    found.values.push_back(static_cast<int>(at->second));
  }
  return found;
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
          what + "expected comma-separated field numbers or column names after the last ':', found none");
  std::set<int> seen;
  std::set<std::string, std::less<>> seen_names;
  for (const std::string_view token : internal::split(fields, ',')) {
    const std::string_view t = internal::trim(token);
    require(!t.empty(), what + "expected a field number (0-based) or a column name, found '" +
                            internal::excerpt(token) + "'");
    // A token that starts like a number is one, so that "2x" is reported as
    // a bad number rather than looked up as a column.
    const bool numeric = (t.front() >= '0' && t.front() <= '9') || t.front() == '-' || t.front() == '+';
    if (!numeric) {
      require(source.fields.empty(), what + "expected a field number (0-based), found '" + internal::excerpt(token) +
                                         "'; FIELDS are all numbers or all column names");
      require(!is_time_name(t), what + "'" + internal::excerpt(t) + "' is the time column; expected value columns");
      require(seen_names.insert(std::string(t)).second,
              what + "column '" + internal::excerpt(t) + "' is listed twice");
      source.names.emplace_back(t);
      continue;
    }
    require(source.names.empty(), what + "expected a column name, found '" + internal::excerpt(token) +
                                      "'; FIELDS are all numbers or all column names");
    int field = -1;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), field);
    require(ec == std::errc{} && ptr == t.data() + t.size(),
            what + "expected a field number (0-based), found '" + internal::excerpt(token) + "'");
    require(field >= 2, what + "field " + std::to_string(field) +
                            ": expected a value field >= 2 (field 0 is the source id, 1 the time)");
    require(seen.insert(field).second, what + "field " + std::to_string(field) + " is listed twice");
    source.fields.push_back(field);
  }
  return source;
}

std::string DemonstrationSource::spec() const {
  return glob + ":" + (names.empty() ? join_fields(fields) : fmt::format("{}", fmt::join(names, ",")));
}

namespace {

// Reads `file` taking the value columns `numbers` (0-based field numbers) or
// `names` (from its header row), one of the two empty. The format is
// docs/algorithms.md §1: the first line that is neither blank nor a comment
// decides the separator (commas if it has one) and is the header when its
// field 1 is not a number, which a file without a header never has there
// (its time), so every file that read before the header existed reads the
// same.
Demonstration read_columns(const fs::path& file, const std::vector<int>& numbers,
                           const std::vector<std::string>& names) {
  const std::string file_name = name_of(file);
  require(!numbers.empty() || !names.empty(),
          file_name + ": no fields requested; expected at least one value field");
  for (int f : numbers) {
    require(f >= 2, file_name + ": field " + std::to_string(f) +
                        " requested; expected value fields >= 2 (0 = source id, 1 = time)");
  }
  std::istringstream in = open_text(file, "demonstration file", kMaxDemonstrationBytes);

  Demonstration demo;
  demo.file = file;
  std::vector<double> values;  // row-major, samples x fields
  std::vector<std::string_view> tokens;
  std::string line;
  int line_no = 0;
  int previous_line = 0;
  int first_comment = 0;
  int layout_line = 0;  // the first line that is neither blank nor a comment
  char separator = ' ';
  std::vector<std::string> header;
  int header_line = 0;
  int time_field = 1;
  std::vector<int> fields = numbers;  // as field numbers, once the header is read
  std::size_t needed =
      numbers.empty() ? 0 : static_cast<std::size_t>(*std::max_element(numbers.begin(), numbers.end())) + 1;

  // "field 3", or "field 3 (x)" when the header names it.
  auto label = [&](std::size_t field) {
    std::string out = "field " + std::to_string(field);
    if (field < header.size()) out += " (" + internal::excerpt(header[field]) + ")";
    return out;
  };
  // A decimal comma ("1,5") or a line in another kind of separator is read
  // as commas between fields; the message says which separator was assumed.
  auto separator_note = [&] {
    return separator == ','
               ? "; fields are separated by commas in this file (line " + std::to_string(layout_line) + " has one)"
               : std::string();
  };

  while (std::getline(in, line)) {
    ++line_no;
    std::string_view text = line;
    if (line_no == 1 && text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a UTF-8 BOM, as spreadsheets write
    const std::string_view trimmed = internal::trim(text);
    if (trimmed.empty()) continue;  // blank line
    if (trimmed.front() == '#') {   // comment line
      if (first_comment == 0) first_comment = line_no;
      continue;
    }
    const std::string where = file_name + ":" + std::to_string(line_no) + ": ";
    if (layout_line == 0) {
      layout_line = line_no;
      if (text.find(',') != std::string_view::npos) separator = ',';
    }
    split_fields(text, separator, &tokens);
    // (if, not require: a message built for every field would cost more than reading it)
    for (std::size_t k = 0; k < tokens.size(); ++k) {
      if (tokens[k].empty()) throw Error(where + label(k) + " is empty; expected a value between the commas");
    }
    if (layout_line == line_no) {
      double number = 0.0;
      const bool is_header =
          tokens.size() >= 2 && internal::parse_double(tokens[1], &number) == internal::ParseResult::not_a_number;
      if (is_header) {
        header_line = line_no;
        header.assign(tokens.begin(), tokens.end());
        const Columns found = resolve_columns(header, names, where);
        time_field = found.time;
        if (!names.empty()) fields = found.values;
        for (int f : fields) {
          if (static_cast<std::size_t>(f) >= header.size())
            throw Error(where + "field " + std::to_string(f) + " requested; the header names " +
                        std::to_string(header.size()) + " columns (fields 0 to " + std::to_string(header.size() - 1) +
                        "): " + column_list(header));
          if (f == time_field)
            throw Error(where + label(static_cast<std::size_t>(f)) + " is the time column; expected a value column");
        }
        needed = header.size();
        continue;
      }
      if (!names.empty()) {
        throw Error(where + "no header row, so column '" + internal::excerpt(names.front()) +
                    "' cannot be found by name: this line is a sample (its field 1 is a number)" +
                    (first_comment > 0 ? "; line " + std::to_string(first_comment) +
                                             " is a comment (a header row is written without '#')"
                                       : std::string()) +
                    "; give the fields by number, or start the file with a header row (docs/algorithms.md §1)");
      }
    }
    if (header_line > 0 && tokens.size() != needed) {
      throw Error(where + "expected " + std::to_string(needed) + " fields, as the header on line " +
                  std::to_string(header_line) + " names, found " + std::to_string(tokens.size()) + separator_note());
    }
    if (header_line == 0 && tokens.size() < needed) {
      throw Error(where + "expected at least " + std::to_string(needed) + " fields, found " +
                  std::to_string(tokens.size()) + separator_note());
    }
    auto number = [&](int field) {
      const std::string_view token = tokens[static_cast<std::size_t>(field)];
      double v = 0.0;
      switch (internal::parse_double(token, &v)) {
        case internal::ParseResult::ok:
          return v;
        case internal::ParseResult::not_finite:
          throw Error(where + label(static_cast<std::size_t>(field)) + ": expected a finite number, found '" +
                      internal::excerpt(token) + "'");
        case internal::ParseResult::not_a_number:
          break;
      }
      const bool spaced = std::any_of(token.begin(), token.end(),
                                      [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; });
      throw Error(where + label(static_cast<std::size_t>(field)) + ": expected a number, found '" +
                  internal::excerpt(token) + "'" + (spaced ? separator_note() : std::string()));
    };
    const double t = number(time_field);
    if (!demo.time_s.empty() && t < demo.time_s.back()) {
      throw Error(where + "timestamp " + internal::format_double(t) + " is earlier than " +
                  internal::format_double(demo.time_s.back()) + " on line " +
                  std::to_string(previous_line) + "; expected time not to go backwards");
    }
    demo.time_s.push_back(t);
    previous_line = line_no;
    for (int f : fields) values.push_back(number(f));
  }
  if (in.bad()) throw Error(file_name + ": read error: " + std::strerror(errno));
  if (demo.time_s.empty()) {
    if (header_line > 0)
      throw Error(file_name + ": no samples after the header row on line " + std::to_string(header_line) +
                  "; expected one sample a line");
    throw Error(file_name + (first_comment > 0 ? ": no samples, only comment lines" : ": empty file") +
                "; expected one sample a line (id, time, values)");
  }

  const auto rows = static_cast<Eigen::Index>(demo.time_s.size());
  const auto cols = static_cast<Eigen::Index>(fields.size());
  demo.values = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), rows, cols);
  return demo;
}

}  // namespace

Demonstration read_demonstration(const fs::path& file, const std::vector<int>& fields) {
  return read_columns(file, fields, {});
}

Demonstration read_demonstration(const fs::path& file, const DemonstrationSource& source) {
  require(source.fields.empty() || source.names.empty(),
          "demonstration source '" + internal::excerpt(source.spec()) +
              "': fields given both by number and by name; expected one or the other");
  return read_columns(file, source.fields, source.names);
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
  for (const fs::path& file : files) demos.push_back(read_demonstration(file, source));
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
