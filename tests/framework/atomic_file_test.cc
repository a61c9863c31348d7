// write_file_atomically: the one writer of run reports, action models,
// tables and plots. It replaces a regular file whole, creates a missing one,
// and refuses anything else at the path, naming it and leaving it as it was.
#include "cgda/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_files.h"

namespace cgda {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using test::error_of;
using test::read_file;

// The folder's entries: after a write, success or not, no temporary stays.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(AtomicFile, CreatesAndReplacesARegularFileWhole) {
  test::TempDir dir;
  const fs::path file = dir.path() / "out.txt";
  write_file_atomically(file, "first\n", "the table");
  EXPECT_EQ(read_file(file), "first\n");
  write_file_atomically(file, std::string("a\0b", 3), "the table");  // bytes, not C strings
  EXPECT_EQ(read_file(file), std::string("a\0b", 3));
  write_file_atomically(file, "", "the table");
  EXPECT_EQ(read_file(file), "");
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, RefusesADirectory) {
  test::TempDir dir;
  const fs::path folder = dir.path() / "taken";
  fs::create_directories(folder / "inside");
  EXPECT_EQ(error_of([&] { write_file_atomically(folder, "x", "the run report"); }),
            folder.string() + ": cannot write the run report: it is a directory; expected a regular file or none");
  EXPECT_TRUE(fs::is_directory(folder / "inside"));
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"taken"});
}

TEST(AtomicFile, RefusesASymbolicLinkAndLeavesItsTargetAlone) {
  test::TempDir dir;
  const fs::path target = dir.write("target.txt", "kept\n");
  const fs::path link = dir.path() / "link.txt";
  fs::create_symlink(target, link);
  EXPECT_EQ(error_of([&] { write_file_atomically(link, "x", "action model"); }),
            link.string() + ": cannot write action model: it is a symbolic link; expected a regular file or none");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read_file(target), "kept\n");
  // A dangling link too: it is not "missing".
  const fs::path dangling = dir.path() / "dangling.txt";
  fs::create_symlink(dir.path() / "nowhere.txt", dangling);
  EXPECT_THAT(error_of([&] { write_file_atomically(dangling, "x"); }), HasSubstr("it is a symbolic link"));
  EXPECT_FALSE(fs::exists(dir.path() / "nowhere.txt"));
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"dangling.txt", "link.txt", "target.txt"}));
}

TEST(AtomicFile, RefusesAFifoWithoutBlocking) {
  test::TempDir dir;
  const fs::path fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opening a FIFO for writing would block until a reader comes: the check
  // must come first (this test hangs if it does not).
  EXPECT_EQ(error_of([&] { write_file_atomically(fifo, "x", "the plot"); }),
            fifo.string() + ": cannot write the plot: it is a FIFO; expected a regular file or none");
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"pipe"});
}

TEST(AtomicFile, RefusesADevice) {
  EXPECT_EQ(error_of([] { write_file_atomically("/dev/null", "x", "the table"); }),
            "/dev/null: cannot write the table: it is a device; expected a regular file or none");
}

TEST(AtomicFile, SystemErrorsSayWhatWentWrong) {
  test::TempDir dir;
  // A missing folder: the system's reason, never "Success".
  const fs::path missing = dir.path() / "no" / "such" / "out.txt";
  EXPECT_THAT(error_of([&] { write_file_atomically(missing, "x", "the run report"); }),
              AllOf(HasSubstr(missing.string() + ": cannot write the run report: "),
                    HasSubstr("No such file or directory"), Not(HasSubstr("Success"))));
  // A regular file where a folder should be.
  const fs::path file = dir.write("plain.txt", "x");
  EXPECT_THAT(error_of([&] { write_file_atomically(file / "out.txt", "x"); }),
              AllOf(HasSubstr("cannot write file: "), HasSubstr("Not a directory")));
  // A folder nobody may write into (root may write anywhere: skip then).
  if (::geteuid() != 0) {
    const fs::path locked = dir.path() / "locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THAT(error_of([&] { write_file_atomically(locked / "out.txt", "x"); }), HasSubstr("Permission denied"));
    fs::permissions(locked, fs::perms::owner_all);
  }
  EXPECT_THAT(error_of([] { write_file_atomically("", "x", "the table"); }),
              HasSubstr("cannot write the table: expected a file name"));
}

