// The render loop: tiles shared out by oneTBB, every pixel's samples taken in order by one worker,
// so the image is bit-identical for any thread count.
#pragma once
#include <atomic>
#include <functional>
#include <stdexcept>

#include "renderer/base/integrator.h"
#include "renderer/image_io.h"
#include "renderer/scene.h"

namespace sweep {

struct RenderOptions {
  int spp = 0;          // 0: the scene's
  int threads = 0;      // 0: all cores
  std::optional<uint64_t> seed;  // unset: the scene's
  // Called from a monitoring thread about twice a second with the fraction done.
  std::function<void(double)> progress;
  // Set (from any thread) to stop the render early: each worker stops at its next pixel row and
  // render() throws RenderCancelled. Null: never checked, and the render is unchanged.
  const std::atomic<bool>* cancel = nullptr;
};

// What render() throws when RenderOptions::cancel was set.
struct RenderCancelled : std::runtime_error {
  RenderCancelled() : std::runtime_error("render cancelled") {}
};

struct RenderResult {
  Image image;                 // R, G, B (+ AOV channels), linear, in the film's colour space
  TraceStats stats;
  uint64_t nonfinite_samples = 0;  // NaN/Inf radiance samples, counted and dropped
  uint64_t samples = 0;
  double seconds = 0, cpu_seconds = 0;
  int spp = 0;
  uint64_t seed = 0;
  int threads = 0;
};

// The bare render loop; renderer/api.h's render_image() adds the header metadata.
RenderResult render(const Scene& scene, const RenderOptions& opts);

}  // namespace sweep
