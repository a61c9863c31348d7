// cgda-jog: moves a robot by hand over its command topics (cgda/dds/jog.h),
// a joint or the tool point at a time, from a terminal: so that a person
// can make a demonstration on the simulated arm (cgda-world) while
// cgda-record records it. Keys on a terminal; one command a line when its
// input is not one (a script).
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cgda/config.h"
#include "cgda/dds/jog.h"
#include "cgda/dds/participant.h"
#include "cgda/error.h"
#include "cli.h"
#include "signal_stop.h"
#include "tool_participant.h"

namespace {

constexpr double kDeg = M_PI / 180;

// The terminal in raw mode (one key at a time, no echo) while it lives.
class RawTerminal {
 public:
  RawTerminal() {
    if (tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~RawTerminal() {
    if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

 private:
  termios saved_{};
  bool active_ = false;
};

struct Steps {
  double joint_rad = 2 * kDeg;
  double tool_m = 0.01;
};

std::string screen(cgda::dds::Jog& jog, std::size_t selected, const Steps& steps, const std::string& last) {
  std::string out = "\x1b[H\x1b[2J";
  out += fmt::format("cgda-jog  {} on DDS domain {}  (commands to {})\n\n", jog.part(), jog.domain_id(),
                     jog.command_topic());
  const auto state = jog.state();
  const auto limits = jog.limits();
  for (std::size_t k = 0; k < jog.joints().size(); ++k) {
    const std::string at = state && k < state->positions.size() ? fmt::format("{:8.2f}", state->positions[k] / kDeg)
                                                                : "       ?";
    out += fmt::format("{} {} {:<20} {} deg   [{:.0f}, {:.0f}]\n", k == selected ? ">" : " ", k + 1, jog.joints()[k],
                       at, limits[k].first / kDeg, limits[k].second / kDeg);
  }
  if (const auto tool = jog.tool())
    out += fmt::format("\ntool  x {:+.4f}  y {:+.4f}  z {:+.4f} m\n", tool->x(), tool->y(), tool->z());
  if (!state)
    out += fmt::format("\nno state yet on {}\n", jog.state_topic());
  else if (!state->refusing.empty())
    out += fmt::format("\nthe robot refuses commands: {}\n", state->refusing);
  out += fmt::format("\nstep {:.1f} deg, {:.0f} mm   last: {}\n", steps.joint_rad / kDeg, steps.tool_m * 1e3, last);
  out += "keys: 1-9 joint, + - (or right, left) move it, x X y Y z Z move the tool (+ then -),\n"
         "      [ ] halve or double the steps, h hold, q quit\n";
  return out;
}

// A line of a script: "joint N DEG", "tool X Y Z" [mm], "hold", "quit".
std::optional<cgda::dds::Jog::Step> run_line(cgda::dds::Jog& jog, const std::string& line, bool& quit) {
  std::istringstream in(line);
  std::string word;
  if (!(in >> word) || word[0] == '#') return std::nullopt;
  if (word == "quit") {
    quit = true;
    return std::nullopt;
  }
  if (word == "hold") return jog.hold();
  if (word == "joint") {
    std::size_t n = 0;
    double deg = 0;
    if (in >> n >> deg && n >= 1 && n <= jog.joints().size() && std::isfinite(deg)) return jog.joint(n - 1, deg * kDeg);
  } else if (word == "tool") {
    double x = 0, y = 0, z = 0;
    if (in >> x >> y >> z && std::isfinite(x) && std::isfinite(y) && std::isfinite(z))
      return jog.tool(Eigen::Vector3d(x, y, z) / 1e3);
  }
  return cgda::dds::Jog::Step{false, fmt::format("not a command: '{}' (joint N DEG, tool X Y Z mm, hold, quit)", line),
                              {}};
}

// One key: selects a joint, changes the steps, or makes a step.
std::optional<cgda::dds::Jog::Step> press(cgda::dds::Jog& jog, const std::string& k, std::size_t& selected,
                                          Steps& steps) {
  if (k.size() == 1 && k[0] >= '1' && k[0] <= '9' && static_cast<std::size_t>(k[0] - '1') < jog.joints().size())
    selected = static_cast<std::size_t>(k[0] - '1');
  else if (k == "+" || k == "=" || k == "\x1b[C")
    return jog.joint(selected, steps.joint_rad);
  else if (k == "-" || k == "\x1b[D")
    return jog.joint(selected, -steps.joint_rad);
  else if (k == "[")
    steps.joint_rad /= 2, steps.tool_m /= 2;
  else if (k == "]")
    steps.joint_rad = std::min(steps.joint_rad * 2, 45 * kDeg), steps.tool_m = std::min(steps.tool_m * 2, 0.2);
  else if (k == "h")
    return jog.hold();
  else if (k.size() == 1 && std::string("xXyYzZ").find(k[0]) != std::string::npos) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[std::tolower(k[0]) - 'x'] = std::isupper(k[0]) ? -steps.tool_m : steps.tool_m;
    return jog.tool(d);
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Moves a robot by hand over its command topics: a joint, or the tool point along the root\n"
      "frame's axes, a step at a time, so that a demonstration can be made on the simulated arm\n"
      "(cgda-world) while cgda-record records it. Each step is sent once the world config's mind\n"
      "(its [simulator]) finds it within the joints' limits and its path out of the world's objects.",
      "cgda-jog"};
  cgda::cli::setup(app, "cgda-jog");
  std::string config_file, part, security_dir, identity;
  std::optional<int> domain;
  double step_deg = 2, step_mm = 10, max_velocity = 0.5;
  app.add_option("--config,-c", config_file,
                 "The config cgda-world runs (its [simulator], [robot] parts and [dds]), e.g. configs/paint-world.toml")
      ->required();
  app.add_option("--part", part, "The body part to jog (default: the part with the most joints)");
  app.add_option("--step-deg", step_deg, "A joint step [deg] (default: 2)")->check(CLI::Range(0.01, 45.0));
  app.add_option("--step-mm", step_mm, "A tool step [mm] (default: 10)")->check(CLI::Range(0.1, 200.0));
  app.add_option("--max-velocity", max_velocity, "The speed of each command [rad/s] (default: 0.5)")
      ->check(CLI::Range(0.01, 10.0));
  app.add_option("--domain,-d", domain, "DDS domain id (default: the --config [dds] domain, else env CGDA_DOMAIN, else 0)")
      ->check(CLI::Range(0, cgda::dds::kMaxDomainId));
  cgda::dds::tools::add_security_options(app, security_dir, identity, "--config's [dds.security]",
                                         "host, the identity allowed to command the robot");
  app.footer(
      "On a terminal: keys (shown on screen). Otherwise one command a line from stdin:\n"
      "  joint N DEG     the part's joint N (1-based) by DEG degrees\n"
      "  tool X Y Z      the tool point by X Y Z millimetres along the root frame's axes\n"
      "  hold            stay where the part is; quit\n"
      "Each line's outcome goes to stdout (sent, or why not). Exit status: 0 on quit or end of\n"
      "input; 2 for a bad command line or config. The participant is localhost-only.\n"
      "Example: cgda-world --config configs/paint-world.toml &  cgda-jog --config configs/paint-world.toml");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;

  try {
    cgda::cli::SignalStop signals("cgda-jog", "quitting");
    cgda::dds::Jog::Options options;
    options.domain = domain;
    options.part = part;
    options.max_velocity = max_velocity;
    options.security_dir = security_dir;
    options.identity = identity;
    cgda::dds::Jog jog(cgda::Config::load(config_file), options);
    Steps steps{step_deg * kDeg, step_mm / 1e3};
    if (!isatty(STDIN_FILENO)) {
      bool quit = false;
      std::string line;
      while (!quit && signals.signal() == 0 && std::getline(std::cin, line)) {
        // A script waits for the robot's state (up to 10 s: discovery on a
        // loaded machine) rather than failing its first step.
        for (int i = 0; i < 500 && !jog.state(); ++i) usleep(20000);
        const auto step = run_line(jog, line, quit);
        if (!step) continue;
        // Each step done before the next (and before the end: the robot
        // side holds once its controller goes away).
        const bool arrived = step->sent && jog.wait(*step, 30.0);
        std::cout << (step->sent ? "sent: " : "refused: ") << step->message
                  << (step->sent && !arrived ? " (not reached within 30 s)" : "") << std::endl;
      }
      return 0;
    }
    RawTerminal raw;
    std::size_t selected = 0;
    std::string last = "none";
    while (signals.signal() == 0) {
      std::cout << screen(jog, selected, steps, last) << std::flush;
      pollfd in{STDIN_FILENO, POLLIN, 0};
      if (poll(&in, 1, 100) <= 0) continue;
      char buffer[64] = {};
      const ssize_t n = read(STDIN_FILENO, buffer, sizeof buffer);
      if (n <= 0) continue;
      // Keys typed (or pasted) quickly arrive together: one at a time, an
      // arrow's escape sequence as one.
      const std::string keys(buffer, static_cast<std::size_t>(n));
      bool quit = false;
      for (std::size_t at = 0; at < keys.size() && !quit;) {
        const std::size_t len = keys.compare(at, 2, "\x1b[") == 0 && at + 2 < keys.size() ? 3 : 1;
        const std::string k = keys.substr(at, len);
        at += len;
        quit = k == "q";
        if (const auto step = press(jog, k, selected, steps)) last = (step->sent ? "sent " : "refused: ") + step->message;
      }
      if (quit) break;
    }
    std::cout << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cgda-jog: error: " << e.what() << "\n";
    return 2;
  }
}
