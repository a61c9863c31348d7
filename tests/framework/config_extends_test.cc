// `extends`: a config file as a variant of another one.
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/error.h"
#include "test_files.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class Extends : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& text) { return dir_.write(name, text); }
  test::TempDir dir_;
};

TEST_F(Extends, MergesTablesAppendsArraysOfTablesReplacesValues) {
  write("base.toml", "[a]\nx = 1\ny = 2\n[[items]]\nname = \"one\"\n[b]\nlist = [1, 2]\n");
  const auto file = write("variant.toml",
                          "extends = \"base.toml\"\n[a]\ny = 20\nz = 30\n[[items]]\nname = \"two\"\n[b]\nlist = [3]\n");
  const auto c = Config::load(file);
  EXPECT_EQ(c.section("a").get_int("x"), 1);
  EXPECT_EQ(c.section("a").get_int("y"), 20);
  EXPECT_EQ(c.section("a").get_int("z"), 30);
  const auto items = c.get_tables("items");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].get_string("name"), "one");
  EXPECT_EQ(items[1].get_string("name"), "two");
  EXPECT_EQ(c.section("b").get_numbers("list"), std::vector<double>{3});
  EXPECT_NO_THROW(c.check_all_used());
}

TEST_F(Extends, ATableNamingAnotherPluginReplacesTheBasesWhole) {
  write("base.toml",
        "[robot]\nplugin = \"simulated\"\n[robot.simulator]\nplugin = \"simbody\"\n"
        "[optimizer]\nplugin = \"sst\"\npopulation = 10\n");
  const auto c = Config::load(write("variant.toml",
                                    "extends = \"base.toml\"\n[robot]\nplugin = \"teo\"\nname = \"teo\"\n"
                                    "[optimizer]\nplugin = \"sst\"\npopulation = 20\n"));
  const auto robot = c.section("robot");
  EXPECT_EQ(robot.get_string("plugin"), "teo");
  EXPECT_EQ(robot.get_string("name"), "teo");
  EXPECT_FALSE(robot.has("simulator"));  // the simulated robot's key is gone
  // The same plugin merges key by key as any table.
  EXPECT_EQ(c.section("optimizer").get_string("plugin"), "sst");
  EXPECT_EQ(c.section("optimizer").get_int("population"), 20);
  EXPECT_NO_THROW(c.check_all_used());
}

TEST_F(Extends, AnUnknownKeyFromTheBaseNamesTheBaseFile) {
  write("base.toml", "[a]\nx = 1\ntypo = 2\n");
  const auto c = Config::load(write("variant.toml", "extends = \"base.toml\"\n[a]\nx = 5\n"));
  EXPECT_EQ(c.section("a").get_int("x"), 5);
  try {
    c.check_all_used();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("base.toml:3"));
    EXPECT_THAT(e.what(), HasSubstr("typo"));
  }
}

TEST_F(Extends, BadBasesAreErrorsNamingTheKey) {
  const auto missing = write("a.toml", "extends = \"nope.toml\"\n");
  EXPECT_THROW(Config::load(missing), Error);
  const auto other_folder = write("b.toml", "extends = \"../b.toml\"\n");
  try {
    Config::load(other_folder);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("b.toml:1"));
    EXPECT_THAT(e.what(), HasSubstr("same folder"));
  }
  const auto cycle = write("c.toml", "extends = \"c.toml\"\n");
  try {
    Config::load(cycle);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cycle"));
  }
  EXPECT_THROW(Config::load(write("d.toml", "extends = 3\n")), Error);
}

}  // namespace
}  // namespace cgda
