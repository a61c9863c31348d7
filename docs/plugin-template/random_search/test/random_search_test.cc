// Loads the plugin the way cgda-host does and minimises a sphere.
#include <gtest/gtest.h>

#include <cgda/config.h>
#include <cgda/error.h>
#include <cgda/evolution.h>
#include <cgda/optimizer.h>
#include <cgda/plugin.h>

TEST(RandomSearch, LoadsAndMinimisesASphere) {
  const cgda::PluginLoader loader({PLUGIN_DIR});
  auto config = cgda::Config::parse("samples = 20\n", "test");
  auto optimizer = loader.create<cgda::Optimizer>("random_search", config);
  config.check_all_used();
  const cgda::Bounds bounds{Eigen::VectorXd::Constant(2, -1.0), Eigen::VectorXd::Constant(2, 1.0)};
  optimizer->start(bounds, 42);
  const auto result = cgda::minimize(
      *optimizer, [](const Eigen::VectorXd& g) { return g.squaredNorm(); },
      {.max_generations = 50, .max_stagnation = 50, .target_fitness = 0});
  EXPECT_EQ(result.evaluations, 20 * 51);
  EXPECT_LT(result.fitness, 0.05);
  EXPECT_TRUE((result.best.array().abs() <= 1.0).all());
}

TEST(RandomSearch, RejectsABadSampleCount) {
  const cgda::PluginLoader loader({PLUGIN_DIR});
  EXPECT_THROW(loader.create<cgda::Optimizer>("random_search", cgda::Config::parse("samples = 0\n", "test")),
               cgda::Error);
}
