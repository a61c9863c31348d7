#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/strategy.h"

namespace cgda {

Termination read_termination(const Config& config) {
  Termination t;
  t.max_generations = config.get_int_as<int>("tc", 300, 0, 1000000);
  t.max_stagnation = config.get_int_as<int>("tcf", 75, 1, 1000000);
  t.target_fitness = config.get_number("target_fitness", 0.0);
  return t;
}

std::vector<KeySpec> termination_keys() {
  return {
      {"tc", "integer", "300", "", "tc: most generations, 0 to 1000000 (paper §V)", false},
      {"tcf", "integer", "75", "", "tcf: most generations without improvement, 1 to 1000000", false},
      {"target_fitness", "number", "0", "", "stop evolving once the fitness is at most this", false},
  };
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
