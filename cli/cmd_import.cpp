// `sweep import SCENE.pbrt -o SCENE.json [--report] [--strict] [--pbrt-colors]`: translates a pbrt-v4 scene into a
// Sweep JSON scene (renderer/pbrt/, docs/pbrt-import.md). The translation is checked by loading
// it as `sweep render` would before anything is written, and the JSON is written atomically, so a
// bad scene leaves no output. --report prints every directive and parameter met (translated,
// approximated and how, ignored) on stdout; --strict refuses anything not translated exactly;
// --pbrt-colors gives RGB reflectances and emitters pbrt-v4's table spectra ("upsampling": "pbrt_table").
#include <filesystem>
#include <iostream>

#include "cli/command.h"
#include "renderer/api.h"
#include "renderer/image_io.h"
#include "renderer/pbrt/translate.h"

namespace sweep {
namespace {

struct Opts {
  std::string scene, output;
  bool report = false, strict = false, pbrt_colors = false;
};

CommandRegistration reg("import", "Translate a pbrt-v4 scene (.pbrt) into a Sweep JSON scene", [](CLI::App& app) {
  auto o = std::make_shared<Opts>();
  app.add_option("scene", o->scene, "pbrt-v4 scene file")->required();
  app.add_option("-o,--output", o->output, "Sweep scene to write (.json)")->required();
  app.add_flag("--report", o->report, "Print what became of every directive and parameter");
  app.add_flag("--strict", o->strict, "Refuse anything approximated or ignored");
  app.add_flag("--pbrt-colors", o->pbrt_colors,
               "RGB reflectances and emitters get pbrt-v4's interpolated-table spectra instead of Sweep's exact fit");
  return [o]() {
    require_output_file(o->output, "--output", {".json"});
    std::string folder = std::filesystem::path(o->output).parent_path().string();
    pbrt::ImportResult r = pbrt::import_pbrt(o->scene, {folder.empty() ? "." : folder, o->strict, o->scene, o->pbrt_colors});
    // The loader validates the translation (paths resolve against the output's folder). Its
    // messages name the output and a JSON path in it; the output is not written when it fails, so
    // the message leads with the pbrt file the user gave.
    try {
      load_scene_json(r.scene, o->output, {});
    } catch (const InputError& e) {
      throw InputError(o->scene + ": its translation does not load (nothing written): " + e.what());
    }
    write_text_file(o->output, r.scene.dump(1) + "\n");
    if (o->report) std::cout << pbrt::format_report(r.report);
    return kExitOk;
  };
});

}  // namespace
}  // namespace sweep
