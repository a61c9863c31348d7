#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/options.h"
#include "cgda/strategy.h"

namespace cgda {

void visit_termination(Keys& keys, Termination& t) {
  keys("tc", t.max_generations, "tc: most generations (paper §V)", {.min = 0, .max = 1000000});
  keys("tcf", t.max_stagnation, "tcf: most generations without improvement", {.min = 1, .max = 1000000});
  keys("target_fitness", t.target_fitness, "stop evolving once the fitness is at most this");
}

namespace {
struct TerminationKeys {
  Termination termination;
  void visit(Keys& keys) { visit_termination(keys, termination); }
};
}  // namespace

Termination read_termination(const Config& config) { return read_keys<TerminationKeys>(config).termination; }

std::vector<KeySpec> termination_keys() { return declared_keys<TerminationKeys>(); }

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
