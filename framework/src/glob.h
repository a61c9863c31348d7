// Private to libcgda: a small file glob for demonstration sources.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cgda::internal {

// Expands `pattern` ('*', '?' and '[...]' in any path component, matched per
// component with fnmatch(3); a leading '.' is matched only explicitly).
// Relative patterns resolve against the current directory and the results stay
// relative, spelled as in the pattern. Returns the regular files that match,
// sorted by path so that every run reads them in the same order. An empty
// result is not an error here (the caller names the glob).
std::vector<std::filesystem::path> expand_glob(const std::string& pattern);

}  // namespace cgda::internal
