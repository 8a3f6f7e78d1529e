// libFuzzer target (issue #13): a scene file's bytes through the whole loader, as `sweep render`
// and `sweep info` read it (size and nesting limits, the JSON parser, every plugin's Params
// checks, textures, meshes, the camera's traceability probe, the Embree build). The contract is
// that bad input is an InputError: a crash, a sanitizer report, a hang (-timeout), a memory
// blow-up (-rss_limit_mb) or any other exception is a finding. Built with -DSWEEP_FUZZ=ON
// (scripts/fuzz); relative paths in an input resolve against the working folder.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "renderer/api.h"
#include "renderer/error.h"
#include "renderer/input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    nlohmann::json j = sweep::parse_json_input(text, "fuzz.json");
    auto scene = sweep::load_scene_json(std::move(j), "fuzz.json", {});
  } catch (const sweep::InputError&) {
    // The one-line error every bad input must become.
  }
  return 0;
}
