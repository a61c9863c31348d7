// Orderly stops of the real cgda-host on the embedded simulation
// (configs/paint.toml, no DDS): SIGINT and SIGTERM during a run hold the
// robot, write the report marked incomplete with the steps done so far and
// exit 130 / 143; a long evolution (FTE) stops between generations; --log
// has one JSON line per step, each on disk as the step ends. cgda-experiment
// stopped mid-run tabulates the runs it finished.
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
const fs::path kExperiment = fs::path(CGDA_BINARY_DIR) / "bin" / "cgda-experiment";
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

// cgda-host (or `program`) as a child process: stdout and stderr to files in `dir`.
class Child {
 public:
  Child(const fs::path& dir, const std::vector<std::string>& args, const fs::path& program = kHost) : dir_(dir) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const int out = ::open((dir / "stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = ::open((dir / "stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(out, 1);
      ::dup2(err, 2);
      if (::chdir(dir.c_str()) != 0) ::_exit(126);
      std::vector<char*> argv;
      std::string exe = program.string();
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
  // Waits until stdout (or stderr) has a line containing `text`; false
  // after `timeout` or when the process ended first.
  bool wait_for_output(const std::string& text, std::chrono::seconds timeout, const char* stream = "stdout.txt") {
    for (const auto deadline = Clock::now() + timeout; Clock::now() < deadline; std::this_thread::sleep_for(10ms)) {
      if (read(dir_ / stream).find(text) != std::string::npos) return true;
      if (finished()) return read(dir_ / stream).find(text) != std::string::npos;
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

// cgda-experiment on the test plugins' toy reach (two goals), each motor
// execution taking 0.5 s (testrobot's move_s), three runs: a SIGINT once
// the second run has begun stops that run in order. The first run is
// tabulated, the stopped one's report is kept, marked incomplete, no run
// starts after it, and the exit status is 130. Should the machine be slow
// enough for the signal to land in a later run, the same holds of that one.
TEST(Stop, ASignalMidExperimentTabulatesTheRunsFinished) {
  const fs::path dir = scratch("experiment");
  const fs::path plugins = fs::path(CGDA_BINARY_DIR) / "lib/cgda/test-plugins";
  std::ofstream(dir / "model.txt") << "# features: reach first\n0.2 0.1\n0.4 0.2\n";
  std::ofstream(dir / "toy.toml")
      << "[plugins]\npaths = [\"" << plugins.string() << "\"]\n"
      << "[action]\nname = \"reach\"\nmodel = \"model.txt\"\nscales = [0.1, 0.1]\n"
         "[[features]]\nplugin = \"testfeature\"\nnames = [\"reach\", \"first\"]\n"
         "[simulator]\nplugin = \"testsimulator\"\njoints = [\"j1\", \"j2\", \"j3\"]\n"
         "[robot]\nplugin = \"testrobot\"\njoints = [\"j3\", \"j2\", \"j1\"]\nmove_s = 0.5\n"
         "[genes]\njoints = [{ joint = \"j1\", lower_deg = -30.0, upper_deg = 60.0 },\n"
         "  { joint = \"j2\", lower_deg = -60.0, upper_deg = 30.0 }]\nhold_deg = { j3 = 5.0 }\n"
         "[optimizer]\nplugin = \"testoptimizer\"\npopulation = 6\n"
         "[strategy]\nplugin = \"teststrategy\"\ntc = 30\ntcf = 8\ntarget = 0.05\n";
  Child experiment(dir, {"--config", "toy.toml", "--strategies", "teststrategy", "-r", "3", "--out", "out"},
                   kExperiment);
  ASSERT_TRUE(experiment.wait_for_output("run 2/3", 120s, "stderr.txt")) << experiment.err();
  experiment.signal(SIGINT);
  const auto status = experiment.wait(60s);
  ASSERT_TRUE(status.has_value()) << "cgda-experiment did not stop:\n" << experiment.err();
  EXPECT_EQ(*status, 130) << experiment.err();
  const std::string err = experiment.err();
  EXPECT_THAT(err, HasSubstr("cgda-experiment: SIGINT: stopping"));
  // The run the signal cut short, and the runs before it, finished.
  int stopped = 0;
  for (int r = 2; r <= 3 && stopped == 0; ++r)
    if (err.find("teststrategy run " + std::to_string(r) + "/3 stopped") != std::string::npos) stopped = r;
  ASSERT_NE(stopped, 0) << err;
  for (int r = 1; r < stopped; ++r) {
    const json report = json::parse(read(dir / "out" / "runs" / ("teststrategy-" + std::to_string(r) + ".json")));
    EXPECT_EQ(report.at("complete"), true) << "run " << r;
  }
  const json cut = json::parse(read(dir / "out" / "runs" / ("teststrategy-" + std::to_string(stopped) + ".json")));
  EXPECT_EQ(cut.at("complete"), false);
  EXPECT_THAT(cut.at("error").get<std::string>(), HasSubstr("stopped by SIGINT"));
  for (int r = stopped + 1; r <= 3; ++r)
    EXPECT_FALSE(fs::exists(dir / "out" / "runs" / ("teststrategy-" + std::to_string(r) + ".json"))) << r;
  // The table: marked incomplete, of the runs finished; and the plots.
  const std::string md = read(dir / "out" / "table.md");
  EXPECT_THAT(md, HasSubstr("**Incomplete:** stopped by SIGINT during teststrategy run " + std::to_string(stopped) +
                            "/3. The table holds the " + std::to_string(stopped - 1) + " run"));
  EXPECT_THAT(md, HasSubstr("| TESTSTRATEGY |"));
  EXPECT_EQ(experiment.out(), md);
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "table.csv"));
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "goals.png"));
}

// A signal before any run finished: no table, the stopped run's report kept.
TEST(Stop, ASignalInTheFirstExperimentRunWritesNoTable) {
  const fs::path dir = scratch("experiment_first");
  Child experiment(dir,
                   {"--config", (kConfigs / "paint.toml").string(), "--strategies", "oet", "-r", "2", "--out", "out",
                    "--set", "strategy.tc=30000", "--set", "strategy.tcf=30000"},
                   kExperiment);
  ASSERT_TRUE(experiment.wait_for_output("[oet] goal", 120s, "stderr.txt")) << experiment.err();
  experiment.signal(SIGTERM);
  const auto status = experiment.wait(60s);
  ASSERT_TRUE(status.has_value()) << experiment.err();
  EXPECT_EQ(*status, 143) << experiment.err();
  EXPECT_THAT(experiment.err(), HasSubstr("stopped before the first run finished; no table written"));
  const json cut = json::parse(read(dir / "out" / "runs" / "oet-1.json"));
  EXPECT_EQ(cut.at("complete"), false);
  EXPECT_GT(cut.at("steps").size(), 0u);
  EXPECT_FALSE(fs::exists(dir / "out" / "table.md"));
  EXPECT_FALSE(fs::exists(dir / "out" / "runs" / "oet-2.json"));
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
