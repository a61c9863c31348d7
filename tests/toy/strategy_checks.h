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

// Each strategy reads its own keys: S reads every key of `own_keys` (TOML
// lines, a valid value for each key S declares), declares exactly those in
// describe(), and leaves `foreign_key` (another strategy's) and a misspelt
// key unread, so that the host reports them instead of ignoring them.
template <class S>
void expect_reads_its_declared_keys(const std::string& own_keys, const std::string& foreign_key) {
  auto config = Config::parse(own_keys, "strategy.toml");
  S strategy(config);
  EXPECT_NO_THROW(config.check_all_used());
  const PluginDescription description = S::describe();
  for (const auto& key : config.present_keys()) EXPECT_NE(find_key(description, key), nullptr) << key;
  EXPECT_EQ(description.keys.size(), config.present_keys().size());
  for (const std::string& other : {foreign_key, std::string("tcc = 30\n")}) {
    auto unread = Config::parse(other, "strategy.toml");
    S ignoring(unread);
    EXPECT_THROW(unread.check_all_used(), Error) << other;
  }
}

}  // namespace cgda::toy
