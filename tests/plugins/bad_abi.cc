// A library whose record claims ABI version 999: the loader must reject it
// before calling anything in it.
#include <cstdlib>

#include "cgda/feature.h"

namespace {

cgda::Feature* make(const cgda::Config&) {
  std::abort();  // never reached: the record is checked first
}

}  // namespace

extern "C" BOOST_SYMBOL_EXPORT const cgda::PluginInfo cgda_plugin_info;
extern "C" BOOST_SYMBOL_EXPORT const cgda::PluginInfo cgda_plugin_info = {
    999, cgda::PluginKind::feature, "badabi", "9.9.9", CGDA_COMPILER_ABI, CGDA_INTERFACE_HASH};
BOOST_DLL_ALIAS(make, cgda_plugin_factory)
