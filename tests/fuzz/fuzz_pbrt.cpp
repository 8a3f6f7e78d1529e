// libFuzzer target (issue #13, #14): a pbrt-v4 scene's bytes through the lexer, parser and
// translator, and the translation through the JSON loader, as `sweep import` and `sweep render
// SCENE.pbrt` take them. Bad input must be an InputError (one line, file:line:col); a crash, a
// sanitizer report, a hang, a memory blow-up or any other exception is a finding. Built with
// -DSWEEP_FUZZ=ON (scripts/fuzz).
#include <cstdint>
#include <string>

#include "renderer/api.h"
#include "renderer/error.h"
#include "renderer/pbrt/parser.h"
#include "renderer/pbrt/translate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    auto directives = sweep::pbrt::parse_text(text, "fuzz.pbrt");
    sweep::pbrt::ImportOptions opts;
    opts.file_for_messages = "fuzz.pbrt";
    auto result = sweep::pbrt::translate(directives, opts);
    auto scene = sweep::load_scene_json(std::move(result.scene), "fuzz.pbrt", {});
  } catch (const sweep::InputError&) {
  }
  return 0;
}
