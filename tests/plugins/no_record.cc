// A library with a factory but no PluginInfo record.
#include <cstdlib>

#include "cgda/feature.h"

namespace {

cgda::Feature* make(const cgda::Config&) {
  std::abort();  // never reached: without a record nothing is called
}

}  // namespace

BOOST_DLL_ALIAS(make, cgda_plugin_factory)
