// Keys declared once (cgda/options.h): the one visit() of an options struct
// reads a config with its checks, declares the keys for describe() with the
// same defaults and ranges, and checks a struct made in code.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/options.h"
#include "test_files.h"

namespace cgda {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using test::error_of;

struct Example {
  int count = 30;
  std::int64_t big = 5;
  bool flag = false;
  double weight = 0.5;
  double free = 1.25;
  std::string mode = "fast";
  std::optional<int> window;
  std::optional<double> step;
  std::optional<std::vector<std::string>> ops;
  void visit(Keys& keys) {
    keys("count", count, "most moves", {.min = 1, .max = 1000});
    keys("big", big, "a wide count", {.min = 0});
    keys("flag", flag, "a switch");
    keys("weight", weight, "F", {.max = 2, .above = 0});
    keys("free", free, "any finite number", {.unit = "m"});
    keys("mode", mode, "how", {.choices = {"fast", "slow"}});
    keys("window", window, "goals ahead", {.min = 1, .max = 99, .absent = "all goals"});
    keys("step", step, "largest step", {.above = 0, .unit = "deg", .absent = "no limit"});
    keys("ops", ops, "operators", {.absent = "all", .choices = {"a", "b"}});
  }
};

Example read(const std::string& toml) { return read_keys<Example>(Config::parse(toml, "plugin.toml")); }

TEST(Keys, AnEmptyTableGivesTheMembersDefaults) {
  const Example e = read("");
  EXPECT_EQ(e.count, 30);
  EXPECT_EQ(e.big, 5);
  EXPECT_FALSE(e.flag);
  EXPECT_EQ(e.weight, 0.5);
  EXPECT_EQ(e.mode, "fast");
  EXPECT_FALSE(e.window);
  EXPECT_FALSE(e.step);
  EXPECT_FALSE(e.ops);
}

TEST(Keys, ReadsEveryTypeItDeclares) {
  const Example e = read(
      "count = 7\nbig = 9000000000\nflag = true\nweight = 2.0\nfree = -3.5\nmode = \"slow\"\nwindow = 4\n"
      "step = 0.5\nops = [\"b\"]\n");
  EXPECT_EQ(e.count, 7);
  EXPECT_EQ(e.big, 9000000000);
  EXPECT_TRUE(e.flag);
  EXPECT_EQ(e.weight, 2.0);
  EXPECT_EQ(e.free, -3.5);
  EXPECT_EQ(e.mode, "slow");
  EXPECT_EQ(e.window, 4);
  EXPECT_EQ(e.step, 0.5);
  EXPECT_EQ(e.ops, (std::vector<std::string>{"b"}));
}

TEST(Keys, RefusesWhatTheDeclarationRefusesNamingFileAndKey) {
  const auto err = [](const std::string& toml) { return error_of([&] { read(toml); }); };
  EXPECT_THAT(err("count = 0\n"), AllOf(HasSubstr("plugin.toml:1"), HasSubstr("key 'count'"), HasSubstr("found 0")));
  // Range-checked in 64 bits before it is narrowed to an int.
  EXPECT_THAT(err("count = 4294967297\n"), AllOf(HasSubstr("key 'count'"), HasSubstr("4294967297")));
  EXPECT_THAT(err("big = -1\n"), HasSubstr("key 'big'"));
  EXPECT_THAT(err("flag = 1\n"), AllOf(HasSubstr("key 'flag'"), HasSubstr("expected true or false")));
  EXPECT_THAT(err("weight = 0\n"), AllOf(HasSubstr("key 'weight'"), HasSubstr("in (0, 2]"), HasSubstr("found 0")));
  EXPECT_THAT(err("weight = 2.5\n"), HasSubstr("found 2.5"));
  EXPECT_THAT(err("free = nan\n"), AllOf(HasSubstr("key 'free'"), HasSubstr("finite")));
  EXPECT_THAT(err("free = inf\n"), HasSubstr("finite"));
  EXPECT_THAT(err("mode = \"slw\"\n"), AllOf(HasSubstr("key 'mode'"), HasSubstr("did you mean 'slow'")));
  EXPECT_THAT(err("window = 100\n"), AllOf(HasSubstr("key 'window'"), HasSubstr("found 100")));
  EXPECT_THAT(err("step = -1\n"), AllOf(HasSubstr("key 'step'"), HasSubstr("> 0"), HasSubstr("found -1")));
  EXPECT_THAT(err("ops = [\"a\", \"c\"]\n"), AllOf(HasSubstr("key 'ops[1]'"), HasSubstr("found \"c\"")));
}

TEST(Keys, DeclaresEachKeyWithTheDefaultAndRangeItReads) {
  const std::vector<KeySpec> k = declared_keys<Example>();
  ASSERT_EQ(k.size(), 9u);
  EXPECT_EQ(k[0].name, "count");
  EXPECT_EQ(k[0].type, "integer");
  EXPECT_EQ(k[0].default_value, "30");
  EXPECT_EQ(k[0].doc, "most moves, 1 to 1000");
  EXPECT_EQ(k[1].doc, "a wide count, at least 0");
  EXPECT_EQ(k[2].default_value, "false");
  EXPECT_EQ(k[3].doc, "F, in (0, 2]");
  EXPECT_EQ(k[3].default_value, "0.5");
  EXPECT_EQ(k[4].unit, "m");
  EXPECT_EQ(k[4].doc, "any finite number");
  EXPECT_EQ(k[5].default_value, "\"fast\"");
  EXPECT_EQ(k[5].doc, "how, one of fast, slow");
  EXPECT_EQ(k[6].default_value, "");
  EXPECT_EQ(k[6].doc, "goals ahead, 1 to 99 (default: all goals)");
  EXPECT_EQ(k[7].doc, "largest step, > 0 (default: no limit)");
  EXPECT_EQ(k[7].unit, "deg");
  EXPECT_EQ(k[8].type, "strings");
  for (const KeySpec& s : k) EXPECT_FALSE(s.required) << s.name;
}

TEST(Keys, ChecksAStructMadeInCodeAgainstTheSameRanges) {
  Example e;
  EXPECT_NO_THROW(check_keys(e, "example"));
  e.weight = 0;
  EXPECT_THAT(error_of([&] { check_keys(e, "example"); }),
              AllOf(HasSubstr("example: key 'weight'"), HasSubstr("in (0, 2]"), HasSubstr("found 0")));
  e = {};
  e.window = 0;
  EXPECT_THAT(error_of([&] { check_keys(e, "example"); }), HasSubstr("key 'window'"));
  e = {};
  e.mode = "medium";
  EXPECT_THAT(error_of([&] { check_keys(e, "example"); }), HasSubstr("key 'mode': expected one of fast, slow"));
}

// Reading marks every declared key as read: a key the struct does not
// declare is left for the host's unknown-key check.
TEST(Keys, LeavesUndeclaredKeysUnread) {
  const Config c = Config::parse("count = 3\ncuont = 4\n", "plugin.toml");
  (void)read_keys<Example>(c);
  EXPECT_THAT(error_of([&] { c.check_all_used(); }), AllOf(HasSubstr("key 'cuont': unknown key"), HasSubstr("count, big, flag")));
}

}  // namespace
}  // namespace cgda
