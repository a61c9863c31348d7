// The demonstration file format (docs/algorithms.md §1): header rows,
// comma separators, comments, and fields chosen by column name.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/action_model.h"
#include "cgda/error.h"
#include "test_files.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using test::error_of;
using test::TempDir;

const fs::path kIcra = fs::path(CGDA_SHARED_DIR) / "datasets" / "icra2018";

Demonstration read_named(const fs::path& file, const std::string& fields) {
  return read_demonstration(file, DemonstrationSource::parse(file.string() + ":" + fields));
}

void expect_same(const Demonstration& a, const Demonstration& b) {
  EXPECT_EQ(a.time_s, b.time_s);
  ASSERT_EQ(a.values.rows(), b.values.rows());
  ASSERT_EQ(a.values.cols(), b.values.cols());
  for (Eigen::Index r = 0; r < a.values.rows(); ++r)
    for (Eigen::Index c = 0; c < a.values.cols(); ++c) EXPECT_EQ(a.values(r, c), b.values(r, c)) << r << "," << c;
}

// ---------------------------------------------------------------- specs

TEST(DemonstrationSourceNames, ParsesNames) {
  const DemonstrationSource s = DemonstrationSource::parse("demos/*.csv: x , z");
  EXPECT_EQ(s.glob, "demos/*.csv");
  EXPECT_TRUE(s.fields.empty());
  EXPECT_EQ(s.names, (std::vector<std::string>{"x", "z"}));
  EXPECT_EQ(s.width(), 2u);
  EXPECT_EQ(s.spec(), "demos/*.csv:x,z");
  EXPECT_EQ(DemonstrationSource::parse(s.spec()).names, s.names);
  const DemonstrationSource n = DemonstrationSource::parse("a:2,3,4");
  EXPECT_TRUE(n.names.empty());
  EXPECT_EQ(n.width(), 3u);
  EXPECT_EQ(n.spec(), "a:2,3,4");
}

TEST(DemonstrationSourceNames, RejectsBadNames) {
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a:x,2"); }),
              AllOf(HasSubstr("'a:x,2'"), HasSubstr("expected a column name, found '2'"),
                    HasSubstr("all numbers or all column names")));
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a:2,x"); }),
              HasSubstr("expected a field number (0-based), found 'x'; FIELDS are all numbers or all column names"));
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a:x,,z"); }),
              HasSubstr("expected a field number (0-based) or a column name, found ''"));
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a:x,z,x"); }), HasSubstr("column 'x' is listed twice"));
  for (const std::string time : {"time", "t", "time_s"})
    EXPECT_THAT(error_of([&] { DemonstrationSource::parse("a:x," + time); }),
                HasSubstr("'" + time + "' is the time column; expected value columns"))
        << time;
  // A token that starts like a number is a number, never a name.
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a:2x"); }),
              HasSubstr("expected a field number (0-based), found '2x'"));
}

// ---------------------------------------------------------------- reading

TEST(DemonstrationHeader, HeaderAndCommasReadAsTheSameDataWithout) {
  TempDir dir;
  const fs::path plain = dir.write("plain.txt", "0 0 1 2 3\n0 0.5 4 5 6\n\n0 1.25 -7 8e-1 9\n");
  const fs::path csv = dir.write("header.csv", "id,time,x,y,z\n0,0,1,2,3\n0 , 0.5 ,\t4 , 5,6 \r\n\n0,1.25,-7,8e-1,9\n");
  const fs::path spaced = dir.write("header.txt", "id time x y z\n0 0 1 2 3\n0 0.5 4 5 6\n0 1.25 -7 8e-1 9\n");
  const fs::path bare_csv = dir.write("bare.csv", "0,0,1,2,3\n0,0.5,4,5,6\n0,1.25,-7,8e-1,9\n");
  const Demonstration want = read_demonstration(plain, {4, 2});
  ASSERT_EQ(want.time_s, (std::vector<double>{0, 0.5, 1.25}));
  expect_same(read_named(csv, "z,x"), want);
  expect_same(read_named(spaced, "z,x"), want);
  expect_same(read_demonstration(csv, {4, 2}), want);     // numbers still work with a header
  expect_same(read_demonstration(bare_csv, {4, 2}), want);  // commas without a header
}

