// Demonstrations, generalization (docs/algorithms.md §2) and the model file format.
#include "cgda/action_model.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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

const fs::path kData = fs::path(CGDA_SOURCE_DIR) / "tests" / "data" / "demos";
const fs::path kIcra = fs::path(CGDA_SHARED_DIR) / "datasets" / "icra2018";

// Changes the working directory for one scope.
class ScopedCwd {
 public:
  explicit ScopedCwd(const fs::path& dir) : old_(fs::current_path()) { fs::current_path(dir); }
  ~ScopedCwd() { fs::current_path(old_); }

 private:
  fs::path old_;
};

// ---------------------------------------------------------------- sources

TEST(DemonstrationSource, ParsesGlobAndFields) {
  const DemonstrationSource s = DemonstrationSource::parse("iron/teo/rightArm/*.csv:2,3,4");
  EXPECT_EQ(s.glob, "iron/teo/rightArm/*.csv");
  EXPECT_EQ(s.fields, (std::vector<int>{2, 3, 4}));
  // The LAST ':' splits, so a glob may hold one.
  const DemonstrationSource t = DemonstrationSource::parse("odd:dir/*.csv: 5 ");
  EXPECT_EQ(t.glob, "odd:dir/*.csv");
  EXPECT_EQ(t.fields, (std::vector<int>{5}));
}

