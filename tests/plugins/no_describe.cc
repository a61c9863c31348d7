// A library with a record of this cgda's ABI and a factory but no describe
// function (made by hand, not by CGDA_PLUGIN): the host could not check its
// table, so the loader refuses it like a library without a record.
#include <cstdlib>

#include "cgda/feature.h"

namespace {

cgda::Feature* make(const cgda::Config&) {
  std::abort();  // never reached: the library is refused first
}

}  // namespace

extern "C" BOOST_SYMBOL_EXPORT const cgda::PluginInfo cgda_plugin_info;
extern "C" BOOST_SYMBOL_EXPORT const cgda::PluginInfo cgda_plugin_info = {
    cgda::kPluginAbiVersion, cgda::PluginKind::feature, "nodescribe", "0.0.1", CGDA_COMPILER_ABI, CGDA_INTERFACE_HASH};
BOOST_DLL_ALIAS(make, cgda_plugin_factory)
