// One way to open an input: configs and the files they extend, world files,
// action models, demonstrations, URDFs and joint limit tables are all read
// through read_input(), which takes regular files only (after following
// links), up to a size cap per kind, and remembers what it read, so that a
// tool can refuse to write its outputs onto any of them (inputs_read(),
// check_not_an_input in cgda/atomic_file.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cgda {

// The size caps, per kind of input (docs/robustness.md): far above any real
// file, low enough that a wrong file is refused before it fills memory.
inline constexpr std::uintmax_t kMaxConfigBytes = 16u << 20;         // a TOML config or world file
inline constexpr std::uintmax_t kMaxModelBytes = 64u << 20;          // a URDF, an action model, a limits table
inline constexpr std::uintmax_t kMaxDemonstrationBytes = 256u << 20;  // one demonstration (or recording)

// The whole text of `file`. Throws cgda::Error "FILE: cannot read WHAT: ..."
// when it does not exist, is not a regular file ("it is a FIFO", "it is a
// character device", "it is a folder", ...), is larger than max_bytes, or
// cannot be read; a FIFO or a device is never opened for reading, so it
// cannot hang the caller.
std::string read_input(const std::filesystem::path& file, std::string_view what, std::uintmax_t max_bytes);

// Every file read_input() has read in this process, once each, in the order
// first read (absolute paths, links resolved).
std::vector<std::filesystem::path> inputs_read();

}  // namespace cgda
