// cgda-record's output (included by cgda-record.cc only: one translation
// unit): how samples become the lines of a demonstration file
// (docs/algorithms.md §1), and the file they go to, replaced only once the
// recording is whole.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cgda/atomic_file.h"
#include "cgda/error.h"

namespace cgda::record {

// One demonstration line: id, timestamp, values (docs/algorithms.md §1). %.9g keeps
// sub-millimetre and sub-microsecond detail without noise digits.
std::string line(long id, double time_s, const std::vector<double>& values) {
  std::string out = fmt::format("{} {:.6f}", id, time_s);
  for (double v : values) out += fmt::format(" {:.9g}", v);
  return out;
}

// How samples become lines: their times from the first line written (or as
// stamped), from the first motion only (or from the first sample), with a
// header row naming the columns (or none).
struct LinePolicy {
  bool epoch_times = false;
  std::optional<double> motion;  // a change of any value beyond this starts the recording
  bool header = false;
};

// Lines go to stdout, or to a file written as write_file_atomically()
// writes one: a hidden temporary in the destination's folder, flushed line
// by line, renamed over FILE by commit() once the recording is done (an
// existing FILE stays whole until then; a recording that fails or has no
// sample never replaces it). A stop by SIGINT/SIGTERM ends the recording
// normally, so it keeps what it had.
class Sink {
 public:
  explicit Sink(const std::string& file, LinePolicy policy = {}) : file_name_(file), policy_(policy) {
    if (!file.empty()) {
      // A folder, a link, a device: refused with what it is, never replaced.
      cgda::check_writable(file, "the recording");
      const std::filesystem::path target(file);
      temp_ = target.parent_path() / fmt::format(".{}.tmp.{}", target.filename().string(), ::getpid());
      file_.open(temp_);
      if (!file_.good()) {
        const int error = errno;
        throw cgda::Error(fmt::format("--out {}: cannot write the recording: {}", file, std::strerror(error)));
      }
    }
  }
  ~Sink() {
    if (!temp_.empty()) {
      file_.close();
      ::unlink(temp_.c_str());
    }
  }
  // One sample stamped `time_s` [s]; `columns` names its values (spaces
  // between them; empty when unknown), for the header row.
  void sample(double time_s, const std::vector<double>& values, const std::string& columns) {
    std::lock_guard lock(mutex_);
    if (committed_) return;  // a sample that came after the end
    if (policy_.motion && lines_ == 0) {
      // Still: the first sample is where the motion is measured from.
      if (!still_) still_ = values;
      bool moved = values.size() != still_->size();
      for (std::size_t k = 0; !moved && k < values.size(); ++k) moved = std::abs(values[k] - (*still_)[k]) > *policy_.motion;
      if (!moved) return;
    }
    std::ostream& out = file_.is_open() ? static_cast<std::ostream&>(file_) : std::cout;
    if (lines_ == 0) {
      first_time_s_ = time_s;
      if (policy_.header) {
        std::string names = columns;
        if (names.empty())
          for (std::size_t k = 0; k < values.size(); ++k) names += fmt::format("{}v{}", k ? " " : "", k + 1);
        out << "id time " << names << '\n';
      }
    }
    out << line(lines_ + 1, policy_.epoch_times ? time_s : time_s - first_time_s_, values) << '\n' << std::flush;
    ++lines_;
  }
  long lines() const {
    std::lock_guard lock(mutex_);
    return lines_;
  }
  // The recording in place: synced to disk, renamed over the file.
  void commit() {
    std::lock_guard lock(mutex_);
    if (temp_.empty()) return;
    file_.close();
    const auto fail = [&](int error) {
      throw cgda::Error(fmt::format("--out {}: cannot write the recording: {}", file_name_, std::strerror(error)));
    };
    if (file_.fail()) fail(errno);
    const int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0) fail(errno);
    ::close(fd);
    if (::rename(temp_.c_str(), file_name_.c_str()) != 0) fail(errno);
    temp_.clear();
    committed_ = true;
  }

 private:
  mutable std::mutex mutex_;
  std::string file_name_;
  LinePolicy policy_;
  std::filesystem::path temp_;
  std::ofstream file_;
  long lines_ = 0;
  bool committed_ = false;
  double first_time_s_ = 0;
  std::optional<std::vector<double>> still_;  // the first sample, until the motion starts
};

}  // namespace cgda::record