TEST(DemonstrationSource, RejectsBadSpecs) {
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a/*.csv"); }),
              AllOf(HasSubstr("'a/*.csv'"), HasSubstr("found no ':'")));
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a/*.csv:"); }),
              AllOf(HasSubstr("'a/*.csv:'"), HasSubstr("expected comma-separated field numbers")));
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a/*.csv:  "); }), HasSubstr("found none"));
  EXPECT_THAT(error_of([] { DemonstrationSource::parse(":2"); }), HasSubstr("expected a file glob"));
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a:2,x"); }),
              HasSubstr("expected a field number (0-based), found 'x'"));
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a:2,,3"); }),
              HasSubstr("expected a field number (0-based) or a column name, found ''"));
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a:1"); }), HasSubstr("field 1: expected a value field >= 2"));
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a:-3"); }), HasSubstr("field -3"));
  EXPECT_THAT(error_of([] { DemonstrationSource::parse("a:2,3,2"); }), HasSubstr("field 2 is listed twice"));
}

// ---------------------------------------------------------------- reading

TEST(ReadDemonstration, TakesTheRequestedFields) {
  const Demonstration d = read_demonstration(kData / "a" / "demo-3.txt", {3, 2});  // tabs
  EXPECT_EQ(d.time_s, (std::vector<double>{50, 50.75, 51.5, 52.25}));
  ASSERT_EQ(d.values.rows(), 4);
  ASSERT_EQ(d.values.cols(), 2);
  EXPECT_EQ(d.values(0, 0), -1);
  EXPECT_EQ(d.values(0, 1), 100);
  EXPECT_EQ(d.values(3, 0), -4);
  EXPECT_EQ(d.values(3, 1), 400);
  EXPECT_DOUBLE_EQ(d.duration_s(), 2.25);
  // A blank line is skipped; Unix-like timestamps are kept exactly.
  const Demonstration e = read_demonstration(kData / "a" / "demo-2.txt", {2});
  ASSERT_EQ(e.time_s.size(), 6u);
  EXPECT_EQ(e.time_s[4], 1501075002.0);
  EXPECT_EQ(e.duration_s(), 3.0);
}

TEST(ReadDemonstration, AcceptsCrLfAndEqualTimestamps) {
  TempDir dir;
  const fs::path f = dir.write("crlf.txt", "0 1 5\r\n0 1 6\r\n0 2 +7e0\r\n");
  const Demonstration d = read_demonstration(f, {2});
  EXPECT_EQ(d.time_s, (std::vector<double>{1, 1, 2}));
  EXPECT_EQ(d.values(2, 0), 7.0);
}

TEST(ReadDemonstration, MissingFile) {
  const std::string msg = error_of([] { read_demonstration("no/such/demo.csv", {2}); });
  EXPECT_THAT(msg, AllOf(HasSubstr("no/such/demo.csv"), HasSubstr("no such file")));
  TempDir dir;
  EXPECT_THAT(error_of([&] { read_demonstration(dir.path(), {2}); }), HasSubstr("is a folder"));
}

TEST(ReadDemonstration, EmptyFile) {
  TempDir dir;
  const fs::path f = dir.write("empty.csv", "");
  EXPECT_THAT(error_of([&] { read_demonstration(f, {2}); }),
              AllOf(HasSubstr(f.string() + ": empty file"), HasSubstr("one sample a line")));
  const fs::path blank = dir.write("blank.csv", "\n   \n\t\n");
  EXPECT_THAT(error_of([&] { read_demonstration(blank, {2}); }), HasSubstr(blank.string() + ": empty file"));
}

TEST(ReadDemonstration, TooFewFields) {
  TempDir dir;
  const fs::path f = dir.write("short.csv", "0 0 1 2\n0 1 1\n");
  EXPECT_THAT(error_of([&] { read_demonstration(f, {2, 3}); }),
              HasSubstr(f.string() + ":2: expected at least 4 fields, found 3"));
  const fs::path g = dir.write("notime.csv", "0\n");
  EXPECT_THAT(error_of([&] { read_demonstration(g, {2}); }),
              HasSubstr(g.string() + ":1: expected at least 3 fields, found 1"));
}

TEST(ReadDemonstration, NotANumber) {
  TempDir dir;
  const fs::path f = dir.write("abc.csv", "0 0 1 2\n0 1 1 2\n0 2 1 abc\n");
  EXPECT_THAT(error_of([&] { read_demonstration(f, {2, 3}); }),
              HasSubstr(f.string() + ":3: field 3: expected a number, found 'abc'"));
  const fs::path t = dir.write("time.csv", "0 0 1\n0 1s 1\n");
  EXPECT_THAT(error_of([&] { read_demonstration(t, {2}); }),
              HasSubstr(t.string() + ":2: field 1: expected a number, found '1s'"));
  // A decimal comma in a file whose first line has none (that would make
  // it comma-separated: demonstration_format_test.cc).
  const fs::path comma = dir.write("comma.csv", "0 0 1\n0 1 1,5\n");
  EXPECT_THAT(error_of([&] { read_demonstration(comma, {2}); }),
              HasSubstr(comma.string() + ":2: field 2: expected a number, found '1,5'"));
  // Field 0 (the id) is never read, so anything goes there.
  const fs::path id = dir.write("id.csv", "x 0 1\ny 1 2\n");
  EXPECT_EQ(read_demonstration(id, {2}).values(1, 0), 2.0);
}

TEST(ReadDemonstration, NonFiniteValues) {
  TempDir dir;
  for (const std::string bad : {"nan", "NaN", "inf", "-inf", "infinity", "1e400"}) {
    const fs::path f = dir.write("nan.csv", "0 0 1\n0 1 " + bad + "\n");
    EXPECT_THAT(error_of([&] { read_demonstration(f, {2}); }),
                HasSubstr(f.string() + ":2: field 2: expected a finite number, found '" + bad + "'"))
        << bad;
  }
  const fs::path t = dir.write("nantime.csv", "0 0 1\n0 nan 1\n");
  EXPECT_THAT(error_of([&] { read_demonstration(t, {2}); }),
              HasSubstr(t.string() + ":2: field 1: expected a finite number, found 'nan'"));
}

TEST(ReadDemonstration, TimeGoingBackwards) {
  TempDir dir;
  const fs::path f = dir.write("back.csv", "0 10 1\n\n0 12 1\n0 11.5 1\n");
  EXPECT_THAT(error_of([&] { read_demonstration(f, {2}); }),
              AllOf(HasSubstr(f.string() + ":4: timestamp 11.5 is earlier than 12 on line 3"),
                    HasSubstr("expected time not to go backwards")));
}

TEST(ReadDemonstrations, GlobIsSortedAndMatchesPerComponent) {
  const std::string root = kData.string();
  const std::vector<Demonstration> a = read_demonstrations(DemonstrationSource::parse(root + "/a/*.txt:2"));
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].file, kData / "a" / "demo-1.txt");
  EXPECT_EQ(a[1].file, kData / "a" / "demo-2.txt");
  EXPECT_EQ(a[2].file, kData / "a" / "demo-3.txt");
  // Wildcards in a folder component, '?' and '[...]'.
  const auto both = read_demonstrations(DemonstrationSource::parse(root + "/*/demo-1.txt:2"));
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0].file, kData / "a" / "demo-1.txt");
  EXPECT_EQ(both[1].file, kData / "b" / "demo-1.txt");
  const auto some = read_demonstrations(DemonstrationSource::parse(root + "/[b]/demo-?.txt:2"));
  ASSERT_EQ(some.size(), 2u);
  EXPECT_EQ(some[1].file, kData / "b" / "demo-2.txt");
  const auto range = read_demonstrations(DemonstrationSource::parse(root + "/a/demo-[13].txt:2"));
  ASSERT_EQ(range.size(), 2u);
  EXPECT_EQ(range[1].file, kData / "a" / "demo-3.txt");
}

