// The runs of an experiment: checked before the first, then run one after
// another or `jobs` at once (a TBB pipeline hands them out in order, so
// that the first runs finish first and a stop leaves a prefix of them).
// Each run has its own host, and so its own plugins, simulators and
// random generators: a run's result depends on its seed alone, not on
// what runs beside it.
#include <algorithm>
#include <atomic>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <oneapi/tbb/parallel_pipeline.h>
#include <oneapi/tbb/task_arena.h>

#include "cgda/atomic_file.h"
#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/experiment.h"
#include "cgda/host.h"
#include "cgda/input_file.h"
#include "experiment_internal.h"

namespace fs = std::filesystem;

namespace cgda::experiment {
namespace {

// When the intervention config's robot is disturbed: the after_step of each
// [[robot.interventions]] (the simulated robot's table), in order; none if
// the config has no such table.
std::vector<int> intervention_moments(const Config& config) {
  std::vector<int> out;
  if (!config.has("robot")) return out;
  const Config robot = config.section("robot");
  if (!robot.has("interventions")) return out;
  for (const auto& table : robot.get_tables("interventions"))
    if (table.has("after_step")) out.push_back(table.get_int_as<int>("after_step", 1, 1, 1000000));
  return out;
}

// Whole lines of one run's progress, each prefixed with the run's name,
// written to a stream shared with the other runs under one lock: runs side
// by side never cut each other's lines.
class PrefixedLines : public std::streambuf {
 public:
  PrefixedLines(std::ostream& out, std::mutex& mutex, std::string prefix)
      : out_(out), mutex_(mutex), prefix_(std::move(prefix)) {}
  ~PrefixedLines() override {
    if (!line_.empty()) overflow('\n');
  }

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    line_.push_back(static_cast<char>(c));
    if (c == '\n') {
      std::lock_guard lock(mutex_);
      out_ << prefix_ << line_ << std::flush;
      line_.clear();
    }
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    for (std::streamsize i = 0; i < n; ++i) overflow(static_cast<unsigned char>(s[i]));
    return n;
  }

 private:
  std::ostream& out_;
  std::mutex& mutex_;
  std::string prefix_, line_;
};

// The report of repetition r (0-based) of `strategy`, or of the
// intervention config's (strategy empty): the first seed's as
// intervention.json, the others beside it.
fs::path report_file(const Plan& plan, const std::string& strategy, int r) {
  if (strategy.empty())
    return plan.out / "runs" / (r == 0 ? std::string("intervention.json") : fmt::format("intervention-{}.json", r + 1));
  return plan.out / "runs" / fmt::format("{}-{}.json", strategy, r + 1);
}

}  // namespace

std::vector<fs::path> outputs(const Plan& plan) {
  std::vector<fs::path> out;
  for (const char* name : {"table.md", "table.csv", "goals.png", "goals.svg", "mind.png", "mind.svg",
                           "intervention.png", "intervention.svg"})
    out.push_back(plan.out / name);
  for (int r = 0; r < plan.repetitions; ++r) out.push_back(report_file(plan, "", r));
  for (const auto& strategy : plan.strategies)
    for (int r = 0; r < plan.repetitions; ++r) out.push_back(report_file(plan, strategy, r));
  return out;
}

std::size_t Outcome::finished() const {
  std::size_t n = 0;
  for (const auto& [strategy, reports] : runs) n += reports.size();
  return n;
}

// One run of the plan: a strategy's repetition, or the intervention
// config's (strategy empty).
struct Job {
  std::string strategy;
  int repetition = 0;  // 0-based
  bool disturbed() const { return strategy.empty(); }
};

struct Runner::Impl {
  Plan plan;
  std::vector<std::string> features;
  // What the configs say, read by the checking hosts: the same for every
  // run, and so known to every process whatever runs it ran.
  ActionModel model;
  std::string action;
  std::vector<std::string> units, disturbed_units;
  std::vector<int> moments;
  std::mutex mutex;  // guards what follows
  std::set<Host*> running;
  std::string stop_reason;
  std::mutex progress_mutex;  // one progress line at a time

