// libFuzzer target (issue #13): an OBJ file's bytes through the scene loader's mesh path, as a
// scene's {"type": "obj", "file": ...} shape reads it (read_text_input's bounds, tinyobjloader's
// parser, the index and finiteness checks, the Embree build of the mesh). Bad input must be an
// InputError naming the file; anything else (a crash, a sanitizer report, a hang, a memory
// blow-up, another exception) is a finding. Built with -DSWEEP_FUZZ=ON (scripts/fuzz).
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "renderer/api.h"
#include "renderer/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // One file per process, rewritten for every input: the loader reads a path, as users' scenes do.
  static const std::string path = "/tmp/sweep-fuzz-obj-" + std::to_string(getpid()) + ".obj";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  nlohmann::json scene = {
      {"film", {{"resolution", {4, 4}}}},
      {"camera", {{"type", "pinhole"}, {"fov", 40}}},
      {"objects", {{{"shape", {{"type", "obj"}, {"file", path}}}, {"emission", {{"radiance", {1, 1, 1}}}}}}},
  };
  try {
    auto loaded = sweep::load_scene_json(std::move(scene), "fuzz.json", {});
  } catch (const sweep::InputError&) {
  }
  return 0;
}