TEST(ReadDemonstrations, RelativeGlobResolvesAgainstTheCurrentDirectory) {
  ScopedCwd cwd(kData);
  const auto demos = read_demonstrations(DemonstrationSource::parse("b/*.txt:2"));
  ASSERT_EQ(demos.size(), 2u);
  EXPECT_EQ(demos[0].file, fs::path("b/demo-1.txt"));  // spelled as given, for messages
}

TEST(ReadDemonstrations, HiddenFilesAreNotMatched) {
  TempDir dir;
  dir.write("x/.hidden.txt", "0 0 1\n0 5 2\n");
  dir.write("x/seen.txt", "0 0 1\n0 5 2\n");
  const auto demos = read_demonstrations(DemonstrationSource::parse((dir.path() / "x" / "*.txt").string() + ":2"));
  ASSERT_EQ(demos.size(), 1u);
  EXPECT_EQ(demos[0].file.filename(), "seen.txt");
}

TEST(ReadDemonstrations, GlobMatchingNothing) {
  const std::string glob = (kData / "a" / "*.nope").string();
  EXPECT_THAT(error_of([&] { read_demonstrations(DemonstrationSource::parse(glob + ":2")); }),
              AllOf(HasSubstr("glob '" + glob + "' matches no file")));
  ScopedCwd cwd(kData);
  EXPECT_THAT(error_of([] { read_demonstrations(DemonstrationSource::parse("zz*/x.txt:2")); }),
              AllOf(HasSubstr("glob 'zz*/x.txt' matches no file"), HasSubstr("relative to the current directory")));
  // A plain path (no wildcard) that is missing is named by the reader.
  EXPECT_THAT(error_of([] { read_demonstrations(DemonstrationSource::parse("a/missing.txt:2")); }),
              AllOf(HasSubstr("a/missing.txt"), HasSubstr("no such file")));
}

TEST(ReadDemonstrations, ErrorsNameTheFileAndLineInsideAGlob) {
  TempDir dir;
  dir.write("s/1.csv", "0 0 1\n0 1 2\n");
  dir.write("s/2.csv", "0 0 1\n0 1 2\n0 2 oops\n");
  const std::string glob = (dir.path() / "s" / "*.csv").string();
  EXPECT_THAT(error_of([&] { read_demonstrations(DemonstrationSource::parse(glob + ":2")); }),
              HasSubstr((dir.path() / "s" / "2.csv").string() + ":3: field 2: expected a number, found 'oops'"));
}

// ---------------------------------------------------------------- generalization

std::vector<Demonstration> source_a() {
  return read_demonstrations(DemonstrationSource::parse((kData / "a" / "*.txt").string() + ":2,3"));
}
std::vector<Demonstration> source_b() {
  return read_demonstrations(DemonstrationSource::parse((kData / "b" / "*.txt").string() + ":2"));
}

TEST(IntermediateGoalCount, HandMadeDataset) {
  // Source A: durations 6, 3, 2.25 s -> ceiled 6, 3, 3; mean 4 s.
  EXPECT_EQ(intermediate_goal_count(source_a(), 1.25), 3);  // floor(4 / 1.25) = floor(3.2)
  EXPECT_EQ(intermediate_goal_count(source_a(), 1.0), 4);   // exactly 4
  EXPECT_EQ(intermediate_goal_count(source_a(), 4.0), 1);
  // Source B: 3 s and 3 s.
  EXPECT_EQ(intermediate_goal_count(source_b(), 1.25), 2);  // floor(2.4)
}

// The paper's plain mean against the reference's rounding up: source A's
// durations 6, 3, 2.25 s give a mean of 3.75 s as they are, 4 s rounded.
TEST(IntermediateGoalCount, WithoutRoundingTheMeanIsPlain) {
  EXPECT_EQ(intermediate_goal_count(source_a(), 1.0, DurationRounding::none), 3);   // floor(3.75)
  EXPECT_EQ(intermediate_goal_count(source_a(), 1.0, DurationRounding::ceil), 4);   // floor(4)
  EXPECT_EQ(intermediate_goal_count(source_a(), 1.25, DurationRounding::none), 3);  // floor(3)
  EXPECT_THAT(error_of([] { intermediate_goal_count(source_a(), 3.8, DurationRounding::none); }),
              AllOf(HasSubstr("the mean of their durations is 3.75 s"), Not(HasSubstr("rounded up"))));
}

TEST(IntermediateGoalCount, ShorterThanTmin) {
  const std::string msg = error_of([] { intermediate_goal_count(source_a(), 4.5); });
  EXPECT_THAT(msg, AllOf(HasSubstr("demonstrations shorter than T_min"), HasSubstr("is 4 s, T_min is 4.5 s"),
                         HasSubstr("n = floor(4 / 4.5) = 0"), HasSubstr("demo-3.txt")));
}

