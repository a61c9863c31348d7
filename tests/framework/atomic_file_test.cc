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

}  // namespace
}  // namespace cgda
