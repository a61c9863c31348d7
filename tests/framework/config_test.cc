// Config: typed reads, positions in every message, unknown keys, --set.
#include "cgda/config.h"

#include <cstdint>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/error.h"
#include "test_files.h"

namespace cgda {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using test::error_of;

constexpr const char* kText = R"(# a run
[action]
name = "paint"
scales = [1.0, 2, 0.5]

[optimizer]
plugin = "sst"
population = 10
populaton = 12
mutation_probability = 0.6

[[features]]
plugin = "painted_area"
threshold = 0.5

[[features]]
plugin = "ee_position"
)";

TEST(ConfigTest, ReadsTypedValues) {
  Config c = Config::parse(kText, "run.toml");
  EXPECT_EQ(c.section("action").get_string("name"), "paint");
  EXPECT_EQ(c.section("action").get_numbers("scales"), (std::vector<double>{1.0, 2.0, 0.5}));
  const Config opt = c.section("optimizer");
  EXPECT_EQ(opt.get_int("population"), 10);
  EXPECT_DOUBLE_EQ(opt.get_number("population"), 10.0);  // an integer is a number
  EXPECT_DOUBLE_EQ(opt.get_number("mutation_probability", 0.1, 0.0, 1.0), 0.6);
  EXPECT_EQ(opt.get_int("tournament", 3), 3);  // absent: the default
  EXPECT_EQ(opt.get_string("plugin", "x"), "sst");
  EXPECT_TRUE(opt.has("plugin"));
  EXPECT_FALSE(opt.has("nothing"));
  EXPECT_EQ(opt.prefix(), "optimizer");
  EXPECT_EQ(c.source(), "run.toml");
  // Dotted keys read through tables.
  EXPECT_EQ(c.get_string("optimizer.plugin"), "sst");
  const auto features = c.get_tables("features");
  ASSERT_EQ(features.size(), 2u);
  EXPECT_EQ(features[1].get_string("plugin"), "ee_position");
  EXPECT_EQ(features[0].prefix(), "features[0]");
  EXPECT_FALSE(c.optional_section("robot").has_value());
}

TEST(ConfigTest, KeysComeInFileOrder) {
  Config c = Config::parse("[t]\nzeta = 1\nalpha = 2\nmid = 3\n", "t.toml");
  EXPECT_EQ(c.section("t").keys(), (std::vector<std::string>{"zeta", "alpha", "mid"}));
  EXPECT_EQ(c.keys(), (std::vector<std::string>{"t"}));
}

