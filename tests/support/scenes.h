// Helpers for tests that build small scenes in memory and render them.
#pragma once
#include <string>

#include "renderer/render.h"

namespace sweep::test {

std::unique_ptr<Scene> scene_from(const json& j);
Image render_scene(const Scene& s, int spp, int threads = 0, uint64_t seed = 0);
// Luminance (CIE Y) of a linear sRGB pixel.
inline double luminance(const Image& img, int x, int y) {
  return 0.2126 * img.at(x, y, 0) + 0.7152 * img.at(x, y, 1) + 0.0722 * img.at(x, y, 2);
}

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};
// Runs the `sweep` binary with `args` (a shell-quoted string), capturing stdout and stderr.
CliResult run_sweep(const std::string& args);
// A fresh empty temporary folder for a test.
std::string temp_dir(const std::string& name);

}  // namespace sweep::test