TEST(IntermediateGoalCount, BadTmin) {
  for (double t : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_THAT(error_of([&] { intermediate_goal_count(source_a(), t); }),
                HasSubstr("T_min: expected a positive number of seconds")) << t;
  }
  EXPECT_THAT(error_of([] { intermediate_goal_count(source_a(), 1e-9); }), HasSubstr("is T_min in seconds?"));
  EXPECT_THAT(error_of([] { intermediate_goal_count({}, 1.0); }), HasSubstr("no demonstrations"));
}

TEST(Generalize, HandMadeDatasetByHand) {
  // n = 3, intervals [0,1/3), [1/3,2/3), [2/3,1). Normalised times:
  //   demo-1: k/6, k = 0..6 -> intervals 0,0,1,1,2,2,- (2/6 and 4/6 sit on boundaries)
  //   demo-2: 0, 1/6, 1/3, 1/2, 2/3, 1 -> 0,0,1,1,2,-
  //   demo-3: 0, 1/3, 2/3, 1 -> 0,1,2,-
  // The final sample (t_norm = 1) of each is in no interval.
  const Eigen::MatrixXd x = generalize(source_a(), 3);
  ASSERT_EQ(x.rows(), 3);
  ASSERT_EQ(x.cols(), 2);
  // Field 2: goal 0 = mean(1,2, 10,20, 100), goal 1 = mean(3,4, 30,40, 200),
  // goal 2 = mean(5,6, 50, 300).
  EXPECT_DOUBLE_EQ(x(0, 0), 133.0 / 5);
  EXPECT_DOUBLE_EQ(x(1, 0), 277.0 / 5);
  EXPECT_DOUBLE_EQ(x(2, 0), 361.0 / 4);
  // Field 3: mean(10,20, .5,1.5, -1), mean(30,40, 2.5,3.5, -2), mean(50,60, 4.5, -3).
  EXPECT_DOUBLE_EQ(x(0, 1), 31.0 / 5);
  EXPECT_DOUBLE_EQ(x(1, 1), 74.0 / 5);
  EXPECT_DOUBLE_EQ(x(2, 1), 111.5 / 4);
}

TEST(Generalize, HandMadeDatasetFourGoals) {
  // n = 4: intervals of a quarter. demo-1 k/6 -> 0,0,1,2,2,3,-; demo-2 0,1/6,1/3,1/2,2/3 -> 0,0,1,2,2;
  // demo-3 0,1/3,2/3 -> 0,1,2. Goal 3 only has demo-1's 5/6 sample.
  const Eigen::MatrixXd x = generalize(source_a(), 4);
  ASSERT_EQ(x.rows(), 4);
  EXPECT_DOUBLE_EQ(x(0, 0), (1 + 2 + 10 + 20 + 100) / 5.0);
  EXPECT_DOUBLE_EQ(x(1, 0), (3 + 30 + 200) / 3.0);
  EXPECT_DOUBLE_EQ(x(2, 0), (4 + 5 + 40 + 50 + 300) / 5.0);
  EXPECT_DOUBLE_EQ(x(3, 0), 6.0);
}

TEST(GeneralizeAction, SecondSourceIsSlicedIntoTheFirstSourcesN) {
  const std::string a = (kData / "a" / "*.txt").string() + ":2,3";
  const std::string b = (kData / "b" / "*.txt").string() + ":2";
  int n = 0;
  double d_time = 0;
  int demos = 0;
  const ActionModel model = generalize_action({DemonstrationSource::parse(a), DemonstrationSource::parse(b)}, 1.25,
                                              &n, &d_time, &demos);
  EXPECT_EQ(n, 3);
  EXPECT_EQ(d_time, 4.0);
  EXPECT_EQ(demos, 3);
  ASSERT_EQ(model.n(), 3);
  ASSERT_EQ(model.m(), 3);
  EXPECT_TRUE(model.feature_names.empty());
  EXPECT_DOUBLE_EQ(model.goals(0, 0), 133.0 / 5);
  EXPECT_DOUBLE_EQ(model.goals(2, 1), 111.5 / 4);
  // B with n = 3: demo-1 (times 0..3 s) 0,1/3,2/3 -> 0,1,2; demo-2 k/6 -> 0,0,1,1,2,2.
  EXPECT_DOUBLE_EQ(model.goals(0, 2), (1 + 4 + 5) / 3.0);
  EXPECT_DOUBLE_EQ(model.goals(1, 2), (2 + 6 + 7) / 3.0);
  EXPECT_DOUBLE_EQ(model.goals(2, 2), (3 + 8 + 9) / 3.0);

  // In the other order, n comes from B: floor(3 / 1.25) = 2.
  const ActionModel swapped =
      generalize_action({DemonstrationSource::parse(b), DemonstrationSource::parse(a)}, 1.25, &n, &d_time, &demos);
  EXPECT_EQ(n, 2);
  EXPECT_EQ(d_time, 3.0);
  EXPECT_EQ(demos, 2);
  ASSERT_EQ(swapped.m(), 3);
  EXPECT_DOUBLE_EQ(swapped.goals(0, 0), (1 + 2 + 4 + 5 + 6) / 5.0);  // [0, 1/2)
  EXPECT_DOUBLE_EQ(swapped.goals(1, 0), (3 + 7 + 8 + 9) / 4.0);      // [1/2, 1)
}

