// PluginLoader: finding plugins, rejecting bad libraries with messages that
// say why, and keeping a library loaded exactly as long as its objects live.
#include "cgda/plugin.h"

#include <dlfcn.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "cgda/feature.h"
#include "cgda/simulator.h"
#include "test_files.h"

namespace cgda {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using test::error_of;

const std::filesystem::path kTestPlugins = std::filesystem::path(CGDA_BINARY_DIR) / "lib/cgda/test-plugins";

std::filesystem::path library_of(const std::string& name) { return kTestPlugins / ("libcgda_plugin_" + name + ".so"); }

// Whether the dynamic linker still has the library mapped.
bool is_loaded(const std::filesystem::path& library) {
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (!handle) return false;
  dlclose(handle);
  return true;
}

Config empty_config() { return Config::parse("", "test"); }

TEST(PluginLoaderTest, SearchOrderStartsWithTheConfigPaths) {
  setenv("CGDA_PLUGIN_PATH", "/nonexistent/a::/nonexistent/b", 1);
  PluginLoader loader({kTestPlugins});
  unsetenv("CGDA_PLUGIN_PATH");
  const auto& paths = loader.search_paths();
  ASSERT_GE(paths.size(), 3u);
  EXPECT_EQ(paths[0], kTestPlugins.lexically_normal());
  EXPECT_EQ(paths[1], std::filesystem::path("/nonexistent/a"));
  EXPECT_EQ(paths[2], std::filesystem::path("/nonexistent/b"));
}

TEST(PluginLoaderTest, PluginPathEnvironmentIsSearched) {
  setenv("CGDA_PLUGIN_PATH", kTestPlugins.c_str(), 1);
  PluginLoader loader;
  unsetenv("CGDA_PLUGIN_PATH");
  auto feature = loader.create<Feature>("testfeature", empty_config());
  ASSERT_NE(feature, nullptr);
  EXPECT_EQ(feature->names(), (std::vector<std::string>{"reach"}));
}

TEST(PluginLoaderTest, ListsPluginsAndRejectedLibraries) {
  PluginLoader loader({kTestPlugins});
  std::vector<std::string> rejected;
  const auto found = loader.list(&rejected);
  auto it = std::find_if(found.begin(), found.end(), [](const FoundPlugin& p) { return p.name == "testfeature"; });
  ASSERT_NE(it, found.end());
  EXPECT_EQ(it->version, "1.2.3");
  EXPECT_EQ(it->info.kind, PluginKind::feature);
  EXPECT_EQ(it->info.abi_version, kPluginAbiVersion);
  EXPECT_STREQ(it->info.name, "testfeature");  // host-owned copy, valid after unload
  EXPECT_EQ(it->library, library_of("testfeature"));
  auto has_rejected = [&](const std::string& name, const std::string& why) {
    return std::any_of(rejected.begin(), rejected.end(), [&](const std::string& r) {
      return r.find(library_of(name).string()) != std::string::npos && r.find(why) != std::string::npos;
    });
  };
  EXPECT_TRUE(has_rejected("badabi", "ABI version 999"));
  EXPECT_TRUE(has_rejected("norecord", "no 'cgda_plugin_info' record"));
  EXPECT_EQ(std::count_if(found.begin(), found.end(), [](const FoundPlugin& p) { return p.name == "badabi"; }), 0);
}

TEST(PluginLoaderTest, CreatesWithItsOwnConfigTable) {
  PluginLoader loader({kTestPlugins});
  Config config = Config::parse("[f]\nnames = [\"first\", \"reach\"]\ngain = 2.0\n", "f.toml");
  auto feature = loader.create<Feature>("testfeature", config.section("f"));
  EXPECT_EQ(feature->names(), (std::vector<std::string>{"first", "reach"}));
  SensorData sensors;
  sensors.joint_positions = {0.5, 0.25};
  std::vector<double> out(2);
  WorldEstimate world;
  feature->extract(sensors, out, world);
  EXPECT_DOUBLE_EQ(out[0], 1.0);
  EXPECT_DOUBLE_EQ(out[1], 1.5);
  EXPECT_NO_THROW(config.check_all_used());
}

TEST(PluginLoaderTest, UnknownNameListsWhatExists) {
  PluginLoader loader({kTestPlugins});
  const std::string msg = error_of([&] { loader.create<Feature>("testfeatur", empty_config()); });
  EXPECT_THAT(msg, HasSubstr("no feature plugin named 'testfeatur' (did you mean 'testfeature'?)"));
  EXPECT_THAT(msg, HasSubstr("feature plugins found: "));
  EXPECT_THAT(msg, HasSubstr("testfeature (" + library_of("testfeature").string() + ")"));
  EXPECT_THAT(msg, HasSubstr("searched: " + kTestPlugins.string()));
  const std::string far = error_of([&] { loader.create<Simulator>("zzzzzzzzzz", empty_config()); });
  EXPECT_THAT(far, AllOf(HasSubstr("no simulator plugin named 'zzzzzzzzzz';"), HasSubstr("testsimulator")));
}

TEST(PluginLoaderTest, WrongAbiNamesLibraryAndBothVersions) {
  PluginLoader loader({kTestPlugins});
  const std::string msg = error_of([&] { loader.create<Feature>("badabi", empty_config()); });
  EXPECT_THAT(msg, AllOf(HasSubstr(library_of("badabi").string()), HasSubstr("ABI version 999"),
                         HasSubstr("expects " + std::to_string(kPluginAbiVersion))));
}

TEST(PluginLoaderTest, MissingRecordIsRejected) {
  PluginLoader loader({kTestPlugins});
  EXPECT_THAT(error_of([&] { loader.create<Feature>("norecord", empty_config()); }),
              AllOf(HasSubstr(library_of("norecord").string()), HasSubstr("no 'cgda_plugin_info' record")));
}

TEST(PluginLoaderTest, APluginBuiltAgainstChangedHeadersIsRejected) {
  PluginLoader loader({kTestPlugins});
  EXPECT_THAT(error_of([&] { loader.create<Feature>("changedabi", empty_config()); }),
              AllOf(HasSubstr(library_of("changedabi").string()),
                    HasSubstr("built against other cgda interface headers"),
                    HasSubstr(std::string(kPluginInterfaceHash).substr(0, 12)),
                    HasSubstr("rebuild the plugin against this cgda")));
}

TEST(PluginLoaderTest, AnotherCompilerMajorVersionIsRejected) {
  PluginLoader loader({kTestPlugins});
  EXPECT_THAT(error_of([&] { loader.create<Feature>("badcompiler", empty_config()); }),
              AllOf(HasSubstr(library_of("badcompiler").string()),
                    HasSubstr("built with compiler 'gcc 1 libstdc++ cxx11-abi', this host with '" CGDA_COMPILER_ABI "'")));
  // What is compared is what the ABI depends on, not the patch level.
  EXPECT_THAT(std::string(CGDA_COMPILER_ABI), ::testing::MatchesRegex("(gcc|clang) [0-9]+ lib(stdc|c)\\+\\+ .*"));
}

TEST(PluginLoaderTest, MissingDescribeIsRejected) {
  PluginLoader loader({kTestPlugins});
  EXPECT_THAT(error_of([&] { loader.create<Feature>("nodescribe", empty_config()); }),
              AllOf(HasSubstr(library_of("nodescribe").string()), HasSubstr("no 'cgda_plugin_describe' function"),
                    HasSubstr("rebuild the plugin against this cgda")));
}

TEST(PluginLoaderTest, FindsADescriptionWithoutMakingThePlugin) {
  PluginLoader loader({kTestPlugins});
  const FoundPlugin p = loader.find(PluginKind::strategy, "teststrategy");
  EXPECT_EQ(p.name, "teststrategy");
  EXPECT_EQ(p.library, library_of("teststrategy"));
  EXPECT_THAT(p.description.summary, HasSubstr("test-only"));
  ASSERT_EQ(p.description.keys.size(), 3u);
  EXPECT_EQ(p.description.keys[0].name, "tc");
  EXPECT_EQ(p.description.keys[0].default_value, "20");
  ASSERT_NE(find_key(p.description, "target"), nullptr);
  EXPECT_EQ(find_key(p.description, "nothing"), nullptr);
  EXPECT_EQ(loader.find(PluginKind::feature, "testfeature").description.gives,
            (std::vector<std::string>{"reach|first (the `names` key)"}));
  // list() carries the descriptions too; find() fails as create() does.
  for (const auto& f : loader.list()) {
    if (f.name == "testoptimizer") {
      EXPECT_EQ(f.description.keys.at(0).name, "population");
    }
  }
  EXPECT_THAT(error_of([&] { loader.find(PluginKind::strategy, "teststrategi"); }),
              HasSubstr("did you mean 'teststrategy'?"));
}

TEST(PluginLoaderTest, WrongKindNamesBothKinds) {
  PluginLoader loader({kTestPlugins});
  EXPECT_THAT(error_of([&] { loader.create<Simulator>("testfeature", empty_config()); }),
              AllOf(HasSubstr("simulator plugin 'testfeature'"), HasSubstr(library_of("testfeature").string()),
                    HasSubstr("holds a feature plugin"), HasSubstr("not a simulator plugin")));
}

TEST(PluginLoaderTest, FactoryExceptionIsCopiedBeforeUnload) {
  std::string msg;
  {
    PluginLoader loader({kTestPlugins});
    Config config = Config::parse("[t]\nreason = 1\n", "t.toml");
    msg = error_of([&] { loader.create<Feature>("throwing", config.section("t")); });
  }
  EXPECT_FALSE(is_loaded(library_of("throwing")));
  // The text was plugin-made; it must be intact with the library gone.
  EXPECT_THAT(msg, AllOf(HasSubstr("feature plugin 'throwing': "), HasSubstr("t.toml:2:1: key 't.reason'"),
                         HasSubstr("deliberate failure in the throwing plugin")));
}

TEST(PluginLoaderTest, LibraryOutlivesLoaderWhileObjectsLive) {
  std::shared_ptr<Feature> feature;
  {
    PluginLoader loader({kTestPlugins});
    feature = loader.create<Feature>("testfeature", empty_config());
  }
  ASSERT_TRUE(is_loaded(library_of("testfeature")));
  SensorData sensors;
  sensors.joint_positions = {0.1, 0.2, 0.3};
  std::vector<double> out(1);
  WorldEstimate world;
  feature->extract(sensors, out, world);  // plugin code, called after the loader is gone
  EXPECT_NEAR(out[0], 0.6, 1e-12);
  EXPECT_EQ(world.count("testfeature_seen"), 1u);
  feature.reset();
  EXPECT_FALSE(is_loaded(library_of("testfeature")));
}

TEST(PluginLoaderTest, AdoptedCloneKeepsTheLibrary) {
  std::shared_ptr<Simulator> clone;
  {
    PluginLoader loader({kTestPlugins});
    std::shared_ptr<Simulator> original = loader.create<Simulator>("testsimulator", empty_config());
    clone = adopt<Simulator>(original, original->clone());
  }  // the loader and the original are gone: only the clone holds the library
  ASSERT_TRUE(is_loaded(library_of("testsimulator")));
  const std::vector<double> target{0.1, 0.2, 0.3};
  clone->move(target);
  std::vector<double> features(clone->feature_names().size());
  clone->features(features);
  EXPECT_NEAR(features[0], 0.6, 1e-12);
  // A clone of the clone chains the same library.
  auto grandchild = adopt<Simulator>(clone, clone->clone());
  clone.reset();
  ASSERT_TRUE(is_loaded(library_of("testsimulator")));
  EXPECT_EQ(grandchild->joint_positions(), target);
  grandchild.reset();
  EXPECT_FALSE(is_loaded(library_of("testsimulator")));
}

TEST(PluginLoaderTest, AdoptWithoutPluginOwnerStillOwns) {
  struct Local {
    int value = 7;
  };
  auto owner = std::make_shared<const Local>();
  auto adopted = adopt<Local>(owner, std::make_unique<Local>());
  EXPECT_EQ(adopted->value, 7);
}

TEST(PluginLoaderTest, KindNames) {
  EXPECT_STREQ(to_string(PluginKind::feature), "feature");
  EXPECT_STREQ(to_string(PluginKind::simulator), "simulator");
  EXPECT_STREQ(to_string(PluginKind::optimizer), "optimizer");
  EXPECT_STREQ(to_string(PluginKind::strategy), "strategy");
  EXPECT_STREQ(to_string(PluginKind::robot), "robot");
}

}  // namespace
}  // namespace cgda