TEST(ConfigTest, UnknownKeyNamesLineKnownKeysAndSuggestion) {
  Config c = Config::parse(kText, "run.toml");
  c.section("action").get_string("name");
  c.section("action").get_numbers("scales");
  const Config opt = c.section("optimizer");
  opt.get_string("plugin");
  opt.get_int("population");
  opt.get_number("mutation_probability");
  opt.get_int("tournament", 3);  // asked, absent: still a known key
  for (const auto& f : c.get_tables("features")) {
    f.get_string("plugin");
    f.get_number("threshold", 0.3);
  }
  const std::string msg = error_of([&] { c.check_all_used(); });
  EXPECT_THAT(msg, HasSubstr("run.toml:9:1: key 'optimizer.populaton': unknown key"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'population'?"));
  EXPECT_THAT(msg, HasSubstr("plugin, population, mutation_probability, tournament"));
}

TEST(ConfigTest, UnknownKeyInsideArrayOfTablesAndWholeTable) {
  Config c = Config::parse("[[features]]\nplugin = \"a\"\nthreshhold = 1\n[extra]\nx = 1\n", "f.toml");
  for (const auto& f : c.get_tables("features")) {
    f.get_string("plugin");
    f.get_number("threshold", 0.5);
  }
  std::string msg = error_of([&] { c.check_all_used(); });
  EXPECT_THAT(msg, HasSubstr("f.toml:3:1: key 'features[0].threshhold': unknown key (did you mean 'threshold'?)"));

  Config d = Config::parse("[run]\nseed = 1\n[extra]\nx = 1\n", "d.toml");
  d.section("run").get_int("seed");
  msg = error_of([&] { d.check_all_used(); });
  EXPECT_THAT(msg, HasSubstr("d.toml:3:1: key 'extra': unknown key"));
  EXPECT_THAT(msg, HasSubstr("keys known at the top level: run"));
}

TEST(ConfigTest, AllUsedPasses) {
  Config c = Config::parse("[run]\nseed = 1\n", "ok.toml");
  c.section("run").get_int("seed");
  EXPECT_NO_THROW(c.check_all_used());
  // has() alone does not count as reading a key.
  Config d = Config::parse("a = 1\n", "has.toml");
  EXPECT_TRUE(d.has("a"));
  EXPECT_THAT(error_of([&] { d.check_all_used(); }), HasSubstr("has.toml:1:1: key 'a': unknown key"));
}

TEST(ConfigTest, WrongTypeNamesExpectedAndFound) {
  Config c = Config::parse("[optimizer]\npopulation = \"ten\"\nrate = 0.5\nlist = [1, \"x\"]\n", "w.toml");
  const Config opt = c.section("optimizer");
  EXPECT_THAT(error_of([&] { opt.get_int("population"); }),
              HasSubstr("w.toml:2:1: key 'optimizer.population': expected an integer, found string \"ten\""));
  EXPECT_THAT(error_of([&] { opt.get_int("rate"); }),
              HasSubstr("w.toml:3:1: key 'optimizer.rate': expected an integer, found float 0.5"));
  EXPECT_THAT(error_of([&] { opt.get_bool("rate"); }), HasSubstr("expected true or false, found float 0.5"));
  EXPECT_THAT(error_of([&] { opt.get_numbers("list"); }),
              HasSubstr("key 'optimizer.list[1]': expected a number, found string \"x\""));
  EXPECT_THAT(error_of([&] { opt.get_tables("rate"); }), HasSubstr("expected an array of tables, found float"));
  EXPECT_THAT(error_of([&] { c.section("optimizer").section("rate"); }), HasSubstr("expected a table"));
  // Also with a default: a present key is type-checked.
  EXPECT_THAT(error_of([&] { opt.get_int("population", 3); }), HasSubstr("found string \"ten\""));
}

TEST(ConfigTest, OutOfRangeNamesTheRange) {
  Config c = Config::parse("[o]\np = 1.5\nn = -2\nnan_value = nan\n", "r.toml");
  const Config o = c.section("o");
  EXPECT_THAT(error_of([&] { o.get_number("p", 0.5, 0.0, 1.0); }),
              HasSubstr("r.toml:2:1: key 'o.p': expected a number in [0, 1], found 1.5"));
  EXPECT_THAT(error_of([&] { o.get_int("n", 1, 1, 100); }),
              HasSubstr("key 'o.n': expected an integer in [1, 100], found -2"));
  EXPECT_THAT(error_of([&] { o.get_number("nan_value"); }), HasSubstr("expected a finite number, found float nan"));
}

// Integers are checked in 64 bits before a caller narrows them, and the
// message quotes the value as written (hex stays hex).
TEST(ConfigTest, IntegersAreRangeCheckedBeforeNarrowing) {
  Config c = Config::parse("[o]\nbig = 4294967306\nhex = 0x10000000A\nmax = 9223372036854775807\nok = 12\n",
                           "i.toml");
  const Config o = c.section("o");
  EXPECT_THAT(error_of([&] { o.get_int_as<int>("big", 10, 2, 1000); }),
              HasSubstr("i.toml:2:1: key 'o.big': expected an integer in [2, 1000], found 4294967306"));
  EXPECT_THAT(error_of([&] { o.get_int_as<int>("hex", 10, 2, 1000); }),
              HasSubstr("expected an integer in [2, 1000], found 0x10000000A"));
  // The whole of int by default: 2^63 - 1 is no int (it would narrow to -1).
  EXPECT_THAT(error_of([&] { o.get_int_as<int>("max", 10); }),
              HasSubstr("expected an integer in [-2147483648, 2147483647], found 9223372036854775807"));
  EXPECT_THAT(error_of([&] { o.get_int_as<std::uint16_t>("big", 1); }), HasSubstr("in [0, 65535]"));
  EXPECT_EQ(o.get_int_as<int>("ok", 1, 0, 20), 12);
  EXPECT_EQ(o.get_int_as<int>("absent", 7, 0, 20), 7);
  Config d;
  EXPECT_THAT(error_of([&] { d.set("o.n", "99999999999999999999"); }),
              HasSubstr("--set o.n: expected an integer in the 64-bit range [-9223372036854775808, "
                        "9223372036854775807], found 99999999999999999999"));
  d.set("o.word", "ten");  // a bare word that is no number is still a string
  EXPECT_EQ(d.section("o").get_string("word"), "ten");
}

// A message quotes at most 80 bytes of a bad value.
TEST(ConfigTest, MessagesQuoteAnExcerptOfALongValue) {
  const std::string huge(100000, 'x');
  Config c = Config::parse("[o]\ns = \"" + huge + "\"\n", "l.toml");
  const std::string e = error_of([&] { c.section("o").get_int("s"); });
  EXPECT_THAT(e, HasSubstr("found string \"" + std::string(80, 'x') + "\u2026(100000 bytes)\""));
  EXPECT_LT(e.size(), 300u);
}

TEST(ConfigTest, MissingKeyPointsAtItsTable) {
  Config c = Config::parse("[run]\nx = 1\n\n[optimizer]\nplugin = \"sst\"\n", "m.toml");
  EXPECT_THAT(error_of([&] { c.section("optimizer").get_int("population"); }),
              HasSubstr("m.toml:4:1: key 'optimizer.population': missing required key"));
  EXPECT_THAT(error_of([&] { c.section("strategy"); }), HasSubstr("m.toml: key 'strategy': missing required table"));
}

TEST(ConfigTest, ChoiceListsTheChoices) {
  Config c = Config::parse("dtw = \"multivarate\"\n", "c.toml");
  EXPECT_THAT(error_of([&] { c.get_choice("dtw", "independent", {"independent", "multivariate"}); }),
              AllOf(HasSubstr("c.toml:1:1: key 'dtw': expected one of 'independent', 'multivariate'"),
                    HasSubstr("did you mean 'multivariate'?")));
  Config d = Config::parse("", "d.toml");
  EXPECT_EQ(d.get_choice("dtw", "independent", {"independent", "multivariate"}), "independent");
}

TEST(ConfigTest, SyntaxErrorNamesTheLine) {
  const std::string msg = error_of([] { Config::parse("[run]\nseed = 1\nbroken = = 2\n", "s.toml"); });
  EXPECT_THAT(msg, HasSubstr("s.toml:3:"));
  EXPECT_THAT(msg, HasSubstr("TOML syntax error"));
}

class ConfigFileTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_.write("models/paint.txt", "1\n"); }
  std::filesystem::path write(const std::string& text) { return dir_.write("run.toml", text); }
  test::TempDir dir_;
};

