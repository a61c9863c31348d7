#include "cgda/plugin.h"

#include <elf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <system_error>
#include <utility>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/feature.h"
#include "cgda/optimizer.h"
#include "cgda/robot.h"
#include "cgda/simulator.h"
#include "cgda/strategy.h"
#include "cgda/world_object.h"
#include "file_kind.h"
#include "text.h"

#ifndef CGDA_BUILD_PLUGIN_DIR
#define CGDA_BUILD_PLUGIN_DIR ""
#endif
#ifndef CGDA_INSTALL_PLUGIN_DIR
#define CGDA_INSTALL_PLUGIN_DIR ""
#endif

namespace cgda {

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::feature: return "feature";
    case PluginKind::simulator: return "simulator";
    case PluginKind::optimizer: return "optimizer";
    case PluginKind::strategy: return "strategy";
    case PluginKind::robot: return "robot";
    case PluginKind::world_object: return "object";
  }
  return "unknown";
}

namespace {

namespace fs = std::filesystem;
using Library = boost::dll::shared_library;

constexpr const char* kInfoSymbol = "cgda_plugin_info";
constexpr const char* kFactorySymbol = "cgda_plugin_factory";
constexpr const char* kDescribeSymbol = "cgda_plugin_describe";
constexpr const char* kFilePrefix = "libcgda_plugin_";
constexpr const char* kFileSuffix = ".so";

// Holds the library of a plugin-made object: the object is destroyed first
// (its destructor is plugin code), then the library may be unloaded.
struct PluginDeleter {
  std::shared_ptr<Library> library;
  void (*destroy)(void*) = nullptr;
  void operator()(void* object) {
    destroy(object);
    library.reset();
  }
};

// One load per library file while anything from it lives (Boost.DLL would
// reference-count dlopen anyway; this keeps a single handle per path).
std::shared_ptr<Library> load_library(const fs::path& file) {
  static std::mutex mutex;
  static std::map<fs::path, std::weak_ptr<Library>> cache;
  std::lock_guard lock(mutex);
  if (auto lib = cache[file].lock()) return lib;
  auto lib = std::make_shared<Library>(boost::dll::fs::path(file.string()), boost::dll::load_mode::default_mode);
  cache[file] = lib;
  return lib;
}

// Plugin records point into their library; FoundPlugin outlives it, so its
// PluginInfo points at host-owned copies that live as long as the process.
const char* intern(const char* text) {
  static std::mutex mutex;
  static std::set<std::string> strings;
  std::lock_guard lock(mutex);
  return strings.insert(text ? text : "").first->c_str();
}

bool is_plugin_file(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.size() > std::strlen(kFilePrefix) + std::strlen(kFileSuffix) && name.starts_with(kFilePrefix) &&
         name.ends_with(kFileSuffix);
}

// "libcgda_plugin_simbody.so" -> "simbody"
std::string name_from_file(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.substr(std::strlen(kFilePrefix), name.size() - std::strlen(kFilePrefix) - std::strlen(kFileSuffix));
}

struct Entry {
  FoundPlugin plugin;
  std::shared_ptr<Library> library;
};

struct Rejected {
  fs::path library;
  std::string reason;
};

// What is wrong with `file` as a shared library for this process, before
// it is mapped ("" when nothing): a regular file (after links), an ELF
// shared object of this process's class, byte order and machine, and no
// shorter than its own headers say (a library cut short gave SIGBUS when
// dlopen mapped it).
std::string library_problem(const fs::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return fmt::format("cannot be read: {}", std::strerror(errno));
  if (!S_ISREG(st.st_mode)) return internal::file_kind(st.st_mode) + ", not a library";
  const auto read_header = [](const fs::path& f, Elf64_Ehdr& h) {
    const int fd = ::open(f.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) return false;
    const bool ok = ::read(fd, &h, sizeof h) == static_cast<ssize_t>(sizeof h);
    ::close(fd);
    return ok;
  };
  Elf64_Ehdr h{};
  if (static_cast<std::size_t>(st.st_size) < sizeof h || !read_header(file, h) ||
      std::memcmp(h.e_ident, ELFMAG, SELFMAG) != 0)
    return "not an ELF shared library";
  static const Elf64_Ehdr self = [&] {
    Elf64_Ehdr e{};
    (void)read_header("/proc/self/exe", e);
    return e;
  }();
  if (h.e_ident[EI_CLASS] != ELFCLASS64 || h.e_ident[EI_DATA] != self.e_ident[EI_DATA] ||
      h.e_machine != self.e_machine)
    return fmt::format("an ELF library for another machine (class {}, machine {}; this process: class {}, machine {})",
                       h.e_ident[EI_CLASS], h.e_machine, self.e_ident[EI_CLASS], self.e_machine);
  if (h.e_type != ET_DYN) return "an ELF file but not a shared library";
  // Every program header's bytes and the section headers lie inside the file.
  std::uint64_t end = h.e_shoff + std::uint64_t{h.e_shnum} * h.e_shentsize;
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return fmt::format("cannot be read: {}", std::strerror(errno));
  for (int k = 0; k < h.e_phnum; ++k) {
    Elf64_Phdr ph{};
    if (::pread(fd, &ph, sizeof ph, static_cast<off_t>(h.e_phoff + std::uint64_t(k) * h.e_phentsize)) !=
        static_cast<ssize_t>(sizeof ph)) {
      end = std::numeric_limits<std::uint64_t>::max();
      break;
    }
    end = std::max(end, ph.p_offset + ph.p_filesz);
  }
  ::close(fd);
  if (end > static_cast<std::uint64_t>(st.st_size))
    return fmt::format("truncated: {} bytes, its headers need {}", st.st_size,
                       end == std::numeric_limits<std::uint64_t>::max() ? std::string("more") : std::to_string(end));
  return {};
}

// Reads and checks a library's record; the factory is not touched here.
std::optional<Entry> inspect(const fs::path& file, std::string* reason) {
  if (std::string problem = library_problem(file); !problem.empty()) {
    *reason = std::move(problem);
    return std::nullopt;
  }
  std::shared_ptr<Library> lib;
  try {
    lib = load_library(file);
  } catch (const std::exception& e) {
    *reason = fmt::format("cannot be loaded: {}", e.what());
    return std::nullopt;
  }
  if (!lib->has(kInfoSymbol)) {
    *reason = fmt::format("no '{}' record (not built with CGDA_PLUGIN)", kInfoSymbol);
    return std::nullopt;
  }
  const PluginInfo& info = lib->get<const PluginInfo>(kInfoSymbol);
  if (info.abi_version != kPluginAbiVersion) {
    *reason = fmt::format("plugin ABI version {}, this host expects {} (rebuild the plugin against this cgda)",
                          info.abi_version, kPluginAbiVersion);
    return std::nullopt;
  }
  const int kind = static_cast<int>(info.kind);
  if (kind < static_cast<int>(PluginKind::feature) || kind > static_cast<int>(PluginKind::world_object)) {
    *reason = fmt::format("unknown plugin kind {}", kind);
    return std::nullopt;
  }
  if (!info.name || !*info.name) {
    *reason = "the record has no plugin name";
    return std::nullopt;
  }
  const char* compiler = info.compiler ? info.compiler : "";
  if (std::strcmp(compiler, CGDA_COMPILER_ABI) != 0) {
    *reason = fmt::format("built with compiler '{}', this host with '{}' (rebuild the plugin with the same compiler "
                          "family, major version and standard library)",
                          compiler, CGDA_COMPILER_ABI);
    return std::nullopt;
  }
  // The headers the plugin was compiled against: any change to them (a
  // virtual function, a struct field) may change what crosses the boundary.
  const char* hash = info.interface_hash ? info.interface_hash : "";
  if (std::strcmp(hash, kPluginInterfaceHash) != 0) {
    *reason = fmt::format("built against other cgda interface headers (hash {}, this cgda's {}): rebuild the "
                          "plugin against this cgda",
                          std::string_view(hash).substr(0, 12), std::string_view(kPluginInterfaceHash).substr(0, 12));
    return std::nullopt;
  }
  if (!lib->has(kFactorySymbol)) {
    *reason = fmt::format("no '{}' factory", kFactorySymbol);
    return std::nullopt;
  }
  // The description is what the host checks a plugin's table against: a
  // plugin without one could take any key, so it is refused like a missing
  // record.
  if (!lib->has(kDescribeSymbol)) {
    *reason = fmt::format("no '{}' function (not built with this cgda's CGDA_PLUGIN; rebuild the plugin against "
                          "this cgda)",
                          kDescribeSymbol);
    return std::nullopt;
  }
  Entry e;
  try {
    e.plugin.description = lib->get_alias<PluginDescription()>(kDescribeSymbol)();
  } catch (const std::exception& ex) {
    *reason = fmt::format("its describe() failed: {}", ex.what());
    return std::nullopt;
  } catch (...) {
    *reason = "its describe() failed with an unknown exception";
    return std::nullopt;
  }
  e.plugin.name = info.name;
  e.plugin.version = info.version ? info.version : "";
  e.plugin.library = file;
  e.plugin.info = PluginInfo{info.abi_version, info.kind, intern(info.name), intern(info.version), intern(compiler),
                             intern(hash)};
  e.library = std::move(lib);
  return e;
}

struct Scan {
  std::vector<Entry> found;
  std::vector<Rejected> rejected;
};

Scan scan(const std::vector<fs::path>& paths) {
  Scan out;
  std::set<std::pair<int, std::string>> seen;
  std::set<fs::path> visited;
  for (const auto& dir : paths) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (is_plugin_file(entry.path())) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      const fs::path canonical = fs::weakly_canonical(file, ec);
      if (!visited.insert(canonical).second) continue;
      std::string reason;
      auto e = inspect(file, &reason);
      if (!e) {
        out.rejected.push_back({file, reason});
        continue;
      }
      // The first library that provides a (kind, name) wins.
      if (!seen.insert({static_cast<int>(e->plugin.info.kind), e->plugin.name}).second) continue;
      out.found.push_back(std::move(*e));
    }
  }
  return out;
}


