// libFuzzer target for one loader, chosen at compile time by
// GRASPCELL_FUZZ_KIND: every loader must accept any bytes, failing only with
// InputError. Anything else (a crash, a sanitizer report, another exception)
// is a finding.
#include "core/errors.hpp"
#include "fuzz_input.hpp"
#include "io/io.hpp"
#include "parsing/load.hpp"
#include "shapes/mesh.hpp"

namespace {

enum Kind { Scene, Gripper, Weights, Protocol, Ply, Pfm, MeshObj, MeshStl, MeshOff };

void load(Kind kind, const std::uint8_t* data, size_t size) {
  using graspcell::fuzz::input_file;
  switch (kind) {
    case Scene: graspcell::load_scene(input_file(data, size, ".yaml")); break;
    case Gripper: graspcell::load_gripper(input_file(data, size, ".yaml")); break;
    case Weights: graspcell::load_weights(input_file(data, size, ".yaml")); break;
    case Protocol: graspcell::load_protocol(input_file(data, size, ".yaml")); break;
    case Ply: graspcell::read_ply(input_file(data, size, ".ply")); break;
    case Pfm: graspcell::read_pfm(input_file(data, size, ".pfm")); break;
    case MeshObj: graspcell::load_mesh(input_file(data, size, ".obj"), 1.0); break;
    case MeshStl: graspcell::load_mesh(input_file(data, size, ".stl"), 1.0); break;
    case MeshOff: graspcell::load_mesh(input_file(data, size, ".off"), 1.0); break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  try {
    load(static_cast<Kind>(GRASPCELL_FUZZ_KIND), data, size);
  } catch (const graspcell::InputError&) {
  }
  return 0;
}