// check_writable: what write_file_atomically() would refuse, said before
// any work is done, and nothing left behind.
TEST(AtomicFile, CheckWritableSaysBeforehandWhatTheWriteWouldSay) {
  test::TempDir dir;
  check_writable(dir.path() / "new.json", "the run report");  // a missing file in a folder that exists
  const fs::path existing = dir.write("old.json", "kept\n");
  check_writable(existing, "the run report");
  EXPECT_EQ(read_file(existing), "kept\n");
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"old.json"});
  EXPECT_EQ(error_of([] { check_writable("/nonexistent/r.json", "the run report"); }),
            "/nonexistent/r.json: cannot write the run report: its folder '/nonexistent': No such file or directory");
  EXPECT_THAT(error_of([&] { check_writable(dir.path(), "the run report"); }), HasSubstr("it is a directory"));
  EXPECT_THAT(error_of([] { check_writable("/dev/null", "the run report"); }), HasSubstr("it is a device"));
  EXPECT_THAT(error_of([&] { check_writable(existing / "r.json", "the run report"); }),
              HasSubstr("Not a directory"));
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"old.json"});
}

// An output that is an input, by any of its names, is refused; another
// file, or a missing one, is not.
TEST(AtomicFile, AnOutputThatIsAnInputIsRefused) {
  test::TempDir dir;
  const fs::path input = dir.write("demo.txt", "0 0 1\n");
  fs::create_hard_link(input, dir.path() / "hard.txt");
  const fs::path inputs[] = {dir.path() / "missing.txt", input};
  for (const fs::path& out : {input, dir.path() / "." / "demo.txt", dir.path() / "hard.txt"})
    EXPECT_EQ(error_of([&] { check_not_an_input(out, inputs, "the action model"); }),
              out.string() + ": cannot write the action model: it is the input '" + input.string() +
                  "'; choose another output file");
  check_not_an_input(dir.path() / "model.txt", inputs, "the action model");
  check_not_an_input(dir.write("other.txt", "x"), inputs, "the action model");
  EXPECT_EQ(read_file(input), "0 0 1\n");
}

// AppendFile: lines appended, never truncated, each whole; a folder or a
// device is refused with what it is; a missing folder with the system's reason.
TEST(AtomicFile, AppendFileAddsWholeLinesAndNeverTruncates) {
  test::TempDir dir;
  const fs::path log = dir.write("steps.jsonl", "{\"earlier\": 1}\n");
  {
    AppendFile file(log, "the step log");
    file.append_line("{\"step\": 1}");
    EXPECT_EQ(read_file(log), "{\"earlier\": 1}\n{\"step\": 1}\n");  // on disk before the next line
    file.append_line("{\"step\": 2}");
  }
  EXPECT_EQ(read_file(log), "{\"earlier\": 1}\n{\"step\": 1}\n{\"step\": 2}\n");
  EXPECT_EQ(error_of([&] { AppendFile(dir.path(), "the step log"); }),
            dir.path().string() + ": cannot write the step log: it is a directory; expected a regular file or none");
  EXPECT_THAT(error_of([] { AppendFile("/dev/null", "the step log"); }), HasSubstr("it is a device"));
  EXPECT_THAT(error_of([&] { AppendFile(dir.path() / "no" / "x.jsonl", "the step log"); }),
              AllOf(HasSubstr("cannot write the step log: No such file or directory")));
  const fs::path link = dir.path() / "link.jsonl";
  fs::create_symlink(log, link);
  EXPECT_THAT(error_of([&] { AppendFile(link, "the step log"); }), HasSubstr("it is a symbolic link"));
}

}  // namespace
}  // namespace cgda