template <class T>
void* call_factory(const Library& lib, const Config& config) {
  auto& factory = lib.get_alias<T*(const Config&)>(kFactorySymbol);
  return static_cast<void*>(factory(config));
}

template <class T>
void destroy_as(void* p) {
  delete static_cast<T*>(p);
}

// The factory and deleter for a kind (the object is deleted through its
// interface type, whose destructor is virtual).
std::pair<void* (*)(const Library&, const Config&), void (*)(void*)> kind_ops(PluginKind kind) {
  switch (kind) {
    case PluginKind::feature: return {&call_factory<Feature>, &destroy_as<Feature>};
    case PluginKind::simulator: return {&call_factory<Simulator>, &destroy_as<Simulator>};
    case PluginKind::optimizer: return {&call_factory<Optimizer>, &destroy_as<Optimizer>};
    case PluginKind::strategy: return {&call_factory<Strategy>, &destroy_as<Strategy>};
    case PluginKind::robot: return {&call_factory<Robot>, &destroy_as<Robot>};
    case PluginKind::world_object: return {&call_factory<WorldObject>, &destroy_as<WorldObject>};
  }
  throw Error(fmt::format("unknown plugin kind {}", static_cast<int>(kind)));
}

std::string join_paths(const std::vector<fs::path>& paths) {
  if (paths.empty()) return "(no folders)";
  std::string out;
  for (const auto& p : paths) out += (out.empty() ? "" : ", ") + p.string();
  return out;
}