TEST(Generalize, SampleExactlyOnABoundaryGoesToTheUpperInterval) {
  // One sample a second for 22 s and n = 22: sample k has t_norm = k/22 and
  // belongs to interval k. In plain double arithmetic (15.0 / 22) * 22 is
  // 14.999..., so floor(t_norm * n) would put sample 15 into interval 14 and
  // leave interval 15 empty; the index must be decided exactly.
  TempDir dir;
  std::string text;
  for (int k = 0; k <= 22; ++k) text += "0 " + std::to_string(1000 + k) + " " + std::to_string(k) + "\n";
  const fs::path f = dir.write("steps.csv", text);
  const std::vector<Demonstration> demos{read_demonstration(f, {2})};
  ASSERT_LT(std::floor((15.0 / 22.0) * 22.0), 15.0);  // the trap is real on this machine
  const Eigen::MatrixXd x = generalize(demos, 22);
  for (int j = 0; j < 22; ++j) EXPECT_EQ(x(j, 0), j) << "interval " << j;
  // n = 11: two samples an interval (2j and 2j+1); the last sample (22) is in none.
  const Eigen::MatrixXd y = generalize(demos, 11);
  for (int j = 0; j < 11; ++j) EXPECT_EQ(y(j, 0), 2 * j + 0.5) << "interval " << j;
  // n = 44: odd intervals [(2k+1)/44, (2k+2)/44) hold no sample.
  EXPECT_THAT(error_of([&] { generalize(demos, 44); }), HasSubstr("intermediate goal j = 1 of n = 44 has no samples"));
}

TEST(Generalize, EmptyInterval) {
  TempDir dir;
  const fs::path f = dir.write("gap.csv", "0 0 1\n0 0.1 1\n0 0.2 1\n0 10 1\n");
  const std::vector<Demonstration> demos{read_demonstration(f, {2})};
  EXPECT_EQ(intermediate_goal_count(demos, 1.0), 10);
  EXPECT_THAT(error_of([&] { generalize(demos, 10); }),
              AllOf(HasSubstr("intermediate goal j = 1 of n = 10 has no samples"),
                    HasSubstr("[1/10, 2/10) = [0.1, 0.2)"), HasSubstr(f.string())));
  // Through generalize_action the message also names the source.
  const std::string spec = (dir.path() / "*.csv").string() + ":2";
  EXPECT_THAT(error_of([&] { generalize_action({DemonstrationSource::parse(spec)}, 1.0); }),
              AllOf(HasSubstr("demonstration source '" + spec + "'"), HasSubstr("j = 1 of n = 10")));
}

TEST(Generalize, ZeroDurationAndBadN) {
  TempDir dir;
  const fs::path f = dir.write("flat.csv", "0 5 1\n0 5 2\n");
  EXPECT_THAT(error_of([&] { generalize({read_demonstration(f, {2})}, 1); }),
              AllOf(HasSubstr(f.string() + ": duration 0 s over 2 samples"), HasSubstr("expected a duration > 0")));
  EXPECT_THAT(error_of([] { generalize(source_a(), 0); }),
              AllOf(HasSubstr("expected n >= 1"), HasSubstr("found n = 0"), HasSubstr("demo-1.txt")));
  EXPECT_THAT(error_of([] { generalize({}, 3); }), HasSubstr("no demonstrations"));
  // Sources of different widths cannot be pooled.
  std::vector<Demonstration> mixed = source_a();
  mixed.push_back(source_b().front());
  EXPECT_THAT(error_of([&] { generalize(mixed, 3); }), HasSubstr("1 value columns; expected 2"));
}

TEST(GeneralizeAction, ShorterThanTminNamesTheFiles) {
  const std::string a = (kData / "a" / "*.txt").string() + ":2";
  EXPECT_THAT(error_of([&] { generalize_action({DemonstrationSource::parse(a)}, 100.0); }),
              AllOf(HasSubstr("shorter than T_min"), HasSubstr("demo-2.txt")));
  EXPECT_THAT(error_of([] { generalize_action({}, 1.0); }), HasSubstr("no demonstration sources"));
}

