// Orderly stops of the real cgda-host on the embedded simulation
// (configs/paint.toml, no DDS): SIGINT and SIGTERM during a run hold the
// robot, write the report marked incomplete with the steps done so far and
// exit 130 / 143; a long evolution (FTE) stops between generations; --log
// has one JSON line per step, each on disk as the step ends.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::HasSubstr;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const fs::path kHost = fs::path(CGDA_BINARY_DIR) / "bin" / "cgda-host";
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(CGDA_BINARY_DIR) / "tests" / "e2e" / "stop_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

// cgda-host as a child process: stdout and stderr to files in `dir`.
class Child {
 public:
  Child(const fs::path& dir, const std::vector<std::string>& args) : dir_(dir) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const int out = ::open((dir / "stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = ::open((dir / "stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(out, 1);
      ::dup2(err, 2);
      if (::chdir(dir.c_str()) != 0) ::_exit(126);
      std::vector<char*> argv;
      std::string exe = kHost.string();
      argv.push_back(exe.data());
      std::vector<std::string> copy = args;
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(exe.c_str(), argv.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !status_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  // Waits until stdout has a line containing `text`; false after `timeout`
  // or when the process ended first.
  bool wait_for_output(const std::string& text, std::chrono::seconds timeout) {
    for (const auto deadline = Clock::now() + timeout; Clock::now() < deadline; std::this_thread::sleep_for(10ms)) {
      if (read(dir_ / "stdout.txt").find(text) != std::string::npos) return true;
      if (finished()) return read(dir_ / "stdout.txt").find(text) != std::string::npos;
    }
    return false;
  }
  void signal(int sig) { ::kill(pid_, sig); }
  // The exit status (128 + N if killed by signal N), or nullopt after timeout.
  std::optional<int> wait(std::chrono::seconds timeout) {
    for (const auto deadline = Clock::now() + timeout; Clock::now() < deadline; std::this_thread::sleep_for(10ms))
      if (finished()) return status_;
    return std::nullopt;
  }
  std::string out() const { return read(dir_ / "stdout.txt"); }
  std::string err() const { return read(dir_ / "stderr.txt"); }

 private:
  bool finished() {
    if (status_) return true;
    int raw = 0;
    if (::waitpid(pid_, &raw, WNOHANG) != pid_) return false;
    status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    return true;
  }
  fs::path dir_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// paint.toml with OET, each step's evolution a hundred times longer than
// the config's (tc 30000: 1000 generations a step; the config's whole run
// takes well under a second), so that a signal sent after the first
// step's progress line lands mid-run.
std::vector<std::string> long_oet_run() {
  return {"--config", (kConfigs / "paint.toml").string(), "--no-dds", "--set", "strategy.tc=30000",
          "--set",    "strategy.tcf=30000", "--report", "report.json", "--log", "steps.jsonl"};
}

// What every stopped run leaves: the report, valid JSON, incomplete with
// the reason, the steps done so far (> 0 when `some_steps`), and the log
// with one line per step, the same steps.
void expect_incomplete_record(const fs::path& dir, const std::string& reason, bool some_steps) {
  ASSERT_TRUE(fs::is_regular_file(dir / "report.json"));
  const json report = json::parse(read(dir / "report.json"));  // throws (fails the test) if not JSON
  EXPECT_EQ(report.at("complete"), false);
  EXPECT_THAT(report.at("error").get<std::string>(), HasSubstr(reason));
  const auto& steps = report.at("steps");
  if (some_steps) {
    EXPECT_GT(steps.size(), 0u);
  }
  EXPECT_LT(steps.size(), 30u);  // not the whole run (otc = 30 steps at most)
  EXPECT_GT(report.at("evaluations").get<long>(), 0);
  EXPECT_EQ(report.at("rit_s").size(), steps.size());
  if (fs::exists(dir / "steps.jsonl")) {
    const auto lines = lines_of(read(dir / "steps.jsonl"));
    ASSERT_EQ(lines.size(), steps.size());
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const json line = json::parse(lines[i]);
      EXPECT_EQ(line.at("step").get<std::size_t>(), i + 1);
      EXPECT_EQ(line.at("goal"), steps[i].at("goal"));
      EXPECT_EQ(line.at("joints_rad"), steps[i].at("joints_rad"));
      EXPECT_DOUBLE_EQ(line.at("features").at("painted_percent").get<double>(),
                       steps[i].at("features")[0].get<double>());
    }
  }
}

void stop_mid_run(int sig, const std::string& name) {
  const fs::path dir = scratch(name);
  Child host(dir, long_oet_run());
  ASSERT_TRUE(host.wait_for_output("[oet] goal", 120s)) << host.out() << host.err();
  const auto sent = Clock::now();
  host.signal(sig);
  const auto status = host.wait(120s);
  ASSERT_TRUE(status.has_value()) << "cgda-host did not stop:\n" << host.out() << host.err();
  std::cout << name << ": exited " << *status << " after "
            << std::chrono::duration<double>(Clock::now() - sent).count() << " s\n";
  EXPECT_EQ(*status, 128 + sig) << host.err();
  EXPECT_THAT(host.err(), HasSubstr(name + ": stopping"));
  EXPECT_THAT(host.out(), HasSubstr("[oet] stopped: "));
  EXPECT_THAT(host.out(), HasSubstr("report: report.json (incomplete)"));
  expect_incomplete_record(dir, "stopped by " + name, true);
}

TEST(Stop, SigintMidRunWritesTheIncompleteReportAndExits130) { stop_mid_run(SIGINT, "SIGINT"); }

TEST(Stop, SigtermMidRunWritesTheIncompleteReportAndExits143) { stop_mid_run(SIGTERM, "SIGTERM"); }

// The other signals a terminal, a shell or a timer sends by default keep
// the record too, each exiting 128 + its number.
TEST(Stop, SighupMidRunWritesTheIncompleteReportAndExits129) { stop_mid_run(SIGHUP, "SIGHUP"); }

TEST(Stop, SigquitMidRunWritesTheIncompleteReportAndExits131) { stop_mid_run(SIGQUIT, "SIGQUIT"); }

TEST(Stop, Sigusr1MidRunWritesTheIncompleteReportAndExits138) { stop_mid_run(SIGUSR1, "SIGUSR1"); }

TEST(Stop, SigalrmMidRunWritesTheIncompleteReportAndExits142) { stop_mid_run(SIGALRM, "SIGALRM"); }

// FTE evolves the whole trajectory before its first move (here up to
// 100000 generations of 10 candidates, 13 mental moves each): a stop
// during the evolution takes effect at the next generation, with no motor
// execution.
// `cgda-host ... | head -1`: the first progress line is read, then stdout
// is closed. The next line's EPIPE (SIGPIPE is ignored) stops the run in
// order: the report is written, incomplete, the reason said, and the
// status is the one a SIGPIPE gives (141).
TEST(Stop, AClosedStdoutStopsTheRunAndKeepsTheRecord) {
  const fs::path dir = scratch("closed_stdout");
  std::string command = "cd '" + dir.string() + "' && '" + kHost.string() + "'";
  for (const auto& a : long_oet_run()) command += " '" + a + "'";
  command += " 2> stderr.txt | head -1 > first.txt; echo ${PIPESTATUS[0]} > status.txt\n";
  std::ofstream(dir / "run.sh") << command;
  ASSERT_EQ(std::system(("bash '" + (dir / "run.sh").string() + "'").c_str()), 0);
  EXPECT_THAT(read(dir / "first.txt"), HasSubstr("[oet] goal"));
  EXPECT_EQ(read(dir / "status.txt"), "141\n") << read(dir / "stderr.txt");
  EXPECT_THAT(read(dir / "stderr.txt"), HasSubstr("its progress output was closed (EPIPE)"));
  expect_incomplete_record(dir, "stopped by its progress output was closed", true);
}

TEST(Stop, AStopDuringALongEvolutionEndsAtTheNextGeneration) {
  const fs::path dir = scratch("fte");
  Child host(dir, {"--config", (kConfigs / "paint.toml").string(), "--no-dds", "--set", "strategy.plugin=fte",
                   "--set", "strategy.tc=100000", "--set", "strategy.tcf=100000", "--report", "report.json"});
  // No progress line comes before the evolution ends: wait until the
  // evolution is surely under way (the plugins load in about a second).
  std::this_thread::sleep_for(4s);
  ASSERT_FALSE(host.wait(0s).has_value()) << host.out() << host.err();
  const auto sent = Clock::now();
  host.signal(SIGTERM);
  const auto status = host.wait(60s);
  ASSERT_TRUE(status.has_value()) << host.out() << host.err();
  const double took_s = std::chrono::duration<double>(Clock::now() - sent).count();
  std::cout << "FTE stopped " << took_s << " s after SIGTERM\n";
  EXPECT_EQ(*status, 143) << host.err();
  const json report = json::parse(read(dir / "report.json"));
  EXPECT_EQ(report.at("complete"), false);
  EXPECT_EQ(report.at("steps").size(), 0u);  // stopped before the first move
  EXPECT_GT(report.at("evaluations").get<long>(), 0);
  EXPECT_THAT(report.at("error").get<std::string>(), HasSubstr("stopped by SIGTERM"));
}

// A whole run with --log: one line per motor execution, the report complete.
TEST(Log, HasOneLinePerStepOfACompleteRun) {
  const fs::path dir = scratch("log");
  Child host(dir, {"--config", (kConfigs / "paint.toml").string(), "--no-dds", "--quiet", "--report", "report.json",
                   "--log", "steps.jsonl"});
  const auto status = host.wait(180s);
  ASSERT_TRUE(status.has_value());
  ASSERT_EQ(*status, 0) << host.err();
  const json report = json::parse(read(dir / "report.json"));
  EXPECT_EQ(report.at("complete"), true);
  EXPECT_TRUE(report.at("error").is_null());
  const auto lines = lines_of(read(dir / "steps.jsonl"));
  ASSERT_EQ(lines.size(), report.at("steps").size());
  double previous_time = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const json line = json::parse(lines[i]);
    EXPECT_EQ(line.at("step").get<std::size_t>(), i + 1);
    EXPECT_EQ(line.at("evaluations"), report.at("steps")[i].at("evaluations"));
    EXPECT_GE(line.at("time_s").get<double>(), previous_time);
    previous_time = line.at("time_s").get<double>();
    EXPECT_EQ(line.at("run"), json::parse(lines[0]).at("run"));
  }
}

}  // namespace