TEST(DemonstrationHeader, NamesPickTheirColumnsAndTheTimeWhereverItIs) {
  TempDir dir;
  const fs::path f = dir.write("moved.csv", "fz,y,x,t\n10,20,30,0\n11,21,31,1\n12,22,32,2.5\n");
  const Demonstration d = read_named(f, "x,fz");
  EXPECT_EQ(d.time_s, (std::vector<double>{0, 1, 2.5}));
  ASSERT_EQ(d.values.cols(), 2);
  EXPECT_EQ(d.values(0, 0), 30);
  EXPECT_EQ(d.values(2, 0), 32);
  EXPECT_EQ(d.values(1, 1), 11);
  const fs::path g = dir.write("time_s.txt", "time_s pos\n3 1\n4 2\n");
  EXPECT_EQ(read_named(g, "pos").time_s, (std::vector<double>{3, 4}));
}

TEST(DemonstrationHeader, CommentLinesAndAByteOrderMarkAreSkipped) {
  TempDir dir;
  const fs::path f = dir.write("notes.txt", "# recorded on TEO\n0 0 1\n  # a pause\n0 1 2\n");
  const Demonstration d = read_demonstration(f, {2});
  EXPECT_EQ(d.time_s, (std::vector<double>{0, 1}));
  EXPECT_EQ(d.values(1, 0), 2);
  const fs::path bom = dir.write("bom.csv", "\xEF\xBB\xBFtime,x\n0,5\n1,6\n");
  EXPECT_EQ(read_named(bom, "x").values(1, 0), 6);
  const fs::path header_after_comment = dir.write("c.csv", "# from the arm\nid,time,x\n0,0,1\n0,1,2\n");
  EXPECT_EQ(read_named(header_after_comment, "x").values(1, 0), 2);
}

TEST(DemonstrationHeader, ShippedDemonstrationsRewrittenWithHeaderGiveTheSameModel) {
  // The iron demonstrations, each rewritten as comma-separated text with a
  // header (the same number tokens), generalize to the same goals bit for bit.
  TempDir dir;
  for (const char* folder : {"iron/teo/rightArm", "iron/jr3"}) {
    for (const auto& entry : fs::directory_iterator(kIcra / folder)) {
      std::ifstream in(entry.path());
      std::ostringstream out;
      std::string line;
      int fields = 0;
      while (std::getline(in, line)) {
        std::istringstream words(line);
        std::vector<std::string> row;
        for (std::string w; words >> w;) row.push_back(w);
        if (row.empty()) continue;
        if (fields == 0) {
          fields = static_cast<int>(row.size());
          out << "id,time";
          for (int k = 2; k < fields; ++k) out << ",c" << k;
          out << "\n";
        }
        for (std::size_t k = 0; k < row.size(); ++k) out << (k > 0 ? ", " : "") << row[k];
        out << "\n";
      }
      dir.write(std::string(folder) + "/" + entry.path().filename().string(), out.str());
    }
  }
  const std::string root = (kIcra / "iron").string();
  const std::string copy = (dir.path() / "iron").string();
  const ActionModel want = generalize_action(
      {DemonstrationSource::parse(root + "/teo/rightArm/*.csv:2,3,4"), DemonstrationSource::parse(root + "/jr3/*.csv:4")},
      3.0);
  const ActionModel got = generalize_action({DemonstrationSource::parse(copy + "/teo/rightArm/*.csv:c2,c3,c4"),
                                             DemonstrationSource::parse(copy + "/jr3/*.csv:c4")},
                                            3.0);
  ASSERT_EQ(got.n(), 9);
  ASSERT_EQ(got.goals.rows(), want.goals.rows());
  ASSERT_EQ(got.goals.cols(), want.goals.cols());
  for (Eigen::Index j = 0; j < want.goals.rows(); ++j)
    for (Eigen::Index i = 0; i < want.goals.cols(); ++i) EXPECT_EQ(got.goals(j, i), want.goals(j, i)) << j << "," << i;
}

// ---------------------------------------------------------------- errors

TEST(DemonstrationHeaderErrors, EmptyField) {
  TempDir dir;
  const fs::path f = dir.write("hole.csv", "id,time,x\n0,0,1\n0,,2\n");
  EXPECT_THAT(error_of([&] { read_named(f, "x"); }),
              HasSubstr(f.string() + ":3: field 1 (time) is empty; expected a value between the commas"));
  const fs::path g = dir.write("trailing.csv", "0,0,1,\n");
  EXPECT_THAT(error_of([&] { read_demonstration(g, {2}); }), HasSubstr(g.string() + ":1: field 3 is empty"));
  const fs::path h = dir.write("name.csv", "id,time,,x\n");
  EXPECT_THAT(error_of([&] { read_named(h, "x"); }), HasSubstr(h.string() + ":1: field 2 is empty"));
}

