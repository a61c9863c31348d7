#include "cgda/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda {
namespace {

// What a non-regular file is, in words, for the refusal message.
const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "it is a directory";
  if (S_ISLNK(mode)) return "it is a symbolic link";
  if (S_ISFIFO(mode)) return "it is a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "it is a device";
  if (S_ISSOCK(mode)) return "it is a socket";
  return "it is not a regular file";
}

// Writes all of `bytes` to fd, retrying short writes and interruptions.
// False with errno set on failure.
bool write_all(int fd, std::string_view bytes) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  return true;
}

// Throws unless `file` names a regular file or nothing (lstat: a symbolic
// link is itself refused).
void check_destination(const std::filesystem::path& file, const std::function<void(const std::string&)>& fail) {
  if (file.empty() || !file.has_filename()) fail("expected a file name");
  struct stat st {};
  if (::lstat(file.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) fail(std::string(kind_of(st.st_mode)) + "; expected a regular file or none");
  } else if (errno != ENOENT) {
    fail(std::strerror(errno));
  }
}

}  // namespace

void write_file_atomically(const std::filesystem::path& file, std::string_view bytes, std::string_view what) {
  const auto fail = [&](const std::string& reason) {
    throw Error(fmt::format("{}: cannot write {}: {}", file.string(), what, reason));
  };
  // The destination must be a regular file or missing. lstat, not stat: a
  // symbolic link is itself refused. (Another process may change the path
  // between this check and the rename; rename(2) still refuses a directory.)
  check_destination(file, fail);

  // A temporary in the destination's folder: rename(2) is atomic only
  // within one file system. O_EXCL with a per-process counter: two writers
  // (threads or processes) never share a temporary.
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path folder = file.parent_path();
  std::filesystem::path temp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    const std::string name =
        fmt::format(".{}.tmp.{}.{}", file.filename().string(), ::getpid(), counter.fetch_add(1));
    temp = folder / name;
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    const int error = errno;
    fail(fmt::format("cannot create a temporary file in '{}': {}", folder.empty() ? "." : folder.string(),
                     std::strerror(error)));
  }

  // Keep the first errno: close() or unlink() must not overwrite it.
  int error = 0;
  if (!write_all(fd, bytes) || ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && ::rename(temp.c_str(), file.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temp.c_str());
    fail(std::strerror(error));
  }
}

void check_writable(const std::filesystem::path& file, std::string_view what) {
  const auto fail = [&](const std::string& reason) {
    throw Error(fmt::format("{}: cannot write {}: {}", file.string(), what, reason));
  };
  check_destination(file, fail);
  const std::filesystem::path folder = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0) {
    const int error = errno;
    fail(fmt::format("its folder '{}': {}", folder.string(), std::strerror(error)));
  }
  if (!S_ISDIR(st.st_mode)) fail(fmt::format("'{}' is not a folder", folder.string()));
  // access(2) answers for the real user; a temporary file answers for this
  // process on this file system (a read-only mount, a full quota's inodes).
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    const int error = errno;
    fail(fmt::format("its folder '{}': {}", folder.string(), std::strerror(error)));
  }
  const std::filesystem::path probe = folder / fmt::format(".{}.probe.{}", file.filename().string(), ::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int error = errno;
    fail(fmt::format("cannot create a file in '{}': {}", folder.string(), std::strerror(error)));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

void check_not_an_input(const std::filesystem::path& output, std::span<const std::filesystem::path> inputs,
                        std::string_view what) {
  std::error_code ec;
  if (!std::filesystem::exists(output, ec)) return;
  for (const auto& input : inputs) {
    std::error_code same_ec;
    if (std::filesystem::equivalent(output, input, same_ec))
      throw Error(fmt::format("{}: cannot write {}: it is the input '{}'; choose another output file", output.string(),
                              what, input.string()));
  }
}

AppendFile::AppendFile(const std::filesystem::path& file, std::string_view what) : file_(file), what_(what) {
  const auto fail = [&](const std::string& reason) {
    throw Error(fmt::format("{}: cannot write {}: {}", file_.string(), what_, reason));
  };
  check_destination(file_, fail);
  // O_NOFOLLOW: a symbolic link put there after the check is refused too.
  fd_ = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd_ < 0) fail(std::strerror(errno));
  struct stat st {};
  const bool stated = ::fstat(fd_, &st) == 0;
  const int error = stated ? 0 : errno;
  if (!stated || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    fail(stated ? std::string(kind_of(st.st_mode)) + "; expected a regular file or none" : std::strerror(error));
  }
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::append_line(std::string_view line) {
  std::string text(line);
  text += '\n';
  // One write(2) of the whole line: with O_APPEND the line lands whole at
  // the end, even if another process appends to the same file.
  if (!write_all(fd_, text) || ::fdatasync(fd_) != 0) {
    const int error = errno;
    throw Error(fmt::format("{}: cannot write {}: {}", file_.string(), what_, std::strerror(error)));
  }
}

}  // namespace cgda
