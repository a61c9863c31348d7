// What the catalogue's cases share: copies of the repository's configs, a
// toy run config, files written on the fly.
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "catalogue.h"

namespace cgda::robustness {

void write(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path file = dir / name;
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  std::size_t from = 0;
  for (;;) {
    const std::size_t huge = text.find(kHuge, from), large = text.find(kLarge, from);
    const std::size_t at = std::min(huge, large);
    if (at == std::string::npos) break;
    const bool is_huge = at == huge;
    out << text.substr(from, at - from) << std::string(is_huge ? kHugeBytes : kLargeBytes, 'x');
    from = at + (is_huge ? kHuge : kLarge).size();
  }
  out << text.substr(from);
}

void fifo(const fs::path& dir, const std::string& name) {
  const fs::path file = dir / name;
  fs::create_directories(file.parent_path());
  ASSERT_EQ(::mkfifo(file.c_str(), 0644), 0) << file;
}

void with_configs(const fs::path& dir) {
  const fs::path from = fs::path(CGDA_SOURCE_DIR) / "configs";
  fs::create_directories(dir / "configs");
  for (const auto& e : fs::directory_iterator(from)) {
    if (e.is_directory() || e.path().extension() == ".toml")
      fs::copy(e.path(), dir / "configs" / e.path().filename(), fs::copy_options::recursive);
  }
}

void toy_config(const fs::path& dir, const std::string& extra) {
  const fs::path plugins = fs::path(CGDA_BINARY_DIR) / "lib/cgda/test-plugins";
  write(dir, "model.txt", "# features: reach\n0.2\n0.4\n0.6\n0.8\n");
  write(dir, "toy.toml",
        "[plugins]\npaths = [\"" + plugins.string() + "\"]\n\n"
        "[action]\nname = \"reach\"\nmodel = \"model.txt\"\nscales = [0.1]\n\n"
        "[[features]]\nplugin = \"testfeature\"\n\n"
        "[simulator]\nplugin = \"testsimulator\"\njoints = [\"j1\", \"j2\", \"j3\"]\n\n"
        "[robot]\nplugin = \"testrobot\"\njoints = [\"j3\", \"j2\", \"j1\"]\n\n"
        "[genes]\njoints = [\n  { joint = \"j1\", lower_deg = -30.0, upper_deg = 60.0 },\n"
        "  { joint = \"j2\", sign = -1.0, lower_deg = -60.0, upper_deg = 30.0 },\n]\n"
        "hold_deg = { j3 = 5.0 }\n\n"
        "[optimizer]\nplugin = \"testoptimizer\"\npopulation = 6\n\n"
        "[strategy]\nplugin = \"teststrategy\"\ntc = 30\ntcf = 8\ntarget = 0.05\n\n"
        "[run]\nseed = 7\n" +
            extra);
}


}  // namespace cgda::robustness
