// Private to libcgda: what kind of file a stat(2) mode is, in the words of
// the errors that refuse it ("it is a FIFO"), for the one input opener
// (input_file.cc) and the plugin loader's check of a library (plugin.cc).
#pragma once

#include <sys/stat.h>

#include <string>

namespace cgda::internal {

inline std::string file_kind(mode_t mode) {
  if (S_ISREG(mode)) return "it is a regular file";
  if (S_ISDIR(mode)) return "it is a folder";
  if (S_ISFIFO(mode)) return "it is a FIFO";
  if (S_ISCHR(mode)) return "it is a character device";
  if (S_ISBLK(mode)) return "it is a block device";
  if (S_ISSOCK(mode)) return "it is a socket";
  return "it is not a regular file";
}

}  // namespace cgda::internal
