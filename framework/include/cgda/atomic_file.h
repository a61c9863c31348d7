// One way to write an output file (run reports, action models, tables,
// plots) so that a reader sees the old contents or the new, never half a
// file: the bytes go to a temporary file in the destination's folder, are
// flushed to disk, and the temporary is renamed over the destination.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace cgda {

// Replaces (or creates) `file` with `bytes`. `what` names the file's role in
// messages: every failure is a cgda::Error "FILE: cannot write WHAT: REASON",
// REASON being the system's (e.g. "No such file or directory") or, for a
// destination that exists but is not a regular file (a directory, a symbolic
// link, a FIFO, a device, a socket), what it is; then nothing is replaced
// (a symbolic link is refused rather than silently replaced by a file, so
// that what it points to is never left stale). On failure no temporary
// file is left behind. The temporary's name starts with '.', so that a glob
// such as "*.txt" over the folder never matches it.
void write_file_atomically(const std::filesystem::path& file, std::string_view bytes,
                           std::string_view what = "file");

// Whether write_file_atomically(file) can succeed, checked before work that
// would be lost if it could not (cgda-host checks --report before the first
// motion): the same refusals (not a regular file), a folder that exists and
// in which this process may create files (access(2) W_OK|X_OK, then a
// temporary created and removed). Throws the same cgda::Error as the write.
void check_writable(const std::filesystem::path& file, std::string_view what = "file");

// Refuses an output that is one of the inputs (std::filesystem::equivalent:
// the same file by any name, a hard link included), before anything is
// read or written: "OUTPUT: cannot write WHAT: it is the input INPUT; ...".
// Inputs that do not exist are skipped; a missing output is never an input.
void check_not_an_input(const std::filesystem::path& output, std::span<const std::filesystem::path> inputs,
                        std::string_view what = "file");

// A file that grows line by line, each line on disk before the next
// (write(2) with O_APPEND, then fdatasync), so that a crash loses at most
// the line being written: cgda-host's --log. The file is appended to (never
// truncated: an earlier run's lines stay); a target that exists and is not a
// regular file is refused as by write_file_atomically(). Errors are
// cgda::Error "FILE: cannot write WHAT: REASON" with the system's reason.
class AppendFile {
 public:
  AppendFile(const std::filesystem::path& file, std::string_view what);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  // Appends `line` and a newline in one write(2), then syncs the data.
  void append_line(std::string_view line);
  const std::filesystem::path& path() const { return file_; }

 private:
  std::filesystem::path file_;
  std::string what_;
  int fd_ = -1;
};

}  // namespace cgda
