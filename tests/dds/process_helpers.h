// Running a shell command from a test, bounded by coreutils `timeout` so a
// hung peer cannot hang CI; output and exit code captured.
#pragma once

#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "cgda/dds/world_server.h"

extern char** environ;

namespace cgda::dds::test {

struct Run {
  int exit_code = -1;  // of the shell command; 124 when `timeout` killed it
  std::string output;  // stdout and stderr
};

inline Run run(const std::string& command, int timeout_s = 30) {
  const std::string bounded = "timeout -k 2 " + std::to_string(timeout_s) + " sh -c '" + command + "' 2>&1";
  Run result;
  FILE* pipe = ::popen(bounded.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// Whether this process may make a network namespace (root, or user
// namespaces allowed); the reason when not.
inline std::string why_no_network_namespace() {
  const Run probe = run("unshare -n sh -c \"ip link set lo up && ip -o link\"", 10);
  if (probe.exit_code == 0) return {};
  return "unshare -n failed (exit " + std::to_string(probe.exit_code) + "): " + probe.output;
}

// A child process (no shell, so that SIGKILL reaches the program itself);
// -1 when it could not be started.
inline pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

// After an event at `from` (a controller killed), when the world had run
// `ticks_at_from` ticks: the seconds until the world was holding, the
// world's own ticks until then, and the seconds until the last change of
// any joint once it held and stood still for 300 ms; watched every
// millisecond for at most 15 s; -1 for what did not happen.
// The ticks say how long the world drove the arm before it held; the
// seconds also count any time the world's thread was not running (a
// loaded machine), when the arm was not driven either.
struct HoldTimes {
  double holding_s = -1;
  std::int64_t holding_ticks = -1;
  double stopped_s = -1;
};
inline HoldTimes hold_times(const WorldServer& world, std::chrono::steady_clock::time_point from,
                            std::int64_t ticks_at_from) {
  using Clock = std::chrono::steady_clock;
  const auto since = [from](Clock::time_point t) { return std::chrono::duration<double>(t - from).count(); };
  HoldTimes out;
  std::vector<double> last = world.joint_positions();
  auto changed = Clock::now();
  for (auto deadline = from + std::chrono::seconds(15); Clock::now() < deadline;
       std::this_thread::sleep_for(std::chrono::milliseconds(1))) {
    const auto q = world.joint_positions();
    if (out.holding_s < 0) {
      if (const auto stats = world.stats(); stats.holding) {
        out.holding_s = since(Clock::now());
        out.holding_ticks = stats.ticks - ticks_at_from;
      }
    }
    if (q != last) {
      last = q;
      changed = Clock::now();
    } else if (Clock::now() - changed >= std::chrono::milliseconds(300) && out.holding_s >= 0) {
      out.stopped_s = since(changed);
      break;
    }
  }
  return out;
}

}  // namespace cgda::dds::test
