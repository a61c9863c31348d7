// The experiment's figures: Fig. 4 (goals.png, .svg: the generalized
// action against what each strategy achieved at each goal), the mind
// against the world (mind.png, .svg) and, with an intervention config, its
// features over the moves against an undisturbed run (intervention.png, .svg).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "cgda/experiment.h"
#include "cgda/plot.h"
#include "experiment_internal.h"

namespace cgda::experiment {

using namespace internal;

namespace {

// Feature f of a run at each goal j: its value after the last move aimed at
// goal j, or at an earlier one when the run went past j without aiming at
// it (OET's localization may skip goals); none before the run's first
// move's goal and after the furthest goal it aimed at.
std::vector<std::optional<double>> at_goals(const RunReport& report, int f, int n) {
  std::vector<std::optional<double>> last(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n));
  int furthest = -1;
  for (const auto& step : report.steps)
    if (step.move.goal >= 0 && step.move.goal < n) {
      last[static_cast<std::size_t>(step.move.goal)] = step.features[f];
      furthest = std::max(furthest, step.move.goal);
    }
  std::optional<double> carried;
  for (int j = 0; j <= furthest; ++j) {
    if (last[static_cast<std::size_t>(j)]) carried = last[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(j)] = carried;
  }
  return out;
}

// A run's retries, as rings added to the chart: the moves that did not
// advance the goal (the next move aimed at the same goal), feature f after
// each, at x_of(move); nothing when the run made none.
template <class X>
void add_retries(plot::Chart& chart, const RunReport& report, int f, X x_of, const std::string& label,
                 const std::array<unsigned char, 3>& colour) {
  plot::Series s{label + " retries", {}, {}, colour, true, false};
  s.line = false;
  s.hollow = true;
  for (std::size_t i = 0; i + 1 < report.steps.size(); ++i)
    if (report.steps[i + 1].move.goal == report.steps[i].move.goal)
      s.x.push_back(x_of(i, report.steps[i])), s.y.push_back(report.steps[i].features[f]);
  if (!s.x.empty()) chart.series.push_back(std::move(s));
}

// The charts as NAME.png (a preview) and NAME.svg (the figure to print),
// their names added to `written`.
void write_charts(const std::vector<plot::Chart>& charts, const std::filesystem::path& out, const std::string& name,
                  std::vector<std::string>& written) {
  plot::write_png(charts, out / (name + ".png"));
  plot::write_svg(charts, out / (name + ".svg"));
  written.insert(written.end(), {name + ".png", name + ".svg"});
}

}  // namespace

