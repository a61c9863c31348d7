// Config::queries(): every key asked for, present or not, with its type and
// default — what docs/config.md is tested against.
#include <algorithm>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/error.h"

namespace cgda {
namespace {

std::optional<Config::KeyQuery> query(const std::string& source, const std::string& key) {
  for (const auto& q : Config::queries())
    if (q.source == source && q.key == key) return q;
  return std::nullopt;
}

TEST(ConfigQueries, RecordTypeRangeAndDefaultOfAskedKeysPresentOrNot) {
  const std::string src = "queries-basic.toml";
  const auto c = Config::parse("a = 3\n[t]\nname = \"x\"\n", src);
  c.get_int("a", 1, 0, 10);
  c.get_number("absent", 0.5);
  c.section("t").get_string("name");
  c.get_choice("mode", "fast", {"fast", "slow"});
  c.get_bool("flag", true);
  EXPECT_THROW(c.get_numbers("needed"), Error);  // asked, missing: still recorded as required

  auto a = query(src, "a");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->type, "integer in [0, 10]");
  EXPECT_EQ(a->default_value, "1");
  auto absent = query(src, "absent");
  ASSERT_TRUE(absent);
  EXPECT_EQ(absent->type, "number");
  EXPECT_EQ(absent->default_value, "0.5");
  auto name = query(src, "t.name");
  ASSERT_TRUE(name);
  EXPECT_EQ(name->type, "string");
  EXPECT_FALSE(name->default_value);
  EXPECT_EQ(query(src, "t")->type, "table");
  EXPECT_EQ(query(src, "mode")->type, "one of fast, slow");
  EXPECT_EQ(query(src, "mode")->default_value, "\"fast\"");
  EXPECT_EQ(query(src, "flag")->default_value, "true");
  auto needed = query(src, "needed");
  ASSERT_TRUE(needed);
  EXPECT_EQ(needed->type, "numbers");
  EXPECT_FALSE(needed->default_value);
}

// Required: no default and read without asking has() first.
TEST(ConfigQueries, OnlyKeysTheCodeCannotDoWithoutAreRequired) {
  const std::string src = "queries-required.toml";
  const auto c = Config::parse("present = [1.0]\nname = \"x\"\n", src);
  if (c.has("present")) c.get_numbers("present");
  if (c.has("absent")) c.get_numbers("absent");
  c.get_string("name");
  c.get_number("with_default", 2.0);
  EXPECT_FALSE(query(src, "present")->required);
  EXPECT_FALSE(query(src, "present")->default_value);
  EXPECT_FALSE(query(src, "absent").has_value());  // has() alone asks for nothing
  EXPECT_TRUE(query(src, "name")->required);
  EXPECT_FALSE(query(src, "with_default")->required);
}

TEST(ConfigQueries, FoldArrayIndexesAndNameTables) {
  const std::string src = "queries-fold.toml";
  const auto c = Config::parse(
      "[[items]]\nw = 1\n[[items]]\nw = 2\n[hold]\nelbow = 10\nwrist = 20\n", src);
  for (const auto& t : c.get_tables("items")) t.get_int("w", 0);
  const auto hold = c.section("hold");
  for (const auto& k : hold.keys()) hold.get_number(k, 0, -360, 360);
  EXPECT_EQ(query(src, "items")->type, "tables");
  ASSERT_TRUE(query(src, "items[].w"));
  EXPECT_FALSE(query(src, "items[0].w"));
  EXPECT_FALSE(query(src, "items[1].w"));
  auto any = query(src, "hold.*");
  ASSERT_TRUE(any);
  EXPECT_EQ(any->type, "number in [-360, 360]");
  EXPECT_FALSE(query(src, "hold.elbow"));
}

TEST(ConfigQueries, AChoiceWithADefaultOutsideItIsRequired) {
  const std::string src = "queries-choice.toml";
  const auto c = Config::parse("kind = \"iron\"\n", src);
  c.get_choice("kind", "", {"paint", "iron"});
  auto kind = query(src, "kind");
  ASSERT_TRUE(kind);
  EXPECT_FALSE(kind->default_value);
}

TEST(ConfigQueries, TheFirstAskNamesTheTypeALaterOneMayAddTheDefault) {
  const std::string src = "queries-merge.toml";
  const auto c = Config::parse("x = 1\n", src);
  c.get_int("x");
  c.get_int("x", 7);
  auto x = query(src, "x");
  ASSERT_TRUE(x);
  EXPECT_EQ(x->type, "integer");
  EXPECT_EQ(x->default_value, "7");
  const auto all = Config::queries();
  const auto n = std::count_if(all.begin(), all.end(),
                               [&](const Config::KeyQuery& q) { return q.source == src; });
  EXPECT_EQ(n, 1);
}

}  // namespace
}  // namespace cgda
