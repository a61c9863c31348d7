// A library whose record says it was built by a compiler of another major
// version: the loader must reject it before calling anything in it.
#include <cstdlib>

#include "cgda/feature.h"

namespace {

cgda::Feature* make(const cgda::Config&) {
  std::abort();  // never reached: the record is checked first
}

}  // namespace

extern "C" BOOST_SYMBOL_EXPORT const cgda::PluginInfo cgda_plugin_info;
extern "C" BOOST_SYMBOL_EXPORT const cgda::PluginInfo cgda_plugin_info = {
    cgda::kPluginAbiVersion, cgda::PluginKind::feature, "badcompiler", "0.0.1", "gcc 1 libstdc++ cxx11-abi",
    CGDA_INTERFACE_HASH};
BOOST_DLL_ALIAS(make, cgda_plugin_factory)