  HostOptions options_for(const Job& job, std::ostream* progress) const {
    HostOptions options;
    options.overrides = plan.overrides;
    if (!job.disturbed()) {
      options.overrides.push_back("strategy.plugin=" + job.strategy);
      if (const auto it = plan.strategy_overrides.find(job.strategy); it != plan.strategy_overrides.end())
        options.overrides.insert(options.overrides.end(), it->second.begin(), it->second.end());
    }
    options.seed = plan.first_seed + static_cast<std::uint64_t>(job.repetition);
    options.progress = progress;
    return options;
  }
  std::string name_of(const Job& job) const {
    return job.disturbed() ? fmt::format("intervention run {}/{}", job.repetition + 1, plan.repetitions)
                           : fmt::format("{} run {}/{}", job.strategy, job.repetition + 1, plan.repetitions);
  }
  fs::path report_of(const Job& job) const { return report_file(plan, job.strategy, job.repetition); }
  bool stopping() {
    std::lock_guard lock(mutex);
    return !stop_reason.empty();
  }
  void say(const std::string& line) {
    std::lock_guard lock(progress_mutex);
    std::cerr << line << std::flush;
  }
};

Runner::Runner(Plan plan) : impl_(std::make_unique<Impl>()) {
  auto& d = *impl_;
  d.plan = std::move(plan);
  const Plan& p = d.plan;
  require(!p.strategies.empty(), "an experiment needs at least one strategy");
  require(p.repetitions >= 1, "an experiment needs at least one repetition");
  require(p.jobs >= 1, "an experiment runs at least one run at a time");
  // No output may be one of the inputs (the config, the intervention
  // config): every file this experiment writes, checked before the first run.
  const auto written = outputs(p);
  std::vector<fs::path> inputs = {p.config};
  if (!p.intervention.empty()) inputs.push_back(p.intervention);
  for (const auto& output : written) check_not_an_input(output, inputs, "an experiment output");
  // Every strategy, the intervention config and the features are checked
  // before the first run: a typo in the last strategy is an error now, not
  // after the runs of the others. Each host is made and let go (no robot is
  // moved by making one); the runs make their own.
  for (const auto& strategy : p.strategies) {
    const auto host = Host::from_config(p.config, d.options_for({strategy, 0}, nullptr));
    if (d.features.empty()) {
      d.features = internal::shown_features(p.features, host.model().feature_names, p.config);
      d.model = host.model();
      d.action = host.action_name();
      d.units = host.units();
    }
  }
  if (!p.intervention.empty()) {
    const auto host = Host::from_config(p.intervention, d.options_for({"", 0}, nullptr));
    internal::shown_features(p.features, host.model().feature_names, p.intervention);
    d.disturbed_units = host.units();
    d.moments = intervention_moments(host.config());
  }
  // Every file those hosts read (the model, the world, the URDF, ...): no
  // output may be one of them either.
  for (const auto& output : written) check_not_an_input(output, inputs_read(), "an experiment output");
}

Runner::~Runner() = default;

void Runner::request_stop(const std::string& reason) {
  std::lock_guard lock(impl_->mutex);
  if (impl_->stop_reason.empty()) impl_->stop_reason = reason;
  for (Host* host : impl_->running) host->request_stop(reason);
}

