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
  double seconds = 0;      // wall time of the run
  bool timed_out = false;  // killed by run_sweep_bounded's time limit
};
// Runs the `sweep` binary with `args` (a shell-quoted string), capturing stdout and stderr;
// `prefix` goes before the binary (a wrapper such as "prlimit --as=N -- ").
CliResult run_sweep(const std::string& args, const std::string& prefix = "");

// Limits of a hostile input's run (issue #13): a bad input must fail fast and small, so the
// hostile-input tables run `sweep` killed after kHostileSeconds and under an address-space limit
// of kHostileMiB (every command needs under 0.8 GiB for these inputs: Embree's and TBB's arenas,
// OpenImageIO's ~260 libraries; an input that makes it allocate its claimed size fails).
// AddressSanitizer reserves terabytes of shadow address space, so under it only the time limit
// applies, scaled by its slowdown.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif
inline constexpr int kHostileSeconds = kAddressSanitizer ? 120 : 30;
inline constexpr int kHostileMiB = 1536;
CliResult run_sweep_bounded(const std::string& args);
// A fresh empty temporary folder for a test.
std::string temp_dir(const std::string& name);

}  // namespace sweep::test
