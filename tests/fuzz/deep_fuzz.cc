// Fuzz target: deep structure, which byte-level fuzzing of whole files
// rarely reaches. The input is read as a recipe: its first byte picks a
// form, the next two a depth (up to 65535), the rest a filler; the text is
// built from them and read the way a tool reads it:
//   0  a TOML key of DEPTH dotted parts      (Config::parse)
//   1  TOML arrays nested DEPTH deep          (Config::parse)
//   2  TOML inline tables nested DEPTH deep   (Config::parse)
//   3  a --set value nested DEPTH deep        (Config::set)
//   4  XML elements nested DEPTH deep in a URDF (RobotModel::load)
//   5  a URDF chain of DEPTH joints           (RobotModel::load)
// Each once crashed a recursive parser past some depth; every one must end
// in a model, a config, or a cgda::Error, at any depth.
#include <cstdint>
#include <string>

#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/kinematics.h"
#include "fuzz_support.h"

namespace {

std::string repeat(std::string_view piece, std::size_t n) {
  std::string out;
  out.reserve(piece.size() * n);
  for (std::size_t k = 0; k < n; ++k) out += piece;
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  const int form = data[0] % 6;
  const std::size_t depth = static_cast<std::size_t>(data[1]) << 8 | data[2];
  std::string filler(cgda::fuzz::as_text(data + 3, size - 3));
  if (filler.size() > 64) filler.resize(64);
  try {
    switch (form) {
      case 0:
        (void)cgda::Config::parse("[run]\na" + repeat(".a", depth) + " = 1 # " + filler + "\n", "deep.toml");
        break;
      case 1:
        (void)cgda::Config::parse("x = " + repeat("[", depth) + filler + repeat("]", depth) + "\n", "deep.toml");
        break;
      case 2:
        (void)cgda::Config::parse("x = " + repeat("{a = ", depth) + "1" + repeat("}", depth) + "\n", "deep.toml");
        break;
      case 3: {
        cgda::Config c;
        c.set("run.x", repeat("[", depth) + filler + repeat("]", depth));
        break;
      }
      case 4: {
        const auto file = cgda::fuzz::write_file(
            "deep.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"r\"><link name=\"l\"/>" + repeat("<a>", depth) +
                             filler + repeat("</a>", depth) + "</robot>\n");
        (void)cgda::RobotModel::load(file);
        break;
      }
      default: {
        std::string urdf = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"l0\"/>\n";
        for (std::size_t k = 1; k <= depth; ++k)
          urdf += "<link name=\"l" + std::to_string(k) + "\"/><joint name=\"j" + std::to_string(k) +
                  "\" type=\"fixed\"><parent link=\"l" + std::to_string(k - 1) + "\"/><child link=\"l" +
                  std::to_string(k) + "\"/></joint>\n";
        (void)cgda::RobotModel::load(cgda::fuzz::write_file("chain.urdf", urdf + "</robot>\n"));
        break;
      }
    }
  } catch (const cgda::Error&) {
  }
  return 0;
}
