// Plugins: shared libraries loaded with Boost.DLL. Each library holds one
// plugin and exports three symbols through CGDA_PLUGIN: a plain-data record
// (ABI version, kind, name, version), read and checked before anything else
// is called, a describe function (the plugin's keys, PluginDescription) and
// a factory. Every object a plugin makes holds a reference to
// its library, so the library stays loaded as long as any object lives.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <boost/config.hpp>
#include <boost/dll/alias.hpp>

#include "cgda/abi.h"
#include "cgda/config.h"
#include "cgda/options.h"

namespace cgda {

// The layout of PluginInfo, the one thing read from a library before its
// other fields can be trusted: bumped when the record changes. Changes to
// the interfaces themselves are caught by the interface hash (cgda/abi.h,
// generated from the headers), and the compiler's ABI by CGDA_COMPILER_ABI.
inline constexpr int kPluginAbiVersion = 2;
inline constexpr const char* kPluginInterfaceHash = CGDA_INTERFACE_HASH;

#define CGDA_PLUGIN_STR2(x) #x
#define CGDA_PLUGIN_STR(x) CGDA_PLUGIN_STR2(x)
// What the C++ ABI between a plugin and the host depends on: the compiler
// family and major version, the standard library and its ABI (not the whole
// version string: a distribution's patch release keeps the ABI).
#if defined(__clang__)
#define CGDA_COMPILER_FAMILY "clang " CGDA_PLUGIN_STR(__clang_major__)
#elif defined(__GNUC__)
#define CGDA_COMPILER_FAMILY "gcc " CGDA_PLUGIN_STR(__GNUC__)
#else
#define CGDA_COMPILER_FAMILY "unknown-compiler"
#endif
#if defined(_LIBCPP_VERSION)
#define CGDA_STDLIB_ABI " libc++ abi" CGDA_PLUGIN_STR(_LIBCPP_ABI_VERSION)
#elif defined(__GLIBCXX__) && _GLIBCXX_USE_CXX11_ABI
#define CGDA_STDLIB_ABI " libstdc++ cxx11-abi"
#elif defined(__GLIBCXX__)
#define CGDA_STDLIB_ABI " libstdc++ old-abi"
#else
#define CGDA_STDLIB_ABI " unknown-stdlib"
#endif
#define CGDA_COMPILER_ABI CGDA_COMPILER_FAMILY CGDA_STDLIB_ABI

enum class PluginKind : int { feature = 1, simulator = 2, optimizer = 3, strategy = 4, robot = 5, world_object = 6 };
const char* to_string(PluginKind kind);

// Plain data: read from the library before any C++ object crosses.
struct PluginInfo {
  int abi_version;
  PluginKind kind;
  const char* name;
  const char* version;
  const char* compiler;        // CGDA_COMPILER_ABI of the compiler the plugin was built with
  const char* interface_hash;  // CGDA_INTERFACE_HASH of the headers it was built against
};

class Feature;
class Simulator;
class Optimizer;
class Strategy;
class Robot;
class WorldObject;

template <class T> struct KindOf;
template <> struct KindOf<Feature> { static constexpr PluginKind value = PluginKind::feature; };
template <> struct KindOf<Simulator> { static constexpr PluginKind value = PluginKind::simulator; };
template <> struct KindOf<Optimizer> { static constexpr PluginKind value = PluginKind::optimizer; };
template <> struct KindOf<Strategy> { static constexpr PluginKind value = PluginKind::strategy; };
template <> struct KindOf<Robot> { static constexpr PluginKind value = PluginKind::robot; };
template <> struct KindOf<WorldObject> { static constexpr PluginKind value = PluginKind::world_object; };

// KeySpec, one declared key: cgda/options.h.

// What a plugin says of itself, in code: every plugin class has
//   static cgda::PluginDescription describe();
struct PluginDescription {
  std::string summary;              // one line: what the plugin does
  std::vector<KeySpec> keys;        // every key its table may hold
  std::vector<std::string> gives;   // feature plugins: the feature names (or how they are formed)
};

// A factory takes the plugin's own config table (keys it does not read are
// reported as unknown by the host) and returns a new object.
template <class T>
using Factory = T* (*)(const Config& config);

struct FoundPlugin {
  PluginInfo info;     // strings copied into the fields below
  std::string name;
  std::string version;
  std::filesystem::path library;
  PluginDescription description;  // what Class::describe() returned (a host-owned copy)
};

// A declared key of `description` named `key` (dotted for nested tables),
// or nullptr.
const KeySpec* find_key(const PluginDescription& description, std::string_view key);

// Finds and loads plugins. Search order: `extra_paths` (from the config),
// CGDA_PLUGIN_PATH (':'-separated), the build tree, the install prefix.
class PluginLoader {
 public:
  explicit PluginLoader(std::vector<std::filesystem::path> extra_paths = {});