// ---------------------------------------------------------------- real data

// A straightforward second implementation of docs/algorithms.md §2, used to check the
// library on the real demonstrations: stream parsing, a linear scan of
// the intervals with double comparisons, plain sums.
struct Reference {
  int n = 0;
  double d_time = 0;
  Eigen::MatrixXd goals;
  std::vector<double> min, max;  // per column, over all samples
};

std::vector<std::vector<double>> read_columns(const fs::path& file, const std::vector<int>& fields,
                                              std::vector<double>* times) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::vector<double> all;
    double v;
    while (ss >> v) all.push_back(v);
    if (all.empty()) continue;
    times->push_back(all.at(1));
    std::vector<double> row;
    for (int f : fields) row.push_back(all.at(static_cast<std::size_t>(f)));
    rows.push_back(row);
  }
  return rows;
}

Reference reference_generalize(const std::vector<std::pair<std::string, std::vector<int>>>& sources, double t_min) {
  Reference ref;
  std::vector<Eigen::MatrixXd> parts;
  for (std::size_t s = 0; s < sources.size(); ++s) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(kIcra / sources[s].first)) {
      if (entry.path().extension() == ".csv") files.push_back(entry.path());
    }
    std::vector<std::vector<double>> times(files.size());
    std::vector<std::vector<std::vector<double>>> rows(files.size());
    double ceiled = 0;
    for (std::size_t k = 0; k < files.size(); ++k) {
      rows[k] = read_columns(files[k], sources[s].second, &times[k]);
      ceiled += std::ceil(times[k].back() - times[k].front());
    }
    if (s == 0) {
      ref.d_time = ceiled / static_cast<double>(files.size());
      ref.n = static_cast<int>(ref.d_time / t_min);
    }
    const std::size_t m = sources[s].second.size();
    Eigen::MatrixXd part = Eigen::MatrixXd::Zero(ref.n, static_cast<Eigen::Index>(m));
    for (int j = 0; j < ref.n; ++j) {
      const double lo = static_cast<double>(j) / ref.n, hi = static_cast<double>(j + 1) / ref.n;
      double count = 0;
      for (std::size_t k = 0; k < files.size(); ++k) {
        const double t0 = times[k].front(), span = times[k].back() - t0;
        for (std::size_t r = 0; r < rows[k].size(); ++r) {
          const double t = (times[k][r] - t0) / span;
          if (t < lo || t >= hi) continue;
          count += 1;
          for (std::size_t i = 0; i < m; ++i) part(j, static_cast<Eigen::Index>(i)) += rows[k][r][i];
        }
      }
      part.row(j) /= count;
    }
    parts.push_back(part);
    for (std::size_t i = 0; i < m; ++i) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const auto& demo : rows) {
        for (const auto& row : demo) {
          lo = std::min(lo, row[i]);
          hi = std::max(hi, row[i]);
        }
      }
      ref.min.push_back(lo);
      ref.max.push_back(hi);
    }
  }
  Eigen::Index cols = 0;
  for (const auto& p : parts) cols += p.cols();
  ref.goals.resize(ref.n, cols);
  cols = 0;
  for (const auto& p : parts) {
    ref.goals.middleCols(cols, p.cols()) = p;
    cols += p.cols();
  }
  return ref;
}

void expect_matches_reference(const ActionModel& model, const Reference& ref) {
  ASSERT_EQ(model.n(), ref.n);
  ASSERT_EQ(model.m(), ref.goals.cols());
  for (int j = 0; j < model.n(); ++j) {
    for (int i = 0; i < model.m(); ++i) {
      const double x = model.goals(j, i);
      EXPECT_TRUE(std::isfinite(x));
      EXPECT_GE(x, ref.min[static_cast<std::size_t>(i)]) << "goal " << j << " feature " << i;
      EXPECT_LE(x, ref.max[static_cast<std::size_t>(i)]) << "goal " << j << " feature " << i;
      EXPECT_NEAR(x, ref.goals(j, i), 1e-9 * std::max(1.0, std::abs(ref.goals(j, i))))
          << "goal " << j << " feature " << i;
    }
  }
}

TEST(GeneralizeReal, Paint) {
  ScopedCwd cwd(kIcra);
  int n = 0, demos = 0;
  double d_time = 0;
  const ActionModel model =
      generalize_action({DemonstrationSource::parse("paint/paintSquaresOnScreen/*.csv:2")}, 10.0, &n, &d_time, &demos);
  EXPECT_EQ(n, 13);  // the paper's n for paint
  EXPECT_EQ(demos, 4);
  EXPECT_EQ(d_time, (113 + 240 + 86 + 88) / 4.0);  // ceiled durations 112.3, 239.5, 85.5, 87.4 s
  ASSERT_EQ(model.n(), 13);
  ASSERT_EQ(model.m(), 1);
  const Reference ref = reference_generalize({{"paint/paintSquaresOnScreen", {2}}}, 10.0);
  EXPECT_EQ(ref.n, 13);
  EXPECT_EQ(ref.d_time, d_time);
  expect_matches_reference(model, ref);
  // Painting only adds paint: the goals do not go down.
  for (int j = 1; j < model.n(); ++j) EXPECT_GE(model.goals(j, 0), model.goals(j - 1, 0)) << j;
}