TEST(DemonstrationHeaderErrors, NameTheFileLacks) {
  TempDir dir;
  const fs::path f = dir.write("arm.csv", "id,time,ee_x,ee_y,force_z\n0,0,1,2,3\n");
  EXPECT_THAT(error_of([&] { read_named(f, "ee_x,forcez"); }),
              HasSubstr(f.string() + ":1: no column named 'forcez'; the header's columns: id, time, ee_x, ee_y, force_z "
                                     "(did you mean 'force_z'?)"));
  EXPECT_THAT(error_of([&] { read_named(f, "pressure"); }),
              AllOf(HasSubstr(f.string() + ":1: no column named 'pressure'; the header's columns: id, time, ee_x"),
                    Not(HasSubstr("did you mean"))));
}

TEST(DemonstrationHeaderErrors, NamesInAFileWithoutAHeader) {
  TempDir dir;
  const fs::path f = dir.write("bare.txt", "0 0 1\n0 1 2\n");
  EXPECT_THAT(error_of([&] { read_named(f, "x"); }),
              AllOf(HasSubstr(f.string() + ":1: no header row, so column 'x' cannot be found by name"),
                    HasSubstr("give the fields by number"), Not(HasSubstr("comment"))));
  // numpy.savetxt's default header is a comment: the message says so.
  const fs::path g = dir.write("numpy.txt", "\n# id time x\n0 0 1\n");
  EXPECT_THAT(error_of([&] { read_named(g, "x"); }),
              AllOf(HasSubstr(g.string() + ":3: no header row"),
                    HasSubstr("line 2 is a comment (a header row is written without '#')")));
}

TEST(DemonstrationHeaderErrors, MixedFilesUnderOneGlob) {
  TempDir dir;
  dir.write("s/1.csv", "id,time,x\n0,0,1\n0,1,2\n");
  dir.write("s/2.csv", "0,0,1\n0,1,2\n");
  dir.write("s/3.csv", "id,time,x\n0,0,1\n0,1,2\n");
  const std::string glob = (dir.path() / "s" / "*.csv").string();
  EXPECT_THAT(error_of([&] { read_demonstrations(DemonstrationSource::parse(glob + ":x")); }),
              HasSubstr((dir.path() / "s" / "2.csv").string() + ":1: no header row, so column 'x'"));
  // By number, the same files read (the header of 1 and 3 names field 1 'time').
  EXPECT_EQ(read_demonstrations(DemonstrationSource::parse(glob + ":2")).size(), 3u);
}

TEST(DemonstrationHeaderErrors, TimeColumn) {
  TempDir dir;
  const fs::path none = dir.write("stamp.csv", "id,stamp,x\n0,0,1\n");
  EXPECT_THAT(error_of([&] { read_named(none, "x"); }),
              HasSubstr(none.string() + ":1: the header names no time column (expected one named 'time', 't' or "
                                        "'time_s'); its columns: id, stamp, x"));
  // By number too: with a header, the time is the column named so.
  EXPECT_THAT(error_of([&] { read_demonstration(none, {2}); }),
              HasSubstr(none.string() + ":1: the header names no time column"));
  const fs::path upper = dir.write("upper.csv", "id,Time,x\n0,0,1\n");
  EXPECT_THAT(error_of([&] { read_named(upper, "x"); }), HasSubstr("(is 'Time' the time? name it 'time')"));
  const fs::path two = dir.write("two.csv", "t,time,x\n0,0,1\n");
  EXPECT_THAT(error_of([&] { read_named(two, "x"); }),
              HasSubstr(two.string() + ":1: the header names two time columns, 't' (field 0) and 'time' (field 1)"));
  const fs::path is_time = dir.write("is_time.csv", "id,x,time\n0,1,2\n");
  EXPECT_THAT(error_of([&] { read_demonstration(is_time, {2}); }),
              HasSubstr(is_time.string() + ":1: field 2 (time) is the time column; expected a value column"));
  const fs::path back = dir.write("back.csv", "time,x\n0,1\n2,1\n1,1\n");
  EXPECT_THAT(error_of([&] { read_named(back, "x"); }),
              HasSubstr(back.string() + ":4: timestamp 1 is earlier than 2 on line 3"));
}