Outcome Runner::run() {
  auto& d = *impl_;
  const Plan& p = d.plan;
  std::vector<Job> jobs;
  for (const auto& strategy : p.strategies)
    for (int r = 0; r < p.repetitions; ++r) jobs.push_back({strategy, r});
  const std::size_t table_jobs = jobs.size();
  for (int r = 0; !p.intervention.empty() && r < p.repetitions; ++r) jobs.push_back({"", r});

  // Each job's result, in the jobs' order, filled as the runs end.
  struct Result {
    std::optional<RunReport> report;  // finished
    bool cut = false;                 // started and stopped
    std::string json;                 // spread: the report to ship (finished or cut)
  };
  std::vector<Result> results(jobs.size());
  // The first failure, as text: the exception itself may belong to a
  // plugin that its host's end has unloaded, so it is not kept.
  std::optional<std::pair<bool, std::string>> failure;  // (a cgda::Error?, its message)
  std::mutex failure_mutex;

  // Spread over processes, this one runs every size()-th run from its rank.
  const bool spread = p.spread != nullptr && p.spread->size() > 1;
  const auto mine = [&](std::size_t i) {
    return !spread || static_cast<int>(i % static_cast<std::size_t>(p.spread->size())) == p.spread->rank();
  };
  const bool side_by_side = p.jobs > 1 || spread;
  const auto run_one = [&](std::size_t i) {
    const Job& job = jobs[i];
    const std::string name = d.name_of(job);
    // Side by side, each run's lines carry its name.
    std::optional<PrefixedLines> lines;
    std::optional<std::ostream> prefixed;
    std::ostream* progress = p.progress;
    if (side_by_side && p.progress != nullptr) {
      lines.emplace(*p.progress, d.progress_mutex, "[" + name + "] ");
      prefixed.emplace(&*lines);
      progress = &*prefixed;
    }
    const HostOptions options = d.options_for(job, progress);
    auto host = Host::from_config(job.disturbed() ? p.intervention : p.config, options);
    Result& result = results[i];
    if (job.disturbed()) {
      d.say(fmt::format("== {} {} with interventions (seed {}, {}/{})\n", host.action_name(), host.strategy_name(),
                        *options.seed, job.repetition + 1, p.repetitions));
    } else {
      d.say(fmt::format("== {} {} run {}/{} (seed {})\n", host.action_name(), job.strategy, job.repetition + 1,
                        p.repetitions, *options.seed));
    }
    {
      std::lock_guard lock(d.mutex);
      if (!d.stop_reason.empty()) return;  // stopped while this host was made: it never runs
      d.running.insert(&host);
    }
    std::optional<RunReport> report;
    std::exception_ptr failed;  // the run's own failure, not a stop
    try {
      report = host.run();
    } catch (...) {
      if (!host.stop_requested()) failed = std::current_exception();
    }
    {
      std::lock_guard lock(d.mutex);
      d.running.erase(&host);
    }
    const fs::path file = d.report_of(job);
    if (spread) {
      // Rank 0 writes every report: a rank may run where out/ is not.
      result.json = to_json(report ? *report : host.report());
    } else {
      // Made once the first run has a record to keep: a refused config
      // leaves no empty output folders behind.
      fs::create_directories(p.out / "runs");
      // Cut short or failed: its record is kept (marked incomplete, with
      // the error), not tabulated.
      write_report(report ? *report : host.report(), file);
    }
    if (failed) std::rethrow_exception(failed);
    if (!report) {
      result.cut = true;
      d.say(fmt::format("cgda-experiment: {}: {} stopped; its report {} is kept, marked incomplete{}\n",
                        d.stop_reason, name, file.string(), job.disturbed() ? "; no intervention plot written" : ""));
      return;
    }
    result.report = std::move(report);
    if (side_by_side && p.progress != nullptr) d.say(fmt::format("== {} finished\n", name));
  };
  // A run that fails stops the others (their reports kept) and no other
  // starts; the first failure is thrown again once they have ended.
  std::vector<std::optional<std::string>> failures(jobs.size());  // spread: each run's, to ship
  const auto failed = [&](std::size_t i, bool error, const std::string& message) {
    {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure.emplace(error, message);
      failures[i] = message;
    }
    request_stop("the failure of " + d.name_of(jobs[i]));
  };
  const auto guarded = [&](std::size_t i) {
    if (d.stopping()) return;
    try {
      run_one(i);
    } catch (const Error& e) {
      failed(i, true, e.what());
    } catch (const std::exception& e) {
      failed(i, false, e.what());
    }
  };
  // The intervention runs start once every table run has finished unstopped,
  // as one after another they would: a stop in the table leaves them out.
  const auto run_range = [&](std::size_t from, std::size_t to) {
    std::vector<std::size_t> here;
    for (std::size_t i = from; i < to; ++i)
      if (mine(i)) here.push_back(i);
    if (p.jobs == 1) {
      for (std::size_t k = 0; k < here.size() && !d.stopping(); ++k) guarded(here[k]);
      return;
    }
    tbb::task_arena arena(p.jobs);
    arena.execute([&] {
      std::size_t next = 0;
      tbb::parallel_pipeline(
          static_cast<std::size_t>(p.jobs),
          tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order,
                                              [&](tbb::flow_control& control) -> std::size_t {
                                                if (next == here.size() || d.stopping()) {
                                                  control.stop();
                                                  return 0;
                                                }
                                                return here[next++];
                                              }) &
              tbb::make_filter<std::size_t, void>(tbb::filter_mode::parallel, guarded));
    });
  };
  run_range(0, table_jobs);
  // Spread, the intervention's runs start whatever the other processes'
  // table runs did: a stop in one process is not seen by the others.
  if (!d.stopping() || spread) run_range(table_jobs, jobs.size());

  Outcome outcome;
  if (spread) {
    std::vector<Shipped> here;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (!mine(i)) continue;
      // Every report made (a failed run's too, incomplete), then the failure.
      const auto job = static_cast<std::uint32_t>(i);
      if (!results[i].json.empty())
        here.push_back({job, results[i].report ? Shipped::State::finished : Shipped::State::cut,
                        std::move(results[i].json)});
      if (failures[i]) here.push_back({job, Shipped::State::failed, *failures[i]});
    }
    const std::vector<Shipped> all = p.spread->gather(std::move(here));
    if (p.spread->rank() != 0) {
      outcome.elsewhere = true;
      return outcome;
    }
    // Rank 0: every process's reports written, tabulated as if run here;
    // the first failure (by the runs' order) is the experiment's.
    std::optional<std::size_t> first_failure;
    std::string failure_text;
    for (const Shipped& s : all) {
      require(s.job < jobs.size(), fmt::format("{}: a result for run {} of {}", p.spread->describe(), s.job,
                                               jobs.size()));
      const Job& job = jobs[s.job];
      if (s.state == Shipped::State::failed) {
        if (!first_failure || s.job < *first_failure) first_failure = s.job, failure_text = s.text;
        continue;
      }
      fs::create_directories(p.out / "runs");
      write_file_atomically(d.report_of(job), s.text, "the run report");
      results[s.job] = {};
      if (s.state == Shipped::State::finished)
        results[s.job].report = parse_report(s.text, d.name_of(job));
      else
        results[s.job].cut = true;
    }
    if (first_failure) throw Error(fmt::format("{}: {}", d.name_of(jobs[*first_failure]), failure_text));
  } else {
    if (failure && failure->first) throw Error(failure->second);
    if (failure) throw std::runtime_error(failure->second);
  }

  outcome.features = d.features;
  outcome.asked = table_jobs;
  outcome.model = d.model;
  outcome.action = d.action;
  outcome.units = d.units;
  outcome.disturbed_units = d.disturbed_units;
  outcome.moments = d.moments;
  {
    std::lock_guard lock(d.mutex);
    outcome.stop_reason = d.stop_reason;
  }
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    Result& result = results[i];
    if (result.cut) outcome.stopped.push_back(d.name_of(jobs[i]));
    if (!result.report) continue;
    if (jobs[i].disturbed())
      outcome.disturbed.push_back(std::move(*result.report));
    else
      outcome.runs[jobs[i].strategy].push_back(std::move(*result.report));
  }
  // Spread, a stop in another process shows as runs cut short there.
  if (spread && outcome.stop_reason.empty() && !outcome.stopped.empty()) outcome.stop_reason = "a stop in another process";
  return outcome;
}

}  // namespace cgda::experiment