TEST(GeneralizeReal, Iron) {
  ScopedCwd cwd(kIcra);
  int n = 0, demos = 0;
  double d_time = 0;
  const ActionModel model = generalize_action(
      {DemonstrationSource::parse("iron/teo/rightArm/*.csv:2,3,4"), DemonstrationSource::parse("iron/jr3/*.csv:4")},
      3.0, &n, &d_time, &demos);
  EXPECT_EQ(n, 9);  // the paper's n for iron
  EXPECT_EQ(demos, 4);
  EXPECT_EQ(d_time, (39 + 35 + 20 + 15) / 4.0);
  ASSERT_EQ(model.n(), 9);
  ASSERT_EQ(model.m(), 4);
  const Reference ref = reference_generalize({{"iron/teo/rightArm", {2, 3, 4}}, {"iron/jr3", {4}}}, 3.0);
  EXPECT_EQ(ref.n, 9);
  EXPECT_EQ(ref.d_time, d_time);
  expect_matches_reference(model, ref);
}

// ---------------------------------------------------------------- model file

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void expect_bit_identical(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      EXPECT_EQ(bits(a(r, c)), bits(b(r, c))) << r << "," << c << ": " << a(r, c) << " vs " << b(r, c);
    }
  }
}

ActionModel random_model(std::mt19937_64& rng, int n, int m) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  std::uniform_int_distribution<std::uint64_t> raw;
  ActionModel model;
  model.goals.resize(n, m);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < m; ++i) {
      double v;
      switch ((j * m + i) % 4) {
        case 0: v = uniform(rng); break;
        case 1: v = std::ldexp(uniform(rng), exponent(rng)); break;
        case 2: v = uniform(rng) * 1e3; break;
        default:  // any finite bit pattern, subnormals included
          do v = std::bit_cast<double>(raw(rng)); while (!std::isfinite(v));
      }
      model.goals(j, i) = v;
    }
  }
  model.goals(0, 0) = -0.0;
  return model;
}

TEST(ActionModelFile, RoundTripIsBitExact) {
  std::mt19937_64 rng(20180401);
  TempDir dir;
  for (int trial = 0; trial < 20; ++trial) {
    ActionModel model = random_model(rng, 1 + trial % 13, 1 + trial % 4);
    if (trial % 2 == 0) {
      for (int i = 0; i < model.m(); ++i) model.feature_names.push_back(std::string("f").append(std::to_string(i)));
    }
    const fs::path file = dir.path() / "model.txt";
    write_action_model(model, file, trial % 3 == 0 ? "line one\n\nline three" : "");
    const ActionModel back = read_action_model(file);
    expect_bit_identical(model.goals, back.goals);
    EXPECT_EQ(back.feature_names, model.feature_names);
    EXPECT_TRUE(std::signbit(back.goals(0, 0)));
  }
}

TEST(ActionModelFile, StreamFormat) {
  ActionModel model;
  model.goals.resize(2, 2);
  model.goals << 0.1, -2, 1e-7, 12345.5;
  model.feature_names = {"ee_x", "fz"};
  std::ostringstream out;
  write_action_model(model, out, "made by hand\nsecond line");
  EXPECT_EQ(out.str(), "# made by hand\n# second line\n# features: ee_x fz\n0.1 -2\n1e-07 12345.5\n");
}

TEST(ActionModelFile, ReadsCommentsAnywhere) {
  TempDir dir;
  const fs::path f = dir.write("m.txt", "# a comment\n\n1 2\n  # features: p q\n3 4\r\n#\n");
  const ActionModel model = read_action_model(f);
  EXPECT_EQ(model.n(), 2);
  EXPECT_EQ(model.m(), 2);
  EXPECT_EQ(model.goals(1, 0), 3);
  EXPECT_EQ(model.feature_names, (std::vector<std::string>{"p", "q"}));
  EXPECT_EQ(model.goal(1), Eigen::Vector2d(3, 4));
}