std::vector<std::string> write_plots(const Plan& plan, const Outcome& outcome) {
  std::vector<std::string> written;
  const auto unit_of = [&](const std::string& name) {
    const int i = feature_index(outcome.model.feature_names, name);
    return i >= 0 && i < static_cast<int>(outcome.units.size()) ? outcome.units[static_cast<std::size_t>(i)] : std::string();
  };
  const std::string seeds = seed_range(plan.first_seed, plan.repetitions);
  // Fig. 4: per feature, the generalized action against what each
  // strategy achieved at each goal: a band of mean ± sd over every run,
  // the first run as a line, its retries as rings.
  std::vector<plot::Chart> charts;
  for (int f = 0; f < outcome.model.m(); ++f) {
    const std::string name = f < static_cast<int>(outcome.model.feature_names.size()) ? outcome.model.feature_names[f]
                                                                               : fmt::format("feature {}", f);
    plot::Chart chart{fmt::format("{}: {}", outcome.action, name), "intermediate goal",
                            labelled(name, unit_of(name)), {}};
    plot::Series x{"generalized action", {}, {}, plot::color(0), true, true};
    for (int j = 0; j < outcome.model.n(); ++j) x.x.push_back(j + 1), x.y.push_back(outcome.model.goals(j, f));
    chart.series.push_back(x);
    int k = 1;
    for (const auto& strategy : tabulated(plan, outcome)) {
      const auto colour = plot::color(k++);
      const std::string shown = display_name(strategy);
      // The band: at each goal, over the runs that got there.
      plot::Series band{shown + " mean ± sd", {}, {}, colour, false, false};
      band.line = false;
      std::vector<std::vector<std::optional<double>>> per_run;
      for (const auto& report : outcome.runs.at(strategy)) per_run.push_back(at_goals(report, f, outcome.model.n()));
      for (int j = 0; j < outcome.model.n(); ++j) {
        Stat s;
        for (const auto& values : per_run)
          if (values[static_cast<std::size_t>(j)]) s.values.push_back(*values[static_cast<std::size_t>(j)]);
        if (s.values.empty()) continue;
        band.x.push_back(j + 1), band.y.push_back(s.mean());
        band.band_low.push_back(s.mean() - s.sd()), band.band_high.push_back(s.mean() + s.sd());
      }
      chart.series.push_back(band);
      const RunReport& first = outcome.runs.at(strategy).front();
      plot::Series line{fmt::format("{} seed {}", shown, first.seed), {}, {}, colour, true, false};
      const auto values = per_run.front();
      for (int j = 0; j < outcome.model.n(); ++j)
        if (values[static_cast<std::size_t>(j)])
          line.x.push_back(j + 1), line.y.push_back(*values[static_cast<std::size_t>(j)]);
      chart.series.push_back(line);
      add_retries(
          chart, first, f, [](std::size_t, const StepRecord& step) { return static_cast<double>(step.move.goal + 1); },
          shown, colour);
    }
    chart.note = fmt::format("Bands: mean ± sd over {} (the feature after the last move aimed at each goal); "
                             "lines: seed {}; rings: its retries.",
                             seeds, plan.first_seed);
    charts.push_back(chart);
  }
  write_charts(charts, plan.out, "goals", written);

  // The mind against the world: per feature, every move's prediction
  // (x) against what was perceived after it (y), over every run; on the
  // dashed diagonal the world did what the mind predicted.
  std::vector<plot::Chart> mind_charts;
  for (int f = 0; f < outcome.model.m(); ++f) {
    const std::string name = f < static_cast<int>(outcome.model.feature_names.size()) ? outcome.model.feature_names[f]
                                                                               : fmt::format("feature {}", f);
    const std::string unit = unit_of(name);
    plot::Chart chart{fmt::format("{}: {}, predicted against perceived", outcome.action, name),
                            labelled("predicted by the mind", unit), labelled("perceived", unit), {}};
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    int k = 0;
    for (const auto& strategy : tabulated(plan, outcome)) {
      plot::Series points{display_name(strategy), {}, {}, plot::color(++k), true, false};
      points.line = false;
      for (const auto& report : outcome.runs.at(strategy))
        for (const StepRecord& step : report.steps) {
          if (step.move.predicted.size() <= f || !std::isfinite(step.move.predicted[f])) continue;
          points.x.push_back(step.move.predicted[f]);
          points.y.push_back(step.features[f]);
          lo = std::min({lo, points.x.back(), points.y.back()});
          hi = std::max({hi, points.x.back(), points.y.back()});
        }
      if (!points.x.empty()) chart.series.push_back(std::move(points));
    }
    if (chart.series.empty()) continue;  // no strategy predicted its moves
    plot::Series diagonal{"perceived = predicted", {lo, hi}, {lo, hi}, plot::color(0), false, true};
    chart.series.insert(chart.series.begin(), diagonal);
    chart.note = fmt::format("One point per motor execution of every run ({}).", seeds);
    mind_charts.push_back(std::move(chart));
  }
  if (!mind_charts.empty()) {
    write_charts(mind_charts, plan.out, "mind", written);
  }

  // The intervention plot, of every seed's disturbed run.
  if (!plan.intervention.empty() && !outcome.disturbed.empty() && outcome.complete()) {
    const RunReport& disturbed = outcome.disturbed.front();
    // One chart per shown feature: its value after each move, disturbed
    // against undisturbed (nothing is assumed of it before the first move):
    // mean ± sd over the runs that made that many moves, and the first
    // seed's run as a line.
    const auto plotted = shown_features(plan.features, disturbed.feature_names, plan.intervention);
    const auto undisturbed_it = outcome.runs.find(disturbed.strategy);
    std::vector<plot::Chart> intervention_charts;
    for (const auto& name : plotted) {
      const int u = feature_index(disturbed.feature_names, name);
      const std::string unit = u >= 0 ? outcome.disturbed_units[static_cast<std::size_t>(u)] : "";
      plot::Chart chart{fmt::format("{} over the run", name), "motor execution", labelled(name, unit), {}};
      const auto add = [&](const std::vector<RunReport>& reports, const std::string& label, int c) {
        const RunReport& r = reports.front();
        const int g = feature_index(r.feature_names, name);
        if (g < 0) return;
        plot::Series band{label + " ± sd", {}, {}, plot::color(c), false, false};
        band.line = false;
        std::size_t longest = 0;
        for (const auto& report : reports) longest = std::max(longest, report.steps.size());
        for (std::size_t i = 0; i < longest; ++i) {
          Stat at;
          for (const auto& report : reports)
            if (i < report.steps.size()) at.values.push_back(report.steps[i].features[g]);
          band.x.push_back(static_cast<double>(i + 1)), band.y.push_back(at.mean());
          band.band_low.push_back(at.mean() - at.sd()), band.band_high.push_back(at.mean() + at.sd());
        }
        chart.series.push_back(band);
        plot::Series s{fmt::format("{}, seed {}", label, r.seed), {}, {}, plot::color(c), true, false};
        for (std::size_t i = 0; i < r.steps.size(); ++i)
          s.x.push_back(static_cast<double>(i + 1)), s.y.push_back(r.steps[i].features[g]);
        chart.series.push_back(s);
        add_retries(
            chart, r, g, [](std::size_t i, const StepRecord&) { return static_cast<double>(i + 1); }, label,
            plot::color(c));
      };
      if (undisturbed_it != outcome.runs.end())
        add(undisturbed_it->second, display_name(disturbed.strategy) + " undisturbed", 2);
      add(outcome.disturbed, display_name(disturbed.strategy) + " disturbed", 1);
      // The simulated robot applies it after that motor execution, before
      // the perception that follows: that move's point already shows it.
      for (int after : outcome.moments)
        chart.marks.push_back({static_cast<double>(after), fmt::format("intervention after move {}", after)});
      chart.note = fmt::format("Bands: mean ± sd over {} (after move k: the runs that made k moves); lines: "
                               "seed {}; rings: its retries.",
                               seeds, plan.first_seed);
      intervention_charts.push_back(chart);
    }
    write_charts(intervention_charts, plan.out, "intervention", written);
  }
  return written;
}

}  // namespace cgda::experiment
