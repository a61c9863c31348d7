// One way to write an output file (run reports, action models, tables,
// plots) so that a reader sees the old contents or the new, never half a
// file: the bytes go to a temporary file in the destination's folder, are
// flushed to disk, and the temporary is renamed over the destination.
#pragma once

#include <filesystem>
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

}  // namespace cgda