  const std::vector<std::filesystem::path>& search_paths() const { return paths_; }

  // Every plugin library in the search paths (first one wins for a name).
  // Libraries whose record is missing or has another ABI are skipped and
  // reported in `rejected` ("path: reason").
  std::vector<FoundPlugin> list(std::vector<std::string>* rejected = nullptr) const;

  // Loads plugin `name` of kind T and calls its factory. Errors name what was
  // asked, the kind, the paths searched and the plugins of that kind found;
  // a wrong ABI or kind names the library and both values.
  template <class T>
  std::shared_ptr<T> create(const std::string& name, const Config& config) const {
    return std::static_pointer_cast<T>(create_any(KindOf<T>::value, name, config));
  }

  // Plugin `name` of `kind` without constructing it: its record checked and
  // its description read. Errors as create()'s.
  FoundPlugin find(PluginKind kind, const std::string& name) const;

 private:
  std::shared_ptr<void> create_any(PluginKind kind, const std::string& name,
                                   const Config& config) const;
  std::vector<std::filesystem::path> paths_;
};

// A plugin table (`plugin = NAME` and its keys, e.g. [strategy]) checked
// against the declarations of the plugin it names, and the view the plugin
// is made with: the table merged with its sub-table named after the plugin
// ([strategy.oet]; the sub-table's keys win). Sub-tables named after other
// plugins of `kind` are checked against their plugin's declarations and left
// unread by this one. An undeclared key, or a sub-table that names no plugin
// of `kind` and is no key the plugin declares, is a cgda::Error naming the
// file, line and key, the plugin's keys, a "did you mean", and the other
// plugins of `kind` that take the key. `host_keys` are keys the host itself
// reads in such a table besides `plugin` (a [[features]] table's `mind`).
Config plugin_table(const PluginLoader& loader, PluginKind kind, const Config& table,
                    const std::vector<std::string>& host_keys = {});

// Wraps an object made by plugin code so that it keeps `like`'s library
// loaded (for objects a plugin object creates, e.g. Simulator::clone()).
std::shared_ptr<void> keep_library_of(const std::shared_ptr<const void>& like, void* object,
                                      void (*destroy)(void*));
template <class T>
std::shared_ptr<T> adopt(const std::shared_ptr<const T>& like, std::unique_ptr<T> object) {
  return std::static_pointer_cast<T>(keep_library_of(
      like, object.release(), [](void* p) { delete static_cast<T*>(p); }));
}

}  // namespace cgda

// One per plugin library: CGDA_PLUGIN(Simulator, SimbodySimulator, "simbody", "0.1.0")
// Class must be constructible from `const cgda::Config&` and have
// `static cgda::PluginDescription describe();`.
#define CGDA_PLUGIN(Interface, Class, Name, Version)                                          \
  extern "C" BOOST_SYMBOL_EXPORT const ::cgda::PluginInfo cgda_plugin_info;                   \
  extern "C" BOOST_SYMBOL_EXPORT const ::cgda::PluginInfo cgda_plugin_info = {                \
      ::cgda::kPluginAbiVersion, ::cgda::KindOf<::cgda::Interface>::value, Name, Version,     \
      CGDA_COMPILER_ABI, CGDA_INTERFACE_HASH};                                                \
  namespace {                                                                                 \
  ::cgda::Interface* cgda_plugin_make(const ::cgda::Config& config) {                         \
    return new Class(config);                                                                 \
  }                                                                                           \
  ::cgda::PluginDescription cgda_plugin_describe_class() { return Class::describe(); }        \
  }                                                                                           \
  BOOST_DLL_ALIAS(cgda_plugin_describe_class, cgda_plugin_describe)                           \
  BOOST_DLL_ALIAS(cgda_plugin_make, cgda_plugin_factory)
