#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/strategy.h"

namespace cgda {

StrategySettings StrategySettings::read(const Config& config) {
  StrategySettings s;
  s.termination.max_generations = static_cast<int>(config.get_int("tc", 300, 0, 1000000));
  s.termination.max_stagnation = static_cast<int>(config.get_int("tcf", 75, 1, 1000000));
  s.termination.target_fitness = config.get_number("target_fitness", 0.0);
  s.otc = static_cast<int>(config.get_int("otc", 30));
  if (s.otc < 1) config.fail("otc", fmt::format("expected an integer >= 1 (the most motor executions), found {}", s.otc));
  if (config.has("scale_by")) s.scale_by = static_cast<int>(config.get_int("scale_by", 1, 1, 1000000));
  s.reinitialise = config.get_bool("reinitialise", false);
  if (config.has("window")) s.window = static_cast<int>(config.get_int("window", 1, 1, 1000000));
  s.skip_futile_moves = config.get_bool("skip_futile_moves", false);
  s.reinitialise_on_retry = config.get_bool("reinitialise_on_retry", false);
  s.persist_to_goal = config.get_bool("persist_to_goal", false);
  if (config.has("max_move_deg")) {
    s.max_move_deg = config.get_number("max_move_deg", 10.0);
    if (!(*s.max_move_deg > 0) || !std::isfinite(*s.max_move_deg))
      config.fail("max_move_deg", fmt::format("expected a finite number of degrees > 0, found {}", *s.max_move_deg));
  }
  return s;
}

void check_context(const Context& c, const std::string& who) {
  require(c.model && c.genes && c.optimizer && c.mental && c.execute,
          fmt::format("{}: the context lacks one of model, genes, optimizer, mental, execute", who));
  require(c.model->n() >= 1 && c.model->m() >= 1,
          fmt::format("{}: the action model has {} goals of {} features; expected at least 1 x 1", who, c.model->n(),
                      c.model->m()));
  require(c.scales.size() == 0 || c.scales.size() == c.model->m(),
          fmt::format("{}: {} feature scales for {} features", who, c.scales.size(), c.model->m()));
  require(c.genes->size() >= 1, fmt::format("{}: no genes (DoF = 0)", who));
}

}  // namespace cgda
