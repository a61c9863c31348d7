#include "glob.h"

#include <fnmatch.h>

#include <algorithm>
#include <system_error>

namespace cgda::internal {
namespace {

namespace fs = std::filesystem;

bool has_wildcard(const std::string& component) {
  return component.find_first_of("*?[") != std::string::npos;
}

// Splits on '/', keeping a leading "/" as its own first component so that an
// absolute pattern stays absolute. Empty components ("a//b") are dropped.
std::vector<std::string> split_components(const std::string& pattern) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  if (!pattern.empty() && pattern.front() == '/') {
    parts.emplace_back("/");
    start = 1;
  }
  while (start <= pattern.size()) {
    const std::size_t slash = std::min(pattern.find('/', start), pattern.size());
    if (slash > start) parts.push_back(pattern.substr(start, slash - start));
    start = slash + 1;
  }
  return parts;
}

}  // namespace

std::vector<fs::path> expand_glob(const std::string& pattern) {
  const std::vector<std::string> parts = split_components(pattern);
  // Partial paths matched so far; an empty path stands for the current directory.
  std::vector<fs::path> current{fs::path{}};
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::string& part = parts[k];
    const bool last = k + 1 == parts.size();
    std::vector<fs::path> next;
    for (const fs::path& base : current) {
      if (!has_wildcard(part)) {
        // A literal component: keep it if it exists (checked at the end for files).
        fs::path candidate = base.empty() ? fs::path(part) : base / part;
        std::error_code ec;
        if (last || fs::is_directory(candidate, ec)) next.push_back(std::move(candidate));
        continue;
      }
      std::error_code ec;
      fs::directory_iterator it(base.empty() ? fs::path(".") : base, ec);
      if (ec) continue;  // not a directory or unreadable: nothing matches below it
      for (const fs::directory_entry& entry : it) {
        const std::string name = entry.path().filename().string();
        if (fnmatch(part.c_str(), name.c_str(), FNM_PERIOD) != 0) continue;
        std::error_code type_ec;
        if (!last && !entry.is_directory(type_ec)) continue;
        next.push_back(base.empty() ? fs::path(name) : base / name);
      }
    }
    current = std::move(next);
    if (current.empty()) break;
  }
  std::vector<fs::path> files;
  // Every match but a folder: a FIFO or a device that matches is kept, so
  // that the one input opener (cgda/input_file.h) refuses it by name rather
  // than the glob dropping it without a word.
  for (fs::path& p : current) {
    std::error_code ec;
    if (!p.empty() && fs::exists(p, ec) && !fs::is_directory(p, ec)) files.push_back(std::move(p));
  }
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.generic_string() < b.generic_string(); });
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}

}  // namespace cgda::internal
