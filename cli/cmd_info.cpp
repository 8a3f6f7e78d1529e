// `sweep info SCENE.json|SCENE.pbrt [--set PATH=VALUE ...]`: what the scene resolves to, as JSON on stdout;
// on stderr one warning line per object outside the focus sweep's depth or motion range.
#include <iostream>

#include "cli/command.h"
#include "renderer/api.h"

namespace sweep {
namespace {

struct Opts {
  std::string scene;
  std::vector<std::string> sets;
};

CommandRegistration reg("info", "Print what a scene resolves to (camera, lights, objects, motion) as JSON", [](CLI::App& app) {
  auto o = std::make_shared<Opts>();
  app.add_option("scene", o->scene, "Scene file (JSON, or pbrt-v4 .pbrt imported in memory)")->required();
  app.add_option("--set", o->sets, "Override a scene value by its JSON path")->take_all();
  return [o]() {
    auto scene = load_scene(o->scene, o->sets);
    std::cout << describe_scene(*scene).dump(2) << std::endl;
    for (const std::string& w : sweep_range_warnings(*scene)) std::cerr << "sweep: warning: " << w << "\n";
    return kExitOk;
  };
});

}  // namespace
}  // namespace sweep
