// `sweep noise IN -o OUT.exr --gaussian SIGMA [--poisson PHOTONS] --seed S`
// Adds deterministic synthetic sensor noise (post/noise.h) to every channel.
#include <memory>

#include "cli/post_options.h"
#include "post/noise.h"
#include "cli/command.h"
#include "renderer/error.h"

namespace sweep::post {
namespace {

struct Opts {
  std::string input, output;
  double gaussian = 0, photons = 0;
  uint64_t seed = 0;
};

CommandRegistration reg("noise", "Add Gaussian (and Poisson) noise, deterministic for a seed", [](CLI::App& app) {
  auto o = std::make_shared<Opts>();
  app.add_option("input", o->input, "Image (EXR or any format OIIO reads)")->required();
  app.add_option("-o,--output", o->output, "Output EXR")->required();
  app.add_option("--gaussian", o->gaussian, "Std of additive white Gaussian noise, [0,1] units")->required();
  auto* photons = app.add_option("--poisson", o->photons, "Shot noise: photons at pixel value 1");
  app.add_option("--seed", o->seed, "Seed of the noise")->required()->check(in_range(0, kMaxSeed));
  return [o, photons]() {
    NoiseParams p;
    p.gaussian_sigma = require_finite_nonnegative(o->gaussian, "--gaussian");
    if (photons->count()) p.poisson_photons = require_finite_positive(o->photons, "--poisson");
    p.seed = o->seed;
    require_output_file(o->output, "--output", {".exr"});
    Image img = read_input_image(o->input);
    add_noise(img, p);
    require_finite_result(img, o->output);
    write_exr(o->output, img);
    return kExitOk;
  };
});

}  // namespace
}  // namespace sweep::post
