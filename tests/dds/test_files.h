// Files of the DDS tests that run the tools as processes: a scratch folder
// per test case in the build tree, whole-file reads and writes, the
// non-empty lines of an output.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cgda::dds::test {

// CGDA_BINARY_DIR/tests/dds/SUITE/NAME, emptied.
inline std::filesystem::path scratch_dir(const std::string& suite, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(CGDA_BINARY_DIR) / "tests" / "dds" / suite / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void write(const std::filesystem::path& file, const std::string& text) { std::ofstream(file) << text; }

inline std::string read(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

}  // namespace cgda::dds::test