// Whether this libcgda is the one in the build tree (build/lib, beside
// build/lib/cgda/plugins) rather than an installed copy.
bool loaded_from_build_tree() {
  const fs::path build_plugins(CGDA_BUILD_PLUGIN_DIR);
  if (build_plugins.empty()) return false;
  try {
    const fs::path library = boost::dll::this_line_location().string();
    std::error_code ec;
    return fs::equivalent(library.parent_path(), build_plugins.parent_path().parent_path(), ec);
  } catch (const std::exception&) {
    return true;  // no location known: keep the build tree's folder
  }
}

// The library of plugin `name` of `kind`; errors name what was asked, the
// kind, the paths searched and the plugins of that kind found.
Entry locate(const std::vector<fs::path>& paths, PluginKind kind, const std::string& name) {
  const char* kind_name = to_string(kind);
  // Fast path: the conventional file name, first folder that has it. Only
  // when that fails is every library scanned (to say what exists and why
  // others were rejected), so a run does not load every plugin it could.
  std::optional<Entry> direct;
  for (const auto& dir : paths) {
    const fs::path file = dir / (kFilePrefix + name + kFileSuffix);
    std::error_code ec;
    if (!fs::exists(file, ec)) continue;
    std::string reason;
    auto e = inspect(file, &reason);
    // The first library of that name on the path is the one meant: a broken
    // one is an error naming it, never replaced by one further down (the
    // build tree's, say) without a word.
    if (!e)
      throw Error(fmt::format("{} plugin '{}': library {} rejected: {} (it comes first on the plugin path)",
                              kind_name, name, file.string(), reason));
    if (e->plugin.info.kind == kind && e->plugin.name == name) direct = std::move(e);
    break;
  }
  Scan s;
  if (direct) s.found.push_back(std::move(*direct));
  else s = scan(paths);
  const Entry* match = nullptr;
  const Entry* other_kind = nullptr;
  for (const auto& e : s.found) {
    if (e.plugin.name != name) continue;
    if (e.plugin.info.kind == kind) {
      match = &e;
      break;
    }
    if (!other_kind) other_kind = &e;
  }
  if (!match) {
    // A library named after the plugin that was rejected says why.
    for (const auto& r : s.rejected)
      if (name_from_file(r.library) == name)
        throw Error(fmt::format("{} plugin '{}': library {} rejected: {}", kind_name, name, r.library.string(),
                                r.reason));
    if (other_kind)
      throw Error(fmt::format("{} plugin '{}': library {} holds a {} plugin named '{}', not a {} plugin", kind_name,
                              name, other_kind->plugin.library.string(), to_string(other_kind->plugin.info.kind),
                              name, kind_name));
    std::string list;
    std::string best;
    std::size_t best_d = std::string::npos;
    for (const auto& e : s.found) {
      if (e.plugin.info.kind != kind) continue;
      list += fmt::format("{}{} ({})", list.empty() ? "" : ", ", e.plugin.name, e.plugin.library.string());
      // The distance is at least the length difference: a name far from
      // this one in length (a megabyte of it) is no misspelling of it.
      const std::size_t gap = name.size() > e.plugin.name.size() ? name.size() - e.plugin.name.size()
                                                                  : e.plugin.name.size() - name.size();
      if (gap > std::max<std::size_t>(2, name.size() / 3)) continue;
      const std::size_t d = internal::edit_distance(name, e.plugin.name);
      if (d < best_d) {
        best_d = d;
        best = e.plugin.name;
      }
    }
    const std::string hint = !best.empty() && best_d <= std::max<std::size_t>(2, name.size() / 3)
                                 ? fmt::format(" (did you mean '{}'?)", best)
                                 : "";
    throw Error(fmt::format("no {} plugin named '{}'{}; {} plugins found: {}; searched: {}", kind_name,
                            internal::excerpt(name), hint,
                            kind_name, list.empty() ? "none" : list, join_paths(paths)));
  }
  return *match;
}

}  // namespace

