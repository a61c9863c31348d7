// The command line every cgda tool shares (docs/cli.md): the tool's bare
// name in usage lines and messages, --version (the project's version, from
// CMake), and one way to end on a usage error: a message that names the
// unknown option or argument, and exit status 2.
#pragma once

#include <charconv>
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

namespace detail {
inline bool is_number(const std::string& s) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc{} && ptr == s.data() + s.size();
}
}  // namespace detail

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
      if (a.size() > 1 && a[0] == '-' && !detail::is_number(a)) return usage_error(app, "unknown option '" + a + "'");
    if (!extras.empty()) return usage_error(app, "unexpected argument '" + extras.front() + "'");
    return usage_error(app, e.what());
  }
}

}  // namespace cgda::cli