TEST_F(ConfigFileTest, MissingFileIsAnError) {
  const auto file = dir_.path() / "nope.toml";
  EXPECT_THAT(error_of([&] { Config::load(file); }), AllOf(HasSubstr(file.string()), HasSubstr("no such file")));
}

TEST_F(ConfigFileTest, PathsResolveAgainstTheConfigFolder) {
  Config c = Config::load(write("model = \"models/paint.txt\"\nmissing = \"models/none.txt\"\n"));
  EXPECT_EQ(c.get_path("model"), (dir_.path() / "models" / "paint.txt").lexically_normal());
  EXPECT_THAT(error_of([&] { c.get_path("missing"); }),
              AllOf(HasSubstr("run.toml:2:1: key 'missing': file not found"), HasSubstr("none.txt")));
  EXPECT_EQ(c.get_path("missing", false), (dir_.path() / "models" / "none.txt").lexically_normal());
}

// A build tree's libcgda has no share/cgda/configs beside it: cgda: paths
// are the source tree's configs/ (tests/sdk/out_of_tree.sh checks an
// installed and a moved prefix).
TEST_F(ConfigFileTest, CgdaPathsNameTheShippedConfigsWhereverTheConfigIs) {
  Config c = Config::load(write("model = \"cgda:teo/teo.urdf\"\nworld = \"cgda:worlds/../worlds/reach.toml\"\n"
                                "none = \"cgda:teo/none.urdf\"\nempty = \"cgda:\"\nabsolute = \"cgda:/etc/passwd\"\n"));
  const std::filesystem::path configs = std::filesystem::path(CGDA_SOURCE_DIR) / "configs";
  EXPECT_EQ(c.get_path("model"), (configs / "teo/teo.urdf").lexically_normal());
  EXPECT_EQ(c.get_path("world"), (configs / "worlds/reach.toml").lexically_normal());
  EXPECT_THAT(error_of([&] { c.get_path("none"); }),
              AllOf(HasSubstr("run.toml:3:1: key 'none': file not found"), HasSubstr("configs/teo/none.urdf")));
  EXPECT_THAT(error_of([&] { c.get_path("empty"); }), HasSubstr("key 'empty': expected a path inside cgda's shipped configs"));
  EXPECT_THAT(error_of([&] { c.get_path("absolute"); }),
              HasSubstr("key 'absolute': expected a path inside cgda's shipped configs after 'cgda:'"));
}