const KeySpec* find_key(const PluginDescription& description, std::string_view key) {
  for (const auto& k : description.keys)
    if (k.name == key) return &k;
  return nullptr;
}

PluginLoader::PluginLoader(std::vector<fs::path> extra_paths) {
  auto add = [&](const fs::path& p, bool only_if_exists) {
    if (p.empty()) return;
    std::error_code ec;
    if (only_if_exists && !fs::is_directory(p, ec)) return;
    const fs::path norm = fs::absolute(p, ec).lexically_normal();
    if (std::find(paths_.begin(), paths_.end(), norm) == paths_.end()) paths_.push_back(norm);
  };
  for (const auto& p : extra_paths) add(p, false);
  if (const char* env = std::getenv("CGDA_PLUGIN_PATH")) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const std::size_t colon = rest.find(':');
      add(fs::path(std::string(rest.substr(0, colon))), false);
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  // The build tree's plugin folder only for the build tree's libcgda: an
  // installed copy must not pick up the plugins of the tree it was built in.
  if (loaded_from_build_tree()) add(fs::path(CGDA_BUILD_PLUGIN_DIR), true);
  // The plugins installed with this libcgda: <prefix>/lib/libcgda.so beside
  // <prefix>/lib/cgda/plugins. Found from the library itself, not from the
  // program (a third party's, anywhere) or the prefix it was configured
  // for, so that a moved prefix finds its own plugins, and finds them
  // before those of another install at the old place.
  try {
    const fs::path library = boost::dll::this_line_location().string();
    add(library.parent_path() / "cgda" / "plugins", true);
  } catch (const std::exception&) {
    // No library location (unusual platforms): the configured prefix still applies.
  }
  add(fs::path(CGDA_INSTALL_PLUGIN_DIR), true);
}

