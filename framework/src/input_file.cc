#include "cgda/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <mutex>

#include <fmt/format.h>

#include "cgda/error.h"
#include "file_kind.h"

namespace cgda {
namespace {

std::mutex inputs_mutex;
std::vector<std::filesystem::path>& inputs() {
  static std::vector<std::filesystem::path> list;
  return list;
}

}  // namespace

std::string read_input(const std::filesystem::path& file, std::string_view what, std::uintmax_t max_bytes) {
  const auto fail = [&](const std::string& why) -> void {
    throw Error(fmt::format("{}: cannot read {}: {}", file.string(), what, why));
  };
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) fail(errno == ENOENT ? std::string("no such file") : std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail(internal::file_kind(st.st_mode));
  const auto too_large = [&] {
    fail(fmt::format("larger than the {} MiB a {} may have", max_bytes >> 20, what));
  };
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) too_large();
  // O_NONBLOCK: should the file be swapped for a FIFO after the check, the
  // open does not wait for a writer; fstat then refuses it.
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(errno == EACCES ? std::string("permission denied") : std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) fail(internal::file_kind(st.st_mode));
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) too_large();  // grew while it was read
  }
  std::error_code ec;
  std::filesystem::path resolved = std::filesystem::canonical(file, ec);
  if (ec) resolved = std::filesystem::absolute(file, ec);
  std::lock_guard lock(inputs_mutex);
  if (std::find(inputs().begin(), inputs().end(), resolved) == inputs().end()) inputs().push_back(resolved);
  return text;
}

std::vector<std::filesystem::path> inputs_read() {
  std::lock_guard lock(inputs_mutex);
  return inputs();
}

}  // namespace cgda