TEST_F(ConfigFileTest, SyntaxErrorInFileNamesFileAndLine) {
  const auto file = write("[a]\nx = 1\n[a]\n");  // a table defined twice
  EXPECT_THAT(error_of([&] { Config::load(file); }), HasSubstr(file.string() + ":3:"));
}

TEST(ConfigSetTest, OverridesAndCreatesKeys) {
  Config c = Config::parse("[run]\nseed = 1\n[optimizer]\nplugin = \"sst\"\n", "o.toml");
  c.set("run.seed", "42");
  c.set("optimizer.population", "20");
  c.set("strategy.plugin", "oet");  // a bare word is a string
  c.set("action.scales", "[1.0, 2.0]");
  c.set("action.multivariate", "true");
  EXPECT_EQ(c.section("run").get_int("seed"), 42);
  EXPECT_EQ(c.section("optimizer").get_int("population"), 20);
  EXPECT_EQ(c.section("strategy").get_string("plugin"), "oet");
  EXPECT_EQ(c.section("action").get_numbers("scales"), (std::vector<double>{1.0, 2.0}));
  EXPECT_TRUE(c.section("action").get_bool("multivariate"));
  EXPECT_EQ(c.section("optimizer").get_string("plugin"), "sst");
  EXPECT_NO_THROW(c.check_all_used());
}

TEST(ConfigSetTest, OverrideMessagesNameTheSetOption) {
  Config c = Config::parse("[optimizer]\nplugin = \"sst\"\npopulation = 10\n", "o.toml");
  c.set("optimizer.population", "ten");
  EXPECT_THAT(error_of([&] { c.section("optimizer").get_int("population"); }),
              AllOf(HasSubstr("--set optimizer.population"), HasSubstr("expected an integer, found string \"ten\""),
                    Not(HasSubstr("o.toml:3"))));
  c.set("optimizer.tournement", "3");
  c.section("optimizer").get_string("plugin");
  c.section("optimizer").get_int("tournament", 3);
  EXPECT_THAT(error_of([&] { c.check_all_used(); }),
              AllOf(HasSubstr("--set optimizer"), HasSubstr("unknown key"), HasSubstr("did you mean 'tournament'?")));
}

TEST(ConfigSetTest, BadKeysAreErrors) {
  Config c = Config::parse("[run]\nseed = 1\n", "o.toml");
  EXPECT_THAT(error_of([&] { c.set("", "1"); }), HasSubstr("expected KEY=VALUE"));
  EXPECT_THAT(error_of([&] { c.set("a..b", "1"); }), HasSubstr("expected KEY=VALUE"));
  EXPECT_THAT(error_of([&] { c.set("run.seed.x", "1"); }),
              AllOf(HasSubstr("--set run.seed.x"), HasSubstr("'run.seed' is integer 1, not a table")));
}

TEST(ConfigSetTest, ArrayElementTables) {
  Config c = Config::parse("[[features]]\nplugin = \"a\"\n", "o.toml");
  c.set("features[0].threshold", "0.7");
  EXPECT_DOUBLE_EQ(c.get_tables("features")[0].get_number("threshold"), 0.7);
  EXPECT_THAT(error_of([&] { c.set("features[3].x", "1"); }), HasSubstr("has no table element 3"));
}

TEST(ConfigTest, ViewsShareUsedKeys) {
  Config c = Config::parse("[a]\nx = 1\ny = 2\n", "v.toml");
  Config a1 = c.section("a");
  Config a2 = c.section("a");
  a1.get_int("x");
  a2.get_int("y");
  EXPECT_NO_THROW(c.check_all_used());
  Config copy = c;  // a copy is another view of the same document
  EXPECT_NO_THROW(copy.check_all_used());
}

TEST(ConfigTest, WhereAndFail) {
  Config c = Config::parse("[t]\nk = 1\n", "p.toml");
  const Config t = c.section("t");
  EXPECT_EQ(t.where("k"), "p.toml:2:1: key 't.k'");
  EXPECT_EQ(t.where(), "p.toml:1:1: table 't'");
  EXPECT_THAT(error_of([&] { t.fail("k", "expected 2 joints, found 1"); }),
              HasSubstr("p.toml:2:1: key 't.k': expected 2 joints, found 1"));
}

}  // namespace
}  // namespace cgda