std::vector<FoundPlugin> PluginLoader::list(std::vector<std::string>* rejected) const {
  Scan s = scan(paths_);
  std::vector<FoundPlugin> out;
  for (auto& e : s.found) out.push_back(e.plugin);
  if (rejected)
    for (auto& r : s.rejected) rejected->push_back(fmt::format("{}: {}", r.library.string(), r.reason));
  return out;
}

FoundPlugin PluginLoader::find(PluginKind kind, const std::string& name) const {
  return locate(paths_, kind, name).plugin;
}

std::shared_ptr<void> PluginLoader::create_any(PluginKind kind, const std::string& name,
                                               const Config& config) const {
  const char* kind_name = to_string(kind);
  Entry match = locate(paths_, kind, name);
  // The library stays referenced by `library` until the object owns it, so an
  // exception from the factory is copied while its code is still loaded.
  std::shared_ptr<Library> library = std::move(match.library);
  auto [factory, destroy] = kind_ops(kind);
  void* object = nullptr;
  std::string failure;
  try {
    object = factory(*library, config);
  } catch (const std::exception& e) {
    failure = e.what();
  } catch (...) {
    failure = "unknown exception";
  }
  if (!failure.empty() || !object) {
    if (failure.empty()) failure = "the factory returned no object";
    throw Error(fmt::format("{} plugin '{}': {}", kind_name, name, failure));
  }
  return std::shared_ptr<void>(object, PluginDeleter{std::move(library), destroy});
}

std::shared_ptr<void> keep_library_of(const std::shared_ptr<const void>& like, void* object,
                                      void (*destroy)(void*)) {
  require(object != nullptr, "keep_library_of: no object to adopt");
  std::shared_ptr<Library> library;
  if (const PluginDeleter* d = std::get_deleter<PluginDeleter>(like)) library = d->library;
  return std::shared_ptr<void>(object, PluginDeleter{std::move(library), destroy});
}

}  // namespace cgda
