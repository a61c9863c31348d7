// Checks every strategy plugin's test makes the same way (FTE, IE, IET,
// OET): written once so that the four suites assert the same contract, and a
// change to it (a key of the shared [strategy] table, how a plugin is found)
// is made in one place. Header-only, for GoogleTest suites; CGDA_PLUGIN_DIR
// is the build tree's plugin folder (cgda_add_test defines it).
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/optimizer.h"
#include "cgda/plugin.h"
#include "cgda/strategy.h"
#include "toy_world.h"

namespace cgda::toy {

// Loads the strategy plugin `name` (as the host would, from the plugin
// folder) with `strategy_toml` as its [strategy] table and runs it in
// `world`, driven by `optimizer`.
inline RunResult run_as_plugin(const std::string& name, const std::string& strategy_toml, ToyWorld& world,
                               Optimizer& optimizer) {
  const PluginLoader loader({CGDA_PLUGIN_DIR});
  const auto strategy = loader.create<Strategy>(name, Config::parse(strategy_toml, "strategy.toml"));
  auto context = world.context(optimizer);
  return strategy->run(context);
}

// cgda-experiment runs every strategy on one config, switching only
// `plugin`: strategy S must read every key of the shared [strategy] table
// (plus `extra_keys`, TOML lines of keys only some strategies take), leave a
// misspelt key unread so that the host reports it, and check otc even where
// it has no effect.
template <class S>
void expect_shares_one_strategy_table(const std::string& extra_keys = {}) {
  auto config = Config::parse("plugin = \"x\"\notc = 30\ntc = 300\ntcf = 75\nscale_by = 2\nreinitialise = false\n"
                              "window = 3\n" + extra_keys, "strategy.toml");
  config.get_string("plugin");  // read by the host
  S strategy(config);
  EXPECT_NO_THROW(config.check_all_used());
  auto misspelt = Config::parse("otcc = 30\n", "strategy.toml");
  S other(misspelt);
  EXPECT_THROW(misspelt.check_all_used(), Error);
  EXPECT_THROW(S(Config::parse("otc = 0\n", "strategy.toml")), Error);
}

}  // namespace cgda::toy