TEST(DemonstrationHeaderErrors, HeaderRows) {
  TempDir dir;
  const fs::path twice = dir.write("twice.csv", "id,time,x,x\n0,0,1,2\n");
  EXPECT_THAT(error_of([&] { read_named(twice, "x"); }),
              HasSubstr(twice.string() + ":1: the header names 'x' twice (fields 2 and 3); expected one name a column"));
  const fs::path ragged = dir.write("ragged.csv", "id,time,x\n0,0,1\n0,1\n");
  EXPECT_THAT(error_of([&] { read_named(ragged, "x"); }),
              HasSubstr(ragged.string() + ":3: expected 3 fields, as the header on line 1 names, found 2"));
  const fs::path wide = dir.write("wide.csv", "id,time,x\n0,0,1,5\n");
  EXPECT_THAT(error_of([&] { read_named(wide, "x"); }),
              HasSubstr(wide.string() + ":2: expected 3 fields, as the header on line 1 names, found 4"));
  const fs::path beyond = dir.write("beyond.csv", "id,time,x\n0,0,1\n");
  EXPECT_THAT(error_of([&] { read_demonstration(beyond, {4}); }),
              HasSubstr(beyond.string() + ":1: field 4 requested; the header names 3 columns (fields 0 to 2): id, time, x"));
  const fs::path only = dir.write("only.csv", "# notes\nid,time,x\n\n");
  EXPECT_THAT(error_of([&] { read_named(only, "x"); }),
              HasSubstr(only.string() + ": no samples after the header row on line 2"));
  const fs::path comments = dir.write("comments.txt", "# nothing yet\n");
  EXPECT_THAT(error_of([&] { read_demonstration(comments, {2}); }),
              HasSubstr(comments.string() + ": no samples, only comment lines"));
  // A second row of words is a sample that is not a number.
  const fs::path words = dir.write("words.csv", "id,time,x\n0,0,1\nid,time,x\n");
  EXPECT_THAT(error_of([&] { read_named(words, "x"); }),
              HasSubstr(words.string() + ":3: field 1 (time): expected a number, found 'time'"));
}

TEST(DemonstrationHeaderErrors, NumbersAreCheckedAsWithout) {
  TempDir dir;
  const fs::path f = dir.write("bad.csv", "id,time,x\n0,0,1\n0,1,abc\n");
  EXPECT_THAT(error_of([&] { read_named(f, "x"); }),
              HasSubstr(f.string() + ":3: field 2 (x): expected a number, found 'abc'"));
  const fs::path nan = dir.write("nan.csv", "time,x\n0,1\n1,nan\n");
  EXPECT_THAT(error_of([&] { read_named(nan, "x"); }),
              HasSubstr(nan.string() + ":3: field 1 (x): expected a finite number, found 'nan'"));
  const fs::path inf = dir.write("inf.csv", "time,x\n0,1\ninf,2\n");
  EXPECT_THAT(error_of([&] { read_named(inf, "x"); }),
              HasSubstr(inf.string() + ":3: field 0 (time): expected a finite number, found 'inf'"));
}

TEST(DemonstrationHeaderErrors, SeparatorsThatDoNotMatch) {
  TempDir dir;
  // A decimal comma makes a comma-separated file, and the message says so.
  const fs::path decimal = dir.write("decimal.txt", "0 0 1,5\n");
  EXPECT_THAT(error_of([&] { read_demonstration(decimal, {2}); }),
              HasSubstr(decimal.string() +
                        ":1: expected at least 3 fields, found 2; fields are separated by commas in this file "
                        "(line 1 has one)"));
  const fs::path mixed = dir.write("mixed.csv", "# x\n0,0,1\n0 1 2\n");
  EXPECT_THAT(error_of([&] { read_demonstration(mixed, {2}); }),
              HasSubstr(mixed.string() + ":3: expected at least 3 fields, found 1; fields are separated by commas in "
                                         "this file (line 2 has one)"));
  const fs::path spaced = dir.write("spaced.csv", "id,time,x\n0,0,1\n0,1,2 3\n");
  EXPECT_THAT(error_of([&] { read_named(spaced, "x"); }),
              HasSubstr(spaced.string() + ":3: field 2 (x): expected a number, found '2 3'; fields are separated by "
                                          "commas in this file (line 1 has one)"));
}

}  // namespace
}  // namespace cgda
