// The command line every cgda tool shares (docs/cli.md): the tool's bare
// name in usage lines and messages, --version (the project's version, from
// CMake), and one way to end on a usage error: a message that names the
// unknown option or argument, and exit status 2.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#ifndef CGDA_VERSION
#error "CGDA_VERSION is defined by the cgda_cli target (framework/CMakeLists.txt)"
#endif

namespace cgda::cli {

// Exit status of every tool when the command line (or the config) is wrong.
inline constexpr int kUsageError = 2;

// Names the tool (usage lines say NAME, not the path it was started by) and
// gives it --version.
inline void setup(CLI::App& app, const std::string& name) {
  app.name(name);
  app.set_version_flag("--version", name + " " + CGDA_VERSION, "Print the version and exit");
}

// "NAME: error: MESSAGE (run NAME --help for usage)" on stderr; returns 2.
inline int usage_error(const CLI::App& app, const std::string& message) {
  std::cerr << app.get_name() << ": error: " << message << " (run " << app.get_name() << " --help for usage)\n";
  return kUsageError;
}

// At most 80 bytes of a command-line argument for a message, longer ones
// cut and marked "…(N bytes)" (as libcgda's messages quote bad input).
inline std::string excerpt(const std::string& text, std::size_t max = 80) {
  if (text.size() <= max) return text;
  std::size_t cut = max;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "\u2026(" + std::to_string(text.size()) + " bytes)";
}

namespace detail {
inline bool is_number(const std::string& s) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc{} && ptr == s.data() + s.size();
}

// A validator of a number option that must be finite and, by `sign`, > 0
// (1), >= 0 (0) or anything (-1). CLI11's PositiveNumber and
// NonNegativeNumber let "nan" through (NaN <= 0 is false) and take "inf"
// and "1e999": a --duration nan would never end. Text that is no number
// at all is left to the option's own conversion, which names it.
// At most `max`, when given (a duration's bound, so that it converts to a
// clock's nanoseconds without overflow).
inline CLI::Validator finite_number(int sign, const std::string& name, std::optional<double> max = {}) {
  return CLI::Validator(
      [sign, max](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str()) return {};
        if (!std::isfinite(v))
          return "expected a finite number, found " + excerpt(text);
        if (sign > 0 && !(v > 0)) return "expected a number > 0, found " + excerpt(text);
        if (sign == 0 && !(v >= 0)) return "expected a number >= 0, found " + excerpt(text);
        if (max && v > *max)
          return "expected at most " + std::to_string(static_cast<long long>(*max)) + ", found " + excerpt(text);
        return {};
      },
      name);
}
}  // namespace detail

// Number options: finite (no nan, inf or overflow), and > 0 or >= 0.
inline const CLI::Validator kFinite = detail::finite_number(-1, "FINITE");
inline const CLI::Validator kPositive = detail::finite_number(1, "POSITIVE");
inline const CLI::Validator kNonNegative = detail::finite_number(0, "NONNEGATIVE");
// Durations in seconds: finite, and at most 1e9 s (31 years; more would
// overflow a deadline in nanoseconds).
inline constexpr double kMaxSeconds = 1e9;
inline const CLI::Validator kSeconds = detail::finite_number(0, "SECONDS", kMaxSeconds);
inline const CLI::Validator kPositiveSeconds = detail::finite_number(1, "SECONDS", kMaxSeconds);

// CLI11's own messages quote the bad argument whole ("Could not convert:
// --tmin = xxxx..."): cut to a few hundred bytes.
inline std::string excerpt_message(const std::string& message) { return excerpt(message, 240); }

// Parses the command line. Returns std::nullopt when the tool goes on, else
// the status to exit with: 0 after --help or --version (printed on stdout),
// 2 after a usage error. An argument no option took is named first, before
// what else is wrong (a missing required option), since it is most often
// the cause (a misspelt option).
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const auto extras = app.remaining();
    for (const std::string& a : extras)
      if (a.size() > 1 && a[0] == '-' && !detail::is_number(a))
        return usage_error(app, "unknown option '" + excerpt(a) + "'");
    if (!extras.empty()) return usage_error(app, "unexpected argument '" + excerpt(extras.front()) + "'");
    return usage_error(app, excerpt_message(e.what()));
  }
}

}  // namespace cgda::cli