TEST(ActionModelFile, ReadErrors) {
  TempDir dir;
  EXPECT_THAT(error_of([&] { read_action_model(dir.path() / "missing.txt"); }),
              AllOf(HasSubstr("missing.txt"), HasSubstr("no such file")));
  const fs::path cols = dir.write("cols.txt", "# c\n1 2\n3 4\n5 6 7\n");
  EXPECT_THAT(error_of([&] { read_action_model(cols); }),
              HasSubstr(cols.string() + ":4: expected 2 columns (as on line 2), found 3"));
  const fs::path word = dir.write("word.txt", "1 2\n3 x\n");
  EXPECT_THAT(error_of([&] { read_action_model(word); }),
              HasSubstr(word.string() + ":2: column 2: expected a number, found 'x'"));
  const fs::path nan = dir.write("nan.txt", "1 2\nnan 3\n");
  EXPECT_THAT(error_of([&] { read_action_model(nan); }),
              HasSubstr(nan.string() + ":2: column 1: expected a finite number, found 'nan'"));
  const fs::path none = dir.write("none.txt", "# only comments\n\n");
  EXPECT_THAT(error_of([&] { read_action_model(none); }), HasSubstr(none.string() + ": no goal rows"));
  const fs::path names = dir.write("names.txt", "# features: a b c\n1 2\n");
  EXPECT_THAT(error_of([&] { read_action_model(names); }),
              HasSubstr(names.string() + ":1: '# features:' names 3 features but the rows have 2 columns"));
  const fs::path twice = dir.write("twice.txt", "# features: a\n# features: b\n1\n");
  EXPECT_THAT(error_of([&] { read_action_model(twice); }),
              HasSubstr(twice.string() + ":2: a second '# features:' line (the first is on line 1)"));
}

TEST(ActionModelFile, WriteRejectsBadModels) {
  std::ostringstream out;
  ActionModel model;
  EXPECT_THAT(error_of([&] { write_action_model(model, out); }), HasSubstr("found 0 x 0"));
  model.goals = Eigen::MatrixXd::Ones(2, 2);
  model.goals(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(error_of([&] { write_action_model(model, out); }),
              HasSubstr("goal 1, feature 0 is nan; expected a finite number"));
  model.goals(1, 0) = 0;
  model.feature_names = {"a"};
  EXPECT_THAT(error_of([&] { write_action_model(model, out); }), HasSubstr("1 feature names for 2 features"));
  model.feature_names = {"a", "b c"};
  EXPECT_THAT(error_of([&] { write_action_model(model, out); }), HasSubstr("'b c' contains white space"));
  model.feature_names = {};
  EXPECT_THAT(error_of([&] { write_action_model(model, out, "ok\nfeatures: x"); }),
              HasSubstr("would read back as the feature names"));
  EXPECT_TRUE(out.str().empty());  // nothing written by a failed call
}

TEST(ActionModelFile, AtomicWriteLeavesNoPartialFile) {
  TempDir dir;
  ActionModel model;
  model.goals = Eigen::MatrixXd::Constant(3, 1, 2.5);
  // A missing folder: nothing can be created.
  const fs::path missing = dir.path() / "no" / "such" / "model.txt";
  EXPECT_THAT(error_of([&] { write_action_model(model, missing); }),
              AllOf(HasSubstr(missing.string()), HasSubstr("cannot create a temporary file")));
  EXPECT_FALSE(fs::exists(missing));
  // The target is a folder: rename fails, the temp file is removed, the folder stays.
  const fs::path folder = dir.path() / "taken";
  fs::create_directories(folder / "inside");
  EXPECT_THAT(error_of([&] { write_action_model(model, folder); }),
              HasSubstr(folder.string() + ": cannot write action model: it is a directory"));
  EXPECT_TRUE(fs::is_directory(folder));
  // An existing model is replaced whole; no temporary file is left behind.
  const fs::path file = dir.path() / "model.txt";
  std::ofstream(file) << "1\n2\n";
  write_action_model(model, file);
  EXPECT_EQ(read_action_model(file).goals, model.goals);
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    (void)entry;
    ++entries;
  }
  EXPECT_EQ(entries, 2);  // model.txt and taken/
  // A symbolic link to the model is refused; the model stays as it was.
  const fs::path link = dir.path() / "link.txt";
  fs::create_symlink(file, link);
  ActionModel other;
  other.goals = Eigen::MatrixXd::Constant(2, 1, 1.0);
  EXPECT_THAT(error_of([&] { write_action_model(other, link); }),
              HasSubstr(link.string() + ": cannot write action model: it is a symbolic link"));
  EXPECT_EQ(read_action_model(file).goals, model.goals);
  fs::remove(link);
  // A bad model never touches the existing file.
  ActionModel bad;
  EXPECT_ANY_THROW(write_action_model(bad, file));
  EXPECT_EQ(read_action_model(file).goals, model.goals);
}

}  // namespace
}  // namespace cgda
