// cgda-host's --timings, beside cli.h: where the process's time went,
// phase by phase, timed by marks and printed on stderr when the object is
// destroyed.
#pragma once

#include <chrono>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>

#include <fmt/format.h>

namespace cgda::cli {

// --timings: where the process's time went, phase by phase, on stderr
// when main returns (declared first in main, so destroyed last: after the
// host and the DDS participants, whose teardown it times too).
class Timings {
 public:
  using Clock = std::chrono::steady_clock;
  Timings() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    before_main_ = seconds(u.ru_utime) + seconds(u.ru_stime);
  }
  Timings(const Timings&) = delete;
  Timings& operator=(const Timings&) = delete;
  ~Timings() {
    if (!on) return;
    mark("teardown: the host, its plugins, DDS");
    std::cerr << fmt::format("cgda-host: timings\n  {:<44} {:8.1f} ms\n", "before main (CPU: loading the libraries)",
                             1e3 * before_main_);
    double total = 0;
    for (const auto& [what, s] : phases_) {
      std::cerr << fmt::format("  {:<44} {:8.1f} ms\n", what, 1e3 * s);
      total += s;
    }
    std::cerr << fmt::format("  {:<44} {:8.1f} ms\n", "total from main", 1e3 * total);
  }
  void mark(const std::string& what) {
    const auto now = Clock::now();
    phases_.emplace_back(what, std::chrono::duration<double>(now - last_).count());
    last_ = now;
  }
  // Phases measured elsewhere (the host's), taken as this one's.
  void add(const std::vector<std::pair<std::string, double>>& phases, const std::string& prefix) {
    for (const auto& [what, s] : phases) phases_.emplace_back(prefix + what, s);
    last_ = Clock::now();
  }
  bool on = false;

 private:
  static double seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); }
  double before_main_ = 0;
  Clock::time_point last_ = Clock::now();
  std::vector<std::pair<std::string, double>> phases_;
};

}  // namespace cgda::cli
