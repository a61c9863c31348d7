// Running a shell command from a test, bounded by coreutils `timeout` so a
// hung peer cannot hang CI; output and exit code captured.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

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

}  // namespace cgda::dds::test
