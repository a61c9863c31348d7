// Fuzz target: the world loader (configs/worlds/*.toml: cgda::sim::WorldDescription,
// plugins/simbody/world.cc, with the object plugins it loads), then the
// simulator's assembly of that world around TEO's model (configs/teo/teo.urdf)
// without the reach check, which only costs time.
#include <cstdint>
#include <string_view>

#include "cgda/config.h"
#include "cgda/error.h"
#include "fuzz_support.h"
#include "simbody_simulator.h"
#include "world.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = cgda::fuzz::as_text(data, size);
  try {
    // [plugins] paths would let an input load any library on the machine.
    if (cgda::Config::parse(text, "world.toml").has("plugins")) return 0;
  } catch (const cgda::Error&) {
  }
  const auto file = cgda::fuzz::write_file("world.toml", text);
  try {
    cgda::sim::WorldDescription::load(file);
    const cgda::sim::SimbodySimulator sim(CGDA_SOURCE_DIR "/configs/teo/teo.urdf", file, false);
  } catch (const cgda::Error&) {
  }
  return 0;
}
